// DEM contact laws: two-sphere collisions integrated here, the Coulomb slider with its history,
// rolling resistance, and evaluation through the registry.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>

#include "quicksand/closures/contact.hpp"
#include "quicksand/closures/contact_kernels.hpp"
#include "quicksand/closures/registry.hpp"

using namespace quicksand::closures;
using std::numbers::pi;

namespace {

// Seed 003's sand, scaled-down stiffness on purpose: E = 8 MPa, nu = 0.3, d = 1 mm, rho = 2650 kg/m3.
constexpr double young = 8e6;
constexpr double poisson = 0.3;
constexpr double diameter = 1e-3;
constexpr double density = 2650.0;
const double mass = density * pi * diameter * diameter * diameter / 6.0;
const double m_eff = mass / 2.0;             // two equal spheres
constexpr double r_eff = diameter / 4.0;     // R* = r r/(r + r)
constexpr double impact_speed = 0.5;         // m/s
constexpr double linear_stiffness = 1e5;     // N/m, seed 002's k_n

struct Collision {
  double restitution;  // separation speed / impact speed
  double duration;     // time during which the contact pushes, F_n > 0 [s]
};

// Two spheres of mass `mass` meet head-on along x at `impact_speed` and are integrated with velocity
// Verlet (half kick, drift, force, half kick) until they part. The force may depend on the
// velocity; as in LIGGGHTS it sees the half-step velocity, which makes the scheme first order in
// dt for damped contacts: the restitution and duration errors measured are about 0.75 dt/t_c, so
// dt = t_c/2000 leaves 4e-4, well inside the 0.5% (restitution) and 1% (duration) asked.
Collision collide(const std::function<double(double, double)>& repulsion, double step) {
  double x_i = 0.0, x_j = diameter;  // touching at t = 0
  double v_i = impact_speed / 2.0, v_j = -impact_speed / 2.0;
  double a_i = 0.0, a_j = 0.0;
  double t = 0.0, pushed_until = -1.0;
  for (long n = 0; n < 100000000; ++n) {
    v_i += 0.5 * step * a_i;
    v_j += 0.5 * step * a_j;
    x_i += step * v_i;
    x_j += step * v_j;
    t += step;
    const double overlap = diameter - (x_j - x_i);
    const double force = overlap > 0.0 ? repulsion(overlap, v_i - v_j) : 0.0;  // d(delta)/dt = v_i - v_j
    a_i = -force / mass;
    a_j = force / mass;
    v_i += 0.5 * step * a_i;
    v_j += 0.5 * step * a_j;
    // The push ends between the last step with a force and the first without (to half a step);
    // with the force clamped at zero that comes a little before delta returns to zero.
    if (force <= 0.0 && pushed_until < 0.0 && n > 0) pushed_until = t - 0.5 * step;
    if (overlap <= 0.0 && n > 0) return {-(v_i - v_j) / impact_speed, pushed_until};
  }
  FAIL("the spheres never separated");
  return {};
}

constexpr double restitution_tolerance = 0.005;
constexpr double time_tolerance = 0.01;

}  // namespace

