#pragma once
// The fluid of unresolved CFD-DEM: the averaged Navier-Stokes solver of the two-fluid model, with
// the particles standing in for the solid phase (dem-numerics.md section 4, "model A").
//
// The particles are deposited into the cells through ParticleCells' shares: the solid fraction,
// the drag coefficient K = sum_i beta_i V_i / eps_s,i over the cell's volume (the two-fluid
// model's beta where the particles match its phase), and the drag-weighted mean particle
// velocity. The fluid solver then takes the solid as a phase whose velocity is known: the drag
// K (v_s - u_f) is implicit in the fluid momentum, the fluid keeps -eps_f grad p, and the fluid
// fraction's change from the last deposit enters its continuity. Each particle feels
//   F_i = beta_i V_i / eps_s (u_f - v_i) - V_i grad p,
// the fluid state gathered to it through the same shares and beta_i from the same drag closure
// the two-fluid model calls, at the particle's own diameter and velocity.
//
// One MPI rank: the particles and the fluid cells live on the same process.
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "quicksand/closures/drag.hpp"
#include "quicksand/coupling/particle_cells.hpp"
#include "quicksand/dem/grain_shape.hpp"
#include "quicksand/fluid/flow_solver.hpp"
#include "quicksand/io/checkpoint.hpp"
#include "quicksand/grid.hpp"
#include "quicksand/scene/scene.hpp"

namespace quicksand::coupling {

// The particles as the fluid sees them [m, m/s].
struct ParticleView {
  Spheres spheres;
  std::span<const Eigen::Vector3d> velocity;
  std::size_t size() const { return spheres.size(); }
};

struct FluidStepReport {
  bool converged = false;
  int outer_iterations = 0;
  double momentum_residual = 0, continuity_residual = 0;
  PetscInt linear_iterations = 0;
  std::string failure;  // why the step was refused, in words (empty when it converged)
};

class ParticleFluid {
 public:
  // Below this fluid fraction a cell's deposit is capped (a packing denser than the grains allow
  // means particles overlapping in the deposit, not a denser bed); the count is reported. Spheres
  // pack to 0.26 at the densest (1 - pi/(3 sqrt 2)), discs in their plane to 0.093 (1 - pi/(2 sqrt 3)).
  double least_fluid_fraction() const { return grains_.is_disc() ? 0.09 : 0.25; }

  ParticleFluid(MPI_Comm comm, const scene::Scene& scene);

  // The particles into the cells, with the drag evaluated at the current fluid state. The next
  // advance takes them as the solid phase at the end of its step.
  void deposit(const ParticleView& particles);
  // Advance the fluid by dt past the last deposit. A step that does not converge leaves the
  // fluid at t_n (the deposit stays).
  FluidStepReport advance(double dt);
  // Find the particles' cells again (the shares are by particle index: after the DEM reorders
  // its arrays, and before `forces`). The cells' fields stay those of the last deposit.
  void locate(const Spheres& spheres);
  // The fluid's force on each particle [N]: the drag K_i (u_f - v_i) at the particle's current
  // velocity, and the pressure gradient's -V grad p. K_i is evaluated once per fluid step (and
  // again when the particles are located anew), at the velocity of the first call: the drag
  // law's dependence on the slip lags by at most a fluid step, while the force follows each DEM
  // step's velocity, which is what keeps a fine grain's drag stable. Uses the shares of the
  // last deposit or locate.
  void forces(const ParticleView& particles, std::span<Eigen::Vector3d> force);

  // Checkpoint and restart: the fluid's state (velocities, pressure, the deposited fractions), and
  // after a restart has filled them, restore() makes that state the start of the next step, with
  // the cell fields the particles read computed from it.
  std::vector<io::CheckpointVector> checkpoint_vectors();
  void restore();

  const StaggeredGrid& grid() const { return grid_; }
  const FlowState& state() const { return state_; }
  const FlowCoefficients& coefficients() const { return coefficients_; }
  // cell_dm: the fluid's hydrostatic pressure at rest, which p_excess is measured from [Pa].
  Vec hydrostatic_pressure() const { return hydrostatic_; }
  // A pressure patch's `pressure` from now on, in the scene's terms (gauge or excess, as the
  // patch says): a stepped inlet pressure.
  void set_patch_pressure(int patch, double pressure);
  const CellLayout& layout() const { return layout_; }
  // Per cell (natural order), after a deposit: the solid fraction and the drag coefficient K [kg/(m3 s)].
  std::span<const double> solid_fraction() const { return solids_; }
  std::span<const double> drag_coefficient() const { return drag_; }
  long capped_cells() const { return capped_cells_; }  // cells of the last deposit held at least_fluid_fraction
  // Fluid pressure and velocity at a cell centre (natural index) of the current state.
  double pressure(std::size_t cell) const;
  std::array<double, 3> fluid_velocity(std::size_t cell) const;

 private:
  // The cell-centred fluid fields the particles read, from the current state (after each step).
  void update_cell_fields();
  // Particle i's drag coefficient K_i = beta_i V_i / eps_s [kg/s] at fluid velocity u and fraction eps_f.
  double particle_drag(std::size_t i, const ParticleView& particles, const std::array<double, 3>& u, double eps_f) const;
  // The deposit into the solver's fractions, solid face velocities and coefficients.
  void write_deposit();
  GridIndex point_of(std::size_t cell) const;

  const scene::Scene& scene_;
  dem::GrainShape grains_;  // a particle's volume: a sphere's, or a disc's across the slab
  StaggeredGrid grid_;
  FlowSolver flow_;
  FlowState state_, old_;
  FlowCoefficients coefficients_;
  CellLayout layout_;
  ParticleCells shares_;
  std::vector<bool> kept_out_materials_;  // by material: the spheres the fluid does not see
  std::unique_ptr<const closures::DragLaw> drag_law_;
  bool deposited_ = false;  // the first deposit sets the start-of-step fractions too
  std::vector<double> solids_, drag_, solid_velocity_;  // per cell: eps_s, K, and v_s (3 per cell)
  long capped_cells_ = 0;
  // Cell-centred fluid state for the particles: fraction, velocity (3 per cell), grad p (3 per cell).
  std::vector<double> fluid_fraction_, fluid_velocity_, pressure_gradient_, pressure_;
  std::vector<double> particle_scratch_, particle_drag_, cell_scratch_;
  // The fluid state at each particle, gathered once for the DEM steps of a fluid step (the
  // fluid is held and the shares do not change between them): u_f (3), grad p (3), and the
  // drag coefficient K_i = beta_i V_i / eps_s at the particle's velocity when gathered.
  std::vector<std::array<double, 7>> at_particles_;
  bool at_particles_stale_ = true;  // the shares or the cell fields changed since the gather
  OwnedVec local_pressure_, hydrostatic_;
  std::array<OwnedVec, 3> local_velocity_;
};

}  // namespace quicksand::coupling
