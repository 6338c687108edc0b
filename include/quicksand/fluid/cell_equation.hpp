#pragma once
// One assembly of a scalar equation at the cell centres into the cell matrix:
//   a_P x_P + sum over the faces of a_nb x_nb = b
// for the equations transported by the cells' mass fluxes: the fluid's pressure correction, each
// solid's fraction correction and granular energy. What they share is here: the boundary cells'
// rows (x = the boundary value), a face on the box's side having no unknown across (its known
// value belongs in b, and its coefficient is dropped), the slots of the stencil, the assembly's
// lifetime. What each equation says of a cell and of its faces (the upwind fluxes of
// face_mass_flux, its diffusion) is its own, written through a CellEquationRow.
#include <stdexcept>

#include "quicksand/fluid/field_view.hpp"
#include "quicksand/fluid/stencil_matrix.hpp"
#include "quicksand/grid.hpp"

namespace quicksand {

class CellEquationRow {
 public:
  CellEquationRow(StencilMatrix::Assembly& matrix, const GridIndex& cell) : matrix_(matrix), cell_(cell) {}
  void add_diagonal(double value) { diagonal_ += value; }
  void add_rhs(double value) { rhs_ += value; }
  // The coefficient of the cell across face f of this cell.
  void add_neighbour(const CellFace& f, double value) {
    if (f.beyond || value == 0.0) return;
    matrix_.at(cell_, StencilMatrix::neighbour_slot(f.axis, f.side)) += value;
    coupled_ = true;
  }
  double diagonal() const { return diagonal_; }
  double rhs() const { return rhs_; }
  bool coupled() const { return coupled_; }

 private:
  StencilMatrix::Assembly& matrix_;
  GridIndex cell_;
  double diagonal_ = 0, rhs_ = 0;
  bool coupled_ = false;
};

// Visits every owned interior cell c as interior(c, row), which writes its row and returns true,
// or returns false, before any neighbour, for a cell the equation does not hold in (a solid's
// granular energy where there are no grains): that row, and every boundary cell's, is
// x = fixed_value. `rhs` is a writable view of the right-hand side on the cell DM.
template <class Interior>
void assemble_cell_equation(const StaggeredGrid& grid, StencilMatrix& entries, FieldView& rhs, double fixed_value, Interior&& interior) {
  StencilMatrix::Assembly matrix(entries);
  for_each_owned(grid, [&](const GridIndex& c) {
    if (grid.is_cell(c)) {
      CellEquationRow row(matrix, c);
      if (interior(c, row)) {
        matrix.at(c, StencilMatrix::diagonal_slot) += row.diagonal();
        rhs(c) = row.rhs();
        return;
      }
      if (row.coupled()) throw std::logic_error("assemble_cell_equation: a row left out after it coupled to a neighbour");
    }
    matrix.at(c, StencilMatrix::diagonal_slot) += 1.0;
    rhs(c) = fixed_value;
  });
  matrix.finish();
}

}  // namespace quicksand
