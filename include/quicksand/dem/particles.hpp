#pragma once
// The spheres of a DEM run, stored as one array per quantity (structure of arrays): the contact
// loop reads positions and velocities of many spheres and writes their forces, so each of those
// is contiguous. SI units. Every sphere keeps the `id` it was given when added, whatever order the
// arrays are sorted into; the tangential contact history is matched by it.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include "quicksand/dem/grain_shape.hpp"

namespace quicksand::dem {

using Vector3 = Eigen::Vector3d;

struct Particles {
  std::vector<Vector3> position;          // x [m]
  std::vector<Vector3> velocity;          // v [m/s]
  std::vector<Vector3> angular_velocity;  // w [rad/s]
  std::vector<Vector3> force;             // F [N], the last force evaluation, gravity included
  std::vector<Vector3> torque;            // T [N m]
  std::vector<double> radius;             // r [m]
  std::vector<double> mass;               // m [kg]
  // I [kg m2]; 2/5 m r^2 for a solid sphere. Infinity holds the sphere's rotation (it can only
  // slide), as a test of sliding friction needs.
  std::vector<double> inertia;
  std::vector<int> material;              // index into the run's materials (the solid phase)
  std::vector<std::int64_t> id;           // stable identity, 0, 1, 2, ... in the order added

  std::size_t size() const { return radius.size(); }

  // A solid sphere of density `density`: m = rho pi d^3/6, I = 2/5 m r^2. Returns its index.
  std::size_t add_sphere(const Vector3& position, double radius, double density, int material,
                         const Vector3& velocity = Vector3::Zero(),
                         const Vector3& angular_velocity = Vector3::Zero());
  // A solid grain of that shape: m = rho shape.volume(r), I = shape.inertia(m, r).
  std::size_t add_grain(const GrainShape& shape, const Vector3& position, double radius, double density, int material,
                        const Vector3& velocity = Vector3::Zero(), const Vector3& angular_velocity = Vector3::Zero());

  // Reorder all arrays: the sphere at index order[k] moves to index k.
  void permute(const std::vector<std::size_t>& order);
  // Keep the first `count` spheres only.
  void truncate(std::size_t count);
};

}  // namespace quicksand::dem
