#pragma once
// Cluster elements (seed 004, its Sec. 2.3 and Fig. 2, after PFC's clump replacement): a grain too
// large for the fluid cells (a cell must hold dozens of particles, or its porosity jumps as a
// single grain crosses a face) is replaced by a disc of a third of its diameter at its centre and
// six more around it, each touching the centre disc and its two neighbours, at a random phase
// angle. The seven move as one rigid body (a Clump): they meet other grains as the grain's rim
// would, and spread its solid over the cells their centres fall in. Their union fits the grain's
// circle and covers 7/9 of its area: a cluster weighs 7/9 of the grain it stands for.
#include <array>
#include <cstdint>
#include <vector>

#include "quicksand/dem/clump.hpp"
#include "quicksand/dem/grain_shape.hpp"
#include "quicksand/dem/particles.hpp"

namespace quicksand::dem {

inline constexpr int cluster_members = 7;
inline constexpr double cluster_area_fraction = 7.0 / 9.0;  // seven discs of d/3 over a disc of d

// The seven members' centres of a cluster of diameter d about `centre`: the centre itself, then
// six at d/3 from it in the x-z plane, at angles phase + k pi/3 from x.
std::array<Vector3, cluster_members> cluster_member_centres(const Vector3& centre, double diameter, double phase);

struct Clustered {
  Particles particles;        // the grains left whole, then each cluster's seven members
  std::vector<Clump> clumps;  // one a cluster, its members' indices into particles
};
// `grains` (discs) with each one of diameter from_diameter or larger replaced by its cluster's
// seven discs, of its density and material; the phase angles drawn from `seed`.
// std::invalid_argument for spheres: clusters are of discs.
Clustered make_clusters(const Particles& grains, const GrainShape& shape, double from_diameter, std::uint64_t seed);

}  // namespace quicksand::dem