TEST_CASE("linear spring-dashpot: a two-sphere collision gives back e and t_c", "[contact]") {
  // e = 0.05 is overdamped (zeta > 1), the others underdamped.
  for (double e : {0.05, 0.3, 0.6, 0.9}) {
    CAPTURE(e);
    const LinearSpringDashpot law{linear_stiffness, linear_stiffness, e};
    const double t_c = law.contact_time(m_eff);
    // The closure's own force, clamped at zero: the restitution asked and the contact time stated.
    const Collision c = collide([&](double delta, double v_n) { return law.normal(delta, v_n, m_eff).force; }, t_c / 2000.0);
    CHECK(c.restitution == Approx(e).epsilon(restitution_tolerance));
    CHECK(c.duration == Approx(t_c).epsilon(time_tolerance));
    // The same dashpot allowed to pull until delta = 0 restitutes exp(-pi zeta/sqrt(1 - zeta^2)),
    // the textbook relation: less than e, since pulling at the end slows the parting spheres.
    if (law.damping_ratio < 1.0) {
      const double zeta = law.damping_ratio;
      const auto pulling = collide([&](double delta, double v_n) { return linear_stiffness * delta + law.normal(delta, v_n, m_eff).damping * v_n; },
                                   t_c / 2000.0);
      CHECK(pulling.restitution == Approx(std::exp(-pi * zeta / std::sqrt(1.0 - zeta * zeta))).epsilon(restitution_tolerance));
      CHECK(pulling.restitution < e);
    }
  }
  SECTION("undamped (e = 1): elastic bounce lasting pi sqrt(m*/k)") {
    const LinearSpringDashpot law{linear_stiffness, linear_stiffness, 1.0};
    const double t_c = pi * std::sqrt(m_eff / linear_stiffness);
    const Collision c = collide([&](double delta, double v_n) { return law.normal(delta, v_n, m_eff).force; }, t_c / 2000.0);
    CHECK(c.restitution == Approx(1.0).epsilon(restitution_tolerance));
    CHECK(c.duration == Approx(t_c).epsilon(time_tolerance));
    CHECK(law.contact_time(m_eff) == Approx(t_c).epsilon(1e-12));
  }
}

TEST_CASE("linear spring-dashpot: the clamped restitution, its inverse, coefficients and clamp", "[contact]") {
  // zeta = 1/2 by hand: x = zeta/sqrt(1 - zeta^2) = 1/sqrt(3), atan x = pi/6, so the spheres part
  // at w t = pi - pi/3 and e = exp(-(2 pi/3)/sqrt(3)) = 0.2984...
  CHECK(clamped_dashpot_restitution(0.5) == Approx(std::exp(-2.0 * pi / (3.0 * std::sqrt(3.0)))).epsilon(1e-14));
  CHECK(damping_ratio_from_restitution(std::exp(-2.0 * pi / (3.0 * std::sqrt(3.0)))) == Approx(0.5).epsilon(1e-12));
  // Continuous through critical damping, where both branches give exp(-2).
  CHECK(clamped_dashpot_restitution(1.0 - 1e-7) == Approx(std::exp(-2.0)).epsilon(1e-5));
  CHECK(clamped_dashpot_restitution(1.0 + 1e-7) == Approx(std::exp(-2.0)).epsilon(1e-5));
  // Monotone falling: more damping, less restitution.
  double previous = 1.0;
  for (double zeta = 0.05; zeta < 20.0; zeta *= 1.3) {
    const double e = clamped_dashpot_restitution(zeta);
    CHECK(e < previous);
    previous = e;
  }
  CHECK(damping_ratio_from_restitution(1.0) == 0.0);
  CHECK_THROWS_AS(damping_ratio_from_restitution(0.0), std::invalid_argument);
  CHECK_THROWS_AS(damping_ratio_from_restitution(1.5), std::invalid_argument);
  const LinearSpringDashpot law{1e5, 5e4, 0.5};
  const double zeta = damping_ratio_from_restitution(0.5);
  CHECK(law.damping_ratio == zeta);
  const NormalContact loading = law.normal(1e-6, 0.1, 1e-6);
  CHECK(loading.damping == Approx(2.0 * zeta * std::sqrt(1e-6 * 1e5)).epsilon(1e-12));
  CHECK(loading.force == Approx(1e5 * 1e-6 + loading.damping * 0.1).epsilon(1e-12));
  CHECK(law.tangential_damping(1e-6) == Approx(2.0 * zeta * std::sqrt(1e-6 * 5e4)).epsilon(1e-12));
  // Separating fast with a small overlap: k delta + c v_n < 0 would pull; the force is zero instead.
  CHECK(law.normal(1e-9, -1.0, 1e-6).force == 0.0);
  CHECK(law.normal(-1e-6, 1.0, 1e-6).force == 0.0);
}

