#include "quicksand/grid.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "quicksand/errors.hpp"

namespace quicksand {
namespace {

// Every rank holds at least this many grid points along every axis: the stencil width, and what
// apply_boundary_values relies on (a boundary cell and its inner neighbour on one rank).
constexpr PetscInt least_points_per_rank = 2;

// The ranks along each axis, m x n (x p) = size, for which every rank holds at least
// least_points_per_rank points: PETSc's own choice in 2D where it fits (its "squarish" split,
// DMSetUp_DA_2D), else the fitting split with the fewest points on the ranks' interfaces; none
// (an empty optional) when no split fits. All ranks compute the same, so all refuse alike:
// left to DMSetUp, the ranks with too few points fail while the others wait for them for ever.
std::optional<std::array<PetscInt, 3>> decomposition(int dimension, const std::array<PetscInt, 3>& points, int size) {
  auto fits = [&](const std::array<PetscInt, 3>& ranks) {
    for (int a = 0; a < dimension; ++a)
      if (points[a] / ranks[a] < least_points_per_rank) return false;
    return true;
  };
  if (dimension == 2) {
    const PetscInt M = points[0], N = points[1];
    auto m = static_cast<PetscInt>(0.5 + std::sqrt(static_cast<double>(M) * size / static_cast<double>(N)));
    if (m == 0) m = 1;
    PetscInt n = 1;
    while (m > 0) {
      n = size / m;
      if (m * n == size) break;
      --m;
    }
    if (M > N && m < n) std::swap(m, n);
    if (fits({m, n, 1})) return std::array<PetscInt, 3>{PETSC_DECIDE, PETSC_DECIDE, PETSC_DECIDE};
  }
  std::optional<std::array<PetscInt, 3>> best;
  double best_interface = 0;
  for (int m = 1; m <= size; ++m) {
    if (size % m) continue;
    for (int n = 1; n <= size / m; ++n) {
      if ((size / m) % n) continue;
      const int p = size / m / n;
      if (dimension == 2 && p != 1) continue;
      const std::array<PetscInt, 3> ranks{m, n, p};
      if (!fits(ranks)) continue;
      const double interface = static_cast<double>(m - 1) * points[1] * points[2] + static_cast<double>(n - 1) * points[0] * points[2] +
                               static_cast<double>(p - 1) * points[0] * points[1];
      if (!best || interface < best_interface) {
        best = ranks;
        best_interface = interface;
      }
    }
  }
  return best;
}

// Create a DMDA of the given points, dof, stencil; `like` (when given) fixes the ownership so
// that every DM of the grid lays its vectors out the same way, and `ranks` otherwise.
DM create_dmda(MPI_Comm comm, int dimension, const std::array<PetscInt, 3>& points, const std::array<bool, 3>& periodic,
               PetscInt dof, DMDAStencilType stencil, PetscInt width, DM like, std::array<PetscInt, 3> ranks) {
  const PetscInt* ownership[3] = {nullptr, nullptr, nullptr};
  if (like != nullptr) {
    QS_CHECK(DMDAGetOwnershipRanges(like, &ownership[0], &ownership[1], &ownership[2]));
    PetscInt m = 0, n = 0, p = 0;
    QS_CHECK(DMDAGetInfo(like, nullptr, nullptr, nullptr, nullptr, &m, &n, &p, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
    ranks = {m, n, p};
  }
  auto type = [&](int axis) { return periodic[axis] ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_NONE; };
  DM dm = nullptr;
  if (dimension == 2)
    QS_CHECK(DMDACreate2d(comm, type(0), type(1), stencil, points[0], points[1], ranks[0], ranks[1], dof, width,
                          ownership[0], ownership[1], &dm));
  else
    QS_CHECK(DMDACreate3d(comm, type(0), type(1), type(2), stencil, points[0], points[1], points[2], ranks[0], ranks[1],
                          ranks[2], dof, width, ownership[0], ownership[1], ownership[2], &dm));
  QS_CHECK(DMSetFromOptions(dm));
  QS_CHECK(DMSetUp(dm));
  return dm;
}

}  // namespace

StaggeredGrid::StaggeredGrid(MPI_Comm comm, const scene::Scene& scene, int phases)
    : scene_(scene), comm_(comm), dimension_(scene.domain.dimension), phases_(phases) {
  for (int a = 0; a < 3; ++a) {
    periodic_[a] = a < dimension_ && scene.domain.periodic[a];
    cells_[a] = scene.mesh.axes[a].cells();
    points_[a] = a >= dimension_ ? 1 : periodic_[a] ? cells_[a] : cells_[a] + 2;
  }
  // Widths of every grid point, two more on each side for stencil reads beyond the boundary cells.
  for (int a = 0; a < 3; ++a) {
    const auto& nodes = scene.mesh.axes[a].nodes;
    const PetscInt n = cells_[a];
    std::vector<double> cell_width(static_cast<std::size_t>(n));
    for (PetscInt c = 0; c < n; ++c) cell_width[c] = nodes[c + 1] - nodes[c];
    const PetscInt offset = first_cell(a);
    const PetscInt size = points_[a] + 4;
    width_[a].assign(size, 0.0);
    centre_[a].assign(size, 0.0);
    centre_gap_[a].assign(size, 0.0);
    for (PetscInt g = -2; g < points_[a] + 2; ++g) {
      PetscInt c = g - offset;  // scene cell index
      double shift = 0.0;       // for points beyond the box: mirrored (walls) or wrapped (periodic)
      if (periodic_[a]) {
        while (c < 0) { c += n; shift -= nodes[n] - nodes[0]; }
        while (c >= n) { c -= n; shift += nodes[n] - nodes[0]; }
        width_[a][g + 2] = cell_width[c];
        centre_[a][g + 2] = 0.5 * (nodes[c] + nodes[c + 1]) + shift;
      } else if (c < 0) {
        // Mirror images of the first cells through the low side.
        const PetscInt image = std::min<PetscInt>(-c - 1, n - 1);
        width_[a][g + 2] = cell_width[image];
        centre_[a][g + 2] = 2.0 * nodes[0] - 0.5 * (nodes[image] + nodes[image + 1]);
      } else if (c >= n) {
        const PetscInt image = std::max<PetscInt>(2 * n - 1 - c, 0);
        width_[a][g + 2] = cell_width[image];
        centre_[a][g + 2] = 2.0 * nodes[n] - 0.5 * (nodes[image] + nodes[image + 1]);
      } else {
        width_[a][g + 2] = cell_width[c];
        centre_[a][g + 2] = 0.5 * (nodes[c] + nodes[c + 1]);
      }
    }
    for (PetscInt s = 0; s + 1 < size; ++s) centre_gap_[a][s] = centre_[a][s + 1] - centre_[a][s];
    centre_gap_[a][size - 1] = centre_gap_[a][size - 2];
  }
  int size = 1;
  QS_CHECK(MPI_Comm_size(comm, &size));
  const auto ranks = decomposition(dimension_, points_, size);
  if (!ranks) {
    std::string cells = "[", points = "";
    PetscInt most = 1;
    for (int a = 0; a < dimension_; ++a) {
      cells += (a ? ", " : "") + std::to_string(cells_[a]);
      most *= std::max<PetscInt>(points_[a] / least_points_per_rank, 1);
    }
    throw InputError(scene.mesh.location, "mesh.cells", cells + "]",
                     "the mesh cannot be split over " + std::to_string(size) + " MPI ranks: each rank needs at least " +
                         std::to_string(least_points_per_rank) +
                         " grid points along every axis (an axis has its cells, and two boundary cells unless it is periodic)",
                     "a run on at most " + std::to_string(most) + (most == 1 ? " rank" : " ranks") + ", or more cells");
  }
  const std::array<PetscInt, 3> unset{PETSC_DECIDE, PETSC_DECIDE, PETSC_DECIDE};
  cell_dm_ = OwnedDm(create_dmda(comm, dimension_, points_, periodic_, 1, DMDA_STENCIL_BOX, 2, nullptr, *ranks));
  phase_dm_ = OwnedDm(create_dmda(comm, dimension_, points_, periodic_, phases_, DMDA_STENCIL_BOX, 2, cell_dm_, unset));
  cell_matrix_dm_ = OwnedDm(create_dmda(comm, dimension_, points_, periodic_, 1, DMDA_STENCIL_STAR, 1, cell_dm_, unset));
  phase_matrix_dm_ = OwnedDm(create_dmda(comm, dimension_, points_, periodic_, phases_, DMDA_STENCIL_STAR, 1, cell_dm_, unset));
  PetscInt xs = 0, ys = 0, zs = 0, xm = 0, ym = 0, zm = 0;
  QS_CHECK(DMDAGetCorners(cell_dm_, &xs, &ys, &zs, &xm, &ym, &zm));
  begin_ = {xs, ys, zs};
  end_ = {xs + xm, ys + ym, zs + zm};
  QS_CHECK(DMDASetFieldName(cell_dm_, 0, "p"));
  QS_CHECK(DMDASetFieldName(phase_dm_, 0, "fluid"));
  for (int m = 1; m < phases_; ++m)
    QS_CHECK(DMDASetFieldName(phase_dm_, m, scene.solids.at(static_cast<std::size_t>(m - 1)).name.c_str()));
}

double StaggeredGrid::volume(const GridIndex& c) const {
  double v = 1.0;
  for (int a = 0; a < dimension_; ++a) v *= width(a, c[a]);
  return v;
}

int StaggeredGrid::patch_index(int axis, const GridIndex& face) const {
  const bool low = is_low_boundary_face(axis, face), high = is_high_boundary_face(axis, face);
  if (!low && !high) return -1;
  for (std::size_t p = 0; p < scene_.patches.size(); ++p) {
    const scene::Patch& patch = scene_.patches[p];
    if (patch.axis != axis || patch.high_side != high) continue;
    // The face belongs to the patch when its centre lies inside the patch's ranges.
    bool inside = true;
    int slot = 0;
    for (int a = 0; a < dimension_; ++a) {
      if (a == axis) continue;
      const auto& range = slot++ == 0 ? patch.range_a : patch.range_b;
      const double x = centre(a, face[a]);
      inside = inside && x > range[0] && x < range[1];
    }
    if (inside) return static_cast<int>(p);
  }
  return -1;
}

const scene::Patch* StaggeredGrid::patch(int axis, const GridIndex& face) const {
  const int p = patch_index(axis, face);
  return p < 0 ? nullptr : &scene_.patches[static_cast<std::size_t>(p)];
}

BoundaryKind StaggeredGrid::boundary(int axis, const GridIndex& face) const {
  if (!is_low_boundary_face(axis, face) && !is_high_boundary_face(axis, face)) return BoundaryKind::interior;
  const scene::Patch* p = patch(axis, face);
  if (p == nullptr) return BoundaryKind::wall;
  switch (p->type) {
    case scene::PatchType::wall: return BoundaryKind::wall;
    case scene::PatchType::velocity_inflow: return BoundaryKind::velocity_inflow;
    case scene::PatchType::pressure_inflow:
    case scene::PatchType::pressure_outflow: return BoundaryKind::pressure;
  }
  return BoundaryKind::wall;
}

}  // namespace quicksand
