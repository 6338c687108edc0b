#pragma once
// The two-fluid model: the fluid and N solid continua on one staggered grid, advanced by an
// implicit, segregated (SIMPLE-family) outer iteration per time step, as MFiX does
// (tfm-numerics.md; design.md section 3):
//
//   advance(dt):
//     keep the state of t_n
//     repeat until the normalised residuals are below the tolerance:
//       closures at the current iterate: beta, p_s, mu_s, d p_s / d eps_s
//       momentum of every phase, interphase drag implicit            (FlowSolver)
//       fluid pressure correction, velocity correction                (FlowSolver)
//       solids volume-fraction correction with d p_s / d eps_s       -> the packed limit stays stable
//     not converged, or a volume fraction out of bounds: restore t_n, report why
#include <array>
#include <memory>
#include <optional>
#include <string>

#include "quicksand/closures/registry.hpp"
#include "quicksand/fluid/flow_solver.hpp"
#include "quicksand/grid.hpp"
#include "quicksand/io/checkpoint.hpp"
#include "quicksand/numerics/anderson_acceleration.hpp"
#include "quicksand/numerics/time_step_controller.hpp"
#include "quicksand/physics.hpp"
#include "quicksand/scene/scene.hpp"
#include "quicksand/tfm/phases.hpp"

namespace quicksand::tfm {

struct StepReport {
  bool converged = false;
  int outer_iterations = 0;
  double momentum_residual = 0, continuity_residual = 0, solids_residual = 0;
  PetscInt linear_iterations = 0;
  // Solids fractions a correction took below zero and were set to zero, over the step's outer
  // iterations (the mass that adds counts in each iteration's solids residual).
  long clipped_fractions = 0;
  numerics::StepFailure failure_kind = numerics::StepFailure::outer_not_converged;  // when not converged
  std::string failure;  // why the step was refused, in words (empty when it converged)
};

class TwoFluidModel {
 public:
  TwoFluidModel(MPI_Comm comm, const scene::Scene& scene);

  // Advance the state by dt. A step that does not converge leaves the state at t_n.
  StepReport advance(double dt);

  const StaggeredGrid& grid() const { return grid_; }
  const FlowState& state() const { return state_; }
  FlowState& state() { return state_; }
  Vec hydrostatic_pressure() const { return hydrostatic_; }
  const FlowCoefficients& coefficients() const { return coefficients_; }
  // The granular temperature of each solid phase [m2/s2]: the algebraic (local-equilibrium) Theta
  // at the coefficients' iterate, zero where the phase is absent or at rest; or, with
  // granular_temperature = "pde", the transported one, never below granular_temperature_floor.
  Vec granular_temperature() const { return granular_temperature_; }
  // The transported Theta's floor [m2/s2]: a fluctuation of 1 um/s. Kinetic theory's production
  // grows as sqrt(Theta) (mu_s ~ sqrt(Theta)), so Theta = 0 would be a state no shear could leave;
  // at the floor the kinetic stresses are negligible (p_s = P Theta: 1e-9 Pa in a sand bed).
  static constexpr double granular_temperature_floor = 1e-12;
  // The granular energy equation's terms over one of its solves, summed over the interior cells
  // and the solid phases [W, or W/m in 2D]: the accumulation 3/2 d(eps rho Theta)/dt, the
  // sources (production and a compression's pressure work), the sinks (collisional and drag
  // dissipation, an expansion's pressure work), and the net convection out of the cells holding
  // the phase (through the box's sides, and into cells without grains, which hold the floor);
  // no conduction leaves them (adiabatic walls and patches). The solve conserves energy:
  // accumulation = sources - sinks - outflow, to the linear solver's tolerance.
  struct GranularEnergyBudget {
    double accumulation = 0, sources = 0, sinks = 0, outflow = 0;
  };
  // One implicit step dt of the granular energy equation alone, at the current velocities and
  // fractions (the fractions taken as unchanged over it) and the coefficients' last update, from
  // the current Theta (for tests of the equation: steady states, cooling, bookkeeping).
  GranularEnergyBudget step_granular_energy(double dt);
  const Physics& physics() const { return physics_; }
  const PhaseTable& phases() const { return phases_; }
  double mass(int phase) const;
  // (solids mass at the start - the regions' mass as filled) / the latter: what an equilibrium
  // bed's balance changed (0 as filled, or without solids).
  double initial_mass_change() const { return initial_mass_change_; }
  // Are all fractions of the current state in [0, 1] (round-off below zero is clipped)? If not and
  // `failure` is given, it gets the first offender: its phase, cell (index and centre) and value,
  // and the count (advance's failure message for such a step). Collective.
  bool fractions_in_bounds(std::string* failure = nullptr);
  // A pressure patch's `pressure` from now on, in the scene's terms (gauge or excess, as the patch
  // says): a stepped inlet pressure.
  void set_patch_pressure(int patch, double pressure);  // total mass of one phase in the interior cells [kg, or kg/m in 2D]

  // Checkpoint and restart. The distributed state a checkpoint holds: velocities, pressure and
  // fractions, and the velocities of the last step's start (the next step's first iterate is
  // extrapolated from them). save() adds the last step's size to the record and drops what a
  // checkpoint cannot hold (the coupled solve's factorisation), so that the run goes on exactly
  // as one restarted from the checkpoint will; restore() takes the record after
  // io::read_checkpoint_vectors has filled checkpoint_vectors().
  std::vector<io::CheckpointVector> checkpoint_vectors();
  void save(io::CheckpointRecord& record);
  void restore(const io::CheckpointRecord& record);

