// Cluster elements: a large disc replaced by seven bonded ones (see quicksand/dem/clusters.hpp).
#include "quicksand/dem/clusters.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "quicksand/dem/size_sampler.hpp"

namespace quicksand::dem {

std::array<Vector3, cluster_members> cluster_member_centres(const Vector3& centre, double diameter, double phase) {
  std::array<Vector3, cluster_members> centres;
  centres[0] = centre;
  // Members of diameter d/3 touching the centre one sit d/3 from it; six of them at pi/3 apart
  // touch each other too (the hexagon's side is its radius), and reach out to d/2.
  const double spacing = diameter / 3.0;
  for (int k = 0; k < 6; ++k) {
    const double angle = phase + k * std::numbers::pi / 3.0;
    centres[static_cast<std::size_t>(k) + 1] = centre + spacing * Vector3(std::cos(angle), 0.0, std::sin(angle));
  }
  return centres;
}

Clustered make_clusters(const Particles& grains, const GrainShape& shape, double from_diameter, std::uint64_t seed) {
  if (!shape.is_disc()) throw std::invalid_argument("clusters are of discs; clusters of spheres are not implemented");
  if (!(from_diameter > 0.0)) throw std::invalid_argument("clusters: the smallest clustered diameter must be positive");
  Clustered result;
  Random random(seed);
  // A grain drawn at a sieve diameter exactly is a cluster; round-off in its radius is not a reason
  // to leave it whole.
  const auto clustered = [&](std::size_t i) { return 2.0 * grains.radius[i] >= from_diameter * (1.0 - 1e-12); };
  const auto density = [&](std::size_t i) { return grains.mass[i] / shape.volume(grains.radius[i]); };
  for (std::size_t i = 0; i < grains.size(); ++i)
    if (!clustered(i)) result.particles.add_grain(shape, grains.position[i], grains.radius[i], density(i), grains.material[i]);
  for (std::size_t i = 0; i < grains.size(); ++i) {
    if (!clustered(i)) continue;
    const double diameter = 2.0 * grains.radius[i];
    Clump clump;
    for (const Vector3& x : cluster_member_centres(grains.position[i], diameter, random.uniform(0.0, 2.0 * std::numbers::pi)))
      clump.members.push_back(result.particles.add_grain(shape, x, diameter / 6.0, density(i), grains.material[i]));
    result.clumps.push_back(std::move(clump));
  }
  return result;
}

}  // namespace quicksand::dem
