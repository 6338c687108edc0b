#pragma once
// The state of a run at t = 0 (the two-fluid model's, and the fluid's of CFD-DEM): volume
// fractions, fluid pressure and solids pressure in every cell, with the fluid at rest and, where
// the scene asks for it, the packed bed carrying its own buoyant weight (tfm-numerics.md
// section 7), so that the run starts without a settling transient.
//
// Storage: cell-centred arrays on the scene's rectilinear graded mesh, x fastest, cell (i, j, k)
// at index i + nx (j + ny k); 2D scenes have nz = 1.
//
// Volume fractions. Each cell takes the fractions of the last initial region whose box holds the
// cell's centre (later regions override earlier ones, box faces count as inside); a cell outside
// every region is clear fluid (eps_s = 0). eps_f = 1 - sum of the solids fractions.
//
// Fluid pressure. Hydrostatic, dp = rho_f g . dx, exact at the cell centres (the profile is
// linear). The reference point is the first pressure-outflow patch: p equals that patch's
// `pressure` on it (along gravity, at the middle of the patch's extent when the patch lies on a
// side parallel to gravity). With pressure_reference = "gauge" the hydrostatic pressure there is
// that pressure, so the fluid starts with zero excess pressure; with "excess" the hydrostatic
// pressure is zero there and the patch's pressure is the excess carried by the whole domain. Without
// a pressure-outflow patch, p = 0 at the top of the domain (the side gravity points away from).
// `hydrostatic_pressure` is the profile that p_excess = p - hydrostatic_pressure is measured
// against for the rest of the run.
//
// Solids pressure: the frictional law of the scene evaluated at the resulting eps_f in every
// mode, so p_s always agrees with the fractions (with friction = "none" it is 0; a bed filled
// looser than eps_star has none either).
//
// bed_state = "equilibrium" with friction = "schaeffer": every column of cells along gravity is
// compressed, from the top of each bed down, until the Schaeffer pressure carries the buoyant
// weight of the solids above,
//   A (eps_star - eps_f(z))^n = int_z^top eps_s (rho_s - rho_f) |g| dz'.
// Discretely, the load at a cell centre is the load at the cell's top face plus the buoyant
// weight of the cell's upper half at the cell's own eps_s, and the load at the bottom face adds
// the lower half. Each cell's equation is solved for its own eps_s (to round-off), so the
// difference of p_s between neighbouring centres equals the buoyant weight of the two half cells
// between them: d p_s / dz = -eps_s (rho_s - rho_f) g holds exactly in this discrete sense.
// * A bed is a run of cells of the column that the regions fill with solids; each bed starts at
//   its top with no load (clear fluid above it carries none). A region holding solids is taken to
//   be a bed: a suspension meant to stay loose wants bed_state = "as-filled".
// * Mass: the regions keep their geometry (the bed's top stays where the scene puts it) and eps_s
//   is set by the balance wherever there is weight to carry, as MFiX's start-up does: raised
//   where the fill is looser (seed 001's bed, 0.3 m of quartz sand filled at eps_f = 0.38 with
//   eps_star = 0.36, gains 4.5%), lowered where it is denser (a uniform fill denser than eps_star
//   carries a uniform p_s that no weight holds up). `mass_change` reports the difference,
//   relative to the mass as filled.
// * Several solid phases: the total solids fraction is compressed and every phase keeps its
//   share of it, so the mixture's composition, and a packing model's eps_star, do not change.
//   With packing = "constant" eps_star is the scene's; with a packing model it is computed per
//   region from the region's composition.
// * No buoyant weight (zero gravity, or solids as dense as the fluid): nothing to carry, the
//   fractions are kept. Solids lighter than the fluid would float and are refused.
// bed_state = "as-filled" or friction = "none": the fractions as the regions give them.
//
// Refused with std::invalid_argument: gravity with components on two axes; an equilibrium bed of
// solids lighter than the fluid; an equilibrium bed along a periodic gravity axis; a friction law
// other than "schaeffer" or "none" for an equilibrium bed.
#include <array>
#include <cstddef>
#include <vector>

#include "quicksand/scene/scene.hpp"

namespace quicksand {

struct InitialState {
  std::array<int, 3> cells{};                 // nx, ny, nz (nz = 1 in 2D)
  std::vector<std::vector<double>> eps_s;     // one array per solid phase, [phase][cell] [-]
  std::vector<double> eps_f;                  // fluid volume fraction [-]
  std::vector<double> pressure;               // fluid pressure p [Pa]
  std::vector<double> p_s;                    // solids (frictional) pressure [Pa]
  std::vector<double> hydrostatic_pressure;   // the rest profile p_excess is measured against [Pa]
  std::vector<std::vector<double>> theta;     // the regions' granular temperatures, [phase][cell] [m2/s2] (0: none given)
  double mass_change = 0;                     // (solids mass - mass as filled) / mass as filled [-]; 0 without solids

  std::size_t cell_count() const { return eps_f.size(); }
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(cells[0]) *
           (static_cast<std::size_t>(j) + static_cast<std::size_t>(cells[1]) * static_cast<std::size_t>(k));
  }
};

InitialState initial_state(const scene::Scene& scene);

// The pressure datum of a pressure patch: its pressure at any point x is datum + rho_f g . x,
// the patch's given pressure (gauge, or excess over the initial hydrostatic pressure) extended
// hydrostatically, so that the boundary cells beyond it agree with the start-up state.
double pressure_datum(const scene::Scene& scene, const scene::Patch& patch);

}  // namespace quicksand
