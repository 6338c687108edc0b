// StencilMatrix writes a DMDA matrix's values in place; the matrix must come out exactly as
// assembled entry by entry through MatSetValues(Blocked)Local. Run on one rank and, by the [mpi]
// case, on two (where neighbours across the rank boundary sit in the off-diagonal block).
#include <catch2/catch.hpp>

#include <array>

#include "quicksand/fluid/field_view.hpp"
#include "quicksand/fluid/stencil_matrix.hpp"
#include "quicksand/petsc.hpp"

using namespace quicksand;

namespace {

// A value that differs for every row point, slot and block entry, so that an entry written to
// the wrong place cannot match.
double entry_value(const GridIndex& g, int slot, int r, int c) {
  return 1.0 + g.i() + 100.0 * g.j() + 10000.0 * g.k() + 0.01 * slot + 0.001 * r + 0.0001 * c;
}

// The largest |difference| between the matrix filled through the stencil writer and the same
// filled through MatSetValuesBlockedLocal, on a DMDA of `points` with `dof` per point.
double assembly_difference(MPI_Comm comm, int dimension, std::array<PetscInt, 3> points, std::array<bool, 3> periodic, PetscInt dof) {
  DM raw = nullptr;
  auto boundary = [&](int a) { return periodic[static_cast<std::size_t>(a)] ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_NONE; };
  if (dimension == 2)
    QS_CHECK(DMDACreate2d(comm, boundary(0), boundary(1), DMDA_STENCIL_STAR, points[0], points[1], PETSC_DECIDE, PETSC_DECIDE, dof, 1,
                          nullptr, nullptr, &raw));
  else
    QS_CHECK(DMDACreate3d(comm, boundary(0), boundary(1), boundary(2), DMDA_STENCIL_STAR, points[0], points[1], points[2], PETSC_DECIDE,
                          PETSC_DECIDE, PETSC_DECIDE, dof, 1, nullptr, nullptr, nullptr, &raw));
  OwnedDm dm(raw);
  QS_CHECK(DMSetUp(dm));
  if (dof > 1) QS_CHECK(DMSetMatType(dm, MATBAIJ));
  OwnedMat by_entry, in_place;
  QS_CHECK(DMCreateMatrix(dm, by_entry.out()));
  QS_CHECK(DMCreateMatrix(dm, in_place.out()));

  PetscInt xs, ys, zs, xm, ym, zm;
  QS_CHECK(DMDAGetCorners(dm, &xs, &ys, &zs, &xm, &ym, &zm));
  PetscInt gxs, gys, gzs, gxm, gym, gzm;  // a point's local (ghosted) number, as MatSetValuesBlockedLocal takes it
  QS_CHECK(DMDAGetGhostCorners(dm, &gxs, &gys, &gzs, &gxm, &gym, &gzm));
  auto index = [&](const GridIndex& p) { return ((p.k() - gzs) * gym + (p.j() - gys)) * gxm + (p.i() - gxs); };
  StencilMatrix writer(in_place, dm);
  StencilMatrix::Assembly assembly(writer);
  for (PetscInt k = zs; k < zs + zm; ++k)
    for (PetscInt j = ys; j < ys + ym; ++j)
      for (PetscInt i = xs; i < xs + xm; ++i) {
        const GridIndex g{i, j, k};
        for (int slot = 0; slot < StencilMatrix::slots; ++slot) {
          GridIndex column = g;
          if (slot > 0) {
            const int axis = (slot - 1) / 2;
            if (axis >= dimension) continue;
            column[axis] += slot % 2 == 1 ? 1 : -1;
            if (!periodic[static_cast<std::size_t>(axis)] && (column[axis] < 0 || column[axis] >= points[static_cast<std::size_t>(axis)]))
              continue;
          }
          std::array<double, 9> block{};  // row-major, as MatSetValuesBlockedLocal reads it
          for (int r = 0; r < dof; ++r)
            for (int c = 0; c < dof; ++c) {
              block[static_cast<std::size_t>(r * dof + c)] = entry_value(g, slot, r, c);
              assembly.at(g, slot, r, c) = entry_value(g, slot, r, c);
            }
          const PetscInt row = index(g), col = index(column);
          QS_CHECK(MatSetValuesBlockedLocal(by_entry, 1, &row, 1, &col, block.data(), INSERT_VALUES));
        }
      }
  assembly.finish();
  QS_CHECK(MatAssemblyBegin(by_entry, MAT_FINAL_ASSEMBLY));
  QS_CHECK(MatAssemblyEnd(by_entry, MAT_FINAL_ASSEMBLY));
  QS_CHECK(MatAXPY(in_place, -1.0, by_entry, SAME_NONZERO_PATTERN));
  PetscReal difference;
  QS_CHECK(MatNorm(in_place, NORM_MAX, &difference));
  PetscReal size;
  QS_CHECK(MatNorm(by_entry, NORM_MAX, &size));
  REQUIRE(size > 1.0);  // the reference was filled
  return difference;
}

}  // namespace

TEST_CASE("a stencil matrix written in place equals the one assembled entry by entry", "[fluid][mpi]") {
  // AIJ with one dof, BAIJ with two and three; closed and periodic sides, 2D and 3D.
  CHECK(assembly_difference(PETSC_COMM_WORLD, 2, {6, 5, 1}, {false, false, false}, 1) == 0.0);
  CHECK(assembly_difference(PETSC_COMM_WORLD, 2, {6, 5, 1}, {true, false, false}, 2) == 0.0);
  CHECK(assembly_difference(PETSC_COMM_WORLD, 3, {4, 5, 3}, {false, true, false}, 1) == 0.0);
  CHECK(assembly_difference(PETSC_COMM_WORLD, 3, {4, 3, 5}, {false, false, true}, 3) == 0.0);
}

TEST_CASE("an entry outside the stencil pattern is refused", "[fluid]") {
  DM raw = nullptr;
  QS_CHECK(DMDACreate2d(PETSC_COMM_SELF, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DMDA_STENCIL_STAR, 3, 3, 1, 1, 1, 1, nullptr, nullptr, &raw));
  OwnedDm dm(raw);
  QS_CHECK(DMSetUp(dm));
  OwnedMat matrix;
  QS_CHECK(DMCreateMatrix(dm, matrix.out()));
  StencilMatrix writer(matrix, dm);
  StencilMatrix::Assembly assembly(writer);
  // The -x neighbour of a point on the low x side does not exist (no periodic side).
  CHECK_THROWS_AS(assembly.at(GridIndex{0, 1, 0}, StencilMatrix::neighbour_slot(0, -1)), std::logic_error);
  CHECK_NOTHROW(assembly.at(GridIndex{0, 1, 0}, StencilMatrix::neighbour_slot(0, +1)));
}
