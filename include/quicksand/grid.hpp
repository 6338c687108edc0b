#pragma once
// The staggered (MAC) grid on a PETSc DMDA. Cell centres hold pressure and volume fractions; the
// face on the high side of cell i along an axis holds that axis' velocity, stored at index i.
//
// Along every non-periodic axis the DMDA holds the n cells of the scene plus one boundary cell on
// each side (index 0 and n+1), as MFiX does: boundary conditions are values in those cells and on
// the faces between them and the interior (face 0 and face n), and every face that can carry an
// unknown velocity, the open boundaries included, is a point of the global vector. A periodic axis
// holds the n cells alone and wraps. In 2D the third axis has one point.
#include <algorithm>
#include <array>
#include <vector>

#include "quicksand/petsc.hpp"
#include "quicksand/scene/scene.hpp"

namespace quicksand {

// A grid point (i, j, k). Stored as an array so that indexing by axis, the inner loops' most
// common operation, is a plain load rather than a chain of branches.
struct GridIndex {
  std::array<PetscInt, 3> at{};
  GridIndex() = default;
  GridIndex(PetscInt i, PetscInt j, PetscInt k) : at{i, j, k} {}
  PetscInt& operator[](int axis) { return at[static_cast<std::size_t>(axis)]; }
  PetscInt operator[](int axis) const { return at[static_cast<std::size_t>(axis)]; }
  PetscInt i() const { return at[0]; }
  PetscInt j() const { return at[1]; }
  PetscInt k() const { return at[2]; }
};

// What sits on one side of the box at one boundary face.
enum class BoundaryKind { interior, wall, pressure, velocity_inflow };

class StaggeredGrid {
 public:
  // `phases`: the fluid plus the solid phases (the dof of the phase DM).
  StaggeredGrid(MPI_Comm comm, const scene::Scene& scene, int phases);

  int dimension() const { return dimension_; }
  int phases() const { return phases_; }
  MPI_Comm comm() const { return comm_; }

  // Ghosted reads need two neighbours (TVD); matrices only the five/seven-point star.
  DM cell_dm() const { return cell_dm_; }           // dof 1, box stencil 2
  DM phase_dm() const { return phase_dm_; }         // dof = phases, box stencil 2
  DM cell_matrix_dm() const { return cell_matrix_dm_; }    // dof 1, star stencil 1, same layout
  DM phase_matrix_dm() const { return phase_matrix_dm_; }  // dof = phases, star stencil 1, same layout

  // Points along an axis (cells + boundary cells), and the owned range [begin, end).
  PetscInt points(int axis) const { return points_[axis]; }
  PetscInt begin(int axis) const { return begin_[axis]; }
  PetscInt end(int axis) const { return end_[axis]; }
  bool periodic(int axis) const { return periodic_[axis]; }
  // The first and last interior cell along an axis (1 and n, or 0 and n-1 when periodic).
  PetscInt first_cell(int axis) const { return periodic_[axis] || axis >= dimension_ ? 0 : 1; }
  PetscInt last_cell(int axis) const { return first_cell(axis) + cells_[axis] - 1; }
  bool is_cell(const GridIndex& c) const {  // an interior cell, not a boundary cell
    for (int a = 0; a < dimension_; ++a)
      if (c[a] < first_cell(a) || c[a] > last_cell(a)) return false;
    return true;
  }

  // Geometry by grid index; boundary cells mirror their interior neighbour; a periodic axis wraps.
  double width(int axis, PetscInt g) const { return width_[axis][wrap(axis, g) + 2]; }
  double centre(int axis, PetscInt g) const { return centre_[axis][wrap(axis, g) + 2]; }
  // Distance between the centres of g and g+1: the length of face g's momentum control volume.
  double centre_distance(int axis, PetscInt g) const { return centre_gap_[axis][wrap(axis, g) + 2]; }
  // Area of the face normal to `axis` of cell c, and the cell's volume.
  double face_area(int axis, const GridIndex& c) const {
    double area = 1.0;
    for (int a = 0; a < dimension_; ++a)
      if (a != axis) area *= width(a, c[a]);
    return area;
  }
  double volume(const GridIndex& c) const;

  // The boundary at the face on the high side of cell `g` along `axis` (face g): `interior` for
  // faces between two interior cells, and which patch for the faces of the box.
  BoundaryKind boundary(int axis, const GridIndex& face) const;
  int patch_index(int axis, const GridIndex& face) const;  // index into scene.patches, -1 for a plain wall
  const scene::Patch* patch(int axis, const GridIndex& face) const;
  // The boundary cell beyond a box face (the outside of face `face` along `axis`).
  bool is_low_boundary_face(int axis, const GridIndex& face) const { return !periodic_[axis] && face[axis] == 0; }
  bool is_high_boundary_face(int axis, const GridIndex& face) const {
    return !periodic_[axis] && axis < dimension_ && face[axis] == cells_[axis];
  }

  const scene::Scene& scene() const { return scene_; }

 private:
  // Geometry lookups beyond the stored points (two either side) clamp to the outermost one.
  PetscInt wrap(int axis, PetscInt g) const { return std::clamp(g, PetscInt{-2}, points_[axis] + 1); }
  const scene::Scene& scene_;
  MPI_Comm comm_;
  int dimension_, phases_;
  std::array<bool, 3> periodic_{};
  std::array<PetscInt, 3> cells_{}, points_{}, begin_{}, end_{};
  std::array<std::vector<double>, 3> width_, centre_, centre_gap_;  // indexed g + 2
  OwnedDm cell_dm_, phase_dm_, cell_matrix_dm_, phase_matrix_dm_;
};

}  // namespace quicksand
