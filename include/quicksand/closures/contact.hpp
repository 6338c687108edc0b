#pragma once
// DEM contact laws between two spheres (or a sphere and a wall: infinite radius and mass).
// Convention: the overlap delta = r_i + r_j - |x_j - x_i| > 0 in contact, the normal n points
// from i to j, and the normal velocity v_n = d(delta)/dt > 0 while the spheres approach.
// Forces are those on sphere i ... stated per function below.
#include <Eigen/Core>

#include "quicksand/closures/arguments.hpp"

namespace quicksand::closures {

// Normal force of one contact and the coefficients behind it.
struct NormalContact {
  double force;      // F_n [N], >= 0 (no attraction), repulsive along -n on sphere i
  double stiffness;  // k_n [N/m]: the linear spring, or Hertz's tangent S_n = 2 E* sqrt(R* delta)
  double damping;    // c_n [kg/s]
};

// Linear spring-dashpot with the damping that gives restitution e: c_n = 2 zeta sqrt(m* k_n), zeta
// from damping_ratio_from_restitution (which accounts for the force clamp). Out of contact
// (delta <= 0) the force is zero.
struct LinearSpringDashpot {
  LinearSpringDashpot(double k_n, double k_t, double restitution);
  double k_n;             // normal stiffness [N/m]
  double k_t;             // tangential stiffness [N/m]
  double restitution;     // e [-], in (0, 1]
  double damping_ratio;   // zeta [-], derived from e once
  NormalContact normal(double delta, double v_n, double m_eff) const;
  double tangential_damping(double m_eff) const;  // c_t [kg/s], same ratio as the normal
  double contact_time(double m_eff) const;        // duration of the push (F_n > 0) of a collision [s]
  double stored_energy(double delta) const;       // the normal spring's 0.5 k_n delta^2 [J]
  bool operator==(const LinearSpringDashpot&) const = default;
};

// Hertz-Mindlin with damping from restitution (the LIGGGHTS `hertz` / Tsuji form).
struct HertzMindlin {
  HertzMindlin(double E_eff, double G_eff, double restitution);
  double E_eff;        // E* [Pa]
  double G_eff;        // G* [Pa]
  double restitution;  // e [-]
  double damping_beta; // beta = -zeta [-], derived from e once
  // 1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j;  1/G* = 2(2-nu_i)(1+nu_i)/E_i + 2(2-nu_j)(1+nu_j)/E_j
  static HertzMindlin from_materials(double E_i, double nu_i, double E_j, double nu_j, double restitution);
  NormalContact normal(double delta, double v_n, double r_eff, double m_eff) const;
  double tangential_stiffness(double delta, double r_eff) const;                // S_t [N/m]
  double tangential_damping(double delta, double r_eff, double m_eff) const;   // c_t [kg/s]
  double contact_time(double v_n, double r_eff, double m_eff) const;           // 2.87 (m*^2/(R* E*^2 v_n))^(1/5) [s]
  double stored_energy(double delta, double r_eff) const;                      // (8/15) E* sqrt(R*) delta^(5/2) [J]
  bool operator==(const HertzMindlin&) const = default;
};

// The Rayleigh time of a sphere of radius r: the time a Rayleigh surface wave takes to cross it,
// T_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766), G = E/(2 (1 + nu)) the shear modulus [s]. The
// DEM's stable step for Hertzian contacts is a fraction of it (Li, Xu & Thornton 2005).
double rayleigh_time(double radius, double density, double youngs_modulus, double poisson_ratio);

// Coulomb slider with tangential history: the spring xi is rotated into the current tangent plane
// (its part along the normal removed, its length kept; a spring lying along the normal is dropped),
// grows by v_t dt (v_t's normal part ignored), and the force -k_t xi - c_t v_t is capped at mu F_n
// (while sliding xi is cut back to k_t |xi| = mu F_n where it is longer, never stretched).
struct TangentialContact {
  Eigen::Vector3d force;   // on sphere i [N]
  Eigen::Vector3d spring;  // the updated history xi [m]
  bool sliding;
};
TangentialContact coulomb_tangential(const Eigen::Vector3d& spring, const Eigen::Vector3d& normal,
                                     const Eigen::Vector3d& v_t, double k_t, double c_t, double mu,
                                     double normal_force, double dt);

// Constant directional torque rolling resistance (seed 003 eq. 5; LIGGGHTS `cdt`):
// M_r = -mu_r R* F_n w_rel/|w_rel|, zero below |w_rel| = w_min (it would chatter at rest).
Eigen::Vector3d rolling_resistance_torque(const Eigen::Vector3d& w_rel, double mu_r, double r_eff,
                                          double normal_force, double w_min);

// Restitution of a linear spring-dashpot collision at damping ratio zeta when the force is clamped
// at zero (no attraction): the spheres part where k delta + c delta' first vanishes, a little
// before delta does, so the textbook e = exp(-pi zeta/sqrt(1 - zeta^2)) (a dashpot that may pull)
// would overestimate the damping needed. Continuous through critical damping, -> 0 as zeta -> inf.
double clamped_dashpot_restitution(double zeta);
// Its inverse: the damping ratio whose clamped collision restitutes exactly e, e in (0, 1].
// The Hertz-Mindlin damping maps onto the same oscillator (beta = -zeta), so both laws use it.
double damping_ratio_from_restitution(double e);

// Evaluations for the registry (named inputs in, named outputs out).
Outputs evaluate_linear_spring_dashpot(const ArgumentValues& inputs, const ParameterValues& parameters);
Outputs evaluate_hertz_mindlin(const ArgumentValues& inputs, const ParameterValues& parameters);
Outputs evaluate_coulomb_tangential(const ArgumentValues& inputs, const ParameterValues& parameters);
Outputs evaluate_rolling_resistance(const ArgumentValues& inputs, const ParameterValues& parameters);

}  // namespace quicksand::closures
