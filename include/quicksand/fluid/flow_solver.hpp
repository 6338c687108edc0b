#pragma once
// The averaged Navier-Stokes machinery that the two-fluid model and CFD-DEM share: the momentum
// of every phase on the staggered faces, with the interphase drag implicit (the phases of one face
// form one dense block of a block-sparse system), and the fluid pressure correction.
// tfm-numerics.md sections 2, 3 and 6 describe the method.
#include <array>
#include <functional>
#include <optional>
#include <stdexcept>
#include <vector>

#include "quicksand/fluid/stencil_matrix.hpp"
#include "quicksand/grid.hpp"
#include "quicksand/petsc.hpp"

namespace quicksand {

// The unknowns of one time level.
struct FlowState {
  explicit FlowState(const StaggeredGrid& grid);
  OwnedVec pressure;                 // cell_dm: fluid pressure p [Pa]
  OwnedVec fractions;                // phase_dm: volume fraction of every phase (fluid first) [-]
  std::array<OwnedVec, 3> velocity;  // phase_dm: face velocity of every phase along each axis [m/s]
  void copy_from(const FlowState& other);
};

// The fluid's effective viscosities in a cell of fluid fraction eps_f: eps_f mu_f, and the second
// viscosity by Stokes' hypothesis (no bulk viscosity), -2/3 eps_f mu_f.
inline double fluid_viscosity(double eps_f, double mu_f) { return eps_f * mu_f; }
inline double fluid_second_viscosity(double eps_f, double mu_f) { return -2.0 / 3.0 * eps_f * mu_f; }

// Cell-centred coefficients from the closures at the current iterate.
struct FlowCoefficients {
  explicit FlowCoefficients(const StaggeredGrid& grid);
  OwnedVec viscosity;        // phase_dm: effective shear viscosity of each phase (fluid: eps_f mu_f) [Pa s]
  // phase_dm: the second viscosity lambda of each phase, tau = 2 mu D + lambda tr(D) I (fluid:
  // -2/3 eps_f mu_f; a solid: the kinetic theory's lambda_s, the bulk viscosity less 2/3 mu_s) [Pa s]
  OwnedVec second_viscosity;
  OwnedVec drag;             // phase_dm: slot m >= 1: beta between the fluid and solid m; slot 0 unused [kg/(m3 s)]
  // phase_dm [Pa]: slot m >= 1: the solids pressure of solid m (kinetic, plus its share of the
  // frictional); slot 0 unused.
  OwnedVec solids_pressure;
  // cell_dm [Pa]: the frictional (plastic) pressure P of the solids mixture, whose gradient each
  // solid feels in proportion to its share of the solids volume.
  OwnedVec frictional_pressure;
  // Several solid phases: F_ml between solids m < l, one cell_dm vector per pair in the order
  // (1,2), (1,3), ..., (2,3), ... [kg/(m3 s)]; empty with one solid phase.
  std::vector<OwnedVec> solids_drag;
  static std::size_t pair_index(int m, int l, int phases);  // m < l, both >= 1
};

struct FlowSettings {
  std::vector<double> density;        // per phase, fluid first [kg/m3]
  std::array<double, 3> gravity{};    // [m/s2]
  // Per scene patch, the pressure datum of a pressure patch [Pa]: its boundary cells hold
  // p = datum + rho_f g . x at the patch (the face between them and the box), where it acts.
  std::vector<double> patch_pressure;
  // The solver's own defaults are MFiX's; a scene's (numerics.under_relaxation.momentum 0.7,
  // numerics.linear_tolerance 1e-3) are set where the two-fluid model builds these settings.
  double momentum_relaxation = 0.5;   // Patankar under-relaxation of the momentum diagonal
  double pressure_relaxation = 0.8;
  double linear_tolerance = 1e-4;     // relative tolerance of the momentum and pressure solves
  bool solids_fixed = false;          // solids held still (a fixed bed)
  scene::Convection convection = scene::Convection::upwind;  // TVD limiter of the momentum's deferred correction
  scene::Convection fraction_convection = scene::Convection::upwind;  // and of the fluid fraction in the pressure correction
  // The whole linearised system of a sweep solved at once (numerics.coupling = "coupled"): built
  // with the solver, used by iterate_coupled().
  bool coupled = false;
  scene::CoupledPreconditioner coupled_preconditioner = scene::CoupledPreconditioner::lu;
  // A body force on the fluid per unit volume at a point [N/m3] (manufactured solutions); none when empty.
  std::function<std::array<double, 3>(const std::array<double, 3>& x)> fluid_body_force;
};

// A numerical failure that a smaller time step may cure (the time loop cuts the step).
class NumericalFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OuterIterationReport {
  double momentum_residual = 0;    // sum |M u - b| / sum |diag(M) u| over every axis and phase
  double continuity_residual = 0;  // fluid mass imbalance over the mass flowing through the cells
  PetscInt momentum_iterations = 0, pressure_iterations = 0;
  // The coupled iteration's own (the segregated one leaves them to the solids correction): the
  // solids mass imbalance over the solids mass flowing, fractions clipped at zero, linear iterations.
  double solids_residual = 0;
  long clipped_fractions = 0;
  PetscInt coupled_iterations = 0;
  double largest_fraction_change = 0;  // the coupled correction's largest |eps'| of a solid in a cell
};

class FlowSolver {
 public:
  // The fluid and up to seven solids: what the fixed-size scratch of the kernels holds (a grid
  // with more phases is refused), so that no assembly allocates.
  static constexpr int max_phases = scene::max_solid_phases + 1;
  static constexpr int max_solids_pairs = (max_phases - 1) * (max_phases - 2) / 2;

