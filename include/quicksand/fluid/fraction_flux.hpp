#pragma once
// The convected volume fraction at a cell face in the continuity equations: first-order upwind
// in the matrices (bounded, and what the pressure and solids corrections linearise), and the
// rest of the TVD face value by deferred correction from the current iterate, as the momentum
// does (tfm-numerics.md section 2). MFiX discretises the continuity equations with the scheme
// of the scene too (its DISCRETIZE(1) and (2)); upwind fractions smear a cavity's edge over
// several cells.
//
// The correction of a face is a function of the face alone (its four cells along the axis, in
// geometric order), so the two cells that share the face add it with opposite signs, and the
// scheme stays conservative.
#include "quicksand/fluid/field_view.hpp"
#include "quicksand/grid.hpp"
#include "quicksand/numerics/limiters.hpp"

namespace quicksand {

// rho u A (eps_f - eps_U) for phase m at the face along `axis` between the cell `low` (at
// position `low_position` of `eps`, a local phase-DM view) and the cell above it, with
// `volume_flux` = rho u A the flux of a unit fraction through the face (its sign picks the
// upwind cell). Zero for upwind, and where the face's four cells are not all interior cells
// of the box (next to a wall or an open side the upwind value stands).
inline double fraction_flux_correction(const StaggeredGrid& grid, scene::Convection scheme, const FieldView& eps, int axis,
                                       const GridIndex& low, PetscInt low_position, int m, double volume_flux) {
  if (scheme == scene::Convection::upwind || volume_flux == 0.0) return 0.0;
  const PetscInt first = low[axis] - 1;
  for (PetscInt k = first; k <= first + 3; ++k) {
    const bool interior = grid.periodic(axis) || (k >= grid.first_cell(axis) && k <= grid.last_cell(axis));
    if (!interior || !eps.contains_along(axis, k)) return 0.0;
  }
  const PetscInt step = eps.step(axis);
  const numerics::FaceStencil around{eps.at(low_position - step, m),
                                     eps.at(low_position, m),
                                     eps.at(low_position + step, m),
                                     eps.at(low_position + 2 * step, m),
                                     grid.centre(axis, first),
                                     grid.centre(axis, first + 1),
                                     grid.centre(axis, first + 2),
                                     grid.centre(axis, first + 3),
                                     grid.centre(axis, low[axis]) + 0.5 * grid.width(axis, low[axis])};
  return numerics::deferred_correction(scheme, around, volume_flux);
}

}  // namespace quicksand
