#include "quicksand/coupling/particle_cells.hpp"

#include "quicksand/dem/from_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace quicksand::coupling {

CellLayout::CellLayout(const scene::Mesh& mesh, const std::array<bool, 3>& periodic) : periodic_(periodic) {
  count_ = 1;
  for (std::size_t a = 0; a < 3; ++a) {
    nodes_[a] = mesh.axes[a].nodes;
    if (nodes_[a].size() < 2) throw std::invalid_argument("CellLayout: an axis without cells");
    count_ *= nodes_[a].size() - 1;
  }
}

std::size_t CellLayout::index_along(int axis, double x) const {
  const std::vector<double>& nodes = nodes_[static_cast<std::size_t>(axis)];
  const double low = nodes.front(), high = nodes.back();
  if (periodic_[static_cast<std::size_t>(axis)] && (x < low || x >= high)) {
    x = low + std::fmod(x - low, high - low);
    if (x < low) x += high - low;
  }
  // The cell whose faces bracket x; beyond the box, the outermost cell.
  const auto above = std::upper_bound(nodes.begin() + 1, nodes.end() - 1, x);
  return static_cast<std::size_t>(above - (nodes.begin() + 1));
}

CellLayout::AxisSpan CellLayout::span_along(int axis, double x, double r) const {
  const std::vector<double>& nodes = nodes_[static_cast<std::size_t>(axis)];
  const std::size_t n = nodes.size() - 1;
  const bool periodic = periodic_[static_cast<std::size_t>(axis)];
  const double low = nodes.front(), high = nodes.back();
  if (periodic && (x < low || x >= high)) {
    x = low + std::fmod(x - low, high - low);
    if (x < low) x += high - low;
  }
  AxisSpan span;
  span.centre = x;
  span.home = index_along(axis, x);
  span.low_face = nodes[span.home];
  span.high_face = nodes[span.home + 1];
  // The cells beyond: across a periodic side the other end's, beyond a wall the wall's own.
  const bool first = span.home == 0, last = span.home + 1 == n;
  span.below = first ? (periodic ? n - 1 : 0) : span.home - 1;
  span.above = last ? (periodic ? 0 : n - 1) : span.home + 1;
  const double below_reach = first ? (periodic ? low - (high - nodes[n - 1]) : -std::numeric_limits<double>::infinity()) : nodes[span.home - 1];
  const double above_reach = last ? (periodic ? high + (nodes[1] - low) : std::numeric_limits<double>::infinity()) : nodes[span.home + 2];
  // A point beyond a wall counts in the cell next to it; beyond a face of the box's first or
  // last cell along a wall, x < low_face then means the wall's side, and `below` is that cell.
  if (first && !periodic) span.low_face = -std::numeric_limits<double>::infinity();
  if (last && !periodic) span.high_face = std::numeric_limits<double>::infinity();
  span.within_neighbours = x - r >= below_reach && x + r < above_reach;
  return span;
}

double sphere_fraction_below(double s) {
  if (s <= -1.0) return 0.0;
  if (s >= 1.0) return 1.0;
  return (1.0 + s) * (1.0 + s) * (2.0 - s) / 4.0;
}

double disc_fraction_below(double s) {
  if (s <= -1.0) return 0.0;
  if (s >= 1.0) return 1.0;
  return (std::asin(s) + s * std::sqrt(1.0 - s * s) + 0.5 * std::numbers::pi) / std::numbers::pi;
}

void CellLayout::axis_shares(int axis, double x, double r, std::vector<std::pair<std::size_t, double>>& out, bool disc) const {
  const auto fraction_below = disc && axis != 1 ? disc_fraction_below : sphere_fraction_below;
  out.clear();
  const std::vector<double>& nodes = nodes_[static_cast<std::size_t>(axis)];
  const std::size_t n = nodes.size() - 1;
  const bool periodic = periodic_[static_cast<std::size_t>(axis)];
  const double low = nodes.front(), high = nodes.back(), length = high - low;
  if (periodic && (x < low || x >= high)) {
    x = low + std::fmod(x - low, length);
    if (x < low) x += length;
  }
  const auto add = [&](std::size_t cell, double share) {
    if (share <= 0.0) return;
    for (auto& entry : out)
      if (entry.first == cell) {
        entry.second += share;
        return;
      }
    out.emplace_back(cell, share);
  };
  // Each image of the sphere across a periodic side (the centre is in the box, so one on each
  // side at most), and the cells each image reaches; beyond a wall the outermost cell's faces
  // reach to infinity.
  const std::array<double, 3> periodic_shifts{-length, 0.0, length}, no_shift{0.0, 0.0, 0.0};
  for (const double shift : periodic ? periodic_shifts : no_shift) {
    const double centre = x + shift;
    if (periodic && (centre + r <= low || centre - r >= high)) continue;
    const std::size_t first = centre - r <= low ? 0 : index_along(axis, std::min(centre - r, high));
    const std::size_t last = centre + r >= high ? n - 1 : index_along(axis, std::max(centre + r, low));
    for (std::size_t c = first; c <= last; ++c) {
      const double face_low = (c == 0 && !periodic) ? -std::numeric_limits<double>::infinity() : nodes[c];
      const double face_high = (c + 1 == n && !periodic) ? std::numeric_limits<double>::infinity() : nodes[c + 1];
      add(c, fraction_below((face_high - centre) / r) - fraction_below((face_low - centre) / r));
    }
    if (!periodic) break;
  }
}