  FlowSolver(const StaggeredGrid& grid, FlowSettings settings);
  ~FlowSolver();
  FlowSolver(const FlowSolver&) = delete;
  FlowSolver& operator=(const FlowSolver&) = delete;

  // Boundary cells and fixed faces from the scene's patches: called on the initial state and
  // after every correction.
  void apply_boundary_values(FlowState& state) const;

  // One outer iteration: momentum of every phase along every axis (drag implicit), then the fluid
  // pressure correction and the velocity correction. `old` is the state at the start of the step.
  OuterIterationReport iterate(FlowState& state, const FlowState& old, const FlowCoefficients& coefficients, double dt);
  // One outer iteration of the coupled method: every equation linearised about the current
  // iterate (the closures' coefficients frozen) and solved as one system for the corrections of
  // every phase's velocities, the pressure and every solid's fraction; then the iterate corrected.
  // The momentum rows are those of iterate(); the continuity rows those of its pressure and
  // solids corrections, with the velocities unknown instead of their local estimate d grad p'.
  // `solids_stiffness` (phase_dm): dp_s,m/d eps_m per cell (solid m's share of the frictional
  // part included); `frictional_stiffness` (cell_dm): dP/d eps_s of the mixture's frictional
  // pressure. Requires settings.coupled.
  // `damping` in (0, 1]: the fraction of the correction taken.
  OuterIterationReport iterate_coupled(FlowState& state, const FlowState& old, const FlowCoefficients& coefficients,
                                       Vec solids_stiffness, Vec frictional_stiffness, double dt, double damping = 1.0);
  // A new time step begins: the next pressure solve builds its preconditioner afresh; within a
  // step the multigrid hierarchy of the first outer iteration is reused.
  void begin_step() { rebuild_pressure_preconditioner_ = true; }
  // The next coupled solve factorises its matrix afresh instead of preconditioning with an
  // earlier factorisation: at a checkpoint, so that the run goes on as one restarted there,
  // which has none, will.
  void renew_factorisations() { refactorise_coupled_ = true; }

  const FlowSettings& settings() const { return settings_; }
  // A pressure patch's `pressure` from now on, in the scene's terms (gauge or excess, as the
  // patch says): a stepped inlet pressure. The boundary cells of `state` take it at once.
  void set_patch_pressure(int patch, double pressure, FlowState& state);
  // Per face and solid phase, the velocity change per unit difference of that solid's own
  // pressure across the face, from the last momentum assembly [m/(s Pa)]: what the solids
  // volume-fraction correction builds on.
  Vec solids_response(int axis) const { return solids_response_[axis]; }

