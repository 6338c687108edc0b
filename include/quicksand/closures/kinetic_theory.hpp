#pragma once
// Kinetic theory of granular flow: the viscous-regime solids stresses as functions of the
// granular temperature Theta [m2/s2].
#include <memory>

#include "quicksand/closures/arguments.hpp"

namespace quicksand::closures {

struct KineticTheoryState {
  double eps_s;  // solids volume fraction [-]
  double theta;  // granular temperature [m2/s2]
  double d;      // particle diameter [m]
  double rho_s;  // particle density [kg/m3]
  double e;      // particle-particle restitution coefficient [-]
  double g0;     // radial distribution at contact [-]
};

struct KineticTheoryCoefficients {
  double p_s;       // solids pressure [Pa]
  double mu_s;      // solids shear viscosity [Pa s]
  double lambda_s;  // solids bulk viscosity [Pa s]
  double kappa;     // granular conductivity [kg/(m s)]
  double gamma;     // collisional dissipation [W/m3 = kg/(m s3)]
};

class KineticTheory {
 public:
  virtual ~KineticTheory() = default;
  virtual KineticTheoryCoefficients coefficients(const KineticTheoryState& state) const = 0;
  // Local-equilibrium (algebraic) granular temperature: production by the solids stress equals
  // collisional dissipation. state.theta is ignored. tr_D = trace of the solids strain rate [1/s],
  // D_D = D:D [1/s2].
  virtual double algebraic_temperature(const KineticTheoryState& state, double tr_D, double D_D) const = 0;
};

// The models as plain functions.
KineticTheoryCoefficients syamlal_1993_coefficients(const KineticTheoryState& state);
double syamlal_1993_algebraic_temperature(const KineticTheoryState& state, double tr_D, double D_D);
KineticTheoryCoefficients lun_1984_coefficients(const KineticTheoryState& state);
double lun_1984_algebraic_temperature(const KineticTheoryState& state, double tr_D, double D_D);

// Local equilibrium of the granular energy for any model whose coefficients scale as
// p_s = P Theta, mu_s = M sqrt(Theta), lambda_s = L sqrt(Theta), gamma = G Theta^1.5 (both models
// here do): the Theta > 0 at which (-p_s I + tau_s):grad v_s = gamma. Throws std::domain_error when
// there is no finite balance (G = 0, elastic grains, unless the solids expand) or D_D < tr_D^2/3
// (not a strain rate).
double local_equilibrium_temperature(double P, double M, double L, double G, double tr_D, double D_D);

// The granular energy equation's sources per unit volume at Theta [W/m3], split for an implicit
// solve: net = explicit_source - implicit_rate Theta, the production (-p_s I + tau_s):grad v_s and
// the pressure work of a compression in explicit_source, the pressure work of an expansion, the
// collisional dissipation gamma and the fluid's 3 beta Theta in implicit_rate (so that both stay
// non-negative and the implicit equation keeps a positive diagonal: Patankar's rule). `unit` holds
// the coefficients at Theta = 1 (P, M, L, G as for local_equilibrium_temperature); beta the
// fluid-solid drag coefficient [kg/(m3 s)].
struct GranularEnergySource {
  double explicit_source;  // [W/m3]
  double implicit_rate;    // [W/m3 per m2/s2] = [kg/(m3 s)]
};
GranularEnergySource granular_energy_source(const KineticTheoryCoefficients& unit, double theta, double tr_D, double D_D, double beta);

// The collisional dissipation of solid m among several solid phases: a grain of m collides with
// the grains of every phase, so the single phase's eps_m g0_mm becomes sum_l eps_l g0_ll,
//   gamma_m = 12 (1 - e_m^2) rho_m eps_m (sum_l eps_l g0_ll) Theta_m^1.5 / (d_m sqrt(pi))
// (MFiX's multi-type form of the Lun and Syamlal dissipation, source_granular_energy.f, the code
// of seed 001). From the single-phase gamma of m (`own_gamma`, with its own eps_m g0_mm), the
// sum `partners` = sum_l eps_l g0_ll [-]. One phase: partners = eps_m g0_mm, gamma unchanged.
double mixture_collisional_dissipation(double own_gamma, double eps_m, double g0_mm, double partners);

// Fluid-solid exchange of granular energy, phi_f = -3 beta Theta [W/m3] (seed 001 eq. 13, the
// MFiX form without the fluctuating-fluid correlation).
double fluid_solid_granular_exchange(double beta, double theta);

std::unique_ptr<const KineticTheory> make_syamlal_1993_kinetic_theory(const ParameterValues& parameters);
std::unique_ptr<const KineticTheory> make_lun_1984_kinetic_theory(const ParameterValues& parameters);

}  // namespace quicksand::closures
