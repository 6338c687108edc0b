// The DEM's energy budget against energies found by hand: a dashpot's share of an impact, the
// friction that brings a sliding sphere to rolling, a moving floor's work, and the balance of a
// settling box to the integrator's order.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "quicksand/dem/packing.hpp"
#include "sand.hpp"

using namespace quicksand::dem;
using namespace dem_test;

namespace {

constexpr double g = 9.81;

DemSettings on_a_floor(ContactLaw law, const Material& material) {
  DemSettings settings = open_box(law, material);
  settings.walls = {PlaneWall{2, false, 0.0, 0.0, {}}};
  settings.gravity = Vector3(0, 0, -g);
  settings.energy_budget = true;
  return settings;
}

// The overlap at which the floor carries a resting sphere's weight m g: Hertz's
// (4/3) E* sqrt(r) delta^(3/2) = m g, or the linear spring's k_n delta = m g.
double resting_overlap(ContactLaw law) {
  return law == ContactLaw::hertz_mindlin ? std::pow(3.0 * sphere_mass * g / (4.0 * sand_pair_modulus * std::sqrt(radius)), 2.0 / 3.0)
                                          : sphere_mass * g / linear_stiffness;
}

// 200 spheres of 0.8-1.2 mm dropped from random places in a closed 5 x 5 x 12 mm box, Hertz-Mindlin
// with the seepage column's friction and rolling resistance, at `fraction` of the largest stable step.
DemEngine settling_box(double fraction, int threads = 1) {
  DemSettings settings;
  settings.contact_law = ContactLaw::hertz_mindlin;
  settings.materials = {sand(0.6, 0.5, 0.1)};
  settings.wall_material = settings.materials[0];
  settings.rolling_resistance = true;
  settings.domain.origin = Vector3::Zero();
  settings.domain.length = Vector3(5e-3, 5e-3, 12e-3);
  for (int a = 0; a < 3; ++a)
    for (bool high : {false, true}) settings.walls.push_back(PlaneWall{a, high, high ? settings.domain.length[a] : 0.0, 0.0, {}});
  settings.gravity = Vector3(0, 0, -g);
  settings.energy_budget = true;
  settings.threads = threads;
  const SizeSampler sizes(quicksand::scene::SizeDistribution{{0.8e-3, 1.2e-3}, {1.0}});
  Particles p = insert_random_count(settings.domain, InsertionRegion{Vector3::Zero(), settings.domain.length}, sizes, density, 0, 200, 3);
  settings.time_step = fraction * settings.time_step_safety * characteristic_contact_time(settings, p);
  return DemEngine(settings, std::move(p));
}

double relative_residual(const DemEngine& engine) {
  const EnergyBudget b = engine.energy_budget();
  return b.residual(engine.mechanical_energy()) / b.gravity_work;
}

}  // namespace

TEST_CASE("a sphere dropped onto a floor: its dashpot dissipates (1 - e^2) of the impact's kinetic energy", "[dem][energy]") {
  // A linear spring-dashpot of restitution e returns the sphere at e times its impact speed, so
  // over the impact the dashpot takes (1 - e^2) 0.5 m v^2. The sphere starts 10 um above the
  // floor moving down at 0.5 m/s; velocity Verlet is exact under a constant force, so it meets
  // the floor with 0.5 m v^2 = 0.5 m v0^2 + m g h.
  // The tolerance: the dashpot sees the half-step velocity, which makes the restitution first order
  // in dt, about 0.75 dt/t_c (tests/closures/test_contact.cpp): 7.5e-4 at dt = t_c/1000; and
  // gravity's impulse over the contact, m g t_c against m v (t_c = pi sqrt(m/k_n) = 1.2e-5 s),
  // shifts the rebound by about 2 g t_c/v = 4.6e-4. Together 1.2e-3.
  // The balance: the springs' work against their stored energy errs where a contact opens and
  // closes, by k_n delta_n delta_n+1 / 2 with the overlaps of the steps on either side, of order
  // (pi dt/t_c)^2 = 1e-5 of the impact's energy; nothing else is left.
  const double t_c = std::numbers::pi * std::sqrt(sphere_mass / linear_stiffness);
  const double gap = 1e-5, v0 = 0.5;
  for (double e : {0.3, 0.6, 0.9}) {
    CAPTURE(e);
    DemSettings settings = on_a_floor(ContactLaw::linear_spring_dashpot, sand(e));
    settings.time_step = t_c / 1000.0;
    Particles p;
    p.add_sphere(Vector3(0, 0, radius + gap), radius, density, 0, Vector3(0, 0, -v0));
    DemEngine engine(settings, p);
    const double impact = 0.5 * sphere_mass * v0 * v0 + sphere_mass * g * gap;
    bool touched = false;
    for (long n = 0; n < 100000; ++n) {
      engine.step();
      const bool touching = engine.normal_elastic_energy() > 0.0;
      touched = touched || touching;
      if (touched && !touching) break;
    }
    REQUIRE(touched);
    REQUIRE(engine.normal_elastic_energy() == 0.0);
    REQUIRE(engine.particles().velocity[0].z() > 0.0);
    const EnergyBudget b = engine.energy_budget();
    // Ratios to the expected energies, which are nanojoules: a failure then shows the relative error.
    CHECK(b.normal_damping / ((1.0 - e * e) * impact) == Approx(1.0).epsilon(1.2e-3));
    CHECK(b.tangential_dissipation == 0.0);
    CHECK(b.rolling_dissipation == 0.0);
    CHECK(b.wall_work == 0.0);
    CHECK(std::abs(b.residual(engine.mechanical_energy())) / impact < 1e-5);
  }
}

