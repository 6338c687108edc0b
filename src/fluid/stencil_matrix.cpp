#include "quicksand/fluid/stencil_matrix.hpp"

#include <algorithm>
#include <string>

namespace quicksand {

namespace {

bool has_type(Mat matrix, const char* type) {
  PetscBool same = PETSC_FALSE;
  QS_CHECK(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(matrix), type, &same));
  return same == PETSC_TRUE;
}

}  // namespace

StencilMatrix::StencilMatrix(Mat matrix, DM matrix_dm) : matrix_(matrix) {
  const PetscInt* off_diagonal_columns = nullptr;  // the global (block) column of each column of the off-diagonal block
  if (has_type(matrix, MATMPIAIJ)) {
    QS_CHECK(MatMPIAIJGetSeqAIJ(matrix, &blocks_[0], &blocks_[1], &off_diagonal_columns));
  } else if (has_type(matrix, MATMPIBAIJ)) {
    QS_CHECK(MatMPIBAIJGetSeqBAIJ(matrix, &blocks_[0], &blocks_[1], &off_diagonal_columns));
    blocked_ = true;
  } else if (has_type(matrix, MATSEQAIJ)) {
    blocks_[0] = matrix;
  } else if (has_type(matrix, MATSEQBAIJ)) {
    blocks_[0] = matrix;
    blocked_ = true;
  } else {
    MatType type;
    QS_CHECK(MatGetType(matrix, &type));
    throw std::logic_error(std::string("StencilMatrix: matrix type ") + type + " (AIJ or BAIJ expected)");
  }
  PetscInt dimension, M, N, P, dof;
  DMBoundaryType boundary[3];
  QS_CHECK(DMDAGetInfo(matrix_dm, &dimension, &M, &N, &P, nullptr, nullptr, nullptr, &dof, nullptr, &boundary[0], &boundary[1],
                       &boundary[2], nullptr));
  if (blocked_) {
    PetscInt bs;
    QS_CHECK(MatGetBlockSize(matrix, &bs));
    block_size_ = static_cast<int>(bs);
  } else if (dof != 1) {
    throw std::logic_error("StencilMatrix: an AIJ matrix with several dof per point (use BAIJ)");
  }
  const std::array<PetscInt, 3> points{M, N, P};
  PetscInt xm, ym, zm, gxs, gys, gzs, gxm, gym, gzm;
  QS_CHECK(DMDAGetCorners(matrix_dm, &start_[0], &start_[1], &start_[2], &xm, &ym, &zm));
  QS_CHECK(DMDAGetGhostCorners(matrix_dm, &gxs, &gys, &gzs, &gxm, &gym, &gzm));
  stride_j_ = xm;
  stride_k_ = xm * ym;
  ISLocalToGlobalMapping local_to_global;
  QS_CHECK(DMGetLocalToGlobalMapping(matrix_dm, &local_to_global));
  PetscInt column_start, column_end;  // this rank's columns, in points
  QS_CHECK(MatGetOwnershipRangeColumn(matrix, &column_start, &column_end));
  column_start /= block_size_;
  column_end /= block_size_;

  // Each block's rows (in points): where a row starts in the arrays and the columns it holds.
  std::array<std::vector<PetscInt>, 2> row_start, columns;
  PetscInt off_diagonal_count = 0;
  for (std::size_t b = 0; b < 2; ++b) {
    if (blocks_[b] == nullptr) continue;
    PetscInt rows;
    const PetscInt *ia, *ja;
    PetscBool done;
    QS_CHECK(MatGetRowIJ(blocks_[b], 0, PETSC_FALSE, PETSC_TRUE, &rows, &ia, &ja, &done));
    if (done != PETSC_TRUE) throw std::logic_error("StencilMatrix: MatGetRowIJ refused the matrix");
    row_start[b].assign(ia, ia + rows + 1);
    columns[b].assign(ja, ja + ia[rows]);
    values_[b] = ia[rows] * block_size_ * block_size_;
    QS_CHECK(MatRestoreRowIJ(blocks_[b], 0, PETSC_FALSE, PETSC_TRUE, &rows, &ia, &ja, &done));
    if (b == 1) {
      PetscInt block_columns;
      QS_CHECK(MatGetLocalSize(blocks_[1], nullptr, &block_columns));
      off_diagonal_count = block_columns / block_size_;
    }
  }

  entries_.assign(static_cast<std::size_t>(xm * ym * zm * slots), Entry{});
  for (PetscInt k = start_[2]; k < start_[2] + zm; ++k)
    for (PetscInt j = start_[1]; j < start_[1] + ym; ++j)
      for (PetscInt i = start_[0]; i < start_[0] + xm; ++i) {
        const GridIndex g{i, j, k};
        const PetscInt row = (k - start_[2]) * stride_k_ + (j - start_[1]) * stride_j_ + (i - start_[0]);
        for (int slot = 0; slot < slots; ++slot) {
          GridIndex column_point = g;
          if (slot > 0) {
            const int axis = (slot - 1) / 2;
            if (axis >= dimension) continue;
            column_point[axis] += slot % 2 == 1 ? 1 : -1;
            const bool periodic = boundary[axis] == DM_BOUNDARY_PERIODIC;
            if (!periodic && (column_point[axis] < 0 || column_point[axis] >= points[static_cast<std::size_t>(axis)])) continue;
          }
          const PetscInt local = (column_point.k() - gzs) * gxm * gym + (column_point.j() - gys) * gxm + (column_point.i() - gxs);
          PetscInt global;
          QS_CHECK(ISLocalToGlobalMappingApplyBlock(local_to_global, 1, &local, &global));
          std::size_t b = 0;
          PetscInt column = global - column_start;
          if (global < column_start || global >= column_end) {
            b = 1;
            const PetscInt* found = std::lower_bound(off_diagonal_columns, off_diagonal_columns + off_diagonal_count, global);
            if (blocks_[1] == nullptr || found == off_diagonal_columns + off_diagonal_count || *found != global)
              throw std::logic_error("StencilMatrix: a neighbour's column is not in the off-diagonal block");
            column = static_cast<PetscInt>(found - off_diagonal_columns);
          }
          const auto first = columns[b].begin() + row_start[b][static_cast<std::size_t>(row)];
          const auto last = columns[b].begin() + row_start[b][static_cast<std::size_t>(row) + 1];
          const auto position = std::find(first, last, column);
          if (position == last) throw std::logic_error("StencilMatrix: the matrix's pattern lacks a stencil entry");
          Entry& e = entries_[static_cast<std::size_t>(row * slots + slot)];
          e.off_diagonal = static_cast<int>(b);
          e.offset = static_cast<PetscInt>(position - columns[b].begin()) * block_size_ * block_size_;
        }
      }
}

