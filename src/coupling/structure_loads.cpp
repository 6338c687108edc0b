#include "quicksand/coupling/structure_loads.hpp"

#include <algorithm>
#include <cmath>

namespace quicksand::coupling {

void structure_water_loads(const scene::Structure& structure, const dem::StructureSpheres& shell,
                           const std::vector<std::size_t>& member_of_shell, const dem::Particles& spheres,
                           const std::function<double(double, double)>& pressure_at_ground, double upstream_pressure,
                           double ground, double water_weight, std::vector<MemberLoad>& out) {
  const auto at = [&](std::size_t k) -> const dem::Vector3& { return spheres.position[member_of_shell.at(k)]; };
  // The body's axes now, from the base's corners (the base is the shell's first spheres, x fastest).
  const std::size_t columns = shell.base_columns, rows = shell.base_rows;
  const dem::Vector3 along_x = at(columns - 1) - at(0), along_y = at((rows - 1) * columns) - at(0);
  const dem::Vector3 x_axis = columns > 1 ? along_x.normalized() : dem::Vector3::UnitX();
  const dem::Vector3 up = columns > 1 && rows > 1 ? along_x.cross(along_y).normalized() : dem::Vector3::UnitZ();

  const double length_x = structure.box.max[0] - structure.box.min[0], length_y = structure.box.max[1] - structure.box.min[1];
  const double height = structure.box.max[2] - structure.box.min[2];
  // U: the pore pressure under each base sphere over its share of the footprint.
  const double base_share = length_x * length_y / static_cast<double>(shell.base_count());
  for (std::size_t k = 0; k < shell.base_count(); ++k) {
    const dem::Vector3& x = at(k);
    out.push_back({member_of_shell[k], std::max(pressure_at_ground(x.x(), x.y()), 0.0) * base_share * up});
  }
  // F_x: the upstream water's hydrostatic pressure on the face towards it, p = rho_f g (h_w - z)
  // from its level h_w = p_upstream / (rho_f g) above the ground. The face is cut into bands, one
  // per layer of its spheres, between the midpoints of the layers' heights (the lowest from the
  // base's underside, the highest to the top); each band's force, the pressure's exact integral
  // over it, is shared equally by its layer's spheres. Heights are the body's, from its base's
  // underside, which stands where the base's corners are now.
  const double depth = upstream_pressure / water_weight;
  if (depth <= 0.0) return;
  std::vector<double> layers;  // the face spheres' heights above the underside, ascending
  for (std::size_t k = shell.base_count(); k < shell.centres.size(); ++k)
    if (shell.x_face[k] == structure.upstream_side) layers.push_back(shell.centres[k].z() - structure.box.min[2]);
  std::sort(layers.begin(), layers.end());
  layers.erase(std::unique(layers.begin(), layers.end(), [](double a, double b) { return std::abs(a - b) < 1e-12; }), layers.end());
  if (layers.empty()) return;
  double underside = 0.0;
  for (std::size_t corner : {std::size_t{0}, columns - 1, (rows - 1) * columns, rows * columns - 1}) underside += at(corner).z();
  underside = underside / 4.0 - shell.radius - ground;  // above the ground [m]
  // The force per unit width on the band [a, b] of heights: rho_f g integral of (h_w - z)+ dz.
  const auto band_force = [&](double a, double b) {
    const double low = underside + a, high = std::min(underside + b, depth);
    return high > low ? water_weight * (depth * (high - low) - 0.5 * (high * high - low * low)) : 0.0;
  };
  const dem::Vector3 into_the_body = -static_cast<double>(structure.upstream_side) * x_axis;
  for (std::size_t j = 0; j < layers.size(); ++j) {
    const double a = j == 0 ? 0.0 : 0.5 * (layers[j - 1] + layers[j]);
    const double b = j + 1 == layers.size() ? height : 0.5 * (layers[j] + layers[j + 1]);
    const double force = band_force(a, b) * length_y;
    if (force <= 0.0) continue;
    std::vector<std::size_t> layer;
    for (std::size_t k = shell.base_count(); k < shell.centres.size(); ++k)
      if (shell.x_face[k] == structure.upstream_side && std::abs(shell.centres[k].z() - structure.box.min[2] - layers[j]) < 1e-12)
        layer.push_back(k);
    for (std::size_t k : layer) out.push_back({member_of_shell[k], force / static_cast<double>(layer.size()) * into_the_body});
  }
}

}  // namespace quicksand::coupling
