// Two-sphere and sphere-wall normal collisions run through the engine: the restitution the
// material asks for and Hertz's contact time.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

#include "quicksand/dem/engine.hpp"
#include "sand.hpp"

using namespace quicksand::dem;
using namespace dem_test;

namespace {

struct Bounce {
  double restitution;  // separation speed / impact speed
  double duration;     // time with the spheres overlapping [s] (a damped push ends a little before)
};

// Let the engine run until the contact made has ended; the relative speed along x before and after.
Bounce collide(DemEngine& engine, const std::function<double(const DemEngine&)>& approach_speed) {
  const double impact = approach_speed(engine);
  double touching_since = -1.0, duration = -1.0;
  for (long n = 0; n < 10000000; ++n) {
    engine.step();
    const bool touching = engine.contact_count() > 0 || engine.normal_elastic_energy() > 0.0;
    if (touching && touching_since < 0.0) touching_since = engine.time() - 0.5 * engine.time_step();
    if (!touching && touching_since >= 0.0) {
      duration = engine.time() - 0.5 * engine.time_step() - touching_since;
      return {-approach_speed(engine) / impact, duration};
    }
  }
  FAIL("the collision never ended");
  return {};
}

// Velocity Verlet with the damping seeing the half-step velocity is first order for damped
// contacts: the restitution's error is about 0.75 dt/t_c (tests/closures/test_contact.cpp), so
// dt = t_c/1000 leaves under 1e-3 against the 1% asked; the duration is known to a step.
constexpr double steps_per_contact = 1000.0;
constexpr double impact_speed = 0.5;  // m/s

DemEngine two_spheres(ContactLaw law, double restitution, double contact_time, bool across_periodic_face = false) {
  DemSettings settings = open_box(law, sand(restitution));
  settings.time_step = contact_time / steps_per_contact;
  Particles p;
  if (across_periodic_face) {
    // The same head-on collision, seen through the periodic x faces of a 5 mm box.
    settings.domain.origin = Vector3::Zero();
    settings.domain.length = Vector3(5e-3, 5e-3, 5e-3);
    settings.domain.periodic = {true, true, true};
    p.add_sphere(Vector3(4.4e-3, 2.5e-3, 2.5e-3), radius, density, 0, Vector3(impact_speed / 2, 0, 0));
    p.add_sphere(Vector3(0.5e-3, 2.5e-3, 2.5e-3), radius, density, 0, Vector3(-impact_speed / 2, 0, 0));
  } else {
    p.add_sphere(Vector3(-0.6e-3, 0, 0), radius, density, 0, Vector3(impact_speed / 2, 0, 0));
    p.add_sphere(Vector3(0.6e-3, 0, 0), radius, density, 0, Vector3(-impact_speed / 2, 0, 0));
  }
  return DemEngine(settings, p);
}

double approach_of_pair(const DemEngine& e) {
  // The particles may have been sorted: find them by id.
  const auto& p = e.particles();
  const std::size_t left = p.id[0] == 0 ? 0 : 1, right = 1 - left;
  return p.velocity[left].x() - p.velocity[right].x();
}

const double m_eff = sphere_mass / 2.0;
constexpr double r_eff = radius / 2.0;

}  // namespace

TEST_CASE("two spheres collide head on: linear spring-dashpot restitution", "[dem][collision]") {
  for (double e : {0.3, 0.6, 0.9}) {
    CAPTURE(e);
    // The undamped spring's half period pi sqrt(m*/k_n) (the damped push is shorter; it only sets dt).
    const double t_c = std::numbers::pi * std::sqrt(m_eff / linear_stiffness);
    DemEngine engine = two_spheres(ContactLaw::linear_spring_dashpot, e, t_c);
    const Bounce b = collide(engine, approach_of_pair);
    CHECK(b.restitution == Approx(e).epsilon(0.01));
  }
  SECTION("elastic: the spheres overlap for half the spring's period, pi sqrt(m*/k_n)") {
    const double t_c = std::numbers::pi * std::sqrt(m_eff / linear_stiffness);
    DemEngine engine = two_spheres(ContactLaw::linear_spring_dashpot, 1.0, t_c);
    const Bounce b = collide(engine, approach_of_pair);
    CHECK(b.duration == Approx(t_c).epsilon(0.01));
    CHECK(b.restitution == Approx(1.0).epsilon(0.01));
  }
}