TEST_CASE("a sphere launched sliding without spin ends rolling at 5/7 of its speed, friction taking m v0^2 / 7", "[dem][energy][friction]") {
  // A sphere (m, r, I = 2/5 m r^2) sliding at v0 on a level floor: friction mu m g at the contact
  // point slows it and spins it up until the point is at rest, v = w l (l = r - delta/2, the lever
  // arm to the contact point, delta the resting overlap). Friction, weight and the normal force
  // have no moment about the contact point, so m v l + I w is kept (by the integrator too, to
  // round-off: each half kick changes m v by F_t h and I w by l n x F_t h): rolling starts at
  //   v = v0 / (1 + I/(m l^2))   (5/7 v0 for l = r),
  // and as nothing is stored once the tangential spring has relaxed, friction has taken
  //   0.5 m v0^2 - 0.5 (m + I/l^2) v^2   (m v0^2 / 7 for l = r).
  // With l = r - delta/2 these hold to round-off, so the tolerance is round-off's over the steps;
  // the sliding lasts 2 v0/(7 mu g) = 5.8 ms, three times that is run.
  const double mu = 0.5, v0 = 0.1;
  const double sliding_time = 2.0 * v0 / (7.0 * mu * g);
  for (const auto& [law, dt] : {std::pair{ContactLaw::hertz_mindlin, 5e-6}, std::pair{ContactLaw::linear_spring_dashpot, 5e-7}}) {
    CAPTURE(static_cast<int>(law));
    DemSettings settings = on_a_floor(law, sand(0.6, mu));
    settings.time_step = dt;
    const double delta = resting_overlap(law);
    Particles p;
    p.add_sphere(Vector3(0, 0, radius - delta), radius, density, 0, Vector3(v0, 0, 0));
    DemEngine engine(settings, p);
    engine.run(static_cast<long>(3.0 * sliding_time / dt));
    const double lever = radius - 0.5 * delta, inertia = 0.4 * sphere_mass * radius * radius;
    const double rolling_speed = v0 / (1.0 + inertia / (sphere_mass * lever * lever));
    const double friction = 0.5 * sphere_mass * v0 * v0 - 0.5 * (sphere_mass + inertia / (lever * lever)) * rolling_speed * rolling_speed;
    CHECK(rolling_speed / v0 == Approx(5.0 / 7.0).epsilon(1e-3));  // the lever's correction: delta/r ~ 4e-4
    CHECK(friction / (sphere_mass * v0 * v0 / 7.0) == Approx(1.0).epsilon(1e-3));
    const auto& s = engine.particles();
    CHECK(s.velocity[0].x() == Approx(rolling_speed).epsilon(1e-9));
    CHECK(s.angular_velocity[0].y() * lever == Approx(rolling_speed).epsilon(1e-9));
    const EnergyBudget b = engine.energy_budget();
    CHECK(b.tangential_dissipation / friction == Approx(1.0).epsilon(1e-9));
    CAPTURE(b.normal_damping, b.gravity_work);
    CHECK(std::abs(b.normal_damping) / friction < 1e-9);
    CHECK(std::abs(b.gravity_work) / friction < 1e-9);
    CHECK(std::abs(b.residual(engine.mechanical_energy())) / friction < 1e-9);
  }
}