std::size_t CellLayout::cell_of(const std::array<double, 3>& x) const {
  const std::size_t i = index_along(0, x[0]), j = index_along(1, x[1]), k = index_along(2, x[2]);
  return (k * cells(1) + j) * cells(0) + i;
}

double CellLayout::volume(std::size_t cell) const {
  const std::size_t i = cell % cells(0), j = (cell / cells(0)) % cells(1), k = cell / (cells(0) * cells(1));
  return (nodes_[0][i + 1] - nodes_[0][i]) * (nodes_[1][j + 1] - nodes_[1][j]) * (nodes_[2][k + 1] - nodes_[2][k]);
}

const std::vector<std::array<double, 3>>& ParticleCells::divided_points() {
  static const std::vector<std::array<double, 3>> points = [] {
    // The 20 vertices of a regular dodecahedron: directions whose mean is zero and whose second
    // moment is isotropic, so the points' centroid is the sphere's centre.
    const double phi = 0.5 * (1.0 + std::sqrt(5.0)), inverse = 1.0 / phi;
    std::vector<std::array<double, 3>> directions;
    for (double a : {-1.0, 1.0})
      for (double b : {-1.0, 1.0}) {
        for (double c : {-1.0, 1.0}) directions.push_back({a, b, c});
        directions.push_back({0.0, a * inverse, b * phi});
        directions.push_back({a * inverse, b * phi, 0.0});
        directions.push_back({a * phi, 0.0, b * inverse});
      }
    for (auto& d : directions)
      for (double& v : d) v /= std::sqrt(3.0);
    // Shells of equal volume, each at its volume-median radius r = ((k + 1/2) / n)^(1/3), and each
    // turned about a skew axis by its own angle, so that no plane of the grid meets the points of
    // all shells at once. The turn of 0.76 rad per shell is the one (in steps of 0.01) with the
    // least worst error of the share beyond an axis-aligned plane, over all the plane's
    // positions: 0.034 of the sphere's volume, against 0.049 at 0.9 rad.
    std::vector<std::array<double, 3>> result;
    const std::array<double, 3> axis{1.0 / std::sqrt(14.0), 2.0 / std::sqrt(14.0), 3.0 / std::sqrt(14.0)};
    for (int shell = 0; shell < divided_shells; ++shell) {
      const double radius = std::cbrt((shell + 0.5) / divided_shells);
      const double angle = 0.76 * shell, c = std::cos(angle), s = std::sin(angle);
      for (const auto& d : directions) {
        // Rodrigues' rotation of d about `axis` by `angle`.
        const double along = axis[0] * d[0] + axis[1] * d[1] + axis[2] * d[2];
        const std::array<double, 3> cross{axis[1] * d[2] - axis[2] * d[1], axis[2] * d[0] - axis[0] * d[2],
                                          axis[0] * d[1] - axis[1] * d[0]};
        std::array<double, 3> p{};
        for (std::size_t a = 0; a < 3; ++a) p[a] = radius * (d[a] * c + cross[a] * s + axis[a] * along * (1.0 - c));
        result.push_back(p);
      }
    }
    return result;
  }();
  return points;
}

