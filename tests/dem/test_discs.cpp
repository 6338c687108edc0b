// Discs (dem.grain_shape = "disc", seed 004's PFC2D grains): cylinders across a slab, moving in
// the x-z plane and turning about y.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "quicksand/dem/from_scene.hpp"
#include "quicksand/dem/packing.hpp"
#include "quicksand/scene/scene.hpp"
#include "sand.hpp"

using namespace quicksand;
using namespace quicksand::dem;
using namespace dem_test;

TEST_CASE("a disc's mass and inertia are a cylinder's, and a sieve class's count per mass goes as 1/d^2", "[dem][discs]") {
  const GrainShape disc = GrainShape::disc(2e-3);
  Particles p;
  p.add_grain(disc, Vector3(0, 1e-3, 0), 0.5e-3, 2650.0, 0);
  // m = rho pi r^2 T = 2650 pi 0.25e-6 2e-3; I = m r^2 / 2 about the axis.
  const double m = 2650.0 * std::numbers::pi * 0.25e-6 * 2e-3;
  CHECK(p.mass[0] == Approx(m).epsilon(1e-14));
  CHECK(p.inertia[0] == Approx(0.5 * m * 0.25e-6).epsilon(1e-14));
  // Two single-size classes of 0.5 and 1 mm, half the mass each: spheres number 8 : 1 (d^3),
  // discs 4 : 1 (d^2).
  const scene::SizeDistribution two{{0.5e-3, 0.5e-3, 1e-3, 1e-3}, {0.5, 0.0, 0.5}};
  CHECK(SizeSampler(two).number_fractions()[0] == Approx(8.0 / 9.0).epsilon(1e-12));
  CHECK(SizeSampler(two, disc).number_fractions()[0] == Approx(4.0 / 5.0).epsilon(1e-12));
  // The mean disc's volume: pi T/4 (0.8 x 0.25e-6 + 0.2 x 1e-6) m3.
  CHECK(SizeSampler(two, disc).mean_volume() == Approx(std::numbers::pi * 2e-3 / 4.0 * (0.8 * 0.25e-6 + 0.2 * 1e-6)).epsilon(1e-12));
}

namespace {

DemSettings disc_box(double friction, double restitution) {
  DemSettings settings = open_box(ContactLaw::linear_spring_dashpot, sand(restitution, friction));
  settings.grains = GrainShape::disc(1e-3);
  return settings;
}

}  // namespace

TEST_CASE("two discs collide head on: the restitution asked, in half the spring's period at their m*", "[dem][discs][collision]") {
  // The linear law takes the pair's m* = m/2 with the disc's own mass rho pi r^2 T: the contact
  // lasts pi sqrt(m*/k_n) undamped (3.7 times a sphere's of that radius: m_disc / m_sphere = 3T/4r).
  const double T = 1e-3, m = density * std::numbers::pi * radius * radius * T;
  const double t_c = std::numbers::pi * std::sqrt(0.5 * m / linear_stiffness);
  for (double e : {0.6, 1.0}) {
    CAPTURE(e);
    DemSettings settings = disc_box(0.0, e);
    settings.time_step = t_c / 1000.0;
    Particles p;
    p.add_grain(settings.grains, Vector3(-0.6e-3, 0, 0), radius, density, 0, Vector3(0.25, 0, 0));
    p.add_grain(settings.grains, Vector3(0.6e-3, 0, 0), radius, density, 0, Vector3(-0.25, 0, 0));
    DemEngine engine(settings, p);
    double touching_since = -1.0, duration = -1.0;
    for (long n = 0; n < 100000 && duration < 0.0; ++n) {
      engine.step();
      const bool touching = engine.contact_count() > 0;
      if (touching && touching_since < 0.0) touching_since = engine.time();
      if (!touching && touching_since >= 0.0) duration = engine.time() - touching_since;
    }
    REQUIRE(duration > 0.0);
    const Particles& after = engine.particles();
    const double separation = std::abs(after.velocity[0].x() - after.velocity[1].x());
    // Velocity Verlet's damped restitution is first order, 0.75 dt/t_c (test_collisions.cpp).
    CHECK(separation / 0.5 == Approx(e).epsilon(0.01));
    if (e == 1.0) CHECK(duration == Approx(t_c).epsilon(0.01));
  }
}

