// Hertz-Mindlin contact with damping from the restitution coefficient (the LIGGGHTS `hertz` model).
//
// Hertz, H. (1882). Ueber die Beruehrung fester elastischer Koerper. J. reine angew. Math. 92,
// 156-171. doi:10.1515/crll.1882.92.156
// Mindlin, R. D. (1949). Compliance of elastic bodies in contact. J. Appl. Mech. 16, 259-268.
// Rayleigh time: Li, Y., Xu, Y. & Thornton, C. (2005). A comparison of discrete element
// simulations and experiments for 'sandpiles' composed of spherical particles. Powder Technol.
// 160, 219-228. doi:10.1016/j.powtec.2005.09.002
// Tsuji, Y., Tanaka, T. & Ishida, T. (1992). Powder Technol. 71, 239-250.
// doi:10.1016/0032-5910(92)88030-L (damping proportional to sqrt(stiffness x mass)).
// Coefficients as LIGGGHTS writes them (Kloss et al. 2012, Prog. Comput. Fluid Dyn. 12, 140-152),
// used by seed 003 (eqs. 3-4). Contact time: Johnson, K. L. (1985). Contact Mechanics, Cambridge
// University Press, section 11.4.
//
// With u = delta^(5/4) and d(tau) = delta^(1/4) dt the damped Hertz equation becomes the linear
// damped oscillator with damping ratio -beta, and its force vanishes where the linear one does;
// so the damping ratio that makes the clamped linear collision restitute e does the same here.
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "quicksand/closures/contact.hpp"

namespace quicksand::closures {
namespace {

const double sqrt_five_sixths = std::sqrt(5.0 / 6.0);

}  // namespace

HertzMindlin HertzMindlin::from_materials(double E_i, double nu_i, double E_j, double nu_j, double restitution) {
  if (!(E_i > 0.0 && E_j > 0.0)) throw std::invalid_argument("Hertz-Mindlin: Young's moduli must be positive");
  if (!(nu_i > -1.0 && nu_i <= 0.5 && nu_j > -1.0 && nu_j <= 0.5))
    throw std::invalid_argument("Hertz-Mindlin: Poisson ratios must lie in (-1, 0.5]");
  // 1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j
  const double E_eff = 1.0 / ((1.0 - nu_i * nu_i) / E_i + (1.0 - nu_j * nu_j) / E_j);
  // 1/G* = 2 (2 - nu_i)(1 + nu_i)/E_i + 2 (2 - nu_j)(1 + nu_j)/E_j
  const double G_eff = 1.0 / (2.0 * (2.0 - nu_i) * (1.0 + nu_i) / E_i + 2.0 * (2.0 - nu_j) * (1.0 + nu_j) / E_j);
  return {E_eff, G_eff, restitution};
}

HertzMindlin::HertzMindlin(double E_eff_, double G_eff_, double restitution_)
    : E_eff(E_eff_), G_eff(G_eff_), restitution(restitution_),
      // LIGGGHTS writes beta = ln(e)/sqrt(ln(e)^2 + pi^2), the textbook -zeta for a contact that may
      // pull; the clamped contact needs the clamped zeta (see linear_spring_dashpot.cpp).
      damping_beta(-damping_ratio_from_restitution(restitution_)) {}

NormalContact HertzMindlin::normal(double delta, double v_n, double r_eff, double m_eff) const {
  if (delta <= 0.0) return {0.0, 0.0, 0.0};
  // S_n = 2 E* sqrt(R* delta)
  const double S_n = 2.0 * E_eff * std::sqrt(r_eff * delta);
  // c_n = -2 sqrt(5/6) beta sqrt(S_n m*)
  const double c_n = -2.0 * sqrt_five_sixths * damping_beta * std::sqrt(S_n * m_eff);
  // F_n = (4/3) E* sqrt(R*) delta^(3/2) + c_n d(delta)/dt, clamped at zero (no attraction)
  const double force = 4.0 / 3.0 * E_eff * std::sqrt(r_eff) * delta * std::sqrt(delta) + c_n * v_n;
  return {force > 0.0 ? force : 0.0, S_n, c_n};
}

double HertzMindlin::tangential_stiffness(double delta, double r_eff) const {
  if (delta <= 0.0) return 0.0;
  // S_t = 8 G* sqrt(R* delta)
  return 8.0 * G_eff * std::sqrt(r_eff * delta);
}

double HertzMindlin::tangential_damping(double delta, double r_eff, double m_eff) const {
  // c_t = -2 sqrt(5/6) beta sqrt(S_t m*)
  return -2.0 * sqrt_five_sixths * damping_beta * std::sqrt(tangential_stiffness(delta, r_eff) * m_eff);
}

double HertzMindlin::contact_time(double v_n, double r_eff, double m_eff) const {
  // No approach, no collision: the time diverges as v_n -> 0.
  if (v_n <= 0.0) return std::numeric_limits<double>::infinity();
  // t_c = 2.87 (m*^2 / (R* E*^2 v_n))^(1/5), v_n the impact speed
  return 2.87 * std::pow(m_eff * m_eff / (r_eff * E_eff * E_eff * v_n), 0.2);
}

double HertzMindlin::stored_energy(double delta, double r_eff) const {
  if (delta <= 0.0) return 0.0;
  // The work of (4/3) E* sqrt(R*) delta^(3/2) from 0 to delta: (8/15) E* sqrt(R*) delta^(5/2)
  return 8.0 / 15.0 * E_eff * std::sqrt(r_eff) * delta * delta * std::sqrt(delta);
}

double rayleigh_time(double radius, double density, double youngs_modulus, double poisson_ratio) {
  if (!(radius > 0.0 && density > 0.0 && youngs_modulus > 0.0))
    throw std::invalid_argument("Rayleigh time: radius, density and Young's modulus must be positive");
  // G = E / (2 (1 + nu))
  const double shear_modulus = youngs_modulus / (2.0 * (1.0 + poisson_ratio));
  // T_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766)
  return std::numbers::pi * radius * std::sqrt(density / shear_modulus) / (0.1631 * poisson_ratio + 0.8766);
}

Outputs evaluate_hertz_mindlin(const ArgumentValues& in, const ParameterValues&) {
  const double E = scalar(in, "E");
  const double nu = scalar(in, "nu");
  const double r_eff = scalar(in, "r_eff");
  const double m_eff = scalar(in, "m_eff");
  const double delta = scalar(in, "delta");
  const double v_n = scalar(in, "v_n");
  // Both spheres of the same material.
  const HertzMindlin law = HertzMindlin::from_materials(E, nu, E, nu, scalar(in, "e"));
  const NormalContact contact = law.normal(delta, v_n, r_eff, m_eff);
  Outputs out{{"F_n", "N", {contact.force}},
              {"k_n", "N/m", {contact.stiffness}},
              {"k_t", "N/m", {law.tangential_stiffness(delta, r_eff)}},
              {"c_n", "kg/s", {contact.damping}},
              {"c_t", "kg/s", {law.tangential_damping(delta, r_eff, m_eff)}}};
  if (v_n > 0.0) out.push_back({"t_c", "s", {law.contact_time(v_n, r_eff, m_eff)}});
  out.push_back({"E_eff", "Pa", {law.E_eff}});
  out.push_back({"G_eff", "Pa", {law.G_eff}});
  return out;
}

}  // namespace quicksand::closures
