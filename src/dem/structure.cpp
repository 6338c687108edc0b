#include "quicksand/dem/structure.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace quicksand::dem {
namespace {

// The intervals of at most `spacing` that fill `span` evenly (0 for a span of zero).
int intervals(double span, double spacing) {
  // A span that is a whole number of spacings to round-off takes that number, not one more.
  return span <= 0.0 ? 0 : static_cast<int>(std::ceil(span / spacing * (1.0 - 1e-12)));
}

}  // namespace

StructureSpheres box_shell(const scene::Structure& structure) {
  StructureSpheres shell;
  const double d = structure.sphere_diameter, r = 0.5 * d;
  shell.radius = r;
  const scene::Box& box = structure.box;
  std::array<double, 3> low{}, span{};
  for (int a = 0; a < 3; ++a) {
    low[static_cast<std::size_t>(a)] = box.min[a] + r;
    span[static_cast<std::size_t>(a)] = box.max[a] - box.min[a] - d;
  }
  const auto at = [&](int a, int i, int n) { return low[static_cast<std::size_t>(a)] + (n == 0 ? 0.0 : span[static_cast<std::size_t>(a)] * i / n); };
  const auto step = [&](int a, int n) { return n == 0 ? 0.0 : span[static_cast<std::size_t>(a)] / n; };

  const int nx = intervals(span[0], structure.base_spacing), ny = intervals(span[1], structure.base_spacing);
  shell.base_spacing_x = step(0, nx);
  shell.base_spacing_y = step(1, ny);
  shell.base_columns = static_cast<std::size_t>(nx + 1);
  shell.base_rows = static_cast<std::size_t>(ny + 1);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      shell.centres.emplace_back(at(0, i, nx), at(1, j, ny), low[2]);
      shell.x_face.push_back(0);
    }

  const int mx = intervals(span[0], structure.wall_spacing), my = intervals(span[1], structure.wall_spacing);
  const int mz = intervals(span[2], structure.wall_spacing);
  shell.wall_spacing_x = step(0, mx);
  shell.wall_spacing_y = step(1, my);
  shell.wall_spacing_z = step(2, mz);
  for (int k = 1; k <= mz; ++k)
    for (int j = 0; j <= my; ++j)
      for (int i = 0; i <= mx; ++i)
        if (i == 0 || i == mx || j == 0 || j == my) {
          shell.centres.emplace_back(at(0, i, mx), at(1, j, my), at(2, k, mz));
          shell.x_face.push_back(static_cast<signed char>(i == 0 ? -1 : i == mx ? 1 : 0));
        }

  const double sphere_volume = 4.0 / 3.0 * M_PI * r * r * r;
  shell.density = structure.mass / (static_cast<double>(shell.centres.size()) * sphere_volume);
  return shell;
}

bool reaches_into(const scene::Box& box, const Vector3& x, double r) {
  double distance_squared = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double outside = std::max({box.min[a] - x[a], 0.0, x[a] - box.max[a]});
    distance_squared += outside * outside;
  }
  return distance_squared < r * r;
}

}  // namespace quicksand::dem
