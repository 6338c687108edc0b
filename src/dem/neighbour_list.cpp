#include "quicksand/dem/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace quicksand::dem {
namespace {

int image_code(int sx, int sy, int sz) { return (sx + 1) + 3 * (sy + 1) + 9 * (sz + 1); }

}  // namespace

NeighbourList::NeighbourList(const Domain& domain, double largest_radius, double skin)
    : domain_(domain), cutoff_(2.0 * largest_radius + skin), skin_(skin) {
  if (!(skin > 0.0)) throw std::invalid_argument("neighbour list: the skin must be positive");
  for (int a = 0; a < 3; ++a)
    if (domain.periodic[a] && !(domain.length[a] >= 3.0 * cutoff_))
      // Fewer than three cells would list a pair twice (through two images) or miss an image.
      throw std::invalid_argument("neighbour list: periodic axis " + std::to_string(a) + " is " +
                                  std::to_string(domain.length[a]) + " m long, less than three cutoffs (3 x " +
                                  std::to_string(cutoff_) + " m = 2 r_max + skin)");
  for (int sz = -1; sz <= 1; ++sz)
    for (int sy = -1; sy <= 1; ++sy)
      for (int sx = -1; sx <= 1; ++sx)
        shifts_[image_code(sx, sy, sz)] = Vector3(sx * domain.length[0], sy * domain.length[1], sz * domain.length[2]);
}

std::array<int, 3> NeighbourList::Grid::coordinates(const Vector3& x) const {
  std::array<int, 3> c;
  for (int a = 0; a < 3; ++a) {
    const int k = static_cast<int>(std::floor((x[a] - low[a]) / width[a]));
    c[a] = std::clamp(k, 0, cells[a] - 1);
  }
  return c;
}

int NeighbourList::Grid::cell_of(const Vector3& x) const {
  const auto c = coordinates(x);
  return c[0] + cells[0] * (c[1] + cells[1] * c[2]);
}

NeighbourList::Grid NeighbourList::grid_for(const std::vector<Vector3>& positions) const {
  Grid grid;
  std::array<double, 3> extent;
  long total = 1;
  for (int a = 0; a < 3; ++a) {
    grid.low[a] = domain_.origin[a];
    extent[a] = domain_.length[a];
    if (!domain_.periodic[a]) {
      // An open axis spans the spheres themselves, wherever they went.
      double low = std::numeric_limits<double>::infinity(), high = -low;
      for (const Vector3& x : positions) {
        low = std::min(low, x[a]);
        high = std::max(high, x[a]);
      }
      if (positions.empty()) low = high = 0.0;
      grid.low[a] = low;
      extent[a] = high - low;
    }
    grid.cells[a] = std::max(1, static_cast<int>(std::floor(extent[a] / cutoff_)));
    total *= grid.cells[a];
  }
  // A few spheres spread over a large open box would make mostly empty cells: widen the open
  // axes' cells until there are at most a few cells per sphere.
  const long limit = 4 * static_cast<long>(positions.size()) + 64;
  while (total > limit) {
    int widest = -1;
    for (int a = 0; a < 3; ++a)
      if (!domain_.periodic[a] && grid.cells[a] > 1 && (widest < 0 || grid.cells[a] > grid.cells[widest])) widest = a;
    if (widest < 0) break;
    total /= grid.cells[widest];
    grid.cells[widest] = (grid.cells[widest] + 1) / 2;
    total *= grid.cells[widest];
  }
  // At least one cutoff wide, so that partners are never more than one cell away.
  for (int a = 0; a < 3; ++a) grid.width[a] = std::max(cutoff_, extent[a] / grid.cells[a]);
  return grid;
}

std::vector<std::size_t> NeighbourList::cell_order(const std::vector<Vector3>& positions, const std::vector<double>&) const {
  const Grid grid = grid_for(positions);
  const int cells = grid.cells[0] * grid.cells[1] * grid.cells[2];
  std::vector<int> count(cells + 1, 0);
  std::vector<int> cell(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) ++count[(cell[i] = grid.cell_of(positions[i])) + 1];
  for (int c = 0; c < cells; ++c) count[c + 1] += count[c];
  std::vector<std::size_t> order(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) order[count[cell[i]]++] = i;
  return order;
}

