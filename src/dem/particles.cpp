#include "quicksand/dem/particles.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace quicksand::dem {
namespace {

template <class T>
void reorder(std::vector<T>& values, const std::vector<std::size_t>& order) {
  std::vector<T> sorted(values.size());
  for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = values[order[k]];
  values.swap(sorted);
}

}  // namespace

std::size_t Particles::add_sphere(const Vector3& x, double r, double density, int material_index,
                                  const Vector3& v, const Vector3& w) {
  return add_grain(GrainShape{}, x, r, density, material_index, v, w);
}

std::size_t Particles::add_grain(const GrainShape& shape, const Vector3& x, double r, double density, int material_index,
                                 const Vector3& v, const Vector3& w) {
  if (!(r > 0.0) || !(density > 0.0)) throw std::invalid_argument("a grain needs a positive radius and density");
  const double m = density * shape.volume(r);
  position.push_back(x);
  velocity.push_back(v);
  angular_velocity.push_back(w);
  force.push_back(Vector3::Zero());
  torque.push_back(Vector3::Zero());
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(shape.inertia(m, r));
  material.push_back(material_index);
  id.push_back(static_cast<std::int64_t>(id.size()));
  return size() - 1;
}

void Particles::truncate(std::size_t count) {
  if (count > size()) throw std::invalid_argument("Particles::truncate: more spheres than there are");
  position.resize(count);
  velocity.resize(count);
  angular_velocity.resize(count);
  force.resize(count);
  torque.resize(count);
  radius.resize(count);
  mass.resize(count);
  inertia.resize(count);
  material.resize(count);
  id.resize(count);
}

void Particles::permute(const std::vector<std::size_t>& order) {
  if (order.size() != size()) throw std::invalid_argument("Particles::permute: the order must name every sphere once");
  reorder(position, order);
  reorder(velocity, order);
  reorder(angular_velocity, order);
  reorder(force, order);
  reorder(torque, order);
  reorder(radius, order);
  reorder(mass, order);
  reorder(inertia, order);
  reorder(material, order);
  reorder(id, order);
}

}  // namespace quicksand::dem
