// Terms of the granular energy equation shared by the kinetic theories: the local-equilibrium
// (algebraic) temperature and the fluid-solid exchange.
//
// References:
//   M. Syamlal, W. Rogers, T. J. O'Brien (1993), MFIX Documentation: Theory Guide,
//     DOE/METC-94/1004, doi:10.2172/10145548 (the algebraic granular energy equation).
//   M. Syamlal (1987), "A review of granular stress constitutive relations", Topical Report
//     DOE/MC/21353-2372, NTIS/DE87006499.
//   A. Ibrahim, M. Meguid (2021), Processes 9(5):785, doi:10.3390/pr9050785, eq. 13.
//
// Local equilibrium. Dropping accumulation, convection and conduction from seed 001 eq. 13 leaves
// production = dissipation:
//   (-p_s I + tau_s) : grad v_s = gamma,   tau_s = 2 mu_s D + lambda_s tr(D) I.
// tau_s is symmetric, so tau_s : grad v_s = tau_s : D, and I : grad v_s = tr(D); the production is
//   -p_s tr(D) + 2 mu_s D:D + lambda_s tr(D)^2.
// With p_s = P Theta, mu_s = M sqrt(Theta), lambda_s = L sqrt(Theta), gamma = G Theta^(3/2) and
// x = sqrt(Theta) > 0, dividing by x gives the quadratic
//   G x^2 + P tr(D) x - (2 M D:D + L tr(D)^2) = 0,   a = G, b = P tr(D), c = 2 M D:D + L tr(D)^2,
// whose non-negative root is
//   x = (-b + sqrt(b^2 + 4 a c)) / (2 a),   Theta = x^2.
// c >= 0 because D:D >= tr(D)^2/3 (Cauchy-Schwarz on the eigenvalues of D) and L >= -2/3 M (the
// bulk viscosity lambda_s + 2/3 mu_s is not negative), so with a > 0 the other root is <= 0 and
// this one is the only physical balance. For b > 0 the printed form cancels; the product of the
// roots, -c/a, gives the same root as 2c / (b + sqrt(b^2 + 4 a c)), used there.
// Elastic grains (e = 1: G = 0) dissipate nothing; they balance only where the pressure work takes
// energy out (b > 0, expansion), at x = c/b. Otherwise production wins and there is no finite Theta:
// std::domain_error (with no strain at all, Theta = 0).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "quicksand/closures/kinetic_theory.hpp"

namespace quicksand::closures {

double local_equilibrium_temperature(double P, double M, double L, double G, double tr_D, double D_D) {
  if (!(D_D >= tr_D * tr_D / 3.0 * (1.0 - 1e-12)))
    throw std::domain_error("local-equilibrium temperature: D:D = " + std::to_string(D_D) + " is below tr(D)^2/3 = " +
                            std::to_string(tr_D * tr_D / 3.0) + ", so it is not the square of a strain rate");
  // c = 2 M D:D + L tr(D)^2, non-negative up to rounding (see above)
  const double c_raw = 2.0 * M * D_D + L * tr_D * tr_D;
  const double c_scale = std::abs(2.0 * M * D_D) + std::abs(L * tr_D * tr_D);
  if (c_raw < -1e-12 * c_scale)
    throw std::domain_error("local-equilibrium temperature: the viscosities give a negative production (bulk viscosity below zero)");
  const double c = c_raw > 0.0 ? c_raw : 0.0;
  const double a = G;
  // b = P tr(D)
  const double b = P * tr_D;
  double x = 0.0;
  if (a > 0.0) {
    const double root = std::sqrt(b * b + 4.0 * a * c);
    // x = (-b + sqrt(b^2 + 4ac)) / (2a), or its cancellation-free form 2c / (b + sqrt(b^2 + 4ac)) for b > 0
    x = b > 0.0 ? 2.0 * c / (b + root) : (-b + root) / (2.0 * a);
  } else if (b > 0.0) {
    // no dissipation: b x = c
    x = c / b;
  } else if (b == 0.0 && c == 0.0) {
    x = 0.0;  // no strain, no production: nothing to balance
  } else {
    throw std::domain_error("local-equilibrium temperature: no dissipation (e = 1) and no compression, so no finite balance");
  }
  // Theta = x^2
  return x * x;
}

// The transport form (seed 001 eq. 13) with the same terms, x = sqrt(Theta):
//   production = x (2 M D:D + L tr(D)^2) - P tr(D) Theta,  dissipation = G x Theta + 3 beta Theta.
// The viscous production and a compression's pressure work (tr(D) < 0) are sources; an expansion's
// pressure work, the collisional dissipation (its x lagged at the iterate) and the drag's are
// rates times Theta.
GranularEnergySource granular_energy_source(const KineticTheoryCoefficients& unit, double theta, double tr_D, double D_D, double beta) {
  const double x = std::sqrt(std::max(theta, 0.0));
  const double viscous = std::max(2.0 * unit.mu_s * D_D + unit.lambda_s * tr_D * tr_D, 0.0);
  const double pressure_work = -unit.p_s * tr_D;  // per unit Theta
  GranularEnergySource s{x * viscous, unit.gamma * x + 3.0 * beta};
  if (pressure_work > 0.0) s.explicit_source += pressure_work * std::max(theta, 0.0);
  else s.implicit_rate -= pressure_work;
  return s;
}

double fluid_solid_granular_exchange(double beta, double theta) {
  // phi_f = -3 beta Theta
  return -3.0 * beta * theta;
}

double mixture_collisional_dissipation(double own_gamma, double eps_m, double g0_mm, double partners) {
  const double own = eps_m * g0_mm;
  if (!(own > 0.0) || !(partners >= own * (1.0 - 1e-12)))
    throw std::domain_error("mixture collisional dissipation: the partners' sum of eps_l g0_ll (" + std::to_string(partners) +
                            ") must hold the phase's own eps_m g0_mm (" + std::to_string(own) + " > 0)");
  // own_gamma is 12 (1 - e^2) rho eps_m^2 g0_mm Theta^1.5 / (d sqrt(pi)) in both theories
  return own_gamma * partners / own;
}

}  // namespace quicksand::closures
