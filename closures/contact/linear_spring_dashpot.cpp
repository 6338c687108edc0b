// Linear spring-dashpot normal contact.
//
// Cundall, P. A. & Strack, O. D. L. (1979). A discrete numerical model for granular assemblies.
// Geotechnique 29(1), 47-65. doi:10.1680/geot.1979.29.1.47
// Damping from the restitution coefficient: Tsuji, Y., Tanaka, T. & Ishida, T. (1992). Lagrangian
// numerical simulation of plug flow of cohesionless particles in a horizontal pipe. Powder Technol.
// 71, 239-250. doi:10.1016/0032-5910(92)88030-L
//
// The damped oscillator m* delta'' + c_n delta' + k_n delta = 0 started at delta = 0 with speed v0
// comes back to delta = 0 with its speed reduced by exp(-zeta pi/sqrt(1 - zeta^2)),
// zeta = c_n/(2 sqrt(m* k_n)): the textbook damping ratio zeta = -ln(e)/sqrt(pi^2 + ln(e)^2)
// (Tsuji et al. 1992). But that contact pulls the spheres together near the end; with the force
// clamped at zero (no attraction) they part where k_n delta + c_n delta' first vanishes, earlier
// and faster, and the textbook zeta would give e_clamped = 0.397 for e = 0.3, 0.632 for 0.6.
// Schwager, T. & Poeschel, T. (2007). Coefficient of restitution and linear-dashpot model
// revisited. Granular Matter 9, 465-469. doi:10.1007/s10035-007-0065-z
// So the damping ratio here is solved from the clamped collision's restitution, and a user who
// asks for e gets e.
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "quicksand/closures/contact.hpp"

namespace quicksand::closures {

double clamped_dashpot_restitution(double zeta) {
  if (!(zeta >= 0.0)) throw std::invalid_argument("damping ratio zeta = " + std::to_string(zeta) + " is negative");
  if (zeta < 1.0) {
    // Underdamped, in units of the natural frequency: delta = (v0/w) exp(-b t) sin(w t) with
    // b/w = x = zeta/sqrt(1 - zeta^2); k delta + c delta' = 0 first at w t = pi - 2 atan(x), where
    // |delta'| = v0 exp(-b t):  e = exp(-x (pi - 2 atan x))
    const double x = zeta / std::sqrt(1.0 - zeta * zeta);
    return std::exp(-x * (std::numbers::pi - 2.0 * std::atan(x)));
  }
  if (zeta == 1.0) return std::exp(-2.0);  // the limit of both branches
  // Overdamped: delta = v0 (exp(s1 t) - exp(s2 t))/(s1 - s2), s1,2 = -zeta +- sqrt(zeta^2 - 1),
  // s1 s2 = 1. k delta + c delta' = 0 where (1 + 2 zeta s1) exp(s1 t) = (1 + 2 zeta s2) exp(s2 t), and
  // 1 + 2 zeta s = -s^2 there:  t* = 2 ln(s2/s1)/(s1 - s2),  e = -delta'(t*)/v0
  const double root = std::sqrt(zeta * zeta - 1.0);
  const double s1 = -zeta + root, s2 = -zeta - root;
  const double t = 2.0 * std::log(s2 / s1) / (s1 - s2);
  return -(s1 * std::exp(s1 * t) - s2 * std::exp(s2 * t)) / (s1 - s2);
}

double damping_ratio_from_restitution(double e) {
  if (!(e > 0.0 && e <= 1.0))
    throw std::invalid_argument("restitution coefficient e = " + std::to_string(e) +
                                " is outside (0, 1]: e = 0 needs infinite damping in a dashpot that does not pull");
  if (e == 1.0) return 0.0;
  // clamped_dashpot_restitution falls monotonically from 1 at zeta = 0 to 0 as zeta -> infinity:
  // bracket e, then bisect (to round-off: the result is computed once per material pair).
  double low = 0.0, high = 1.0;
  while (clamped_dashpot_restitution(high) > e) {
    low = high;
    high *= 2.0;
  }
  for (int i = 0; i < 200 && high - low > 1e-15 * high; ++i) {
    const double middle = 0.5 * (low + high);
    (clamped_dashpot_restitution(middle) > e ? low : high) = middle;
  }
  return 0.5 * (low + high);
}

LinearSpringDashpot::LinearSpringDashpot(double k_n_, double k_t_, double restitution_)
    : k_n(k_n_), k_t(k_t_), restitution(restitution_), damping_ratio(damping_ratio_from_restitution(restitution_)) {}

NormalContact LinearSpringDashpot::normal(double delta, double v_n, double m_eff) const {
  // c_n = 2 zeta sqrt(m* k_n)
  const double c_n = 2.0 * damping_ratio * std::sqrt(m_eff * k_n);
  if (delta <= 0.0) return {0.0, k_n, c_n};
  // F_n = k_n delta + c_n d(delta)/dt, clamped at zero (no attraction)
  const double force = k_n * delta + c_n * v_n;
  return {force > 0.0 ? force : 0.0, k_n, c_n};
}

double LinearSpringDashpot::tangential_damping(double m_eff) const {
  // c_t = 2 zeta sqrt(m* k_t)
  return 2.0 * damping_ratio * std::sqrt(m_eff * k_t);
}

double LinearSpringDashpot::contact_time(double m_eff) const {
  // The clamped collision: in units of the natural frequency w0 = sqrt(k_n/m*), contact lasts
  // (pi - 2 atan x)/sqrt(1 - zeta^2), x = zeta/sqrt(1 - zeta^2), underdamped, and
  // 2 ln(s2/s1)/(s1 - s2) overdamped (see clamped_dashpot_restitution).
  const double zeta = damping_ratio;
  const double w0 = std::sqrt(k_n / m_eff);
  if (zeta < 1.0) {
    const double x = zeta / std::sqrt(1.0 - zeta * zeta);
    return (std::numbers::pi - 2.0 * std::atan(x)) / (w0 * std::sqrt(1.0 - zeta * zeta));
  }
  if (zeta == 1.0) return 2.0 / w0;
  const double root = std::sqrt(zeta * zeta - 1.0);
  const double s1 = -zeta + root, s2 = -zeta - root;
  return 2.0 * std::log(s2 / s1) / ((s1 - s2) * w0);
}

double LinearSpringDashpot::stored_energy(double delta) const {
  if (delta <= 0.0) return 0.0;
  // The work of the spring k_n delta: 0.5 k_n delta^2
  return 0.5 * k_n * delta * delta;
}

Outputs evaluate_linear_spring_dashpot(const ArgumentValues& in, const ParameterValues&) {
  const double k_n = scalar(in, "k_n");
  const double m_eff = scalar(in, "m_eff");
  const LinearSpringDashpot law{k_n, k_n, scalar(in, "e")};
  const NormalContact contact = law.normal(scalar(in, "delta"), scalar(in, "v_n"), m_eff);
  return {{"F_n", "N", {contact.force}},
          {"k_n", "N/m", {contact.stiffness}},
          {"c_n", "kg/s", {contact.damping}},
          {"zeta", "-", {law.damping_ratio}},
          {"t_c", "s", {law.contact_time(m_eff)}}};
}

}  // namespace quicksand::closures
