#pragma once
// Direct writes into the values of a DMDA matrix whose nonzero pattern is the star stencil of
// width 1 (what DMCreateMatrix lays down), AIJ or BAIJ, on one rank or several.
//
// Why: the solvers assemble every matrix once per outer iteration with the same pattern. Through
// MatSetValues(Blocked)Local each entry is mapped local -> global and searched for in its row,
// on every call: a tenth of a jet run. The positions of a point's entries in the value arrays
// are fixed by the pattern, so they are found once here, and an assembly writes each entry in
// place.
#include <array>
#include <stdexcept>
#include <vector>

#include "quicksand/grid.hpp"
#include "quicksand/petsc.hpp"

namespace quicksand {

class StencilMatrix {
 public:
  // A point's entries: slot 0 is the point itself, slot 1 + 2 b its neighbour along +b and
  // slot 2 + 2 b along -b.
  static constexpr int slots = 7;
  static constexpr int diagonal_slot = 0;
  static constexpr int neighbour_slot(int axis, int sign) { return 1 + 2 * axis + (sign > 0 ? 0 : 1); }

  // `matrix` from DMCreateMatrix(matrix_dm), its pattern as created (it must not change later).
  StencilMatrix(Mat matrix, DM matrix_dm);

  // One assembly: zeroes every value on construction; entries are then set or added in place;
  // finish() hands the values back to PETSc and assembles the matrix (its pattern unchanged).
  class Assembly {
   public:
    explicit Assembly(StencilMatrix& matrix);
    ~Assembly();
    Assembly(const Assembly&) = delete;
    Assembly& operator=(const Assembly&) = delete;
    void finish();
    // The entry (row r, column c) of the bs x bs block at point g (owned) and slot s.
    // A slot outside the pattern (a neighbour beyond a non-periodic side) is a programming error.
    double& at(const GridIndex& g, int slot, int r = 0, int c = 0) {
      const Entry& e = owner_.entry(g, slot);
      return base_[static_cast<std::size_t>(e.off_diagonal)][e.offset + c * block_size_ + r];  // BAIJ blocks are column-major
    }

   private:
    void release();
    StencilMatrix& owner_;
    std::array<PetscScalar*, 2> base_{nullptr, nullptr};
    int block_size_;
  };

 private:
  struct Entry {
    int off_diagonal = -1;  // 0: the rank's diagonal block, 1: its off-diagonal block, -1: absent
    PetscInt offset = 0;    // position of the entry (or of the block's first value) in that block's array
  };
  const Entry& entry(const GridIndex& g, int slot) const {
    const PetscInt point = (g.k() - start_[2]) * stride_k_ + (g.j() - start_[1]) * stride_j_ + (g.i() - start_[0]);
    const Entry& e = entries_[static_cast<std::size_t>(point * slots + slot)];
    if (e.off_diagonal < 0) throw std::logic_error("StencilMatrix: an entry outside the matrix's stencil pattern");
    return e;
  }

  Mat matrix_;
  std::array<Mat, 2> blocks_{nullptr, nullptr};  // the diagonal and off-diagonal sequential matrices
  bool blocked_ = false;                         // BAIJ
  int block_size_ = 1;
  std::array<PetscInt, 2> values_{0, 0};         // how many values each block's array holds
  std::array<PetscInt, 3> start_{};
  PetscInt stride_j_ = 0, stride_k_ = 0;
  std::vector<Entry> entries_;  // slots per owned point
};

}  // namespace quicksand
