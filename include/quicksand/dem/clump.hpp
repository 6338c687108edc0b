#pragma once
// Rigid clumps: bodies made of several spheres (overlapping, touching or apart) that move as one
// rigid body, as in PFC's clumps and LIGGGHTS's multisphere (Kruggel-Emden et al. 2008, Powder
// Technol. 188, 153). The members keep their own contacts with other bodies and walls; contacts
// between members of one clump are never computed. The body's translation is velocity Verlet, as
// a sphere's; its rotation is the symplectic splitting of Dullweber, Leimkuhler & McLachlan 1997
// (J. Chem. Phys. 107, 5840; Miller et al. 2002, J. Chem. Phys. 116, 8649, call it NO_SQUISH):
// the torque kicks the space-frame angular momentum by half steps, and between them the free body
// turns about its principal axes 1, 2, 3, 2, 1 in turn for dt/2, dt/2, dt, dt/2, dt/2, each turn
// an exact rotation. A torque-free body's angular momentum is then kept exactly (the turns leave
// it alone) and its energy to the splitting's bounded error, second order in w dt.
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "quicksand/dem/particles.hpp"

namespace quicksand::dem {

// A rigid body's mass, centre of mass and inertia tensor about that centre (space frame).
struct RigidBodyMass {
  double mass = 0;                                      // M [kg]
  Vector3 centre = Vector3::Zero();                     // x_c [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();    // I about x_c [kg m2]
};

// The mass properties of the spheres `members` of `particles` as one body: M = sum m_i,
// x_c = sum m_i x_i / M, I = sum (I_i 1 + m_i (|r_i|^2 1 - r_i r_i^T)), r_i = x_i - x_c (each
// sphere's own inertia I_i, 2/5 m r^2 for a solid one, moved to the centre by the parallel-axis
// theorem). Overlaps are counted twice: the sum is that of the spheres, not of their union. Where
// members overlap much, give the union's properties to the Clump instead (mass_properties).
// std::invalid_argument for no members, an index out of range or a member held from turning.
RigidBodyMass sphere_sum_mass(const Particles& particles, const std::vector<std::size_t>& members);

// A clump as it is handed to the engine.
struct Clump {
  std::vector<std::size_t> members;  // indices into the spheres given to the engine
  // The body's mass, centre and inertia, if not the members' sum (sphere_sum_mass): a union's
  // computed without double-counting overlaps, say. The members then stay where they are, and the
  // gravity on the body is M g at this centre.
  std::optional<RigidBodyMass> mass_properties;
};

// A clump as the engine moves it. The body frame is the principal frame: its axes are the
// eigenvectors of the inertia tensor, moments ascending (I_1 <= I_2 <= I_3).
struct ClumpState {
  std::vector<std::size_t> members;    // the members' sphere indices now (they follow a sort)
  std::vector<Vector3> body_offsets;   // x_i - x_c in the body frame [m]
  double mass = 0;                     // M [kg]
  Vector3 principal_moments = Vector3::Zero();  // I_1, I_2, I_3 [kg m2]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body -> space, unit
  Vector3 position = Vector3::Zero();  // x_c [m]
  Vector3 velocity = Vector3::Zero();  // v_c [m/s]
  Vector3 angular_momentum = Vector3::Zero();  // L about x_c, space frame [kg m2/s]
  Vector3 force = Vector3::Zero();     // the last force evaluation's sum on the body [N]
  Vector3 torque = Vector3::Zero();    // and its torque about x_c [N m]

  // w = R I_body^-1 R^T L [rad/s]
  Vector3 angular_velocity() const;
  // R I_body R^T [kg m2]
  Eigen::Matrix3d inertia() const;
  // 0.5 w . L [J]
  double rotational_kinetic_energy() const { return 0.5 * angular_velocity().dot(angular_momentum); }

  // What the engine keeps beside the state: the members' offsets x_i - x_c in the space frame at
  // the orientation now, the periodic image each member was wrapped to at the last neighbour-list
  // build (its position is x_c + offset + image), the members' own mass sum and, in the body
  // frame, their first mass moment about x_c (sum m_i r_i: zero unless mass_properties moved the
  // centre), with which the engine takes the members' gravity out and puts the body's in.
  std::vector<Vector3> offsets, images;
  double member_mass = 0;
  Vector3 member_mass_moment = Vector3::Zero();
};

// The state of `clump` of `particles`: mass properties, principal frame, and the rigid motion
// that carries the members' momenta: w = I_m^-1 L_m (I_m and L_m the members' inertia and angular
// momentum about x_c, the members' own spins included) and v_c the mass-weighted mean of
// v_i - w x r_i. For members given a rigid motion (v_i = v + w x r_i, w_i = w) that is the motion.
// std::invalid_argument for a clump the engine cannot move (see sphere_sum_mass; a given mass or
// inertia that is not positive definite).
ClumpState make_clump_state(const Particles& particles, const Clump& clump);

// The torque-free rotation over `dt` of a body with `principal_moments`, orientation q (body to
// space) and space-frame angular momentum L (kept): the splitting 1(dt/2) 2(dt/2) 3(dt) 2(dt/2)
// 1(dt/2) of Dullweber, Leimkuhler & McLachlan 1997, each an exact rotation
// about body axis k by the angle tau pi_k / I_k, pi the body-frame momentum.
Eigen::Quaterniond free_rotation(const Eigen::Quaterniond& orientation, const Vector3& angular_momentum,
                                 const Vector3& principal_moments, double dt);

}  // namespace quicksand::dem