TEST_CASE("hertz-mindlin: a two-sphere collision gives back e and the Hertz contact time", "[contact]") {
  const HertzMindlin law0 = HertzMindlin::from_materials(young, poisson, young, poisson, 1.0);
  const double t_hertz = law0.contact_time(impact_speed, r_eff, m_eff);

  SECTION("undamped (e = 1): duration 2.87 (m*^2/(R* E*^2 v))^(1/5)") {
    // E* = E/(2 (1 - nu^2)) for equal materials.
    CHECK(law0.E_eff == Approx(young / (2.0 * (1.0 - poisson * poisson))).epsilon(1e-12));
    CHECK(t_hertz == Approx(2.87 * std::pow(m_eff * m_eff / (r_eff * law0.E_eff * law0.E_eff * impact_speed), 0.2)).epsilon(1e-12));
    const Collision c = collide([&](double delta, double v_n) { return law0.normal(delta, v_n, r_eff, m_eff).force; }, t_hertz / 2000.0);
    CHECK(c.duration == Approx(t_hertz).epsilon(time_tolerance));
    CHECK(c.restitution == Approx(1.0).epsilon(restitution_tolerance));
  }

  for (double e : {0.05, 0.3, 0.6, 0.9}) {
    CAPTURE(e);
    const HertzMindlin law = HertzMindlin::from_materials(young, poisson, young, poisson, e);
    // The closure's own force, clamped at zero. With u = delta^(5/4) and d(tau) = delta^(1/4) dt the
    // damped Hertz equation is the linear damped oscillator with zeta = -beta, so the damping that
    // gives e for the clamped linear law gives e here too.
    const Collision clamped =
        collide([&](double delta, double v_n) { return law.normal(delta, v_n, r_eff, m_eff).force; }, t_hertz / 4000.0);
    CHECK(clamped.restitution == Approx(e).epsilon(restitution_tolerance));
  }
}

TEST_CASE("hertz-mindlin: stiffness and damping by hand", "[contact]") {
  // Unequal materials: E* and G* from both.
  const HertzMindlin mixed = HertzMindlin::from_materials(8e6, 0.3, 7e10, 0.25, 0.5);
  CHECK(mixed.E_eff == Approx(1.0 / (0.91 / 8e6 + 0.9375 / 7e10)).epsilon(1e-12));
  CHECK(mixed.G_eff == Approx(1.0 / (2.0 * 1.7 * 1.3 / 8e6 + 2.0 * 1.75 * 1.25 / 7e10)).epsilon(1e-12));

  const HertzMindlin law = HertzMindlin::from_materials(young, poisson, young, poisson, 0.6);
  const double delta = 1e-6, v_n = 0.2;
  const double S_n = 2.0 * law.E_eff * std::sqrt(r_eff * delta);
  const double S_t = 8.0 * law.G_eff * std::sqrt(r_eff * delta);
  const double beta = -damping_ratio_from_restitution(0.6);
  CHECK(law.damping_beta == beta);
  const NormalContact c = law.normal(delta, v_n, r_eff, m_eff);
  CHECK(c.stiffness == Approx(S_n).epsilon(1e-12));
  CHECK(c.damping == Approx(-2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(S_n * m_eff)).epsilon(1e-12));
  CHECK(c.force == Approx(4.0 / 3.0 * law.E_eff * std::sqrt(r_eff) * std::pow(delta, 1.5) + c.damping * v_n).epsilon(1e-12));
  CHECK(law.tangential_stiffness(delta, r_eff) == Approx(S_t).epsilon(1e-12));
  CHECK(law.tangential_damping(delta, r_eff, m_eff) == Approx(-2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(S_t * m_eff)).epsilon(1e-12));
  // No attraction while separating fast, nothing out of contact.
  CHECK(law.normal(1e-9, -5.0, r_eff, m_eff).force == 0.0);
  CHECK(law.normal(0.0, 1.0, r_eff, m_eff).force == 0.0);
}