TEST_CASE("a floor that starts to rise under a resting sphere: it works m g u per second, and the dashpot takes 0.5 m u^2",
          "[dem][energy][wall]") {
  // The floor moves up at u from t = 0 under a sphere resting on it (Hertz-Mindlin, e = 0.6). In
  // the floor's frame, inertial, the sphere starts at its resting overlap moving down at u, and
  // the damped contact ends it at rest there: the dashpot dissipates that relative kinetic
  // energy 0.5 m u^2, whatever e and however the scheme damps. The contact at rest is a spring
  // S_n = 2 E* sqrt(r delta) = 92 N/m, w = sqrt(S_n/m) = 8.1e3 rad/s; u = 1 mm/s swings the overlap
  // by u/w = 1.2e-7 m against the resting 2.2e-7 m, so the contact never opens and the clamp never
  // acts, and the swing decays in 1/(zeta w) = 0.8 ms (zeta = 0.16 for e = 0.6), 60 times within
  // the 50 ms run. What is left is the springs' error in the balance, (w dt)^2/8 = 2e-4 of the
  // oscillation's energy at dt = 5 us. Once at rest on the floor the sphere rises with it, the
  // floor carrying its weight: the floor's work grows by m g u per second, gravity's falls by as much.
  const double u = 1e-3;
  DemSettings settings = on_a_floor(ContactLaw::hertz_mindlin, sand(0.6));
  settings.walls[0].velocity = u;
  settings.time_step = 5e-6;
  Particles p;
  p.add_sphere(Vector3(0, 0, radius - resting_overlap(ContactLaw::hertz_mindlin)), radius, density, 0);
  DemEngine engine(settings, p);
  engine.run(10000);  // 50 ms
  const EnergyBudget settled = engine.energy_budget();
  const double relative = 0.5 * sphere_mass * u * u;
  CHECK(settled.normal_damping / relative == Approx(1.0).epsilon(2e-4));
  CHECK(engine.particles().velocity[0].z() == Approx(u).epsilon(1e-6));
  engine.run(2000);  // 10 ms more
  const EnergyBudget later = engine.energy_budget();
  const double carried = sphere_mass * g * u * 10e-3;
  CHECK((later.wall_work - settled.wall_work) / carried == Approx(1.0).epsilon(1e-6));
  CHECK((later.gravity_work - settled.gravity_work) / carried == Approx(-1.0).epsilon(1e-6));
  CHECK(std::abs(later.residual(engine.mechanical_energy())) / later.wall_work < 1e-6);
}

TEST_CASE("a closed box of spheres settling: gravity's work is the change of kinetic and stored energy plus the dissipation, "
          "to second order in dt",
          "[dem][energy]") {
  // Each force part's work is summed half kick by half kick as the kick changes the kinetic energy
  // (engine.hpp, EnergyBudget), so only the springs' work against their stored energy can miss,
  // by velocity Verlet's own energy error: second order in dt, bounded. Expected order 2; the
  // level at the default step (0.2 of the Rayleigh time, 8 us) is of order (pi dt/t_c)^2 / 8 =
  // 2.4e-3 of the energy that passes through the springs, t_c = 0.18 ms being Hertz's contact
  // time of two of these spheres meeting at 0.1 m/s, and gravity's work bounds that energy.
  // 0.15 s: the box has come to rest (its kinetic energy 5e-8 of gravity's work, the rolling
  // resistance's chatter; the last grains slip at 0.08 to 0.13 s).
  double residual[2];
  for (int k = 0; k < 2; ++k) {
    DemEngine engine = settling_box(k == 0 ? 1.0 : 0.5);
    engine.run(std::lround(0.15 / engine.time_step()));
    const EnergyBudget b = engine.energy_budget();
    CAPTURE(k, b.gravity_work, b.normal_damping, b.tangential_dissipation, b.rolling_dissipation);
    CHECK(engine.translational_kinetic_energy() + engine.rotational_kinetic_energy() < 1e-5 * b.gravity_work);
    CHECK(b.normal_damping > 0.1 * b.gravity_work);
    CHECK(b.tangential_dissipation > 0.1 * b.gravity_work);
    CHECK(b.rolling_dissipation > 0.1 * b.gravity_work);
    CHECK(b.wall_work == 0.0);
    CHECK(b.external_work == 0.0);
    residual[k] = relative_residual(engine);
    CHECK(std::abs(residual[k]) < 2.4e-3);
  }
  const double order = std::log2(std::abs(residual[0] / residual[1]));
  CAPTURE(residual[0], residual[1]);
  CHECK(order == Approx(2.0).margin(0.3));
}

TEST_CASE("the energy budget leaves the motion as it is, bit for bit", "[dem][energy]") {
  const auto run = [](bool budget) {
    DemEngine box = settling_box(1.0);
    DemSettings settings = box.settings();
    settings.energy_budget = budget;
    DemEngine engine(settings, box.particles());
    engine.run(1500);
    return engine.particles();
  };
  const Particles with = run(true), without = run(false);
  CHECK(with.position == without.position);
  CHECK(with.velocity == without.velocity);
  CHECK(with.angular_velocity == without.angular_velocity);
}

