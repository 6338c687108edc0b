#pragma once
// Index a PETSc DMDA vector's raw array by grid point and dof, the same way in 2D and 3D. A view
// of a local (ghosted) vector reads the owned points and their ghosts; a view of a global vector
// reads and writes the owned points.
#include <petscdmda.h>

#include "quicksand/grid.hpp"
#include "quicksand/petsc.hpp"

namespace quicksand {

class FieldView {
 public:
  // `ghosted`: the vector is a local vector of `dm` (DMGetLocalVector / DMGlobalToLocal).
  FieldView(DM dm, Vec vector, bool ghosted, bool writable = false) : vector_(vector), writable_(writable) {
    PetscInt dof = 1;
    QS_CHECK(DMDAGetInfo(dm, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, &dof, nullptr, nullptr, nullptr,
                         nullptr, nullptr));
    dof_ = dof;
    PetscInt xs, ys, zs, xm, ym, zm;
    if (ghosted)
      QS_CHECK(DMDAGetGhostCorners(dm, &xs, &ys, &zs, &xm, &ym, &zm));
    else
      QS_CHECK(DMDAGetCorners(dm, &xs, &ys, &zs, &xm, &ym, &zm));
    start_ = {xs, ys, zs};
    size_ = {xm, ym, zm};
    if (writable_)
      QS_CHECK(VecGetArray(vector_, &data_));
    else
      QS_CHECK(VecGetArrayRead(vector_, const_cast<const PetscScalar**>(&data_)));
    stride_j_ = xm * dof_;
    stride_k_ = ym * stride_j_;
    offset_ = -(xs * dof_ + ys * stride_j_ + zs * stride_k_);
  }
  ~FieldView() {
    if (writable_)
      VecRestoreArray(vector_, &data_);
    else
      VecRestoreArrayRead(vector_, const_cast<const PetscScalar**>(&data_));
  }
  FieldView(const FieldView&) = delete;
  FieldView& operator=(const FieldView&) = delete;

  PetscScalar& operator()(PetscInt i, PetscInt j, PetscInt k, PetscInt c = 0) const {
    return data_[offset_ + k * stride_k_ + j * stride_j_ + i * dof_ + c];
  }
  PetscScalar& operator()(const GridIndex& g, PetscInt c = 0) const { return (*this)(g.i(), g.j(), g.k(), c); }
  bool contains(const GridIndex& g) const {
    for (int a = 0; a < 3; ++a)
      if (g[a] < start_[a] || g[a] >= start_[a] + size_[a]) return false;
    return true;
  }
  // Is index k along `axis` inside the view (the other two indices of a point already are)?
  bool contains_along(int axis, PetscInt k) const { return k >= start_[axis] && k < start_[axis] + size_[axis]; }

  // Flat positions, for kernels that read many fields around one point: the array position of
  // point g's first dof, and the distance from a point to its neighbour along an axis. Views of
  // vectors of one DM with the same ghosting share both, so a position found in one serves all.
  PetscInt position(const GridIndex& g) const { return offset_ + g.k() * stride_k_ + g.j() * stride_j_ + g.i() * dof_; }
  PetscInt step(int axis) const { return axis == 0 ? dof_ : axis == 1 ? stride_j_ : stride_k_; }
  PetscScalar& at(PetscInt position, PetscInt c = 0) const { return data_[position + c]; }

 private:
  Vec vector_;
  bool writable_;
  PetscScalar* data_ = nullptr;
  PetscInt dof_ = 1;
  std::array<PetscInt, 3> start_{}, size_{};
  PetscInt stride_j_ = 0, stride_k_ = 0, offset_ = 0;  // the array index is offset + k sk + j sj + i dof + c
};

// A grid point shifted by `offset` along `axis`.
inline GridIndex shifted(GridIndex g, int axis, PetscInt offset) {
  g[axis] += offset;
  return g;
}

// Loop over the owned points of the grid.
template <class Body>
void for_each_owned(const StaggeredGrid& grid, Body&& body) {
  for (PetscInt k = grid.begin(2); k < grid.end(2); ++k)
    for (PetscInt j = grid.begin(1); j < grid.end(1); ++j)
      for (PetscInt i = grid.begin(0); i < grid.end(0); ++i) body(GridIndex{i, j, k});
}

// One of the 2 * dim faces of a cell, with what a continuity balance over the cell needs.
struct CellFace {
  int axis;
  int side;            // +1: the face on the cell's high side (outward along +axis); -1: its low side
  GridIndex face;      // where the face's velocity is stored (the cell below the face)
  GridIndex neighbour; // the cell across the face
  double area;
  bool beyond;         // the cell across is a boundary cell of the box, not an unknown
};

// Visit the faces of cell c in a fixed order (+x, -x, +y, -y, +z, -z).
template <class Visit>
void for_each_face_of_cell(const StaggeredGrid& grid, const GridIndex& c, Visit&& visit) {
  for (int a = 0; a < grid.dimension(); ++a) {
    const double area = grid.face_area(a, c);
    for (int side : {+1, -1}) {
      const GridIndex neighbour = shifted(c, a, side);
      const bool beyond = !grid.periodic(a) && (neighbour[a] < grid.first_cell(a) || neighbour[a] > grid.last_cell(a));
      visit(CellFace{a, side, side > 0 ? c : shifted(c, a, -1), neighbour, area, beyond});
    }
  }
}

}  // namespace quicksand
