// The coupled outer iteration (numerics.coupling = "coupled"): each outer iteration linearises
// every equation of the step about the current iterate, with the closures' coefficients frozen,
// and solves for the corrections of all of them at once:
//
//   [ M_a        G_a (eps A)   G_a (A K) ] [ u'   ]   [ -(M u - b)       ]   momentum, per axis a
//   [ D_f        .             C_f       ] [ p'   ] = [ -fluid imbalance ]   fluid continuity
//   [ D_s        .             C_s       ] [ eps' ]   [ -solids imbalance]   each solid's continuity
//
// M_a are the momentum blocks iterate() assembles (every phase, the drag between them implicit),
// G the face differences of the pressure and of each solid's own pressure p_s,m + K_m eps'_m
// (K = dp_s,m / d eps_m from the closures), D the upwind mass fluxes of the continuity equations
// and C their dependence on the fractions (the transient, and the fraction carried by each face's
// flux). The segregated sweep solves the same rows one block after the other, with the velocity's
// answer to a pressure difference taken from the momentum diagonal alone (u' = d grad p'); where
// the solids' frictional viscosity dominates that diagonal (a packed bed on fine cells: mu/h^2 ~
// 1e8 against rho/dt ~ 1e7) the estimate misses most of the answer to a smooth correction, and the
// sweeps converge by a factor of 0.8 to 0.85 each with the coefficients held fixed (the coarse
// leaking pipe). Solved together, what is left to the outer iteration is the change of the
// coefficients themselves.
//
// The cross terms of the transposed viscous stress, the bulk stress and the TVD corrections stay
// on the right-hand side, from the current iterate, as in iterate().
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "quicksand/fluid/cell_face_tvd.hpp"
#include "quicksand/fluid/field_view.hpp"
#include "quicksand/fluid/flow_solver.hpp"