TEST_CASE("a sphere taken out carries its kinetic energy out of the budget", "[dem][energy][boundaries]") {
  // Two spheres falling apart from each other; one is taken out half way. What it held leaves
  // with it, and the opening half kick of the next step, whose works the closing one counted
  // ahead, does not move it: the balance stays closed to round-off.
  DemSettings settings = on_a_floor(ContactLaw::hertz_mindlin, sand(0.6));
  settings.time_step = 5e-6;
  Particles p;
  p.add_sphere(Vector3(-3e-3, 0, 5e-3), radius, density, 0, Vector3(0, 0, -0.1));
  p.add_sphere(Vector3(3e-3, 0, 5e-3), radius, density, 0, Vector3(0.05, 0, -0.2), Vector3(100, 0, 0));
  DemEngine engine(settings, p);
  engine.run(200);
  const std::size_t second = engine.particles().id[0] == 1 ? 0 : 1;
  const double carried = 0.5 * sphere_mass * engine.particles().velocity[second].squaredNorm() +
                         0.5 * engine.particles().inertia[second] * engine.particles().angular_velocity[second].squaredNorm();
  std::vector<bool> out(2, false);
  out[second] = true;
  REQUIRE(engine.remove_spheres(out) == 1);
  CHECK(engine.energy_budget().removed / carried == Approx(1.0).epsilon(1e-12));
  engine.run(200);
  const EnergyBudget b = engine.energy_budget();
  CHECK(b.removed / carried == Approx(1.0).epsilon(1e-12));
  CHECK(std::abs(b.residual(engine.mechanical_energy())) / b.gravity_work < 1e-12);
}

TEST_CASE("the energy budget on two threads sums what one thread sums, to round-off", "[dem][energy][threads]") {
  // The threads sum each sphere's forces and the budget's sums in another order: the motion
  // agrees to round-off, which the contacts amplify step by step; after 1500 steps of the
  // falling spheres the sums agree to 1e-9.
  const auto budget = [](int threads) {
    DemEngine engine = settling_box(1.0, threads);
    engine.run(1500);
    return engine.energy_budget();
  };
  const EnergyBudget one = budget(1), two = budget(2);
  CHECK(two.gravity_work / one.gravity_work == Approx(1.0).epsilon(1e-9));
  CHECK(two.normal_damping / one.normal_damping == Approx(1.0).epsilon(1e-9));
  CHECK(two.tangential_dissipation / one.tangential_dissipation == Approx(1.0).epsilon(1e-9));
  CHECK(two.rolling_dissipation / one.rolling_dissipation == Approx(1.0).epsilon(1e-9));
}

TEST_CASE("a sphere falling through a wall's opening stores nothing in the wall, and leaves with its energy", "[dem][energy][boundaries]") {
  // The floor has a 2 mm slot the sphere drops through: nothing pushes it, so nothing is stored
  // (normal_elastic_energy counts no wall contact over an opening) and it falls freely; taken out
  // below, it carries its kinetic energy away, and gravity's work over the fall is all of it.
  DemSettings settings = on_a_floor(ContactLaw::hertz_mindlin, sand(0.6));
  settings.walls[0].openings = {WallOpening{{-1e-3, 1e-3}, {-1e-3, 1e-3}}};
  settings.time_step = 5e-6;
  Particles p;
  p.add_sphere(Vector3(0, 0, 1e-3), radius, density, 0);
  DemEngine engine(settings, p);
  double largest_stored = 0.0;
  for (long n = 0; n < 4000; ++n) {  // 20 ms: from z = 1 mm to -1 mm
    engine.step();
    largest_stored = std::max(largest_stored, engine.normal_elastic_energy() + engine.tangential_elastic_energy());
  }
  CHECK(largest_stored == 0.0);
  REQUIRE(engine.particles().position[0].z() < -radius);
  const double carried = engine.translational_kinetic_energy();
  REQUIRE(engine.remove_spheres({true}) == 1);
  const EnergyBudget b = engine.energy_budget();
  CHECK(b.removed / carried == Approx(1.0).epsilon(1e-12));
  CHECK(b.gravity_work / carried == Approx(1.0).epsilon(1e-12));
  CHECK(b.normal_damping == 0.0);
  CHECK(std::abs(b.residual(engine.mechanical_energy())) / carried < 1e-12);
}

TEST_CASE("the energy budget is refused when it is off", "[dem][energy]") {
  DemSettings settings = on_a_floor(ContactLaw::linear_spring_dashpot, sand(0.6));
  settings.energy_budget = false;
  Particles p;
  p.add_sphere(Vector3(0, 0, 2 * radius), radius, density, 0);
  const DemEngine engine(settings, p);
  CHECK_THROWS_AS(engine.energy_budget(), std::logic_error);
}
