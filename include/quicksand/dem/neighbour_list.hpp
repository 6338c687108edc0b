#pragma once
// Verlet list over linked cells (Allen & Tildesley, Computer Simulation of Liquids, 2nd ed. 2017,
// sections 5.3-5.4): every pair (i, j), i < j, whose surfaces are closer than the skin at the
// build is listed once (a half list). The list stays valid until some sphere has moved more than
// half the skin since the build: two unlisted spheres were at least skin apart and each moved less
// than skin/2, so they cannot touch. Cells are at least one largest cutoff (2 r_max + skin) wide,
// so a sphere's partners lie in its own or the 26 surrounding cells: the build costs O(N).
//
// Each listed pair carries the tangential spring of its contact (xi, Cundall & Strack 1979). A
// rebuild keeps the spring of every pair listed before and after it: the spring belongs to the
// pair of spheres, not to the list.
#include <cstdint>
#include <vector>

#include "quicksand/dem/domain.hpp"

namespace quicksand::dem {

class NeighbourList {
 public:
  // `skin` [m] is the margin beyond contact; `largest_radius` [m] sets the cell width.
  NeighbourList(const Domain& domain, double largest_radius, double skin);

  // List the pairs of the spheres at `positions` (wrapped into the domain on its periodic axes).
  // The springs of the last build are carried over to the pairs still listed; if the spheres were
  // reordered since, `new_index_of_old[k]` is the current index of the sphere that had index k
  // (an index at or beyond positions.size(): the sphere was taken out, and its springs with it).
  // `body`, if not empty, names each sphere's rigid body (a clump's index, or -1 for a free
  // sphere): two spheres of one body never touch as a contact, and are not listed.
  void build(const std::vector<Vector3>& positions, const std::vector<double>& radii,
             const std::vector<std::size_t>& new_index_of_old = {}, const std::vector<int>& body = {});

  // True when some sphere moved more than skin/2 since the last build.
  bool needs_rebuild(const std::vector<Vector3>& positions) const;

  // An order of the spheres by cell (x fastest), for memory locality: positions[order[k]] is the
  // k-th sphere after sorting. Uses the cell grid of `positions` itself.
  std::vector<std::size_t> cell_order(const std::vector<Vector3>& positions, const std::vector<double>& radii) const;

  std::size_t pair_count() const { return first_.size(); }
  long builds() const { return builds_; }
  // A restarted run's list continues the count of the run it was saved from (the engine sorts
  // the spheres at every n-th build).
  void restore_build_count(long builds) { builds_ = builds; }
  double skin() const { return skin_; }

  // The listed pairs: i = first[k] < j = second[k]; the nearest image of j is at
  // positions[j] + image_shift(image[k]) (fixed between rebuilds, since wrapping waits for one).
  const std::vector<std::uint32_t>& first() const { return first_; }
  // Sphere i's pairs are k = row_start[i] .. row_start[i + 1] - 1 (first[k] = i), partners ascending.
  const std::vector<std::uint32_t>& row_start() const { return row_start_; }
  const std::vector<std::uint32_t>& second() const { return second_; }
  const std::vector<std::uint8_t>& image() const { return image_; }
  const Vector3& image_shift(std::uint8_t code) const { return shifts_[code]; }
  // The tangential spring of pair k: on sphere i, F_t = -k_t xi - c_t v_t, v_t of i relative to j.
  std::vector<Vector3>& springs() { return springs_; }
  const std::vector<Vector3>& springs() const { return springs_; }

 private:
  struct Grid {
    std::array<int, 3> cells;
    Vector3 low, width;
    int cell_of(const Vector3& x) const;
    std::array<int, 3> coordinates(const Vector3& x) const;
  };
  Grid grid_for(const std::vector<Vector3>& positions) const;

  Domain domain_;
  double cutoff_;  // 2 r_max + skin
  double skin_;
  std::array<Vector3, 27> shifts_;
  std::vector<std::uint32_t> first_, second_, row_start_;
  std::vector<std::uint8_t> image_;
  std::vector<Vector3> springs_;
  std::vector<Vector3> positions_at_build_;
  // Scratch kept between builds so that a rebuild allocates nothing once sizes settle.
  std::vector<int> cell_start_, cell_of_particle_;
  std::vector<std::uint32_t> cell_particles_;
  long builds_ = 0;
};

}  // namespace quicksand::dem