TEST_CASE("coulomb: sticking, sliding and the rotated history", "[contact]") {
  const Eigen::Vector3d z(0.0, 0.0, 1.0);
  const Eigen::Vector3d xi0(1e-6, 0.0, 0.0);
  const Eigen::Vector3d v_t(0.01, 0.02, 0.0);
  const double k_t = 1e3, c_t = 1e-3, dt = 1e-6;
  // Trial: xi = xi0 + v_t dt = (1.01e-6, 2e-8, 0); F = -k_t xi - c_t v_t = (-1.02e-3, -4e-5, 0), |F| = 1.0208e-3.
  const Eigen::Vector3d trial_spring(1.01e-6, 2e-8, 0.0);
  const Eigen::Vector3d trial_force(-1.02e-3, -4e-5, 0.0);

  SECTION("below mu F_n the spring sticks") {
    const TangentialContact c = coulomb_tangential(xi0, z, v_t, k_t, c_t, 0.5, 1.0, dt);
    CHECK_FALSE(c.sliding);
    CHECK((c.spring - trial_spring).norm() <= 1e-15 * trial_spring.norm());
    CHECK((c.force - trial_force).norm() <= 1e-12 * trial_force.norm());
  }
  SECTION("above mu F_n it slides: |F_t| = mu F_n along the trial force, k_t |xi| = mu F_n") {
    const double mu = 0.5, F_n = 1e-3;  // cap 5e-4 N < 1.0208e-3 N
    const TangentialContact c = coulomb_tangential(xi0, z, v_t, k_t, c_t, mu, F_n, dt);
    CHECK(c.sliding);
    CHECK(c.force.norm() == Approx(mu * F_n).epsilon(1e-14));
    CHECK(c.force.normalized().dot(trial_force.normalized()) == Approx(1.0).epsilon(1e-14));
    CHECK(k_t * c.spring.norm() == Approx(mu * F_n).epsilon(1e-14));
    CHECK(c.spring.normalized().dot(trial_spring.normalized()) == Approx(1.0).epsilon(1e-14));
  }
  SECTION("a tilted normal: the history is turned into the new tangent plane, its length kept") {
    const Eigen::Vector3d n = Eigen::Vector3d(1.0, 0.0, 1.0).normalized();
    const TangentialContact c = coulomb_tangential(xi0, n, Eigen::Vector3d::Zero(), k_t, 0.0, 0.5, 1.0, dt);
    CHECK(std::abs(c.spring.dot(n)) <= 1e-20);
    CHECK(c.spring.norm() == Approx(1e-6).epsilon(1e-14));
    CHECK(c.spring.normalized().dot(Eigen::Vector3d(1.0, 0.0, -1.0).normalized()) == Approx(1.0).epsilon(1e-14));
    CHECK((c.force + k_t * c.spring).norm() <= 1e-15);
  }
  SECTION("a normal turning by 90 degrees in small steps carries the spring with it") {
    // n goes from z to x, a rotation by +90 degrees about y, which takes x to -z.
    const int steps = 900;
    Eigen::Vector3d spring = xi0;
    for (int s = 1; s <= steps; ++s) {
      const double angle = 0.5 * pi * s / steps;
      const Eigen::Vector3d n(std::sin(angle), 0.0, std::cos(angle));
      spring = coulomb_tangential(spring, n, Eigen::Vector3d::Zero(), k_t, 0.0, 0.5, 1.0, dt).spring;
    }
    CHECK((spring - Eigen::Vector3d(0.0, 0.0, -1e-6)).norm() <= 1e-12 * 1e-6);
  }
  SECTION("a spring lying along a new normal (a 90 degree turn in one step) is dropped") {
    const TangentialContact c = coulomb_tangential(xi0, Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Vector3d::Zero(), k_t, c_t, 0.5, 1.0, dt);
    CHECK(c.spring.norm() == 0.0);
    CHECK(c.force.norm() == 0.0);
    CHECK_FALSE(c.sliding);
  }
  SECTION("a normal part of v_t does not load the spring") {
    const TangentialContact a = coulomb_tangential(xi0, z, v_t, k_t, c_t, 0.5, 1.0, dt);
    const TangentialContact b = coulomb_tangential(xi0, z, v_t + Eigen::Vector3d(0.0, 0.0, 3.0), k_t, c_t, 0.5, 1.0, dt);
    CHECK((a.spring - b.spring).norm() <= 1e-20);
    CHECK((a.force - b.force).norm() <= 1e-16);
  }
}

