#pragma once
// The coupling tests' scene: a column of water, periodic across, on 4 mm cells, with one solid
// phase of quartz whose particles the test places itself.
#include <optional>
#include <sstream>
#include <string>

namespace coupling_test {

struct Column {
  double width = 0.008;   // across, x and y [m] (a multiple of 4 mm)
  double height = 0.024;  // [m] (a multiple of 4 mm)
  double diameter = 1.9e-3;
  double restitution = 0.6;
  double viscosity = 1.0e-3;  // [Pa s]
  std::string drag = "di-felice";
  std::string void_fraction = "divided";
  // Water let in through the floor at this superficial velocity [m/s] and out at the top; none:
  // a closed box.
  std::optional<double> inflow;
  double tolerance = 1e-9, linear_tolerance = 1e-10;
  // Discs (dem.grain_shape = "disc") across a slab one 4 mm cell thick in y, periodic in x only.
  bool discs = false;
};

inline std::string column_scene(const Column& c) {
  std::ostringstream s;
  s.precision(12);
  const int across = static_cast<int>(c.width / 4e-3 + 0.5), up = static_cast<int>(c.height / 4e-3 + 0.5);
  s << "model = \"cfd-dem\"\n[domain]\ndimension = 3\nlength = [" << c.width << ", " << (c.discs ? 4e-3 : c.width) << ", " << c.height << "]\n"
    << (c.discs ? "periodic = [\"x\"]" : "periodic = [\"x\", \"y\"]") << "\n[mesh]\ncells = [" << across << ", " << (c.discs ? 1 : across) << ", " << up << "]\n"
    << "[fluid]\ndensity = 1000.0\nviscosity = " << c.viscosity << "\n"
    << "[[solids]]\ndiameter = " << c.diameter << "\ndensity = 2650.0\nrestitution = " << c.restitution << "\nfriction_angle = 30.0\n"
    << "[solids.dem]\nyoungs_modulus = 8.0e6\npoisson_ratio = 0.3\nfriction_coefficient = 0.5\n"
    << "[closures]\ndrag = \"" << c.drag << "\"\ncontact = \"hertz-mindlin\"\neps_star = 0.4\n"
    << "[walls]\nfluid = \"free-slip\"\nsolids = \"free-slip\"\n";
  if (c.inflow)
    s << "[[boundaries]]\nname = \"inlet\"\ntype = \"velocity-inflow\"\nside = \"z-\"\nvelocity = " << *c.inflow << "\n"
      << "[[boundaries]]\nname = \"outlet\"\ntype = \"pressure-outflow\"\nside = \"z+\"\npressure = 0.0\npressure_reference = \"gauge\"\n";
  s << "[time]\nend = 1.0\ndt = 1.0e-3\n[numerics]\ntolerance = " << c.tolerance << "\nlinear_tolerance = " << c.linear_tolerance
    << "\nmax_outer_iterations = 200\n[dem]\nvoid_fraction = \"" << c.void_fraction << "\"\n";
  if (c.discs) s << "grain_shape = \"disc\"\n";
  return s.str();
}

}  // namespace coupling_test