 private:
  // Both read the ghosted copies that iterate() scatters.
  void assemble_momentum(int axis, double dt);
  void assemble_pressure_correction(double dt);
  void correct(FlowState& state);
  // The fields an outer iteration reads, into their ghosted copies.
  void scatter_iterate(const FlowState& state, const FlowState& old, const FlowCoefficients& coefficients);
  // After assemble_momentum: momentum_residual_ = M u - b, its 1-norm added to `residual` and
  // that of diag(M) u to `scale`.
  void add_momentum_residual(Vec velocity, double& residual, double& scale);
  // The momentum residual of every axis's sums: residual / (scale + the ranks' momentum_weight_).
  // Collective.
  double normalised_momentum_residual(double residual, double scale) const;
  // The coupled system's layout: per point, u of phase m along axis a at m * dim + a, then p,
  // then the fraction of each solid m >= 1.
  PetscInt coupled_velocity(int m, int a) const { return m * grid_.dimension() + a; }
  PetscInt coupled_pressure() const { return grid_.phases() * grid_.dimension(); }
  PetscInt coupled_fraction(int m) const { return coupled_pressure() + m; }
  void assemble_coupled_continuity(double dt, double& continuity_residual, double& solids_residual);
  void create_coupled_system();
  // A row of coupled_matrix_ (dof `row` of point g), built entry by entry (dof `column` of point
  // `at`) and added in one call.
  void coupled_row_begin(const GridIndex& g, PetscInt row);
  void coupled_row_add(const GridIndex& at, PetscInt column, double value);
  void coupled_row_end();
  static constexpr int coupled_row_capacity = 64;
  MatStencil coupled_row_{};
  std::array<MatStencil, coupled_row_capacity> coupled_columns_{};
  std::array<PetscScalar, coupled_row_capacity> coupled_values_{};
  int coupled_entries_ = 0;
  bool fixed_phase(int phase) const { return phase > 0 && settings_.solids_fixed; }

  const StaggeredGrid& grid_;
  FlowSettings settings_;
  bool closed_box_ = true;  // no pressure patch: the pressure is fixed only up to a constant

  // Created once, reused every iteration.
  OwnedMat momentum_matrix_, pressure_matrix_;
  std::optional<StencilMatrix> momentum_entries_, pressure_entries_;  // where each stencil entry lives in their arrays
  OwnedVec momentum_rhs_, momentum_residual_, momentum_diagonal_;
  OwnedVec pressure_rhs_, pressure_correction_;
  std::array<OwnedVec, 3> d_;  // phase_dm: velocity change per unit pressure-correction difference [m/(s Pa)]
  std::array<OwnedVec, 3> solids_response_;
  OwnedVec local_fractions_, local_old_fractions_, local_pressure_, local_viscosity_, local_second_viscosity_, local_drag_,
      local_solids_pressure_, local_frictional_pressure_;
  std::array<OwnedVec, 3> local_velocity_, local_old_velocity_, local_d_;
  // The TVD deferred correction of the momentum control-volume face on the +b side of each face
  // (per axis b, per phase), computed once per assembly: neighbouring control volumes share it.
  std::array<OwnedVec, 3> local_deferred_;
  OwnedVec local_pressure_correction_;
  std::vector<OwnedVec> local_solids_drag_;
  OwnedKsp momentum_ksp_, pressure_ksp_;
  MatNullSpace pressure_null_space_ = nullptr;  // closed box: p' is known up to a constant over the cells
  double continuity_reference_ = 0;
  double momentum_weight_ = 0;  // this rank's share of the residual scale, summed in assemble_momentum
  bool rebuild_pressure_preconditioner_ = true;
  // The coupled iteration's system (settings.coupled): created once.
  OwnedDm coupled_dm_;
  OwnedMat coupled_matrix_;
  OwnedVec coupled_rhs_, coupled_correction_, local_stiffness_, local_frictional_stiffness_;
  OwnedKsp coupled_ksp_;
  bool assembling_coupled_ = false;  // assemble_momentum writes its rows into coupled_matrix_ too
  bool coupled_factorised_ = false;   // the coupled KSP holds a factorisation (of an earlier matrix)
  bool refactorise_coupled_ = false;  // the last solve needed too many iterations on it
  // GMRES iterations on an earlier factorisation: beyond the first a new one is made for the next
  // solve; at the second the solve is repeated on a new one.
  static constexpr PetscInt refactorise_after_iterations = 8;
  static constexpr PetscInt stale_factorisation_iterations = 30;
  // GMRES on ILU(2): restarted after 60 (the coarse leaking pipe at 27 kPa and the paper's mesh
  // need about 15 and 26 a solve), given up after 400.
  static constexpr PetscInt incomplete_factorisation_restart = 60;
  static constexpr PetscInt incomplete_factorisation_iterations = 400;
  // FGMRES on multigrid: 2 (PSD1) to 7 (the paper's mesh) a solve on the benchmark scenes.
  static constexpr PetscInt multigrid_iterations = 100;
  void configure_coupled_blocks();
};

}  // namespace quicksand