TEST_CASE("constant directional torque: mu_r R* F_n against w_rel, off below w_min", "[contact]") {
  const double mu_r = 0.1, F_n = 0.5;
  const Eigen::Vector3d w(1.0, -2.0, 2.0);  // |w| = 3
  const Eigen::Vector3d M = rolling_resistance_torque(w, mu_r, r_eff, F_n, 1e-9);
  CHECK(M.norm() == Approx(mu_r * r_eff * F_n).epsilon(1e-14));
  CHECK((M + mu_r * r_eff * F_n / 3.0 * w).norm() <= 1e-15 * M.norm());
  // The magnitude does not depend on the rate.
  CHECK(rolling_resistance_torque(1e-3 * w, mu_r, r_eff, F_n, 1e-9).norm() == Approx(M.norm()).epsilon(1e-14));
  CHECK(rolling_resistance_torque(Eigen::Vector3d(1e-10, 0.0, 0.0), mu_r, r_eff, F_n, 1e-9).norm() == 0.0);
  CHECK(rolling_resistance_torque(Eigen::Vector3d::Zero(), mu_r, r_eff, F_n, 0.0).norm() == 0.0);
}

namespace {
const Output& output(const Outputs& outputs, const std::string& name) {
  for (const auto& o : outputs)
    if (o.name == name) return o;
  FAIL("no output named " << name);
  return outputs.front();
}
bool has_output(const Outputs& outputs, const std::string& name) {
  for (const auto& o : outputs)
    if (o.name == name) return true;
  return false;
}
}  // namespace