TEST_CASE("two spheres collide head on: Hertz-Mindlin restitution and contact time", "[dem][collision]") {
  // Hertz (Johnson 1985, section 11.4): t_c = 2.87 (m*^2/(R* E*^2 v))^(1/5), E* = E/(2 (1 - nu^2)).
  const double t_hertz = 2.87 * std::pow(m_eff * m_eff / (r_eff * sand_pair_modulus * sand_pair_modulus * impact_speed), 0.2);
  SECTION("elastic: the contact lasts Hertz's time") {
    DemEngine engine = two_spheres(ContactLaw::hertz_mindlin, 1.0, t_hertz);
    const Bounce b = collide(engine, approach_of_pair);
    CHECK(b.duration == Approx(t_hertz).epsilon(0.02));
    CHECK(b.restitution == Approx(1.0).epsilon(0.01));
  }
  SECTION("damped: the restitution asked") {
    for (double e : {0.3, 0.6, 0.9}) {
      CAPTURE(e);
      DemEngine engine = two_spheres(ContactLaw::hertz_mindlin, e, t_hertz);
      CHECK(collide(engine, approach_of_pair).restitution == Approx(e).epsilon(0.01));
    }
  }
  SECTION("the same collision through the periodic faces") {
    DemEngine engine = two_spheres(ContactLaw::hertz_mindlin, 0.6, t_hertz, true);
    CHECK(collide(engine, approach_of_pair).restitution == Approx(0.6).epsilon(0.01));
  }
}

TEST_CASE("a sphere bounces off a wall with the wall's material", "[dem][collision][wall]") {
  // Sphere-wall: R* = r, m* = m, E* from both materials (here both the sand).
  const double t_hertz = 2.87 * std::pow(sphere_mass * sphere_mass / (radius * sand_pair_modulus * sand_pair_modulus * impact_speed), 0.2);
  SECTION("restitution, and Hertz's time when elastic") for (double e : {0.3, 0.6, 1.0}) {
    CAPTURE(e);
    DemSettings settings = open_box(ContactLaw::hertz_mindlin, sand(e));
    settings.walls = {PlaneWall{2, false, 0.0, 0.0, {}}};
    settings.time_step = t_hertz / steps_per_contact;
    Particles p;
    p.add_sphere(Vector3(0, 0, radius + 1e-5), radius, density, 0, Vector3(0, 0, -impact_speed));
    DemEngine engine(settings, p);
    const Bounce b = collide(engine, [](const DemEngine& en) { return -en.particles().velocity[0].z(); });
    CHECK(b.restitution == Approx(e).epsilon(0.01));
    if (e == 1.0) CHECK(b.duration == Approx(t_hertz).epsilon(0.02));
  }
  SECTION("a stiffer wall: E* from both materials shortens the contact") {
    Material steel = sand(1.0);
    steel.youngs_modulus = 2e11;
    steel.poisson_ratio = 0.3;
    const double E_eff = 1.0 / ((1.0 - poisson * poisson) / young + (1.0 - 0.09) / 2e11);
    const double t_steel = 2.87 * std::pow(sphere_mass * sphere_mass / (radius * E_eff * E_eff * impact_speed), 0.2);
    DemSettings settings = open_box(ContactLaw::hertz_mindlin, sand(1.0));
    settings.wall_material = steel;
    settings.walls = {PlaneWall{2, false, 0.0, 0.0, {}}};
    settings.time_step = t_steel / steps_per_contact;
    Particles p;
    p.add_sphere(Vector3(0, 0, radius + 1e-5), radius, density, 0, Vector3(0, 0, -impact_speed));
    DemEngine engine(settings, p);
    const Bounce b = collide(engine, [](const DemEngine& en) { return -en.particles().velocity[0].z(); });
    CHECK(b.duration == Approx(t_steel).epsilon(0.02));
  }
}