namespace quicksand {

void FlowSolver::create_coupled_system() {
  const int dim = grid_.dimension(), phases = grid_.phases();
  const PetscInt dof = coupled_fraction(phases - 1) + 1;  // velocities, the pressure, each solid's fraction
  QS_CHECK(DMDACreateCompatibleDMDA(grid_.phase_matrix_dm(), dof, coupled_dm_.out()));
  // Which dofs a row couples to at its own point (`within`) and at a neighbour (`between`).
  std::vector<PetscInt> within(static_cast<std::size_t>(dof * dof), 0), between(static_cast<std::size_t>(dof * dof), 0);
  auto couple = [&](std::vector<PetscInt>& fill, PetscInt row, PetscInt column) {
    fill[static_cast<std::size_t>(row * dof + column)] = 1;
  };
  for (PetscInt r = 0; r < dof; ++r) couple(within, r, r);
  for (int m = 0; m < phases; ++m)
    for (int a = 0; a < dim; ++a) {
      const PetscInt row = coupled_velocity(m, a);
      for (int q = 0; q < phases; ++q) couple(within, row, coupled_velocity(q, a));  // drag
      couple(between, row, row);                                                       // a_nb
      for (auto* fill : {&within, &between}) {
        couple(*fill, row, coupled_pressure());
        if (m > 0)
          for (int l = 1; l < phases; ++l) couple(*fill, row, coupled_fraction(l));  // the mixture's frictional pressure
      }
    }
  for (auto* fill : {&within, &between})
    for (int b = 0; b < dim; ++b) {
      couple(*fill, coupled_pressure(), coupled_velocity(0, b));
      for (int m = 1; m < phases; ++m) {
        couple(*fill, coupled_pressure(), coupled_fraction(m));
        couple(*fill, coupled_fraction(m), coupled_velocity(m, b));
        couple(*fill, coupled_fraction(m), coupled_fraction(m));
      }
    }
  QS_CHECK(DMDASetBlockFills(coupled_dm_, within.data(), between.data()));
  QS_CHECK(DMSetMatType(coupled_dm_, MATAIJ));
  QS_CHECK(DMCreateMatrix(coupled_dm_, coupled_matrix_.out()));
  QS_CHECK(MatSetOption(coupled_matrix_, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
  QS_CHECK(DMCreateGlobalVector(coupled_dm_, coupled_rhs_.out()));
  QS_CHECK(VecDuplicate(coupled_rhs_, coupled_correction_.out()));
  QS_CHECK(DMCreateLocalVector(grid_.phase_dm(), local_stiffness_.out()));
  QS_CHECK(DMCreateLocalVector(grid_.cell_dm(), local_frictional_stiffness_.out()));

  // GMRES on a sparse LU factorisation (MUMPS, on one rank or several): the rows mix momentum,
  // mass and fraction units and the system is indefinite, which a direct factorisation takes as
  // it comes. The factorisation is most of the cost (80% of a coarse leaking pipe run when each
  // iteration made its own), and the matrix changes little from one iteration, or one step, to
  // the next: an old one preconditions GMRES until GMRES needs more than a few iterations on it.
  // With coupled_preconditioner = "ilu", GMRES on ILU(2) of each rank's rows instead (block
  // Jacobi), in reverse Cuthill-McKee order, the factorisation fresh each time: a fraction of a
  // triangular solve of the LU's per iteration for a few times the iterations. The order decides
  // it on the paper's mesh, whose 0.155 mm columns beside 5 mm rows couple the unknowns of a row
  // strongly: there ILU(1) in the grid's order took 213 GMRES iterations a step, twice the LU's
  // time, and ILU(2) in RCM order 59, the LU's time; on the coarse pipe 283 and 139. ILU(0) loses
  // the pressure rows' zero diagonal to the shift and diverges (the coarse leaking pipe's first
  // step); ILU(1) in RCM order clipped fractions there, ILU(3) took a retried step.
  //
  // With "multigrid", flexible GMRES on PETSc's algebraic multigrid (GAMG) of the whole system,
  // kept across iterations as the LU is. Its aggregates are the grid points (the matrix's blocks
  // hold a point's velocities, pressure and fractions together, so a coarse unknown stays one
  // kind of unknown); plain aggregation, as smoothing the prolongator assumes a definite operator,
  // and this one is a saddle point. Each level is smoothed by 2 Richardson iterations on ILU(1)
  // of each rank's rows (ILU(0) loses the pressure rows as above): the fine level's smoothing is
  // most of a solve's cost, and against 3 GMRES iterations on the same ILU (the setting before)
  // the same outer iterations took 15-33% less CPU time (PSD1's first 0.01 s 53.7 s against 63.0,
  // the coarse pipe's first 4 ms 5.4 against 8.1, the paper's mesh's 12.6 against 18.4, the
  // jet's first 0.05 s 1.8 against 2.5), one Richardson iteration took 60% more linear
  // iterations. The outer GMRES is the flexible one, so that a user's GMRES smoother
  // (-coupled_mg_levels_ksp_type gmres), which changes from one application to the next, works
  // too. On PSD1 a solve takes 2 to 3 iterations and the run half the LU's time, on the coarse
  // pipe and the jet about 0.7 of it; on the paper's mesh, whose 0.155 mm columns beside 5 mm rows
  // the ILU smoother does not reach across, 1.3 times it.
  //
  // Every choice is open to the options with prefix coupled_ (-coupled_ksp_type,
  // -coupled_sub_pc_factor_levels for the blocks of "ilu", -coupled_mg_levels_* for "multigrid").
  const auto preconditioner = settings_.coupled_preconditioner;
  QS_CHECK(KSPCreate(grid_.comm(), coupled_ksp_.out()));
  QS_CHECK(KSPSetOptionsPrefix(coupled_ksp_, "coupled_"));
  // The DM only tells the preconditioners the grid's layout; the operator is the matrix assembled here.
  QS_CHECK(KSPSetDM(coupled_ksp_, coupled_dm_));
  QS_CHECK(KSPSetDMActive(coupled_ksp_, PETSC_FALSE));
  PC pc = nullptr;
  QS_CHECK(KSPGetPC(coupled_ksp_, &pc));
  switch (preconditioner) {
    case scene::CoupledPreconditioner::lu:
      QS_CHECK(KSPSetType(coupled_ksp_, KSPGMRES));
      QS_CHECK(KSPSetTolerances(coupled_ksp_, settings_.linear_tolerance, 1e-30, PETSC_DEFAULT, stale_factorisation_iterations));
      QS_CHECK(PCSetType(pc, PCLU));
      QS_CHECK(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
      break;
    case scene::CoupledPreconditioner::ilu:
      QS_CHECK(KSPSetType(coupled_ksp_, KSPGMRES));
      QS_CHECK(KSPSetTolerances(coupled_ksp_, settings_.linear_tolerance, 1e-30, PETSC_DEFAULT, incomplete_factorisation_iterations));
      QS_CHECK(KSPGMRESSetRestart(coupled_ksp_, incomplete_factorisation_restart));
      QS_CHECK(PCSetType(pc, PCBJACOBI));
      break;
    case scene::CoupledPreconditioner::multigrid: {
      QS_CHECK(KSPSetType(coupled_ksp_, KSPFGMRES));
      QS_CHECK(KSPSetTolerances(coupled_ksp_, settings_.linear_tolerance, 1e-30, PETSC_DEFAULT, multigrid_iterations));
      QS_CHECK(PCSetType(pc, PCGAMG));
      QS_CHECK(PCGAMGSetNSmooths(pc, 0));
      // Couplings below a tenth of a row's largest are left out of the aggregation graph, which
      // keeps the aggregates along the strong (thin-cell, drag) directions: PSD1's first ms took
      // 10.2 linear iterations a step at 0.01, 5.2 at 0.1 and 0.2, 16.6 at 0.3 and 36 at 0.5.
      PetscReal threshold = 0.1;
      QS_CHECK(PCGAMGSetThreshold(pc, &threshold, 1));
      // The levels' smoothers are made by GAMG at its set-up, from the options: these are the
      // defaults, a user's own -coupled_mg_levels_* options taking precedence.
      const std::pair<const char*, const char*> smoother[] = {
          {"-coupled_mg_levels_ksp_type", "richardson"},  {"-coupled_mg_levels_ksp_max_it", "2"},
          {"-coupled_mg_levels_pc_type", "bjacobi"},      {"-coupled_mg_levels_sub_pc_type", "ilu"},
          {"-coupled_mg_levels_sub_pc_factor_levels", "1"}, {"-coupled_mg_levels_sub_pc_factor_shift_type", "nonzero"}};
      for (const auto& [name, value] : smoother) {
        PetscBool given = PETSC_FALSE;
        QS_CHECK(PetscOptionsHasName(nullptr, nullptr, name, &given));
        if (!given) QS_CHECK(PetscOptionsSetValue(nullptr, name, value));
      }
      break;
    }
  }
  QS_CHECK(KSPSetFromOptions(coupled_ksp_));
}

void FlowSolver::configure_coupled_blocks() {
  // The blocks exist once the KSP is set up, and are factorised at the solve: ILU(2) in RCM
  // order, its zero pivots (the fluid continuity rows hold no pressure) shifted, then the
  // sub-options read so a user's -coupled_sub_* still decide.
  QS_CHECK(KSPSetUp(coupled_ksp_));
  PC pc = nullptr;
  QS_CHECK(KSPGetPC(coupled_ksp_, &pc));
  PetscBool block_jacobi = PETSC_FALSE;
  QS_CHECK(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCBJACOBI, &block_jacobi));
  if (!block_jacobi) return;  // a user's -coupled_pc_type
  PetscInt blocks = 0;
  KSP* block_ksps = nullptr;
  QS_CHECK(PCBJacobiGetSubKSP(pc, &blocks, nullptr, &block_ksps));
  for (PetscInt b = 0; b < blocks; ++b) {
    PC block = nullptr;
    QS_CHECK(KSPGetPC(block_ksps[b], &block));
    QS_CHECK(PCSetType(block, PCILU));
    QS_CHECK(PCFactorSetLevels(block, 2));
    QS_CHECK(PCFactorSetMatOrderingType(block, MATORDERINGRCM));
    QS_CHECK(PCFactorSetShiftType(block, MAT_SHIFT_NONZERO));
    QS_CHECK(KSPSetFromOptions(block_ksps[b]));
  }
}

void FlowSolver::coupled_row_begin(const GridIndex& g, PetscInt row) {
  coupled_row_ = MatStencil{g.k(), g.j(), g.i(), row};
  coupled_entries_ = 0;
}

void FlowSolver::coupled_row_add(const GridIndex& at, PetscInt column, double value) {
  if (coupled_entries_ == coupled_row_capacity) throw std::logic_error("FlowSolver: a coupled row with too many entries");
  coupled_columns_[static_cast<std::size_t>(coupled_entries_)] = MatStencil{at.k(), at.j(), at.i(), column};
  coupled_values_[static_cast<std::size_t>(coupled_entries_)] = value;
  ++coupled_entries_;
}

void FlowSolver::coupled_row_end() {
  QS_CHECK(MatSetValuesStencil(coupled_matrix_, 1, &coupled_row_, coupled_entries_, coupled_columns_.data(), coupled_values_.data(),
                               ADD_VALUES));
}

void FlowSolver::assemble_coupled_continuity(double dt, double& continuity_residual, double& solids_residual) {
  const int dim = grid_.dimension(), phases = grid_.phases();
  DM dm = grid_.phase_dm();
  FieldView eps(dm, local_fractions_, true), eps_old(dm, local_old_fractions_, true);
  std::array<std::optional<FieldView>, 3> u;
  for (int a = 0; a < dim; ++a) u[a].emplace(dm, local_velocity_[a], true);
  FieldView rhs(coupled_dm_, coupled_rhs_, false, true);
  int rank = 0;
  QS_CHECK(MPI_Comm_rank(grid_.comm(), &rank));
  // A closed box fixes the pressure only up to a constant, and its continuity equations sum to
  // zero (every face's flux leaves one cell and enters the next; the transients of the fluid and
  // the solids cancel, the fractions adding up to one): the first cell's fluid continuity is
  // implied by the others, and its row holds p' = 0 instead.
  const GridIndex pinned{grid_.first_cell(0), grid_.first_cell(1), grid_.first_cell(2)};
  const bool pin_here = closed_box_ && rank == 0;
  // The imbalances and their scales: this rank's cells, summed over the ranks below.
  double totals[4] = {0, 0, 0, 0};  // fluid imbalance, fluid reference, solids imbalance, solids throughput

  for_each_owned(grid_, [&](const GridIndex& c) {
    if (!grid_.is_cell(c)) {
      // Boundary cells hold the patch's pressure and fractions (apply_boundary_values).
      for (PetscInt row = coupled_pressure(); row < coupled_fraction(phases - 1) + 1; ++row) {
        coupled_row_begin(c, row);
        coupled_row_add(c, row, 1.0);
        coupled_row_end();
        rhs(c, row) = 0.0;
      }
      return;
    }
    const PetscInt P = eps.position(c);
    const double volume = grid_.volume(c);
    for (int m = 0; m < phases; ++m) {
      const double rho = settings_.density[static_cast<std::size_t>(m)];
      // rho (eps - eps^n) V/dt + sum of the outflowing rho eps_upwind u A, with eps_f = 1 - sum
      // of the solids: for the fluid each solid's fraction enters with the opposite sign.
      const PetscInt row = m == 0 ? coupled_pressure() : coupled_fraction(m);
      coupled_row_begin(c, row);
      double imbalance = rho * (eps.at(P, m) - eps_old.at(P, m)) * volume / dt;
      double throughput = 0;
      auto add_fraction = [&](const GridIndex& at, double value) {
        if (m > 0) {
          coupled_row_add(at, coupled_fraction(m), value);
        } else {
          for (int l = 1; l < phases; ++l) coupled_row_add(at, coupled_fraction(l), -value);
        }
      };
      add_fraction(c, rho * volume / dt);
      for_each_face_of_cell(grid_, c, [&](const CellFace& f) {
        const FaceMassFlux flux = face_mass_flux(grid_, settings_.fraction_convection, eps, *u[f.axis], c, P, f, m, rho);
        imbalance += f.side * (flux.upwind + flux.correction);
        throughput += std::abs(flux.upwind);
        // The flux's answer to its face's velocity and to the upwind fraction.
        coupled_row_add(f.face, coupled_velocity(m, f.axis), f.side * rho * flux.eps_upwind * f.area);
        if (flux.velocity != 0.0) add_fraction(flux.outflow ? c : f.neighbour, f.side * rho * flux.velocity * f.area);
      });
      rhs(c, row) = -imbalance;
      if (m == 0) {
        totals[0] += std::abs(imbalance);
        // As the segregated pressure correction's scale: the mass flowing, and a thousandth of
        // the cell's mass per step.
        totals[1] += throughput + 1e-3 * rho * eps.at(P, m) * volume / dt;
        if (pin_here && c.i() == pinned.i() && c.j() == pinned.j() && c.k() == pinned.k()) {
          coupled_entries_ = 0;
          coupled_row_add(c, coupled_pressure(), 1.0);
          rhs(c, row) = 0.0;
        }
      } else {
        totals[2] += std::abs(imbalance);
        totals[3] += throughput + 1e-3 * rho * eps.at(P, m) * volume / dt;
      }
      coupled_row_end();
    }
  });
  double global[4];
  QS_CHECK(MPI_Allreduce(totals, global, 4, MPI_DOUBLE, MPI_SUM, grid_.comm()));
  continuity_reference_ = global[1];
  continuity_residual = global[1] > 0 ? global[0] / global[1] : global[0];
  solids_residual = phases == 1 ? 0.0 : global[3] > 0 ? global[2] / global[3] : global[2];
}

OuterIterationReport FlowSolver::iterate_coupled(FlowState& state, const FlowState& old, const FlowCoefficients& k, Vec solids_stiffness,
                                                 Vec frictional_stiffness, double dt, double damping) {
  if (!settings_.coupled) throw std::logic_error("FlowSolver::iterate_coupled: the solver was built without the coupled system");
  const int dim = grid_.dimension(), phases = grid_.phases();
  DM dm = grid_.phase_dm();
  scatter_iterate(state, old, k);
  QS_CHECK(DMGlobalToLocal(dm, solids_stiffness, INSERT_VALUES, local_stiffness_));
  QS_CHECK(DMGlobalToLocal(grid_.cell_dm(), frictional_stiffness, INSERT_VALUES, local_frictional_stiffness_));

  OuterIterationReport report;
  QS_CHECK(MatZeroEntries(coupled_matrix_));
  QS_CHECK(VecSet(coupled_rhs_, 0.0));
  double residual = 0, scale = 0;
  momentum_weight_ = 0;
  struct Writing {  // the momentum assembly writes into the coupled system only while this lasts
    bool& flag;
    explicit Writing(bool& f) : flag(f) { flag = true; }
    ~Writing() { flag = false; }
  };
  {
    const Writing writing(assembling_coupled_);
    for (int a = 0; a < dim; ++a) {
      assemble_momentum(a, dt);
      // The residual of the current iterate, as iterate() measures it, and its negative as the
      // right-hand side of the momentum rows.
      add_momentum_residual(state.velocity[a], residual, scale);
      FieldView r(dm, momentum_residual_, false);
      FieldView rhs(coupled_dm_, coupled_rhs_, false, true);
      for_each_owned(grid_, [&](const GridIndex& g) {
        for (int m = 0; m < phases; ++m) rhs(g, coupled_velocity(m, a)) = -r(g, m);
      });
    }
  }
  report.momentum_residual = normalised_momentum_residual(residual, scale);
  assemble_coupled_continuity(dt, report.continuity_residual, report.solids_residual);
  QS_CHECK(MatAssemblyBegin(coupled_matrix_, MAT_FINAL_ASSEMBLY));
  QS_CHECK(MatAssemblyEnd(coupled_matrix_, MAT_FINAL_ASSEMBLY));

  QS_CHECK(KSPSetOperators(coupled_ksp_, coupled_matrix_, coupled_matrix_));
  const bool ilu = settings_.coupled_preconditioner == scene::CoupledPreconditioner::ilu;
  if (ilu && !coupled_factorised_) configure_coupled_blocks();
  KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
  // On the LU factorisation (or the multigrid hierarchy) of an earlier iteration while it serves;
  // on a new one when it did not, or when the last solve needed many iterations on it. An
  // incomplete factorisation is made new each time.
  for (bool reusing : {!ilu && coupled_factorised_ && !refactorise_coupled_, false}) {
    QS_CHECK(KSPSetReusePreconditioner(coupled_ksp_, reusing ? PETSC_TRUE : PETSC_FALSE));
    QS_CHECK(VecSet(coupled_correction_, 0.0));
    QS_CHECK(KSPSolve(coupled_ksp_, coupled_rhs_, coupled_correction_));
    QS_CHECK(KSPGetConvergedReason(coupled_ksp_, &reason));
    QS_CHECK(KSPGetIterationNumber(coupled_ksp_, &report.coupled_iterations));
    coupled_factorised_ = true;
    refactorise_coupled_ = report.coupled_iterations > refactorise_after_iterations;
    if (reason >= 0 || !reusing) break;
  }
  if (reason < 0)
    throw NumericalFailure("the coupled solve diverged (KSP reason " + std::to_string(static_cast<int>(reason)) + ")");
  if (damping != 1.0) QS_CHECK(VecScale(coupled_correction_, damping));

  // The corrections, whole: velocities on every face (fixed faces have rows u' = 0), the pressure
  // and the solids' fractions in the cells; a fraction taken below zero is set to zero.
  {
    FieldView x(coupled_dm_, coupled_correction_, false);
    FieldView p(grid_.cell_dm(), state.pressure, false, true);
    FieldView eps(dm, state.fractions, false, true);
    for (int a = 0; a < dim; ++a) {
      FieldView u(dm, state.velocity[a], false, true);
      for_each_owned(grid_, [&](const GridIndex& g) {
        for (int m = 0; m < phases; ++m) u(g, m) += x(g, coupled_velocity(m, a));
      });
    }
    for_each_owned(grid_, [&](const GridIndex& c) {
      if (!grid_.is_cell(c)) return;
      p(c) += x(c, coupled_pressure());
      double solids = 0;
      for (int m = 1; m < phases; ++m) {
        eps(c, m) += x(c, coupled_fraction(m));
        report.largest_fraction_change = std::max(report.largest_fraction_change, std::abs(x(c, coupled_fraction(m))));
        if (eps(c, m) < 0.0) {
          eps(c, m) = 0.0;
          ++report.clipped_fractions;
        }
        solids += eps(c, m);
      }
      eps(c, 0) = 1.0 - solids;
    });
  }
  long clipped = report.clipped_fractions;
  QS_CHECK(MPI_Allreduce(&clipped, &report.clipped_fractions, 1, MPI_LONG, MPI_SUM, grid_.comm()));
  double largest = report.largest_fraction_change;
  QS_CHECK(MPI_Allreduce(&largest, &report.largest_fraction_change, 1, MPI_DOUBLE, MPI_MAX, grid_.comm()));
  apply_boundary_values(state);
  return report;
}

}  // namespace quicksand