TEST_CASE("contact laws through the registry", "[contact]") {
  SECTION("hertz-mindlin") {
    const double delta = 1e-6, v_n = 0.2;
    const Outputs out = evaluate(closure(Family::contact, "hertz-mindlin"),
                                 {{"E", {8e6}}, {"nu", {0.3}}, {"e", {0.6}}, {"r_eff", {r_eff}}, {"m_eff", {m_eff}},
                                  {"delta", {delta}}, {"v_n", {v_n}}});
    // By hand: E* = 8e6/(2 x 0.91) = 4.395604e6 Pa, G* = 8e6/(4 x 1.7 x 1.3) = 0.904977e6 Pa.
    const double E_eff = 8e6 / 1.82, G_eff = 8e6 / 8.84;
    CHECK(output(out, "E_eff").values.at(0) == Approx(E_eff).epsilon(1e-12));
    CHECK(output(out, "E_eff").unit == "Pa");
    CHECK(output(out, "G_eff").values.at(0) == Approx(G_eff).epsilon(1e-12));
    const double S_n = 2.0 * E_eff * std::sqrt(r_eff * delta);
    const double beta = -damping_ratio_from_restitution(0.6);
    const double c_n = -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(S_n * m_eff);
    CHECK(output(out, "k_n").values.at(0) == Approx(S_n).epsilon(1e-12));
    CHECK(output(out, "k_t").values.at(0) == Approx(8.0 * G_eff * std::sqrt(r_eff * delta)).epsilon(1e-12));
    CHECK(output(out, "c_n").values.at(0) == Approx(c_n).epsilon(1e-12));
    CHECK(output(out, "c_n").unit == "kg/s");
    CHECK(output(out, "F_n").values.at(0) == Approx(4.0 / 3.0 * E_eff * std::sqrt(r_eff) * std::pow(delta, 1.5) + c_n * v_n).epsilon(1e-12));
    CHECK(output(out, "F_n").unit == "N");
    CHECK(output(out, "t_c").values.at(0) == Approx(2.87 * std::pow(m_eff * m_eff / (r_eff * E_eff * E_eff * v_n), 0.2)).epsilon(1e-12));
    // v_n defaults to 0: no impact speed, no contact time.
    const Outputs at_rest = evaluate(closure(Family::contact, "hertz-mindlin"),
                                     {{"E", {8e6}}, {"nu", {0.3}}, {"e", {0.6}}, {"r_eff", {r_eff}}, {"m_eff", {m_eff}}, {"delta", {delta}}});
    CHECK_FALSE(has_output(at_rest, "t_c"));
    CHECK(output(at_rest, "F_n").values.at(0) == Approx(4.0 / 3.0 * E_eff * std::sqrt(r_eff) * std::pow(delta, 1.5)).epsilon(1e-12));
  }
  SECTION("linear-spring-dashpot") {
    const Outputs out = evaluate(closure(Family::contact, "linear-spring-dashpot"),
                                 {{"k_n", {1e5}}, {"e", {0.5}}, {"m_eff", {1e-6}}, {"delta", {1e-6}}, {"v_n", {0.1}}});
    const double zeta = damping_ratio_from_restitution(0.5);
    const double c_n = 2.0 * zeta * std::sqrt(1e-6 * 1e5);
    CHECK(output(out, "zeta").values.at(0) == Approx(zeta).epsilon(1e-12));
    CHECK(output(out, "c_n").values.at(0) == Approx(c_n).epsilon(1e-12));
    CHECK(output(out, "F_n").values.at(0) == Approx(0.1 + c_n * 0.1).epsilon(1e-12));
    // The clamped collision parts at w t = pi - 2 atan(zeta/sqrt(1 - zeta^2)), w = sqrt(k/m* (1 - zeta^2)).
    const double w = std::sqrt(1e11 * (1.0 - zeta * zeta));
    CHECK(output(out, "t_c").values.at(0) == Approx((pi - 2.0 * std::atan(zeta / std::sqrt(1.0 - zeta * zeta))) / w).epsilon(1e-12));
    CHECK(output(out, "t_c").unit == "s");
  }
  SECTION("coulomb") {
    const Outputs out = evaluate(closure(Family::contact, "coulomb"),
                                 {{"xi", {1e-6, 0, 0}}, {"n", {0, 0, 1}}, {"v_t", {0.01, 0.02, 0}}, {"k_t", {1e3}},
                                  {"c_t", {1e-3}}, {"mu", {0.5}}, {"F_n", {1e-3}}, {"dt", {1e-6}}});
    CHECK(output(out, "sliding").values.at(0) == 1.0);
    const auto& F = output(out, "F_t").values;
    REQUIRE(F.size() == 3);
    CHECK(std::hypot(F[0], F[1], F[2]) == Approx(5e-4).epsilon(1e-14));
    CHECK(output(out, "xi").values.size() == 3);
    CHECK_THROWS_WITH(evaluate(closure(Family::contact, "coulomb"),
                               {{"n", {0.5, 0, 0}}, {"v_t", {0, 0, 0}}, {"k_t", {1}}, {"mu", {0.5}}, {"F_n", {1}}, {"dt", {1e-6}}}),
                      Catch::Contains("not a unit vector"));
  }
  SECTION("constant-directional-torque") {
    const Outputs out = evaluate(closure(Family::contact, "constant-directional-torque"),
                                 {{"w_rel", {0, 0, 2}}, {"mu_r", {0.1}}, {"r_eff", {r_eff}}, {"F_n", {0.5}}});
    const auto& M = output(out, "M_r");
    CHECK(M.unit == "N m");
    REQUIRE(M.values.size() == 3);
    CHECK(M.values[2] == Approx(-0.1 * r_eff * 0.5).epsilon(1e-14));
    CHECK(M.values[0] == 0.0);
  }
}

TEST_CASE("contact laws: the normal spring's stored energy is the work of its force", "[contact]") {
  // Trapezoidal integral of the undamped force from 0 to delta, against the closed forms.
  const double delta = 2e-6;
  const auto work = [&](const std::function<double(double)>& force) {
    const int n = 20000;
    double sum = 0.0;
    for (int k = 0; k < n; ++k) sum += 0.5 * (force(delta * k / n) + force(delta * (k + 1) / n)) * delta / n;
    return sum;
  };
  const LinearSpringDashpot linear{linear_stiffness, linear_stiffness, 0.6};
  CHECK(linear.stored_energy(delta) == Approx(work([&](double d) { return linear.normal(d, 0.0, m_eff).force; })).epsilon(1e-8));
  CHECK(linear.stored_energy(delta) == Approx(0.5 * linear_stiffness * delta * delta).epsilon(1e-14));
  const HertzMindlin hertz = HertzMindlin::from_materials(young, poisson, young, poisson, 0.6);
  CHECK(hertz.stored_energy(delta, r_eff) == Approx(work([&](double d) { return hertz.normal(d, 0.0, r_eff, m_eff).force; })).epsilon(1e-6));
  CHECK(linear.stored_energy(-1e-6) == 0.0);
  CHECK(hertz.stored_energy(0.0, r_eff) == 0.0);
}

