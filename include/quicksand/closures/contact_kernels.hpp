#pragma once
// The contact closures of contact.hpp in the form the DEM's inner loop calls, once per contact
// per step: inline, and with what two closures share computed once (Hertz's sqrt(R* delta) serves
// its normal force, both stiffnesses and both dampings). The equations are those of the
// closures, cited there; tests/closures/test_contact.cpp checks that each kernel gives what its
// closure gives. coulomb_tangential and rolling_resistance_torque are the kernels themselves (the
// closure functions call them), so their physics is written once, here.
#include <cmath>

#include <Eigen/Core>

#include "quicksand/closures/contact.hpp"

// The contact loop runs them millions of times a second: inlined, they share registers with it.
#if defined(__GNUC__)
#define QUICKSAND_CONTACT_KERNEL inline __attribute__((always_inline))
#else
#define QUICKSAND_CONTACT_KERNEL inline
#endif

namespace quicksand::closures {

// What a contact's normal law gives the tangential spring.
struct ContactCoefficients {
  double normal_force;  // F_n [N], >= 0
  double k_t;           // tangential stiffness [N/m]
  double c_t;           // tangential damping [kg/s]
};

// LinearSpringDashpot::normal with its k_t and tangential_damping, the law's constants taken once.
struct LinearSpringDashpotKernel {
  explicit LinearSpringDashpotKernel(const LinearSpringDashpot& law)
      : k_n(law.k_n), k_t(law.k_t),
        // c = 2 zeta sqrt(m* k): the factors 2 zeta sqrt(k) of both dashpots
        normal_damping_factor(2.0 * law.damping_ratio * std::sqrt(law.k_n)),
        tangential_damping_factor(2.0 * law.damping_ratio * std::sqrt(law.k_t)) {}
  double k_n, k_t, normal_damping_factor, tangential_damping_factor;

  QUICKSAND_CONTACT_KERNEL ContactCoefficients operator()(double delta, double v_n, double, double m_eff) const {
    if (delta <= 0.0) return {0.0, k_t, 0.0};
    const double root_mass = std::sqrt(m_eff);
    const double c_n = normal_damping_factor * root_mass;
    // F_n = k_n delta + c_n d(delta)/dt, clamped at zero
    const double force = k_n * delta + c_n * v_n;
    return {force > 0.0 ? force : 0.0, k_t, tangential_damping_factor * root_mass};
  }
};

// HertzMindlin::normal with tangential_stiffness and tangential_damping, the law's constants taken once.
struct HertzMindlinKernel {
  explicit HertzMindlinKernel(const HertzMindlin& law)
      : E_eff(law.E_eff), G_eff(law.G_eff),
        // c = -2 sqrt(5/6) beta sqrt(S m*), S_n = 2 E* sqrt(R* delta), S_t = 8 G* sqrt(R* delta):
        // c_n = -2 sqrt(5/6) beta sqrt(2 E*) sqrt(m* sqrt(R* delta)), and c_t with sqrt(8 G*)
        normal_damping_factor(-2.0 * std::sqrt(5.0 / 6.0) * law.damping_beta * std::sqrt(2.0 * law.E_eff)),
        tangential_damping_factor(-2.0 * std::sqrt(5.0 / 6.0) * law.damping_beta * std::sqrt(8.0 * law.G_eff)) {}
  double E_eff, G_eff, normal_damping_factor, tangential_damping_factor;

  QUICKSAND_CONTACT_KERNEL ContactCoefficients operator()(double delta, double v_n, double r_eff, double m_eff) const {
    if (delta <= 0.0) return {0.0, 0.0, 0.0};
    const double contact_radius = std::sqrt(r_eff * delta);  // sqrt(R* delta)
    const double root_mass_stiffness = std::sqrt(m_eff * contact_radius);
    const double c_n = normal_damping_factor * root_mass_stiffness;
    // F_n = (4/3) E* sqrt(R*) delta^(3/2) + c_n d(delta)/dt = (4/3) E* sqrt(R* delta) delta + ..., clamped at zero
    const double force = 4.0 / 3.0 * E_eff * contact_radius * delta + c_n * v_n;
    // S_t = 8 G* sqrt(R* delta)
    return {force > 0.0 ? force : 0.0, 8.0 * G_eff * contact_radius, tangential_damping_factor * root_mass_stiffness};
  }
};

// The Coulomb slider with history; see coulomb_tangential in contact.hpp and closures/contact/coulomb.cpp.
QUICKSAND_CONTACT_KERNEL TangentialContact coulomb_tangential_kernel(const Eigen::Vector3d& spring, const Eigen::Vector3d& normal,
                                                   const Eigen::Vector3d& v_t, double k_t, double c_t, double mu,
                                                   double normal_force, double dt) {
  // Rotate the history into the current tangent plane: xi <- (xi - (xi.n) n) |xi| / |xi - (xi.n) n|
  Eigen::Vector3d xi = spring - spring.dot(normal) * normal;
  const double length_before_squared = spring.squaredNorm();
  const double length_projected_squared = xi.squaredNorm();
  if (length_projected_squared > 1e-24 * length_before_squared)
    xi *= std::sqrt(length_before_squared / length_projected_squared);
  else
    xi.setZero();

  // Only the tangential part of the relative velocity loads the spring.
  const Eigen::Vector3d tangential_velocity = v_t - v_t.dot(normal) * normal;
  // xi <- xi + v_t dt
  xi += tangential_velocity * dt;

  // F_t = -k_t xi - c_t v_t
  Eigen::Vector3d force = -k_t * xi - c_t * tangential_velocity;
  // |F_t| <= mu F_n
  const double limit = mu * (normal_force > 0.0 ? normal_force : 0.0);
  const double magnitude_squared = force.squaredNorm();
  if (magnitude_squared <= limit * limit) return {force, xi, false};

  force *= limit / std::sqrt(magnitude_squared);
  // Sliding: rescale the spring so that k_t |xi| = mu F_n.
  const double spring_length = xi.norm();
  if (k_t > 0.0 && spring_length > 0.0)
    xi *= limit / (k_t * spring_length);
  else
    xi.setZero();
  return {force, xi, true};
}

// Constant directional torque; see rolling_resistance_torque in contact.hpp.
QUICKSAND_CONTACT_KERNEL Eigen::Vector3d rolling_resistance_torque_kernel(const Eigen::Vector3d& w_rel, double mu_r, double r_eff,
                                                        double normal_force, double w_min) {
  const double rate = w_rel.norm();
  if (rate <= w_min || rate == 0.0) return Eigen::Vector3d::Zero();
  // M_r = -mu_r R* F_n w_rel / |w_rel|
  return (-mu_r * r_eff * normal_force / rate) * w_rel;
}

}  // namespace quicksand::closures