StencilMatrix::Assembly::Assembly(StencilMatrix& matrix) : owner_(matrix), block_size_(matrix.block_size_) {
  for (std::size_t b = 0; b < 2; ++b) {
    if (owner_.blocks_[b] == nullptr) continue;
    if (owner_.blocked_)
      QS_CHECK(MatSeqBAIJGetArray(owner_.blocks_[b], &base_[b]));
    else
      QS_CHECK(MatSeqAIJGetArray(owner_.blocks_[b], &base_[b]));
    std::fill_n(base_[b], owner_.values_[b], 0.0);
  }
}

void StencilMatrix::Assembly::release() {
  for (std::size_t b = 0; b < 2; ++b) {
    if (base_[b] == nullptr) continue;
    if (owner_.blocked_)
      QS_CHECK(MatSeqBAIJRestoreArray(owner_.blocks_[b], &base_[b]));
    else
      QS_CHECK(MatSeqAIJRestoreArray(owner_.blocks_[b], &base_[b]));
    base_[b] = nullptr;
  }
}

void StencilMatrix::Assembly::finish() {
  release();
  // The values changed and the pattern did not. The assembly marks the matrix changed, so that
  // a preconditioner built on the old values is rebuilt; with nothing stashed it costs little.
  QS_CHECK(MatAssemblyBegin(owner_.matrix_, MAT_FINAL_ASSEMBLY));
  QS_CHECK(MatAssemblyEnd(owner_.matrix_, MAT_FINAL_ASSEMBLY));
}

StencilMatrix::Assembly::~Assembly() {
  try {
    release();  // an assembly abandoned by an exception still hands the arrays back
  } catch (...) {
  }
}

}  // namespace quicksand