void NeighbourList::build(const std::vector<Vector3>& positions, const std::vector<double>& radii,
                          const std::vector<std::size_t>& new_index_of_old, const std::vector<int>& body) {
  const std::size_t n = positions.size();
  if (n > std::numeric_limits<std::uint32_t>::max()) throw std::length_error("neighbour list: too many spheres");

  // The springs in contact at the last build, keyed by their pair's current indices (a < b), bucketed by a.
  struct Carried {
    std::uint32_t partner;
    Vector3 spring;
  };
  std::vector<int> carried_start(n + 1, 0);
  std::vector<Carried> carried;
  {
    const auto current = [&](std::uint32_t k) { return new_index_of_old.empty() ? k : static_cast<std::uint32_t>(new_index_of_old[k]); };
    // A pair with a sphere mapped beyond the spheres now (taken out) is not carried.
    const auto carries = [&](std::size_t k) {
      return (springs_[k][0] != 0.0 || springs_[k][1] != 0.0 || springs_[k][2] != 0.0) && current(first_[k]) < n && current(second_[k]) < n;
    };
    std::size_t live = 0;
    for (std::size_t k = 0; k < first_.size(); ++k)
      if (carries(k)) ++carried_start[std::min(current(first_[k]), current(second_[k])) + 1], ++live;
    for (std::size_t i = 0; i < n; ++i) carried_start[i + 1] += carried_start[i];
    carried.resize(live);
    std::vector<int> fill(carried_start.begin(), carried_start.end() - 1);
    for (std::size_t k = 0; k < first_.size(); ++k) {
      if (!carries(k)) continue;
      const std::uint32_t a = current(first_[k]), b = current(second_[k]);
      // The spring acts on the pair's first sphere: swapping the pair's order turns it round.
      if (a < b)
        carried[fill[a]++] = {b, springs_[k]};
      else
        carried[fill[b]++] = {a, -springs_[k]};
    }
  }

  // Linked cells: a counting sort of the spheres by cell.
  const Grid grid = grid_for(positions);
  const int cells = grid.cells[0] * grid.cells[1] * grid.cells[2];
  cell_start_.assign(cells + 1, 0);
  cell_of_particle_.resize(n);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[(cell_of_particle_[i] = grid.cell_of(positions[i])) + 1];
  for (int c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_particles_.resize(n);
  {
    std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_particles_[fill[cell_of_particle_[i]]++] = static_cast<std::uint32_t>(i);
  }

  first_.clear();
  second_.clear();
  row_start_.assign(n + 1, 0);
  image_.clear();
  springs_.clear();
  std::vector<std::pair<std::uint32_t, std::uint8_t>> row;
  const bool bodies = !body.empty();
  for (std::size_t i = 0; i < n; ++i) {
    const int body_i = bodies ? body[i] : -1;
    const std::array<int, 3> c = grid.coordinates(positions[i]);
    const Vector3& x_i = positions[i];
    const std::size_t row_begin = first_.size();
    row_start_[i] = static_cast<std::uint32_t>(row_begin);
    for (int oz = -1; oz <= 1; ++oz)
      for (int oy = -1; oy <= 1; ++oy)
        for (int ox = -1; ox <= 1; ++ox) {
          const std::array<int, 3> offset{ox, oy, oz};
          std::array<int, 3> neighbour;
          std::array<int, 3> wraps{0, 0, 0};
          bool outside = false;
          for (int a = 0; a < 3; ++a) {
            int k = c[a] + offset[a];
            if (k < 0 || k >= grid.cells[a]) {
              if (!domain_.periodic[a]) {
                outside = true;
                break;
              }
              // Crossing a periodic face: the neighbour cell's spheres are seen through their image.
              wraps[a] = k < 0 ? -1 : 1;
              k -= wraps[a] * grid.cells[a];
            }
            neighbour[a] = k;
          }
          if (outside) continue;
          const std::uint8_t code = static_cast<std::uint8_t>(image_code(wraps[0], wraps[1], wraps[2]));
          const Vector3& shift = shifts_[code];
          const int cell = neighbour[0] + grid.cells[0] * (neighbour[1] + grid.cells[1] * neighbour[2]);
          for (int k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
            const std::uint32_t j = cell_particles_[k];
            if (j <= i) continue;
            if (body_i >= 0 && body[j] == body_i) continue;  // members of one clump
            const Vector3 d = positions[j] + shift - x_i;
            const double reach = radii[i] + radii[j] + skin_;
            if (d.squaredNorm() >= reach * reach) continue;
            first_.push_back(static_cast<std::uint32_t>(i));
            second_.push_back(j);
            image_.push_back(code);
          }
        }
    // Ascending partners, for locality in the force loop.
    const std::size_t row_end = first_.size();
    {
      row.clear();
      for (std::size_t k = row_begin; k < row_end; ++k) row.emplace_back(second_[k], image_[k]);
      std::sort(row.begin(), row.end());
      for (std::size_t k = row_begin; k < row_end; ++k) {
        second_[k] = row[k - row_begin].first;
        image_[k] = row[k - row_begin].second;
      }
    }
    for (std::size_t k = row_begin; k < row_end; ++k) {
      Vector3 spring = Vector3::Zero();
      for (int m = carried_start[i]; m < carried_start[i + 1]; ++m)
        if (carried[m].partner == second_[k]) {
          spring = carried[m].spring;
          break;
        }
      springs_.push_back(spring);
    }
  }
  row_start_[n] = static_cast<std::uint32_t>(first_.size());
  positions_at_build_ = positions;
  ++builds_;
}

bool NeighbourList::needs_rebuild(const std::vector<Vector3>& positions) const {
  if (positions.size() != positions_at_build_.size()) return true;
  const double limit = 0.25 * skin_ * skin_;  // (skin/2)^2
  for (std::size_t i = 0; i < positions.size(); ++i)
    if ((positions[i] - positions_at_build_[i]).squaredNorm() > limit) return true;
  return false;
}

}  // namespace quicksand::dem
