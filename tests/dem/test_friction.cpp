// Friction and rolling resistance of a sphere on a plane wall, against Newton's laws by hand.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>

#include "quicksand/dem/engine.hpp"
#include "sand.hpp"

using namespace quicksand::dem;
using namespace dem_test;

namespace {

constexpr double g = 9.81;
constexpr double friction = 0.5;

// The static Hertz overlap of a sphere resting on a wall of the same sand under its weight:
// (4/3) E* sqrt(r) delta^(3/2) = m g n  ->  delta = (3 m g n/(4 E* sqrt r))^(2/3). Starting there
// avoids a bounce at the start.
double resting_overlap(double normal_gravity) {
  return std::pow(3.0 * sphere_mass * normal_gravity / (4.0 * sand_pair_modulus * std::sqrt(radius)), 2.0 / 3.0);
}

// One sphere on the floor z = 0 (Hertz-Mindlin, e = 0.6), gravity tilted by `angle` about y so
// that the slope runs down +x: g = 9.81 (sin a, 0, -cos a).
DemEngine sphere_on_slope(double angle, bool rotation_held, double rolling = 0.0, const Vector3& velocity = Vector3::Zero(),
                          const Vector3& spin = Vector3::Zero()) {
  DemSettings settings = open_box(ContactLaw::hertz_mindlin, sand(0.6, friction, rolling));
  settings.walls = {PlaneWall{2, false, 0.0, 0.0, {}}};
  settings.gravity = Vector3(g * std::sin(angle), 0.0, -g * std::cos(angle));
  settings.rolling_resistance = rolling > 0.0;
  settings.time_step = 5e-6;  // 1/10 of the Rayleigh time's 0.2 x 5e-5 s
  Particles p;
  p.add_sphere(Vector3(0, 0, radius - resting_overlap(g * std::cos(angle))), radius, density, 0, velocity, spin);
  if (rotation_held) p.inertia[0] = std::numeric_limits<double>::infinity();
  return DemEngine(settings, p);
}

}  // namespace

TEST_CASE("a sphere that cannot turn stays put on a slope below tan(a) = mu and slides above", "[dem][friction]") {
  SECTION("tan(a) = 0.9 mu: it sticks") {
    DemEngine engine = sphere_on_slope(std::atan(0.9 * friction), true);
    engine.run(40000);  // 0.2 s
    // Only the tangential spring's stretch, F_t/k_t = m g sin(a)/(8 G* sqrt(r delta)) ~ 1e-7 m.
    CHECK(std::abs(engine.particles().position[0].x()) < 1e-6);
    CHECK(std::abs(engine.particles().velocity[0].x()) < 1e-5);
  }
  SECTION("tan(a) = 1.1 mu: it slides at g (sin a - mu cos a)") {
    const double angle = std::atan(1.1 * friction);
    DemEngine engine = sphere_on_slope(angle, true);
    engine.run(20000);
    const double v1 = engine.particles().velocity[0].x(), t1 = engine.time();
    engine.run(20000);
    const double acceleration = (engine.particles().velocity[0].x() - v1) / (engine.time() - t1);
    CHECK(acceleration == Approx(g * (std::sin(angle) - friction * std::cos(angle))).epsilon(0.01));
  }
}

TEST_CASE("a free sphere rolls down a slope without slipping at 5/7 g sin(a)", "[dem][friction]") {
  // Rolling without slip needs |F_t| = (2/7) m g sin(a) <= mu m g cos(a): tan(a) <= 7 mu/2.
  const double angle = std::atan(0.8 * friction);
  DemEngine engine = sphere_on_slope(angle, false);
  engine.run(20000);
  const double v1 = engine.particles().velocity[0].x(), t1 = engine.time();
  engine.run(20000);
  const auto& p = engine.particles();
  CHECK((p.velocity[0].x() - v1) / (engine.time() - t1) == Approx(5.0 / 7.0 * g * std::sin(angle)).epsilon(0.01));
  // No slip: the contact point is at rest, v = w_y l (l = r - delta/2, the lever arm).
  CHECK(p.angular_velocity[0].y() * radius == Approx(p.velocity[0].x()).epsilon(0.01));
}

TEST_CASE("constant-torque rolling resistance stops a rolling sphere at 7 v0^2/(10 mu_r g)", "[dem][friction][rolling]") {
  // A sphere (mass m, radius R, I = 2/5 m R^2) rolls without slip along +x on a level floor with
  // speed v and spin w = v/R about +y. The floor pushes up F_n = m g, pulls back with friction f
  // (along +x, to be found) and resists the spin with M_r = mu_r R F_n (R* = R for a wall):
  //   m dv/dt = f,   I dw/dt = -f R - M_r   (f at the contact point, R below the centre),
  // and no slip keeps dv/dt = R dw/dt, so  I a/R = -m a R - mu_r R m g, i.e.
  //   a = -mu_r m g R^2/(I + m R^2) = -mu_r g/(2/5 + 1) = -(5/7) mu_r g.
  // Constant deceleration from v0: the sphere stops after s = v0^2/(2|a|) = 7 v0^2/(10 mu_r g).
  // (f = (5/7) mu_r m g <= mu m g: no slip while mu_r <= 7 mu/5.)
  const double mu_r = 0.1, v0 = 0.1;
  DemEngine engine = sphere_on_slope(0.0, false, mu_r, Vector3(v0, 0, 0), Vector3(0, v0 / radius, 0));
  double travelled = -1.0;
  for (long n = 0; n < 1000000 && travelled < 0.0; ++n) {
    engine.step();
    if (engine.particles().velocity[0].x() <= 0.0) travelled = engine.particles().position[0].x();
  }
  REQUIRE(travelled > 0.0);
  CHECK(travelled == Approx(7.0 * v0 * v0 / (10.0 * mu_r * g)).epsilon(0.02));
}