TEST_CASE("an oblique frictional collision keeps discs in their plane, turning about y, momentum kept", "[dem][discs][collision]") {
  DemSettings settings = disc_box(0.5, 0.6);
  const double T = 1e-3, m = density * std::numbers::pi * radius * radius * T;
  settings.time_step = std::numbers::pi * std::sqrt(0.5 * m / linear_stiffness) / 200.0;
  Particles p;
  // Offset by 0.6 r along z, meeting at 0.3 m/s along x, one of them spinning: a glancing,
  // sliding contact.
  p.add_grain(settings.grains, Vector3(-0.49e-3, 0.5e-3, 0.0), radius, density, 0, Vector3(0.15, 0, 0), Vector3(0, 40.0, 0));
  p.add_grain(settings.grains, Vector3(0.49e-3, 0.5e-3, 0.3e-3), radius, density, 0, Vector3(-0.15, 0, 0));
  const auto momenta = [](const Particles& q) {
    Vector3 linear = Vector3::Zero();
    double angular_y = 0.0;  // about the origin: sum m (x v)_y + I w_y
    for (std::size_t i = 0; i < q.size(); ++i) {
      linear += q.mass[i] * q.velocity[i];
      angular_y += q.mass[i] * q.position[i].cross(q.velocity[i]).y() + q.inertia[i] * q.angular_velocity[i].y();
    }
    return std::pair{linear, angular_y};
  };
  DemEngine engine(settings, p);
  const auto [linear_before, angular_before] = momenta(engine.particles());
  bool touched = false;
  for (int n = 0; n < 4000; ++n) {
    engine.step();
    touched = touched || engine.contact_count() > 0;
  }
  REQUIRE(touched);
  const Particles& after = engine.particles();
  for (std::size_t i = 0; i < after.size(); ++i) {
    CHECK(after.position[i].y() == 0.5e-3);
    CHECK(after.velocity[i].y() == 0.0);
    CHECK(after.angular_velocity[i].x() == 0.0);
    CHECK(after.angular_velocity[i].z() == 0.0);
  }
  // The collision turned the second disc and moved both off the x axis.
  CHECK(std::abs(after.angular_velocity[1].y()) > 1.0);
  CHECK(std::abs(after.velocity[0].z()) > 1e-3);
  const auto [linear_after, angular_after] = momenta(after);
  const double scale = m * 0.15;
  CHECK((linear_after - linear_before).norm() < 1e-12 * scale);
  CHECK(std::abs(angular_after - angular_before) < 1e-12 * scale * 1e-3);
}

TEST_CASE("a scene's bed of discs settles in its slab and rests its buoyant weight on the box", "[dem][discs][packing]") {
  const std::filesystem::path file = std::filesystem::path(QUICKSAND_SOURCE_DIR) / "tests" / "data" / "disc_bed.toml";
  const scene::Scene scene = scene::load_scene(file);
  const std::filesystem::path packing_file = std::filesystem::temp_directory_path() / "quicksand_test_disc_packing.txt";
  std::filesystem::remove(packing_file);
  const ScenePacking packing = scene_packing(scene, packing_file);
  std::filesystem::remove(packing_file);
  const Particles& p = packing.particles;
  // 0.7 of the 8 x 6 mm region's area in discs of 0.5 to 1 mm: about 60.
  REQUIRE(p.size() > 40);
  double area = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(p.position[i].y() == 0.5);  // the slab's mid-plane
    CHECK(p.inertia[i] == Approx(0.5 * p.mass[i] * p.radius[i] * p.radius[i]).epsilon(1e-14));
    area += std::numbers::pi * p.radius[i] * p.radius[i];
  }
  // The inserted area is 0.7 x 8 x 6 mm2, to one disc's.
  CHECK(area == Approx(0.7 * 0.008 * 0.006).margin(std::numbers::pi * 0.25e-6));

  // At rest the box carries the discs' buoyant weight sum (rho - rho_f) pi r^2 T g, to within
  // walls_carry's bound (as for the structure on its bed, test_structures.cpp).
  const double g = 9.81, rho_f = scene.fluid.density, buoyancy = 1.0 - rho_f / scene.solids[0].density;
  double buoyant_weight = 0.0, total_mass = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    buoyant_weight += p.mass[i] * buoyancy * g;
    total_mass += p.mass[i];
  }
  DemSettings settings = dem_settings(scene);
  settings.gravity *= buoyancy;
  for (const PlaneWall& wall : settings.walls) CHECK(wall.axis != 1);
  DemEngine engine(settings, p);
  const auto [walls_force, bound] = walls_carry(engine, 4000, total_mass);
  CAPTURE(walls_force, buoyant_weight, bound, p.size());
  CHECK(std::abs(walls_force - buoyant_weight) <= bound);
  CHECK(bound < 0.01 * buoyant_weight);
}