TEST_CASE("rayleigh time: pi r sqrt(rho/G)/(0.1631 nu + 0.8766)", "[contact]") {
  // By hand for the test sand, r = 0.3 mm: G = 8e6/2.6 = 3.0769e6 Pa, sqrt(2650/G) = 2.93470e-2 s/m,
  // 0.1631 x 0.3 + 0.8766 = 0.92553: T_R = pi 3e-4 x 2.93470e-2 / 0.92553 = 2.98845e-5 s.
  CHECK(rayleigh_time(3e-4, density, young, poisson) == Approx(2.98845e-5).epsilon(1e-5));
  // Linear in the radius.
  CHECK(rayleigh_time(6e-4, density, young, poisson) == Approx(2.0 * rayleigh_time(3e-4, density, young, poisson)).epsilon(1e-14));
  CHECK_THROWS_AS(rayleigh_time(0.0, density, young, poisson), std::invalid_argument);
}

TEST_CASE("contact kernels: the inner loop's inline forms give what the closures give", "[contact]") {
  // Random overlaps, approach speeds (either sign), radii and masses over the DEM's range.
  std::uint64_t state = 12345;
  const auto uniform = [&](double low, double high) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return low + (high - low) * static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  const HertzMindlin hertz = HertzMindlin::from_materials(young, poisson, 7e10, 0.25, 0.6);
  const LinearSpringDashpot linear{1e5, 4e4, 0.3};
  const HertzMindlinKernel hertz_kernel(hertz);
  const LinearSpringDashpotKernel linear_kernel(linear);
  for (int n = 0; n < 1000; ++n) {
    const double delta = uniform(-1e-6, 2e-5), v_n = uniform(-1.0, 1.0), r = uniform(1e-4, 1e-3), m = uniform(1e-7, 1e-5);
    const ContactCoefficients h = hertz_kernel(delta, v_n, r, m);
    const NormalContact hn = hertz.normal(delta, v_n, r, m);
    CHECK(h.normal_force == Approx(hn.force).epsilon(1e-13).margin(1e-300));
    CHECK(h.k_t == Approx(hertz.tangential_stiffness(delta, r)).epsilon(1e-13));
    if (delta > 0.0) CHECK(h.c_t == Approx(hertz.tangential_damping(delta, r, m)).epsilon(1e-13));
    const ContactCoefficients l = linear_kernel(delta, v_n, r, m);
    CHECK(l.normal_force == Approx(linear.normal(delta, v_n, m).force).epsilon(1e-13).margin(1e-300));
    CHECK(l.k_t == linear.k_t);
    if (delta > 0.0) CHECK(l.c_t == Approx(linear.tangential_damping(m)).epsilon(1e-13));
    // The elastic part (the energy budget's spring) is the derivative of the stored energy, which
    // a central difference over 1e-4 of the overlap gives to 1e-8 (its error (h/delta)^2 / 24 for Hertz).
    if (delta > 1e-7) {
      const double step = 1e-4 * delta;
      CHECK(h.elastic_force == Approx((hertz.stored_energy(delta + step, r) - hertz.stored_energy(delta - step, r)) / (2 * step)).epsilon(1e-8));
      CHECK(l.elastic_force == Approx((linear.stored_energy(delta + step) - linear.stored_energy(delta - step)) / (2 * step)).epsilon(1e-8));
      // At rest the contact's force is its spring's.
      CHECK(hertz_kernel(delta, 0.0, r, m).normal_force == h.elastic_force);
      CHECK(linear_kernel(delta, 0.0, r, m).normal_force == l.elastic_force);
    } else if (delta <= 0.0) {
      CHECK(h.elastic_force == 0.0);
      CHECK(l.elastic_force == 0.0);
    }
  }
}
