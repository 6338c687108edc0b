// A clump's mass properties, principal frame and free rotation (see quicksand/dem/clump.hpp).
#include "quicksand/dem/clump.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <stdexcept>
#include <string>

namespace quicksand::dem {
namespace {

// The inertia tensor of a point mass m at r about the origin: m (|r|^2 1 - r r^T).
Eigen::Matrix3d point_inertia(double m, const Vector3& r) {
  return m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
}

void check_members(const Particles& particles, const std::vector<std::size_t>& members) {
  if (members.empty()) throw std::invalid_argument("DEM clump: a clump needs at least one member sphere");
  for (std::size_t i : members) {
    if (i >= particles.size())
      throw std::invalid_argument("DEM clump: member " + std::to_string(i) + " is not a sphere (there are " +
                                  std::to_string(particles.size()) + ")");
    if (!std::isfinite(particles.inertia[i]))
      throw std::invalid_argument("DEM clump: member " + std::to_string(i) +
                                  " is held from turning (infinite inertia); a clump's members turn with it");
  }
}

}  // namespace

RigidBodyMass sphere_sum_mass(const Particles& particles, const std::vector<std::size_t>& members) {
  check_members(particles, members);
  RigidBodyMass body;
  Vector3 moment = Vector3::Zero();
  for (std::size_t i : members) {
    body.mass += particles.mass[i];
    moment += particles.mass[i] * particles.position[i];
  }
  body.centre = moment / body.mass;
  // Overlapping members are counted as whole spheres each: the double-counted lens is the
  // caller's to take out (Clump::mass_properties) where it matters.
  for (std::size_t i : members)
    body.inertia += particles.inertia[i] * Eigen::Matrix3d::Identity() +
                    point_inertia(particles.mass[i], particles.position[i] - body.centre);
  return body;
}

ClumpState make_clump_state(const Particles& particles, const Clump& clump) {
  check_members(particles, clump.members);
  const RigidBodyMass members = sphere_sum_mass(particles, clump.members);
  const RigidBodyMass body = clump.mass_properties ? *clump.mass_properties : members;
  if (!(body.mass > 0.0) || !body.centre.allFinite())
    throw std::invalid_argument("DEM clump: the given mass must be positive and the centre finite");
  if (!body.inertia.isApprox(body.inertia.transpose(), 1e-12))
    throw std::invalid_argument("DEM clump: the given inertia tensor is not symmetric");

  ClumpState s;
  s.members = clump.members;
  s.mass = body.mass;
  s.position = body.centre;
  s.member_mass = members.mass;

  // The principal frame: the eigenvectors as the body axes, made right-handed so that they are a
  // rotation (the solver sorts the moments ascending).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(0.5 * (body.inertia + body.inertia.transpose()));
  if (eigen.info() != Eigen::Success || !(eigen.eigenvalues().minCoeff() > 0.0))
    throw std::invalid_argument("DEM clump: the inertia tensor must be positive definite (every principal moment > 0)");
  Eigen::Matrix3d axes = eigen.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
  s.principal_moments = eigen.eigenvalues();
  s.orientation = Eigen::Quaterniond(axes).normalized();

  // The members' rigid motion v_i = v_c + w x r_i, w_i = w (r_i = x_i - x_c) that carries their
  // momenta: with S = sum m_i r_i, P = sum m_i v_i and L_m = sum m_i r_i x v_i + I_i w_i about x_c,
  //   P = m v_c + w x S,   L_m = S x v_c + I_m w,
  // so (I_m - (|S|^2 1 - S S^T)/m) w = L_m - S x P/m, the matrix being the members' inertia about
  // their own centre (S = 0 there, and w = I_m^-1 L_m). Then v_c = sum m_i (v_i - w x r_i) / m.
  Eigen::Matrix3d member_inertia = Eigen::Matrix3d::Zero();
  Vector3 angular_momentum = Vector3::Zero(), momentum = Vector3::Zero(), mass_moment = Vector3::Zero();
  for (std::size_t i : clump.members) {
    const Vector3 r = particles.position[i] - s.position;
    member_inertia += particles.inertia[i] * Eigen::Matrix3d::Identity() + point_inertia(particles.mass[i], r);
    angular_momentum += particles.mass[i] * r.cross(particles.velocity[i]) + particles.inertia[i] * particles.angular_velocity[i];
    momentum += particles.mass[i] * particles.velocity[i];
    mass_moment += particles.mass[i] * r;
  }
  const double m = members.mass;
  const Vector3 w = (member_inertia - point_inertia(1.0 / m, mass_moment))
                        .ldlt()
                        .solve(angular_momentum - mass_moment.cross(momentum) / m);
  Vector3 velocity_sum = Vector3::Zero();
  for (std::size_t i : clump.members)
    velocity_sum += particles.mass[i] * (particles.velocity[i] - w.cross(particles.position[i] - s.position));
  s.velocity = velocity_sum / m;
  s.angular_momentum = body.inertia * w;

  const Eigen::Matrix3d to_body = axes.transpose();
  s.body_offsets.reserve(clump.members.size());
  for (std::size_t i : clump.members) s.body_offsets.push_back(to_body * (particles.position[i] - s.position));
  // At the members' own centre sum m_i r_i is zero but for round-off; kept exactly zero there, so
  // that the engine's weight correction adds nothing.
  if (clump.mass_properties) s.member_mass_moment = to_body * mass_moment;
  s.offsets.assign(clump.members.size(), Vector3::Zero());
  s.images.assign(clump.members.size(), Vector3::Zero());
  return s;
}

Vector3 ClumpState::angular_velocity() const {
  const Vector3 body_momentum = orientation.conjugate() * angular_momentum;
  return orientation * body_momentum.cwiseQuotient(principal_moments);
}

Eigen::Matrix3d ClumpState::inertia() const {
  const Eigen::Matrix3d R = orientation.toRotationMatrix();
  return R * principal_moments.asDiagonal() * R.transpose();
}

Eigen::Quaterniond free_rotation(const Eigen::Quaterniond& orientation, const Vector3& angular_momentum,
                                 const Vector3& principal_moments, double dt) {
  Eigen::Quaterniond q = orientation;
  Vector3 pi = q.conjugate() * angular_momentum;  // body frame
  // The flow of T_k = pi_k^2 / (2 I_k) alone: the body turns about its axis k at the rate
  // pi_k / I_k (R -> R R_k(phi)), so the body-frame momentum turns the other way
  // (pi -> R_k(-phi) pi), pi_k itself unchanged. Each such flow is exact; only their order errs.
  const auto turn = [&](int k, double tau) {
    const double phi = tau * pi[k] / principal_moments[k];
    const double c = std::cos(phi), s = std::sin(phi);
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    const double pa = pi[a], pb = pi[b];
    pi[a] = c * pa + s * pb;
    pi[b] = -s * pa + c * pb;
    Eigen::Quaterniond r(std::cos(0.5 * phi), 0.0, 0.0, 0.0);
    r.vec()[k] = std::sin(0.5 * phi);
    q = q * r;
  };
  const double half = 0.5 * dt;
  turn(0, half);
  turn(1, half);
  turn(2, dt);
  turn(1, half);
  turn(0, half);
  // Each turn is a unit quaternion; renormalising keeps round-off from growing |q| over many steps.
  return q.normalized();
}

}  // namespace quicksand::dem
