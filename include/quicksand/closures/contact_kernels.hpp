#pragma once
// The contact closures of contact.hpp in the form the DEM's inner loop calls, once per contact
// per step: inline, and with what two closures share computed once (Hertz's sqrt(R* delta) serves
// its normal force, both stiffnesses and both dampings). The equations are those of the
// closures, cited there; tests/closures/test_contact.cpp checks that each kernel gives what its
// closure gives. coulomb_tangential and rolling_resistance_torque are the kernels themselves (the
// closure functions call them), so their physics is written once, here.
//
// Each kernel is written once for a `Real` that is either a double or a DoublePair: two
// contacts evaluated at once in the two lanes of one SSE2 register (the DEM loop's fast path).
// A lane does exactly the arithmetic a double does, in the same order, so both give the same
// results bit for bit; a branch becomes a selection of each lane's result (both sides computed,
// the lane's own kept), skipped where no lane needs the costly side.
#include <cmath>
#include <type_traits>

#include <Eigen/Core>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "quicksand/closures/contact.hpp"

// The contact loop runs them millions of times a second: inlined, they share registers with it.
#if defined(__GNUC__)
#define QUICKSAND_CONTACT_KERNEL inline __attribute__((always_inline))
#else
#define QUICKSAND_CONTACT_KERNEL inline
#endif

