#pragma once
// The TVD deferred correction at the face between two neighbouring cell-centre points along an
// axis (tfm-numerics.md section 2): the matrix holds first-order upwind, bounded, and the source
// F (phi_f - phi_U), the rest of the limited face value, from the current iterate. Two users:
//   - the volume fractions in the continuity equations (the pressure and solids corrections
//     linearise the upwind part). MFiX discretises those with the scene's scheme too (its
//     DISCRETIZE(1) and (2)); upwind fractions smear a cavity's edge over several cells;
//   - the momentum convected across its control volume's sides, whose stencils are velocities at
//     points aligned with the cell centres along that axis.
//
// The correction of a face is a function of the face alone (its four points along the axis, in
// geometric order), so the two control volumes that share the face take it with opposite signs,
// and the scheme stays conservative.
#include "quicksand/fluid/field_view.hpp"
#include "quicksand/grid.hpp"
#include "quicksand/numerics/limiters.hpp"

namespace quicksand {

// F (phi_f - phi_U) for component m of `values` (a local view) at the face along `axis` between
// the point `low` (at position `low_position` of `values`) and the one above it, where F is the
// face's flux per unit of phi (its sign picks the upwind point). Zero for upwind, and where the
// four points are not all interior cells of the box (next to a wall or an open side the upwind
// value stands).
inline double cell_face_correction(const StaggeredGrid& grid, scene::Convection scheme, const FieldView& values, int axis,
                                   const GridIndex& low, PetscInt low_position, int m, double flux) {
  if (scheme == scene::Convection::upwind || flux == 0.0) return 0.0;
  const PetscInt first = low[axis] - 1;
  for (PetscInt k = first; k <= first + 3; ++k) {
    const bool interior = grid.periodic(axis) || (k >= grid.first_cell(axis) && k <= grid.last_cell(axis));
    if (!interior || !values.contains_along(axis, k)) return 0.0;
  }
  const PetscInt step = values.step(axis);
  const numerics::FaceStencil around{values.at(low_position - step, m),
                                     values.at(low_position, m),
                                     values.at(low_position + step, m),
                                     values.at(low_position + 2 * step, m),
                                     grid.centre(axis, first),
                                     grid.centre(axis, first + 1),
                                     grid.centre(axis, first + 2),
                                     grid.centre(axis, first + 3),
                                     grid.centre(axis, low[axis]) + 0.5 * grid.width(axis, low[axis])};
  return numerics::deferred_correction(scheme, around, flux);
}

// The mass flux of phase m through face f of the interior cell c, as the continuity equations
// (the pressure correction, the solids correction and the coupled iteration's rows) take it: rho eps_upwind u A (first-order upwind) and its TVD deferred correction. `eps` and `u`
// are local views of one phase-DM layout, and P is c's position in them.
struct FaceMassFlux {
  PetscInt face;      // the face's position in u (the cell below the face along f.axis)
  PetscInt across;    // the cell across the face, its position in eps
  double velocity;    // u_m on the face [m/s]
  bool outflow;       // the flux leaves c
  double eps_upwind;  // the upwind cell's fraction of phase m
  double upwind;      // rho eps_upwind u A [kg/s per unit depth in 2D], positive along +axis
  double correction;  // the TVD limiter's part, F (phi_f - phi_U), as cell_face_correction
};

inline FaceMassFlux face_mass_flux(const StaggeredGrid& grid, scene::Convection scheme, const FieldView& eps, const FieldView& u,
                                   const GridIndex& c, PetscInt P, const CellFace& f, int m, double rho) {
  const PetscInt step = eps.step(f.axis);
  FaceMassFlux flux;
  flux.face = f.side > 0 ? P : P - step;
  flux.across = P + f.side * step;
  flux.velocity = u.at(flux.face, m);
  flux.outflow = f.side * flux.velocity > 0;
  flux.eps_upwind = flux.outflow ? eps.at(P, m) : eps.at(flux.across, m);
  flux.upwind = rho * flux.eps_upwind * flux.velocity * f.area;
  flux.correction = cell_face_correction(grid, scheme, eps, f.axis, f.side > 0 ? c : f.neighbour, flux.face, m, rho * flux.velocity * f.area);
  return flux;
}

}  // namespace quicksand