  // Closures at the current iterate (called by advance; public for tests and output). A factor
  // w < 1 in `relaxation` moves the frictional viscosity, or the algebraic granular temperature
  // (and with it the kinetic theory's p_s, mu_s and lambda_s), only the fraction w of the way from
  // its value at the previous iterate to the closures' value; advance does so from a step's second
  // outer iteration on. Every other coefficient is the closures' value.
  struct CoefficientRelaxation {
    double frictional_viscosity = 1.0;
    double granular_temperature = 1.0;
  };
  void update_coefficients(const CoefficientRelaxation& relaxation);
  void update_coefficients() { update_coefficients(CoefficientRelaxation{}); }

 private:
  struct SolidsCorrection {
    double residual;         // the normalised solids continuity residual, clipped mass included
    long clipped_fractions;  // fractions set to zero from below (all ranks)
  };
  SolidsCorrection correct_solids_fractions(double dt);
  // Solves the cell equation assembled in solids_matrix_ and solids_rhs_ into solids_correction_;
  // NumericalFailure "<what> diverged" when the KSP does.
  void solve_cell_equation(const char* what);
  struct GranularEnergySolve {
    double largest_change = 0;  // max |Theta change| / max Theta over the phases (all ranks)
    GranularEnergyBudget budget;  // with_budget only (a second pass over the cells and a reduction)
  };
  // The transported Theta at the current iterate: the granular energy equation of every solid
  // phase, implicit, from (old_fractions, old_theta) at t_n over dt, with the sources and the
  // conductivity of the coefficients' last update; the new Theta moved the fraction `relaxation`
  // of the way from the current one. with_budget also sums its terms (step_granular_energy).
  GranularEnergySolve solve_granular_energy(double dt, Vec old_fractions, Vec old_theta, double relaxation, bool with_budget);
  // The Anderson coupling's view of the state: pressure, fractions and velocities in one vector.
  void pack(const FlowState& state, Vec packed) const;
  void unpack(Vec packed, FlowState& state) const;
  // weights_ from a step's first sweep: per block (the pressure; each phase's fractions; each
  // phase's velocities) the inverse of its change, so that the blocks count alike.
  void weigh_sweep(Vec iterate, Vec swept);
  // The next iterate after a sweep that began at iterate_ and left its result in state_:
  // Anderson's combination of the last sweeps, or the sweep's own result where the combination
  // leaves a fraction's bounds; or, when the last combination raised the worst residual, the
  // plain sweep result that combination replaced.
  void accelerate(bool first_sweep, bool residual_grew);

  const scene::Scene& scene_;
  const PhaseTable phases_;
  Physics physics_;
  double initial_mass_change_ = 0;
  StaggeredGrid grid_;
  FlowSolver flow_;
  FlowState state_, old_;
  // The velocities of the last accepted step's start, t_(n-1), and that step's size: the first
  // iterate of a step is extrapolated from them and t_n.
  std::array<OwnedVec, 3> previous_velocity_;
  double previous_dt_ = 0;  // 0 until a step has been accepted
  FlowCoefficients coefficients_;
  OwnedVec hydrostatic_;
  OwnedVec granular_temperature_;  // phase_dm: the algebraic or transported Theta of each solid [m2/s2] (0 for the fluid dof)
  // With the transported Theta: its value at t_n, and per solid the granular energy equation's
  // explicit source [W/m3], implicit rate [kg/(m3 s)] and conductivity kappa [kg/(m s)] from the
  // coefficients' last update (phase_dm; the fluid dof unused).
  bool transported_theta_ = false;
  OwnedVec old_granular_temperature_, energy_source_, energy_rate_, conductivity_;
  OwnedVec local_theta_, local_old_theta_, local_conductivity_;
  OwnedVec solids_stiffness_;  // phase_dm: d p_s,m / d eps_m of each solid m, its share of the frictional part included [Pa]
  OwnedVec frictional_stiffness_;  // cell_dm: dP / d eps_s of the mixture's frictional pressure P [Pa]
  OwnedVec frictional_viscosity_;  // phase_dm: each solid's share of the frictional viscosity at the last update [Pa s]
  OwnedVec local_stiffness_, local_fractions_, local_old_fractions_;
  std::array<OwnedVec, 3> local_velocity_, local_response_;
  OwnedMat solids_matrix_;
  std::optional<StencilMatrix> solids_entries_;  // where each stencil entry lives in its arrays
  OwnedVec solids_rhs_, solids_correction_, local_solids_correction_;
  OwnedKsp solids_ksp_;
  bool monitor_ = false;  // -tfm_monitor: print the residuals of every outer iteration
  // The Anderson coupling (none with the segregated one): its history, the iterate a sweep
  // started from, and the weights (the inverse scale of each block's first change in a step).
  std::optional<numerics::AndersonAcceleration> anderson_;
  OwnedVec iterate_, swept_, weights_;
  OwnedVec previous_swept_;  // the last sweep's own result (unweighted)
  bool combined_ = false;    // the current iterate is a combination, not a sweep's result

  std::unique_ptr<const closures::DragLaw> drag_;
  std::unique_ptr<const closures::FrictionLaw> friction_;
  std::unique_ptr<const closures::KineticTheory> kinetic_theory_;
  std::unique_ptr<const closures::RadialDistribution> radial_distribution_;
  // A packing model of the size distribution: eps_star of each cell from its own mixture
  // (none: the scene's constant eps_star everywhere).
  std::unique_ptr<const closures::PackingModel> packing_;
  std::unique_ptr<const closures::SolidSolidDragLaw> solids_drag_;
};

}  // namespace quicksand::tfm