void ParticleCells::update(const CellLayout& layout, const Spheres& spheres, scene::VoidFraction method, double roof,
                           const std::vector<bool>& kept_out, bool discs) {
  if (discs && method == scene::VoidFraction::divided)
    throw std::invalid_argument("the divided void fraction samples a sphere's volume; for discs the smooth or the centroid method");
  const std::size_t n = spheres.size();
  first_.assign(n + 1, 0);
  cell_.clear();
  share_.clear();
  const auto& points = divided_points();
  const double point_share = 1.0 / static_cast<double>(points.size());
  for (std::size_t p = 0; p < n; ++p) {
    const std::array<double, 3> centre{spheres.centre[p].x(), spheres.centre[p].y(), spheres.centre[p].z()};
    const double r = spheres.radius[p];
    const bool excluded = !kept_out.empty() && kept_out.at(static_cast<std::size_t>(spheres.material[p]));
    if (centre[2] > roof || excluded) {
      first_[p + 1] = cell_.size();
      continue;
    }
    // A share of the sphere to a cell, added to the cell's share if the sphere has one there.
    const std::size_t start = cell_.size();
    const auto add = [&](std::size_t cell, double share) {
      const auto seen = std::find(cell_.begin() + static_cast<std::ptrdiff_t>(start), cell_.end(), cell);
      if (seen != cell_.end()) {
        share_[static_cast<std::size_t>(seen - cell_.begin())] += share;
      } else {
        cell_.push_back(cell);
        share_.push_back(share);
      }
    };
    if (method == scene::VoidFraction::centroid) {
      add(layout.cell_of(centre), 1.0);
      first_[p + 1] = cell_.size();
      continue;
    }
    if (method == scene::VoidFraction::smooth) {
      // A disc lies in the slab's one cell across y, which its radius does not leave.
      for (int a = 0; a < 3; ++a) layout.axis_shares(a, centre[static_cast<std::size_t>(a)], r, axis_shares_[static_cast<std::size_t>(a)], discs);
      for (const auto& [k, share_z] : axis_shares_[2])
        for (const auto& [j, share_y] : axis_shares_[1])
          for (const auto& [i, share_x] : axis_shares_[0]) add(layout.index(i, j, k), share_x * share_y * share_z);
      first_[p + 1] = cell_.size();
      continue;
    }
    const std::array<CellLayout::AxisSpan, 3> span{layout.span_along(0, centre[0], r), layout.span_along(1, centre[1], r),
                                                   layout.span_along(2, centre[2], r)};
    if (span[0].within_neighbours && span[1].within_neighbours && span[2].within_neighbours) {
      // The common case, a sphere smaller than the cells around it: each sample point's cell by
      // three comparisons, and a sphere inside its centre's cell needs no sampling.
      bool inside = true;
      for (const auto& s : span) inside = inside && s.centre - r >= s.low_face && s.centre + r < s.high_face;
      if (inside) {
        add(layout.index(span[0].home, span[1].home, span[2].home), 1.0);
      } else {
        // Each point falls below, in or above the home cell along each axis: one of 27 cells.
        // Count the points per cell, then add the cells in the order their first point met them.
        std::array<int, 27> count{};
        std::array<int, 27> first_met{};
        int met = 0;
        for (const auto& offset : points) {
          int code = 0;
          for (int a = 2; a >= 0; --a) {
            const CellLayout::AxisSpan& s = span[static_cast<std::size_t>(a)];
            const double q = s.centre + r * offset[static_cast<std::size_t>(a)];
            code = 3 * code + (q < s.low_face ? 0 : q >= s.high_face ? 2 : 1);
          }
          if (count[static_cast<std::size_t>(code)]++ == 0) first_met[static_cast<std::size_t>(met++)] = code;
        }
        for (int m = 0; m < met; ++m) {
          const int code = first_met[static_cast<std::size_t>(m)];
          std::size_t at[3];
          for (int a = 0, c = code; a < 3; ++a, c /= 3) {
            const CellLayout::AxisSpan& s = span[static_cast<std::size_t>(a)];
            at[a] = c % 3 == 0 ? s.below : c % 3 == 2 ? s.above : s.home;
          }
          add(layout.index(at[0], at[1], at[2]), point_share * count[static_cast<std::size_t>(code)]);
        }
      }
    } else {
      // A sphere reaching past the cells next to its own: each sample point looked up.
      for (const auto& offset : points)
        add(layout.cell_of({centre[0] + r * offset[0], centre[1] + r * offset[1], centre[2] + r * offset[2]}), point_share);
    }
    first_[p + 1] = cell_.size();
  }
}

void ParticleCells::deposit(std::span<const double> per_particle, std::span<double> per_cell) const {
  for (std::size_t p = 0; p + 1 < first_.size(); ++p)
    for (std::size_t e = first_[p]; e < first_[p + 1]; ++e) per_cell[cell_[e]] += share_[e] * per_particle[p];
}

double ParticleCells::gather(std::size_t particle, std::span<const double> per_cell) const {
  double value = 0;
  for (std::size_t e = first_[particle]; e < first_[particle + 1]; ++e) value += share_[e] * per_cell[cell_[e]];
  return value;
}

CellSizeCheck check_cell_size(const scene::Scene& scene) {
  CellSizeCheck check;
  check.smallest_cell = std::numeric_limits<double>::infinity();
  for (int a = 0; a < scene.domain.dimension; ++a) {
    const auto& nodes = scene.mesh.axes[static_cast<std::size_t>(a)].nodes;
    for (std::size_t i = 0; i + 1 < nodes.size(); ++i) check.smallest_cell = std::min(check.smallest_cell, nodes[i + 1] - nodes[i]);
  }
  // The particles', not the grains': a clustered grain's discs are a third of it.
  for (std::size_t phase = 0; phase < scene.solids.size(); ++phase)
    check.largest_diameter = std::max(check.largest_diameter, dem::size_sampler(scene, phase).largest_particle_diameter());
  return check;
}

std::string CellSizeCheck::warning(const std::string& file) const {
  if (ratio() >= least_ratio) return {};
  char text[400];
  std::snprintf(text, sizeof text,
                "warning: %s: the smallest fluid cell (%.3g m) is %.2f of the largest particle diameter (%.3g m); unresolved "
                "CFD-DEM wants cells of at least %.0f-4 diameters, or a cell's solid fraction jumps as single particles cross its faces",
                file.c_str(), smallest_cell, ratio(), largest_diameter, least_ratio);
  return text;
}

}  // namespace quicksand::coupling