namespace quicksand::closures {

// --- Lanes: one double, or a pair of them (GCC's and Clang's vector extension).
using DoublePair = double __attribute__((vector_size(16)));
// What comparing two DoublePairs gives: per lane all bits set (true) or none.
using DoublePairMask = decltype(DoublePair{} < DoublePair{});

inline double square_root(double x) { return std::sqrt(x); }
inline DoublePair square_root(DoublePair x) {
#if defined(__SSE2__)
  return _mm_sqrt_pd(x);
#else
  return DoublePair{std::sqrt(x[0]), std::sqrt(x[1])};
#endif
}
// Each lane's a where its mask is true, b where not.
inline double select(bool mask, double a, double b) { return mask ? a : b; }
inline DoublePair select(DoublePairMask mask, DoublePair a, DoublePair b) { return mask ? a : b; }
// Whether some lane's mask is true.
inline bool any(bool mask) { return mask; }
inline bool any(DoublePairMask mask) { return (mask[0] | mask[1]) != 0; }
// The constant c in every lane.
template <class Real> Real splat(double c) {
  if constexpr (std::is_same_v<Real, double>)
    return c;
  else
    return Real{c, c};
}

// A 3-vector of Real: x, y, z of one contact, or of two in lanes.
template <class Real>
struct Vec3 {
  Real x, y, z;
};
template <class Real> QUICKSAND_CONTACT_KERNEL Vec3<Real> operator+(const Vec3<Real>& a, const Vec3<Real>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class Real> QUICKSAND_CONTACT_KERNEL Vec3<Real> operator-(const Vec3<Real>& a, const Vec3<Real>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
// s v, s a Real or a double (the same in every lane)
template <class Scale, class Real> QUICKSAND_CONTACT_KERNEL Vec3<Real> operator*(Scale s, const Vec3<Real>& v) {
  return {s * v.x, s * v.y, s * v.z};
}
template <class Real> QUICKSAND_CONTACT_KERNEL Real dot(const Vec3<Real>& a, const Vec3<Real>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class Real> QUICKSAND_CONTACT_KERNEL Vec3<Real> cross(const Vec3<Real>& a, const Vec3<Real>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class Mask, class Real> QUICKSAND_CONTACT_KERNEL Vec3<Real> select(Mask mask, const Vec3<Real>& a, const Vec3<Real>& b) {
  return {select(mask, a.x, b.x), select(mask, a.y, b.y), select(mask, a.z, b.z)};
}
inline Vec3<double> vec3(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }
inline Eigen::Vector3d eigen(const Vec3<double>& v) { return {v.x, v.y, v.z}; }

// What a contact's normal law gives the tangential spring, and the energy budget.
template <class Real>
struct ContactCoefficientsOf {
  Real normal_force;   // F_n [N], >= 0
  Real k_t;            // tangential stiffness [N/m]
  Real c_t;            // tangential damping [kg/s]
  // The spring's part of F_n before the clamp: k_n delta, or Hertz's (4/3) E* sqrt(R*) delta^(3/2)
  // [N]; the derivative of the law's stored_energy. F_n less it is the dashpot's (with the clamp's) part.
  Real elastic_force;
};
using ContactCoefficients = ContactCoefficientsOf<double>;

// LinearSpringDashpot::normal with its k_t and tangential_damping, the law's constants taken once.
struct LinearSpringDashpotKernel {
  explicit LinearSpringDashpotKernel(const LinearSpringDashpot& law)
      : k_n(law.k_n), k_t(law.k_t),
        // c = 2 zeta sqrt(m* k): the factors 2 zeta sqrt(k) of both dashpots
        normal_damping_factor(2.0 * law.damping_ratio * std::sqrt(law.k_n)),
        tangential_damping_factor(2.0 * law.damping_ratio * std::sqrt(law.k_t)) {}
  double k_n, k_t, normal_damping_factor, tangential_damping_factor;
  bool operator==(const LinearSpringDashpotKernel&) const = default;

  template <class Real>
  QUICKSAND_CONTACT_KERNEL ContactCoefficientsOf<Real> operator()(Real delta, Real v_n, Real, Real m_eff) const {
    const auto touching = delta > 0.0;
    if (!any(touching)) return {Real{}, splat<Real>(k_t), Real{}, Real{}};
    const Real root_mass = square_root(m_eff);
    const Real c_n = normal_damping_factor * root_mass;
    const Real elastic = k_n * delta;
    // F_n = k_n delta + c_n d(delta)/dt, clamped at zero
    const Real force = elastic + c_n * v_n;
    return {select(touching & (force > 0.0), force, Real{}), splat<Real>(k_t),
            select(touching, tangential_damping_factor * root_mass, Real{}), select(touching, elastic, Real{})};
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
  bool operator==(const HertzMindlinKernel&) const = default;

  template <class Real>
  QUICKSAND_CONTACT_KERNEL ContactCoefficientsOf<Real> operator()(Real delta, Real v_n, Real r_eff, Real m_eff) const {
    const auto touching = delta > 0.0;
    if (!any(touching)) return {Real{}, Real{}, Real{}, Real{}};
    const Real contact_radius = square_root(r_eff * delta);  // sqrt(R* delta)
    const Real root_mass_stiffness = square_root(m_eff * contact_radius);
    const Real c_n = normal_damping_factor * root_mass_stiffness;
    const Real elastic = 4.0 / 3.0 * E_eff * contact_radius * delta;
    // F_n = (4/3) E* sqrt(R*) delta^(3/2) + c_n d(delta)/dt = (4/3) E* sqrt(R* delta) delta + ..., clamped at zero
    const Real force = elastic + c_n * v_n;
    // S_t = 8 G* sqrt(R* delta)
    return {select(touching & (force > 0.0), force, Real{}), select(touching, 8.0 * G_eff * contact_radius, Real{}),
            select(touching, tangential_damping_factor * root_mass_stiffness, Real{}), select(touching, elastic, Real{})};
  }
};

// The Coulomb slider with history; see coulomb_tangential in contact.hpp and closures/contact/coulomb.cpp.
template <class Real>
struct TangentialContactOf {
  Vec3<Real> force;
  Vec3<Real> spring;
  decltype(Real{} < Real{}) sliding;
};
template <class Real>
QUICKSAND_CONTACT_KERNEL TangentialContactOf<Real> coulomb_tangential_lanes(const Vec3<Real>& spring, const Vec3<Real>& normal,
                                                                           const Vec3<Real>& v_t, Real k_t, Real c_t, double mu,
                                                                           Real normal_force, double dt) {
  // Rotate the history into the current tangent plane: xi <- (xi - (xi.n) n) |xi| / |xi - (xi.n) n|
  Vec3<Real> xi = spring - dot(spring, normal) * normal;
  const Real length_before_squared = dot(spring, spring);
  const Real length_projected_squared = dot(xi, xi);
  const auto kept = length_projected_squared > 1e-24 * length_before_squared;
  xi = select(kept, square_root(length_before_squared / length_projected_squared) * xi, Vec3<Real>{});

  // Only the tangential part of the relative velocity loads the spring.
  const Vec3<Real> tangential_velocity = v_t - dot(v_t, normal) * normal;
  // xi <- xi + v_t dt
  xi = xi + dt * tangential_velocity;

  // F_t = -k_t xi - c_t v_t
  Vec3<Real> force = -k_t * xi - c_t * tangential_velocity;
  // |F_t| <= mu F_n
  const Real limit = mu * select(normal_force > 0.0, normal_force, Real{});
  const Real magnitude_squared = dot(force, force);
  const auto sliding = magnitude_squared > limit * limit;
  if (!any(sliding)) return {force, xi, sliding};

  force = select(sliding, (limit / square_root(magnitude_squared)) * force, force);
  // Sliding: the spring cut back so that k_t |xi| <= mu F_n. Only cut back: where the dashpot's
  // part alone carried the force past the limit the spring is shorter than mu F_n / k_t already,
  // and stretching it to that length would store energy no motion put there (a frictional bed
  // then never comes to rest; LIGGGHTS likewise leaves such a spring as it is).
  const Real spring_length = square_root(dot(xi, xi));
  const auto too_long = (k_t * spring_length) > limit;
  const Vec3<Real> rescaled =
      select((k_t > 0.0) & (spring_length > 0.0), (limit / (k_t * spring_length)) * xi, Vec3<Real>{});
  return {force, select(sliding & too_long, rescaled, xi), sliding};
}
QUICKSAND_CONTACT_KERNEL TangentialContact coulomb_tangential_kernel(const Eigen::Vector3d& spring, const Eigen::Vector3d& normal,
                                                                     const Eigen::Vector3d& v_t, double k_t, double c_t, double mu,
                                                                     double normal_force, double dt) {
  const TangentialContactOf<double> t =
      coulomb_tangential_lanes(vec3(spring), vec3(normal), vec3(v_t), k_t, c_t, mu, normal_force, dt);
  return {eigen(t.force), eigen(t.spring), t.sliding};
}

// Constant directional torque; see rolling_resistance_torque in contact.hpp.
template <class Real>
QUICKSAND_CONTACT_KERNEL Vec3<Real> rolling_resistance_torque_lanes(const Vec3<Real>& w_rel, double mu_r, Real r_eff,
                                                                    Real normal_force, double w_min) {
  const Real rate = square_root(dot(w_rel, w_rel));
  const auto off = (rate <= w_min) | (rate == 0.0);
  // M_r = -mu_r R* F_n w_rel / |w_rel|
  return select(off, Vec3<Real>{}, (-mu_r * r_eff * normal_force / rate) * w_rel);
}
QUICKSAND_CONTACT_KERNEL Eigen::Vector3d rolling_resistance_torque_kernel(const Eigen::Vector3d& w_rel, double mu_r, double r_eff,
                                                                          double normal_force, double w_min) {
  return eigen(rolling_resistance_torque_lanes(vec3(w_rel), mu_r, r_eff, normal_force, w_min));
}

}  // namespace quicksand::closures
