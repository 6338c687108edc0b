#pragma once
// The sand of the DEM tests: seed 003's scaled-down stiffness (E = 8 MPa, nu = 0.3), quartz
// density, 1 mm spheres; the linear law with seed 002's k_n = 1e5 N/m.
#include <algorithm>
#include <cmath>
#include <vector>
#include <numbers>

#include "quicksand/dem/engine.hpp"

namespace dem_test {

using quicksand::dem::Vector3;

constexpr double young = 8e6;
constexpr double poisson = 0.3;
constexpr double density = 2650.0;
constexpr double diameter = 1e-3;
constexpr double radius = diameter / 2;
constexpr double linear_stiffness = 1e5;
const double sphere_mass = density * std::numbers::pi * diameter * diameter * diameter / 6.0;

inline quicksand::dem::Material sand(double restitution, double friction = 0.0, double rolling = 0.0) {
  quicksand::dem::Material m;
  m.density = density;
  m.youngs_modulus = young;
  m.poisson_ratio = poisson;
  m.normal_stiffness = linear_stiffness;
  m.tangential_stiffness = linear_stiffness;
  m.friction = friction;
  m.rolling_friction = rolling;
  m.restitution = restitution;
  return m;
}

// An open box (no periodic axis, no wall, no gravity) with one material.
inline quicksand::dem::DemSettings open_box(quicksand::dem::ContactLaw law, const quicksand::dem::Material& material) {
  quicksand::dem::DemSettings s;
  s.contact_law = law;
  s.materials = {material};
  s.wall_material = material;
  s.domain.origin = Vector3(-0.01, -0.01, -0.01);
  s.domain.length = Vector3(0.02, 0.02, 0.02);
  return s;
}

// E* of two spheres of the test sand, or of a sphere and a wall of it (the wall's infinite radius
// changes R*, not its compliance): 1/E* = 2 (1 - nu^2)/E.
constexpr double sand_pair_modulus = young / (2.0 * (1.0 - poisson * poisson));

// The largest differences, sphere by sphere matched by id, of two runs' positions and velocities,
// and the largest speed of the first.
struct Difference {
  double position = 0, velocity = 0, speed = 0;
};
inline Difference difference(const quicksand::dem::Particles& one, const quicksand::dem::Particles& two) {
  std::vector<std::size_t> index_of_id(two.size());
  for (std::size_t i = 0; i < two.size(); ++i) index_of_id[static_cast<std::size_t>(two.id[i])] = i;
  Difference d;
  for (std::size_t i = 0; i < one.size(); ++i) {
    const std::size_t k = index_of_id[static_cast<std::size_t>(one.id[i])];
    d.speed = std::max(d.speed, one.velocity[i].norm());
    d.position = std::max(d.position, (one.position[i] - two.position[k]).norm());
    d.velocity = std::max(d.velocity, (one.velocity[i] - two.velocity[k]).norm());
  }
  return d;
}

// The walls' vertical push on the bodies, averaged over `steps` steps of `engine` (measured at
// every step), and the bound on its difference from the bodies' weight at rest: the change of
// their vertical momentum over that time T, at most 2 sqrt(2 M E) / T (Cauchy-Schwarz; M their
// mass, E the largest kinetic energy on the way).
struct WallsCarry {
  double force, bound;
};
inline WallsCarry walls_carry(quicksand::dem::DemEngine& engine, long steps, double total_mass) {
  double force = 0.0, largest_energy = engine.translational_kinetic_energy();
  for (long n = 0; n < steps; ++n) {
    engine.measure_next_forces();
    engine.step();
    for (const Vector3& on_wall : engine.wall_forces()) force -= on_wall.z() / static_cast<double>(steps);
    largest_energy = std::max(largest_energy, engine.translational_kinetic_energy());
  }
  const double duration = static_cast<double>(steps) * engine.time_step();
  return {force, 2.0 * std::sqrt(2.0 * total_mass * largest_energy) / duration};
}

}  // namespace dem_test
