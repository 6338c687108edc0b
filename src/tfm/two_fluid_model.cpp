#include "quicksand/tfm/two_fluid_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <string>

#include "quicksand/fluid/field_view.hpp"
#include "quicksand/format.hpp"
#include "quicksand/fluid/cell_equation.hpp"
#include "quicksand/fluid/cell_face_tvd.hpp"
#include "quicksand/fluid/scene_settings.hpp"
#include "quicksand/numerics/outer_convergence.hpp"
#include "quicksand/fluid/initial_state.hpp"

namespace quicksand::tfm {
namespace {

// Below this solids fraction a cell holds no solids stress: the kinetic-theory and frictional
// closures are not evaluated for a phase that is not there.
constexpr double dilute_fraction = 1e-6;
// The coupled iteration's step converges when, besides the residuals, its last correction moved no
// solid's fraction by more than this many times the tolerance (see advance()).
constexpr double coupled_fraction_change_factor = 10.0;
// Solids fractions this far below zero are round-off, set to zero; further is a failed iterate.
constexpr double negative_fraction_clip = 1e-8;

}  // namespace

TwoFluidModel::TwoFluidModel(MPI_Comm comm, const scene::Scene& scene)
    : scene_(scene),
      phases_(scene),
      physics_(resolve_physics(scene)),
      grid_(comm, scene, phases_.count()),
      flow_(grid_, flow_settings(scene, phases_.densities())),
      state_(grid_),
      old_(grid_),
      coefficients_(grid_) {
  const auto& k = scene.closures;
  if (!physics_.fluid_only) {
    drag_ = closures::make_drag(k.drag.model, k.drag.parameters);
    if (physics_.friction) friction_ = closures::make_friction(k.friction.model, k.friction.parameters);
    if (physics_.kinetic_theory)
      kinetic_theory_ = closures::make_kinetic_theory(k.kinetic_theory.model, k.kinetic_theory.parameters);
    if (physics_.solids_drag) solids_drag_ = closures::make_solids_drag(k.solids_drag.model, k.solids_drag.parameters);
    if (physics_.packing_per_cell) packing_ = closures::make_packing(k.packing.model, k.packing.parameters);
    if (physics_.kinetic_theory || physics_.solids_drag)
      radial_distribution_ = closures::make_radial_distribution(k.radial_distribution.model, k.radial_distribution.parameters);
  }
  QS_CHECK(DMCreateGlobalVector(grid_.cell_dm(), hydrostatic_.out()));
  QS_CHECK(DMCreateGlobalVector(grid_.phase_dm(), solids_stiffness_.out()));
  QS_CHECK(DMCreateGlobalVector(grid_.cell_dm(), frictional_stiffness_.out()));
  QS_CHECK(DMCreateGlobalVector(grid_.phase_dm(), frictional_viscosity_.out()));
  for (int a = 0; a < grid_.dimension(); ++a) QS_CHECK(VecDuplicate(state_.velocity[a], previous_velocity_[a].out()));
  QS_CHECK(DMCreateGlobalVector(grid_.phase_dm(), granular_temperature_.out()));
  transported_theta_ = physics_.kinetic_theory && physics_.granular_temperature == scene::GranularTemperature::pde;
  if (transported_theta_) {
    for (OwnedVec* v : {&old_granular_temperature_, &energy_source_, &energy_rate_, &conductivity_})
      QS_CHECK(DMCreateGlobalVector(grid_.phase_dm(), v->out()));
    for (OwnedVec* v : {&local_theta_, &local_old_theta_, &local_conductivity_}) QS_CHECK(DMCreateLocalVector(grid_.phase_dm(), v->out()));
  }
  for (OwnedVec* v : {&local_stiffness_, &local_fractions_, &local_old_fractions_})
    QS_CHECK(DMCreateLocalVector(grid_.phase_dm(), v->out()));
  for (int a = 0; a < 3; ++a) {
    QS_CHECK(DMCreateLocalVector(grid_.phase_dm(), local_velocity_[a].out()));
    QS_CHECK(DMCreateLocalVector(grid_.phase_dm(), local_response_[a].out()));
  }
  QS_CHECK(DMCreateMatrix(grid_.cell_matrix_dm(), solids_matrix_.out()));
  solids_entries_.emplace(solids_matrix_, grid_.cell_matrix_dm());
  QS_CHECK(DMCreateGlobalVector(grid_.cell_dm(), solids_rhs_.out()));
  QS_CHECK(DMCreateGlobalVector(grid_.cell_dm(), solids_correction_.out()));
  QS_CHECK(DMCreateLocalVector(grid_.cell_dm(), local_solids_correction_.out()));
  QS_CHECK(KSPCreate(comm, solids_ksp_.out()));
  QS_CHECK(KSPSetOptionsPrefix(solids_ksp_, "solids_"));
  QS_CHECK(KSPSetType(solids_ksp_, KSPGMRES));
  PC pc = nullptr;
  QS_CHECK(KSPGetPC(solids_ksp_, &pc));
  QS_CHECK(PCSetType(pc, PCBJACOBI));
  QS_CHECK(KSPSetTolerances(solids_ksp_, scene.numerics.linear_tolerance, 1e-30, PETSC_DEFAULT, 1000));
  QS_CHECK(KSPSetFromOptions(solids_ksp_));
  PetscBool monitor = PETSC_FALSE;
  QS_CHECK(PetscOptionsGetBool(nullptr, nullptr, "-tfm_monitor", &monitor, nullptr));
  monitor_ = monitor == PETSC_TRUE;

  // The start-up state: fractions, hydrostatic pressure, the bed balanced against its weight.
  const InitialState start = initial_state(scene);
  initial_mass_change_ = start.mass_change;
  {
    FieldView eps(grid_.phase_dm(), state_.fractions, false, true);
    FieldView p(grid_.cell_dm(), state_.pressure, false, true);
    FieldView hydrostatic(grid_.cell_dm(), hydrostatic_, false, true);
    for_each_owned(grid_, [&](const GridIndex& g) {
      if (!grid_.is_cell(g)) return;
      const int i = static_cast<int>(g.i() - grid_.first_cell(0)), j = static_cast<int>(g.j() - grid_.first_cell(1)),
                kk = static_cast<int>(g.k() - grid_.first_cell(2));
      const std::size_t c = start.index(i, j, kk);
      eps(g, 0) = start.eps_f[c];
      for (int m = 1; m < phases_.count(); ++m) eps(g, m) = start.eps_s[PhaseTable::solid_entry(m)][c];
      p(g) = start.pressure[c];
      hydrostatic(g) = start.hydrostatic_pressure[c];
    });
  }
  if (transported_theta_) {
    FieldView theta(grid_.phase_dm(), granular_temperature_, false, true);
    for_each_owned(grid_, [&](const GridIndex& g) {
      for (int m = 1; m < phases_.count(); ++m) {
        double start_theta = granular_temperature_floor;
        if (grid_.is_cell(g)) {
          const std::size_t c = start.index(static_cast<int>(g.i() - grid_.first_cell(0)), static_cast<int>(g.j() - grid_.first_cell(1)),
                                            static_cast<int>(g.k() - grid_.first_cell(2)));
          start_theta = std::max(start.theta[PhaseTable::solid_entry(m)][c], granular_temperature_floor);
        }
        theta(g, m) = start_theta;
      }
    });
  }
  flow_.apply_boundary_values(state_);
  update_coefficients();

  if (scene.numerics.coupling == scene::OuterCoupling::anderson) {
    PetscInt size = 0, part = 0;
    QS_CHECK(VecGetLocalSize(state_.pressure, &part));
    size += part;
    QS_CHECK(VecGetLocalSize(state_.fractions, &part));
    size += part;
    for (int a = 0; a < grid_.dimension(); ++a) {
      QS_CHECK(VecGetLocalSize(state_.velocity[a], &part));
      size += part;
    }
    QS_CHECK(VecCreateMPI(comm, size, PETSC_DETERMINE, iterate_.out()));
    QS_CHECK(VecDuplicate(iterate_, swept_.out()));
    QS_CHECK(VecDuplicate(iterate_, weights_.out()));
    QS_CHECK(VecDuplicate(iterate_, previous_swept_.out()));
    anderson_.emplace(iterate_, scene.numerics.anderson_depth);
  }
}

namespace {

// The packed state's pieces in order: the pressure, the fractions, the velocity along each axis.
template <class Visit>
void for_each_piece(const FlowState& state, int dimension, Visit&& visit) {
  visit(state.pressure.get());
  visit(state.fractions.get());
  for (int a = 0; a < dimension; ++a) visit(state.velocity[static_cast<std::size_t>(a)].get());
}

}  // namespace

void TwoFluidModel::pack(const FlowState& state, Vec packed) const {
  PetscScalar* out = nullptr;
  QS_CHECK(VecGetArray(packed, &out));
  PetscInt offset = 0;
  for_each_piece(state, grid_.dimension(), [&](Vec piece) {
    const PetscScalar* in = nullptr;
    PetscInt n = 0;
    QS_CHECK(VecGetLocalSize(piece, &n));
    QS_CHECK(VecGetArrayRead(piece, &in));
    std::copy(in, in + n, out + offset);
    QS_CHECK(VecRestoreArrayRead(piece, &in));
    offset += n;
  });
  QS_CHECK(VecRestoreArray(packed, &out));
}

void TwoFluidModel::unpack(Vec packed, FlowState& state) const {
  const PetscScalar* in = nullptr;
  QS_CHECK(VecGetArrayRead(packed, &in));
  PetscInt offset = 0;
  for_each_piece(state, grid_.dimension(), [&](Vec piece) {
    PetscScalar* out = nullptr;
    PetscInt n = 0;
    QS_CHECK(VecGetLocalSize(piece, &n));
    QS_CHECK(VecGetArray(piece, &out));
    std::copy(in + offset, in + offset + n, out);
    QS_CHECK(VecRestoreArray(piece, &out));
    offset += n;
  });
  QS_CHECK(VecRestoreArrayRead(packed, &in));
}

void TwoFluidModel::weigh_sweep(Vec iterate, Vec swept) {
  // The least-squares norm of Anderson's combination weighs every entry alike, but a pressure
  // changes by kPa where a packed bed's solids velocity changes by um/s: each block (the
  // pressure; per phase, its fraction and its velocity on every axis) is weighed by the inverse
  // of its change in the step's first sweep, so that each counts as much as the others.
  const int phases = grid_.phases();
  const std::size_t blocks = 1 + 2 * static_cast<std::size_t>(phases);
  std::array<double, 1 + 2 * FlowSolver::max_phases> change{}, global{};
  auto block_of = [&](int piece, PetscInt entry) {
    return piece == 0 ? std::size_t{0} : piece == 1 ? 1 + static_cast<std::size_t>(entry % phases)
                                                    : 1 + static_cast<std::size_t>(phases + entry % phases);
  };
  const PetscScalar *x = nullptr, *g = nullptr;
  QS_CHECK(VecGetArrayRead(iterate, &x));
  QS_CHECK(VecGetArrayRead(swept, &g));
  PetscInt offset = 0;
  int piece = 0;
  for_each_piece(state_, grid_.dimension(), [&](Vec part) {
    PetscInt n = 0;
    QS_CHECK(VecGetLocalSize(part, &n));
    for (PetscInt i = 0; i < n; ++i) {
      const double difference = g[offset + i] - x[offset + i];
      change[block_of(piece, i)] += difference * difference;
    }
    offset += n;
    ++piece;
  });
  QS_CHECK(MPI_Allreduce(change.data(), global.data(), static_cast<int>(blocks), MPI_DOUBLE, MPI_SUM, grid_.comm()));
  PetscScalar* w = nullptr;
  QS_CHECK(VecGetArray(weights_, &w));
  offset = 0;
  piece = 0;
  for_each_piece(state_, grid_.dimension(), [&](Vec part) {
    PetscInt n = 0;
    QS_CHECK(VecGetLocalSize(part, &n));
    for (PetscInt i = 0; i < n; ++i) {
      const double norm = std::sqrt(global[block_of(piece, i)]);
      // A block the first sweep left unchanged (a fixed bed's solids) keeps weight one.
      w[offset + i] = norm > 0.0 ? 1.0 / norm : 1.0;
    }
    offset += n;
    ++piece;
  });
  QS_CHECK(VecRestoreArray(weights_, &w));
  QS_CHECK(VecRestoreArrayRead(iterate, &x));
  QS_CHECK(VecRestoreArrayRead(swept, &g));
}

void TwoFluidModel::accelerate(bool first_sweep, bool residual_grew) {
  if (residual_grew && combined_) {
    // The last combination made the residual worse than at the iterate before it (a least-
    // squares fit on differences that round-off or a change of regime has spoiled): it is
    // dropped for the plain sweep it replaced, and the history starts anew.
    unpack(previous_swept_, state_);
    anderson_->restart();
    combined_ = false;
    if (monitor_) QS_CHECK(PetscPrintf(grid_.comm(), "    anderson: the last combination raised the residual; restarted from the sweep before it\n"));
    return;
  }
  pack(state_, swept_);
  QS_CHECK(VecCopy(swept_, previous_swept_));
  if (first_sweep) weigh_sweep(iterate_, swept_);
  QS_CHECK(VecPointwiseMult(iterate_, iterate_, weights_));
  QS_CHECK(VecPointwiseMult(swept_, swept_, weights_));
  anderson_->next(iterate_, swept_);
  combined_ = anderson_->used() > 0;
  if (!combined_) return;  // a plain step: state_ is the sweep's result already
  QS_CHECK(VecPointwiseDivide(swept_, swept_, weights_));
  unpack(swept_, state_);
  flow_.apply_boundary_values(state_);
  const bool admissible = fractions_in_bounds();
  if (monitor_)
    QS_CHECK(PetscPrintf(grid_.comm(), admissible ? "    anderson: %d sweeps combined\n"
                                                  : "    anderson: the combination of %d sweeps left a fraction's bounds; the sweep's own result taken\n",
                         anderson_->used() + 1));
  if (admissible) return;
  // A combination is extrapolation, and may take a fraction past its bounds where the sweep's
  // own clipping kept it in: the sweep's result is the next iterate, and the history starts anew.
  unpack(previous_swept_, state_);
  anderson_->restart();
  combined_ = false;
}

void TwoFluidModel::update_coefficients(const CoefficientRelaxation& relaxation) {
  const int dim = grid_.dimension(), phases = grid_.phases();
  const auto& scene = scene_;
  QS_CHECK(DMGlobalToLocal(grid_.phase_dm(), state_.fractions, INSERT_VALUES, local_fractions_));
  for (int a = 0; a < dim; ++a) QS_CHECK(DMGlobalToLocal(grid_.phase_dm(), state_.velocity[a], INSERT_VALUES, local_velocity_[a]));
  FieldView eps(grid_.phase_dm(), local_fractions_, true);
  std::array<std::optional<FieldView>, 3> u;
  for (int a = 0; a < dim; ++a) u[a].emplace(grid_.phase_dm(), local_velocity_[a], true);
  FieldView viscosity(grid_.phase_dm(), coefficients_.viscosity, false, true);
  FieldView second_viscosity(grid_.phase_dm(), coefficients_.second_viscosity, false, true);
  FieldView beta(grid_.phase_dm(), coefficients_.drag, false, true);
  FieldView p_s(grid_.phase_dm(), coefficients_.solids_pressure, false, true);
  FieldView stiffness(grid_.phase_dm(), solids_stiffness_, false, true);
  FieldView frictional_pressure(grid_.cell_dm(), coefficients_.frictional_pressure, false, true);
  FieldView frictional_stiffness(grid_.cell_dm(), frictional_stiffness_, false, true);
  FieldView theta(grid_.phase_dm(), granular_temperature_, false, true);
  FieldView frictional_viscosity(grid_.phase_dm(), frictional_viscosity_, false, true);
  std::optional<FieldView> energy_source, energy_rate, conductivity;
  if (transported_theta_) {
    energy_source.emplace(grid_.phase_dm(), energy_source_, false, true);
    energy_rate.emplace(grid_.phase_dm(), energy_rate_, false, true);
    conductivity.emplace(grid_.phase_dm(), conductivity_, false, true);
  }
  // The value at the previous iterate moved the fraction w toward the closures' value.
  auto relaxed = [](double previous, double closure_value, double w) { return w < 1.0 ? previous + w * (closure_value - previous) : closure_value; };
  const double rho_f = phases_.fluid().density, mu_f = phases_.fluid().viscosity, bed_eps_star = scene.closures.eps_star;

  // Positions in the phase DM's local vectors, shared by eps and u (one layout): the point's
  // own, and the step to the next point along each axis.
  std::array<PetscInt, 3> step{};
  for (int a = 0; a < dim; ++a) step[a] = eps.step(a);
  // The velocity of phase m at the centre of the cell at position P (grid index g): the mean of
  // its two faces along each axis.
  auto centre_velocity = [&](const GridIndex& g, PetscInt P, int a, int m) {
    return u[a]->contains_along(a, g[a] - 1) ? 0.5 * (u[a]->at(P - step[a], m) + u[a]->at(P, m)) : u[a]->at(P, m);
  };
  // The velocity u_a of phase m at the centre of the cell next to g (at position P) on side
  // `sign` along b. Beyond the box that cell's centre is the mirror image of g's, and its velocity
  // the one the boundary implies, as the momentum equations take it: minus g's where the side
  // holds the phase's tangential velocity at zero (a no-slip wall for it, a velocity inflow),
  // g's own where the gradient is zero (a free-slip wall, a pressure patch). The boundary cells'
  // stored tangential velocities are not kept up to date and are not read.
  auto across_velocity = [&](const GridIndex& g, PetscInt P, int b, int sign, int a, int m) {
    const PetscInt across = g[b] + sign;
    if (grid_.periodic(b) || (across >= grid_.first_cell(b) && across <= grid_.last_cell(b)))
      return centre_velocity(shifted(g, b, sign), P + sign * step[b], a, m);
    const GridIndex face = sign > 0 ? g : shifted(g, b, -1);
    const BoundaryKind kind = grid_.boundary(b, face);
    bool at_rest = kind == BoundaryKind::velocity_inflow;
    if (kind == BoundaryKind::wall) {
      const scene::Patch* patch = grid_.patch(b, face);
      const scene::Walls slip = patch != nullptr ? patch->slip : scene.walls;
      at_rest = (m == 0 ? slip.fluid : slip.solids) == scene::Slip::no_slip;
    }
    const double inner = centre_velocity(g, P, a, m);
    return at_rest ? -inner : inner;
  };
  // The strain-rate tensor D = (grad u + grad u^T)/2 of phase m at the centre of the cell g (at
  // position P): normal rates from the cell's two faces, shear rates by central differences of
  // the cell-centre velocities of the neighbours across.
  auto strain_rate = [&](const GridIndex& g, PetscInt P, int m) {
    Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
    for (int a = 0; a < dim; ++a) {
      D(a, a) = (u[a]->at(P, m) - u[a]->at(P - step[a], m)) / grid_.width(a, g[a]);
      for (int b = 0; b < dim; ++b) {
        if (b == a) continue;
        // dU_a/dx_b, shared half and half between D_ab and D_ba
        const double gradient = (across_velocity(g, P, b, +1, a, m) - across_velocity(g, P, b, -1, a, m)) /
                                (grid_.centre(b, g[b] + 1) - grid_.centre(b, g[b] - 1));
        D(a, b) += 0.5 * gradient;
        D(b, a) += 0.5 * gradient;
      }
    }
    return D;
  };
  // Fixed-size scratch (no allocation per iteration), seen through a span of the solids' count.
  std::array<double, FlowSolver::max_phases> fraction_storage{};
  const std::span<double> solids_fractions(fraction_storage.data(), static_cast<std::size_t>(phases_.solid_count()));
  const std::span<const double> diameters = phases_.solid_diameters();

  std::array<std::optional<FieldView>, FlowSolver::max_solids_pairs> solids_drag;
  for (std::size_t pair = 0; pair < coefficients_.solids_drag.size(); ++pair)
    solids_drag[pair].emplace(grid_.cell_dm(), coefficients_.solids_drag[pair], false, true);

  for_each_owned(grid_, [&](const GridIndex& g) {
    const PetscInt P = eps.position(g);
    const double eps_f = eps.at(P, 0);
    // Each solid's own g0_ll in this cell, evaluated once when first asked for (negative: not yet),
    // and their sum_l eps_l g0_ll likewise (the granular energy's dissipation among several solids).
    std::array<double, FlowSolver::max_phases> own_g0_storage;
    own_g0_storage.fill(-1.0);
    std::optional<double> partners;
    viscosity(g, 0) = fluid_viscosity(eps_f, mu_f);
    second_viscosity(g, 0) = fluid_second_viscosity(eps_f, mu_f);
    theta(g, 0) = 0.0;
    double eps_s_total = 0;
    for (int m = 1; m < phases; ++m) eps_s_total += solids_fractions[PhaseTable::solid_entry(m)] = std::max(eps.at(P, m), 0.0);
    // The packing limit of this cell's mixture (a fine fraction fills the voids of a coarse one).
    const double eps_star = packing_ && eps_s_total > dilute_fraction
                                ? 1.0 - packing_->max_solids_fraction(diameters, solids_fractions, phases_.solid_max_packings())
                                : bed_eps_star;
    // Are the points a strain rate reads (the neighbours on either side along every axis) in the
    // local arrays? (Always, with the DMDA's stencil width of 2; the check keeps it so.)
    bool strain_interior = true;
    for (int b = 0; b < dim; ++b)
      strain_interior = strain_interior && eps.contains_along(b, g[b] - 1) && eps.contains_along(b, g[b] + 1);
    // The first solid's strain rate, which both the friction and its kinetic theory read.
    const Eigen::Matrix3d first_solid_strain =
        strain_interior && phases > 1 && (friction_ || kinetic_theory_) ? strain_rate(g, P, 1) : Eigen::Matrix3d::Zero();
    // Frictional stress of the packed mixture, shared among the phases by volume fraction (MFiX).
    closures::FrictionalStress plastic{0, 0, 0};
    if (friction_ && eps_s_total > dilute_fraction && eps_f < eps_star) {
      // I2D of the mixture from the first solid phase's strain rate (a packed bed moves as one).
      const double i2d = strain_interior ? closures::strain_rate_second_invariant(first_solid_strain) : 0.0;
      plastic = friction_->stress({eps_f, eps_star, phases_.mixture_friction_angle(), i2d});
    }
    frictional_pressure(g) = plastic.p_s;
    // dP/d eps_s of the mixture's frictional pressure, which each solid feels by its share (the
    // coupled iteration linearises P in every solid's fraction with it).
    frictional_stiffness(g) = plastic.dp_s_deps_s;
    p_s(g, 0) = stiffness(g, 0) = 0.0;  // the fluid's slots
    for (int m = 1; m < phases; ++m) {
      const SolidPhase& solid = phases_.solid(m);
      const double eps_m = solids_fractions[PhaseTable::solid_entry(m)];
      double slip_squared = 0;
      for (int a = 0; a < dim; ++a) {
        const double difference = centre_velocity(g, P, a, m) - centre_velocity(g, P, a, 0);
        slip_squared += difference * difference;
      }
      beta(g, m) = eps_m > 0 ? drag_->beta({eps_f, eps_m, std::sqrt(slip_squared), solid.diameter, rho_f, mu_f}) : 0.0;
      const double share = eps_s_total > dilute_fraction ? eps_m / eps_s_total : 0.0;
      p_s(g, m) = share * plastic.p_s;
      frictional_viscosity(g, m) = relaxed(frictional_viscosity(g, m), share * plastic.mu_s, relaxation.frictional_viscosity);
      viscosity(g, m) = frictional_viscosity(g, m);
      // The frictional stress has no bulk part (MFiX: lambda of the Schaeffer model is zero).
      second_viscosity(g, m) = 0.0;
      stiffness(g, m) = share * plastic.dp_s_deps_s;
      // Drag between this solid and the following ones (Syamlal 1987), g0 between the two.
      for (int l = m + 1; l < phases && solids_drag_; ++l) {
        const SolidPhase& other = phases_.solid(l);
        const double eps_l = solids_fractions[PhaseTable::solid_entry(l)];
        double slip_ml = 0;
        for (int a = 0; a < dim; ++a) {
          const double difference = centre_velocity(g, P, a, l) - centre_velocity(g, P, a, m);
          slip_ml += difference * difference;
        }
        double coupling = 0;
        if (eps_m > dilute_fraction && eps_l > dilute_fraction && eps_s_total < 1.0) {
          const double g0 = std::min(radial_distribution_->g0(solids_fractions, diameters, eps_star, PhaseTable::solid_entry(m),
                                                              PhaseTable::solid_entry(l)),
                                     1e6);
          coupling = solids_drag_->coefficient({eps_m, eps_l, solid.density, other.density, solid.diameter, other.diameter, g0,
                                                0.5 * (solid.restitution + other.restitution), std::sqrt(slip_ml)});
        }
        (*solids_drag[FlowCoefficients::pair_index(m, l, phases)])(g) = coupling;
      }
      // The granular temperature's kinetic stress: the algebraic Theta's (at rest, without strain,
      // it vanishes), or the transported one's with the terms of its equation at this iterate.
      const double previous_theta = theta(g, m);
      if (transported_theta_) {
        (*energy_source)(g, m) = (*energy_rate)(g, m) = (*conductivity)(g, m) = 0.0;
      } else {
        theta(g, m) = 0.0;
      }
      if (kinetic_theory_ && eps_m > dilute_fraction && eps_s_total < 1.0) {
        // tr(D) and D:D of the solid's own strain rate, shear included: a sheared bed produces
        // granular temperature as much as a compressed one.
        double tr_D = 0, D_D = 0;
        if (strain_interior) {
          const Eigen::Matrix3d D = m == 1 ? first_solid_strain : strain_rate(g, P, m);
          tr_D = D.trace();
          D_D = D.squaredNorm();
        }
        auto g0_of = [&](int l) {
          double& g0 = own_g0_storage[PhaseTable::solid_entry(l)];
          if (g0 < 0.0)
            g0 = std::min(radial_distribution_->g0(solids_fractions, diameters, eps_star, PhaseTable::solid_entry(l),
                                                   PhaseTable::solid_entry(l)),
                          1e6);
          return g0;
        };
        auto own_g0 = [&] { return g0_of(m); };
        auto collision_partners = [&] {
          if (!partners) {
            partners = 0.0;
            for (int l = 1; l < phases; ++l) {
              const double eps_l = solids_fractions[PhaseTable::solid_entry(l)];
              if (eps_l > dilute_fraction) *partners += eps_l * g0_of(l);
            }
          }
          return *partners;
        };
        if (transported_theta_) {
          // The coefficients at Theta = 1 are P, M, L, G and kappa / sqrt(Theta) (both theories scale so).
          const double g0_mm = own_g0();
          closures::KineticTheoryCoefficients unit =
              kinetic_theory_->coefficients({eps_m, 1.0, solid.diameter, solid.density, solid.restitution, g0_mm});
          // Several solids: m's grains collide with every phase's (sum_l eps_l g0_ll), as MFiX has it.
          if (phases > 2) unit.gamma = closures::mixture_collisional_dissipation(unit.gamma, eps_m, g0_mm, collision_partners());
          const double transported = std::max(previous_theta, granular_temperature_floor), root = std::sqrt(transported);
          p_s(g, m) += unit.p_s * transported;
          viscosity(g, m) += unit.mu_s * root;
          second_viscosity(g, m) = unit.lambda_s * root;
          stiffness(g, m) += 2.0 * unit.p_s * transported / eps_m;  // d(K1 eps^2 Theta)/d eps at fixed Theta and g0
          const closures::GranularEnergySource terms = closures::granular_energy_source(unit, transported, tr_D, D_D, beta(g, m));
          (*energy_source)(g, m) = terms.explicit_source;
          (*energy_rate)(g, m) = terms.implicit_rate;
          (*conductivity)(g, m) = unit.kappa * root;
          continue;
        }
        // A cell at rest with no temperature left to relax keeps Theta = 0 (no g0 needed).
        closures::KineticTheoryState kt{eps_m, 0.0, solid.diameter, solid.density, solid.restitution, 0.0};
        if (D_D > 0 || previous_theta > 0) {
          kt.g0 = own_g0();
          const double local_equilibrium = D_D > 0 ? kinetic_theory_->algebraic_temperature(kt, tr_D, D_D) : 0.0;
          kt.theta = relaxed(previous_theta, local_equilibrium, relaxation.granular_temperature);
        }
        if (kt.theta > 0) {
          theta(g, m) = kt.theta;
          const closures::KineticTheoryCoefficients c = kinetic_theory_->coefficients(kt);
          p_s(g, m) += c.p_s;
          viscosity(g, m) += c.mu_s;
          second_viscosity(g, m) = c.lambda_s;
          // d(K1 eps^2 Theta)/d eps at fixed Theta and g0: 2 p_s/eps
          stiffness(g, m) += 2.0 * c.p_s / eps_m;
        }
      }
    }
  });
}

void TwoFluidModel::solve_cell_equation(const char* what) {
  QS_CHECK(KSPSetOperators(solids_ksp_, solids_matrix_, solids_matrix_));
  QS_CHECK(VecSet(solids_correction_, 0.0));
  QS_CHECK(KSPSolve(solids_ksp_, solids_rhs_, solids_correction_));
  KSPConvergedReason reason;
  QS_CHECK(KSPGetConvergedReason(solids_ksp_, &reason));
  if (reason < 0) throw NumericalFailure(std::string(what) + " diverged");
}

TwoFluidModel::SolidsCorrection TwoFluidModel::correct_solids_fractions(double dt) {
  const int dim = grid_.dimension(), phases = grid_.phases();
  DM pdm = grid_.phase_dm(), cdm = grid_.cell_dm();
  QS_CHECK(DMGlobalToLocal(pdm, state_.fractions, INSERT_VALUES, local_fractions_));
  QS_CHECK(DMGlobalToLocal(pdm, old_.fractions, INSERT_VALUES, local_old_fractions_));
  QS_CHECK(DMGlobalToLocal(pdm, solids_stiffness_, INSERT_VALUES, local_stiffness_));
  for (int a = 0; a < dim; ++a) {
    QS_CHECK(DMGlobalToLocal(pdm, state_.velocity[a], INSERT_VALUES, local_velocity_[a]));
    QS_CHECK(DMGlobalToLocal(pdm, flow_.solids_response(a), INSERT_VALUES, local_response_[a]));
  }
  double residual = 0, throughput = 0, clipped = 0;
  for (int m = 1; m < phases; ++m) {
    const double rho = phases_.density(m);
    {
      FieldView eps(pdm, local_fractions_, true), eps_old(pdm, local_old_fractions_, true), K(pdm, local_stiffness_, true);
      std::array<std::optional<FieldView>, 3> u, e;
      for (int a = 0; a < dim; ++a) {
        u[a].emplace(pdm, local_velocity_[a], true);
        e[a].emplace(pdm, local_response_[a], true);
      }
      FieldView rhs(cdm, solids_rhs_, false, true);
      assemble_cell_equation(grid_, *solids_entries_, rhs, 0.0, [&](const GridIndex& c, CellEquationRow& row) {
        // rho_s (eps_s - eps_s^n) V/dt + sum of the outflowing rho_s eps_s,upwind u_s A = 0, with
        // eps_s = eps_s* + eps' and u_s = u_s* + e K (eps'_c - eps'_nb): a convection-diffusion
        // equation for eps' whose diffusion rho_s eps_s e K A is large where the bed is packed.
        const double volume = grid_.volume(c);
        // Positions in the phase DM's local vectors (all share one layout).
        const PetscInt P = eps.position(c);
        double imbalance = rho * (eps.at(P, m) - eps_old.at(P, m)) * volume / dt;
        double diagonal = rho * volume / dt;
        for_each_face_of_cell(grid_, c, [&](const CellFace& f) {
          const FaceMassFlux flux = face_mass_flux(grid_, scene_.numerics.fraction_convection, eps, *u[f.axis], c, P, f, m, rho);
          imbalance += f.side * (flux.upwind + flux.correction);
          throughput += std::abs(flux.upwind);
          const double stiffness_face = 0.5 * (K.at(P, m) + K.at(flux.across, m));
          const double packing = rho * flux.eps_upwind * e[f.axis]->at(flux.face, m) * stiffness_face * f.area;
          const double outflowing = rho * std::abs(flux.velocity) * f.area;
          diagonal += packing + (flux.outflow ? outflowing : 0.0);
          row.add_neighbour(f, -packing - (flux.outflow ? 0.0 : outflowing));
        });
        row.add_diagonal(diagonal);
        row.add_rhs(-imbalance);
        residual += std::abs(imbalance);  // this rank's cells; summed over the ranks below
        throughput += 1e-3 * rho * eps.at(P, m) * volume / dt;  // as the fluid's continuity scale
        return true;
      });
    }
    solve_cell_equation("the solids volume-fraction correction");
    // Under-relaxed (the scene's solids_fraction factor): the Schaeffer pressure is so stiff that
    // the full linearised correction overshoots near the packing and the iterates cycle.
    QS_CHECK(VecScale(solids_correction_, scene_.numerics.under_relaxation.solids_fraction));
    QS_CHECK(DMGlobalToLocal(cdm, solids_correction_, INSERT_VALUES, local_solids_correction_));
    FieldView correction(cdm, local_solids_correction_, true);
    FieldView K(pdm, local_stiffness_, true);
    {
      // A fraction the correction takes below zero is set to zero, and the solids mass that
      // adds counts in this iteration's residual: an intermediate iterate that overshoots at
      // the edge of a cavity need not fail the step, but a converged one conserves mass to the
      // tolerance, clip included.
      FieldView eps(pdm, state_.fractions, false, true);
      for_each_owned(grid_, [&](const GridIndex& c) {
        if (!grid_.is_cell(c)) return;
        eps(c, m) += correction(c);
        if (eps(c, m) < 0.0) {
          residual += rho * -eps(c, m) * grid_.volume(c) / dt;
          ++clipped;
          eps(c, m) = 0.0;
        }
      });
    }
    for (int a = 0; a < dim; ++a) {
      FieldView u(pdm, state_.velocity[a], false, true);
      FieldView e(pdm, flow_.solids_response(a), false);
      for_each_owned(grid_, [&](const GridIndex& g) {
        const GridIndex next = shifted(g, a, 1);
        if (!correction.contains(next)) return;
        u(g, m) += e(g, m) * 0.5 * (K(g, m) + K(next, m)) * (correction(g) - correction(next));
      });
    }
  }
  // eps_f = 1 - sum of the solids
  {
    FieldView eps(pdm, state_.fractions, false, true);
    for_each_owned(grid_, [&](const GridIndex& c) {
      if (!grid_.is_cell(c)) return;
      double solids = 0;
      for (int m = 1; m < phases; ++m) solids += eps(c, m);
      eps(c, 0) = 1.0 - solids;
    });
  }
  double totals[3] = {residual, throughput, clipped}, global[3];
  QS_CHECK(MPI_Allreduce(totals, global, 3, MPI_DOUBLE, MPI_SUM, grid_.comm()));
  return {global[1] > 0 ? global[0] / global[1] : global[0], static_cast<long>(global[2])};
}

bool TwoFluidModel::fractions_in_bounds(std::string* failure) {
  const int phases = grid_.phases();
  int bad = 0;
  // The first offending fraction on this rank: its phase, cell and value.
  int bad_phase = -1;
  GridIndex bad_cell{0, 0, 0};
  double bad_value = 0;
  {
    FieldView eps(grid_.phase_dm(), state_.fractions, false, true);
    for_each_owned(grid_, [&](const GridIndex& c) {
      if (!grid_.is_cell(c)) return;
      auto note = [&](int phase, double value) {
        if (bad++ == 0) bad_phase = phase, bad_cell = c, bad_value = value;
      };
      bool clipped = false;
      double solids = 0;
      for (int m = 1; m < phases; ++m) {
        const double value = eps(c, m);
        if (!std::isfinite(value) || value < -negative_fraction_clip) note(m, value);
        // Round-off below zero is clipped, and the fluid fraction follows; a real excursion
        // fails the step.
        if (value < 0.0 && value >= -negative_fraction_clip) {
          eps(c, m) = 0.0;
          clipped = true;
        }
        solids += eps(c, m);
      }
      if (clipped) eps(c, 0) = 1.0 - solids;
      const double fluid = eps(c, 0);
      if (!std::isfinite(fluid) || fluid < 0.0 || fluid > 1.0 + 1e-12) note(0, fluid);
    });
  }
  int global = 0;
  QS_CHECK(MPI_Allreduce(&bad, &global, 1, MPI_INT, MPI_SUM, grid_.comm()));
  if (global == 0 || failure == nullptr) return global == 0;
  // The lowest rank with an offender describes it, and every rank gets its words.
  int rank = 0, first = 0;
  QS_CHECK(MPI_Comm_rank(grid_.comm(), &rank));
  const int candidate = bad > 0 ? rank : std::numeric_limits<int>::max();
  QS_CHECK(MPI_Allreduce(&candidate, &first, 1, MPI_INT, MPI_MIN, grid_.comm()));
  std::array<double, 5> description{};  // phase, value, cell index per axis
  if (rank == first) {
    description = {static_cast<double>(bad_phase), bad_value, static_cast<double>(bad_cell[0] - grid_.first_cell(0)),
                   static_cast<double>(bad_cell[1] - grid_.first_cell(1)), static_cast<double>(bad_cell[2] - grid_.first_cell(2))};
  }
  QS_CHECK(MPI_Bcast(description.data(), static_cast<int>(description.size()), MPI_DOUBLE, first, grid_.comm()));
  const int phase = static_cast<int>(description[0]);
  const std::string name = phases_.describe(phase);
  std::string where = "cell (", at = "(";
  for (int a = 0; a < grid_.dimension(); ++a) {
    const auto index = static_cast<PetscInt>(description[static_cast<std::size_t>(2 + a)]);
    where += (a ? ", " : "") + std::to_string(index);
    at += (a ? ", " : "") + formatted("%.6g", grid_.centre(a, index + grid_.first_cell(a)));
  }
  *failure = "a volume fraction left [0, 1]: " + name + " at " + formatted("%.6g", description[1]) + " in " + where + ") at " + at +
             ") m, " + std::to_string(global) + " fraction" + (global == 1 ? "" : "s") + " out of bounds in all";
  return false;
}

// The granular energy equation of each solid m (seed 001 eq. 13; MFiX's form), per interior cell
// c, implicit in Theta over the step, upwind:
//   3/2 rho (eps Theta - eps^n Theta^n) V/dt + 3/2 sum_f F_f Theta_upwind
//     - sum_f kappa_f A_f (Theta_nb - Theta_c) / h_f = (S - R Theta) V,
// F_f the phase's outward mass flux rho eps_upwind u A (the continuity equations' own), kappa_f the
// harmonic mean of the cells' conductivities (none where a side holds no grains), h_f the distance
// between the centres, S and R from closures::granular_energy_source. Through the box's sides no
// conduction (adiabatic walls and patches); a flux in brings grains at the floor's Theta. Every
// off-diagonal entry is an inflow or a conduction, negative, and the diagonal holds the outflows,
// the conduction, R V and the accumulation: the matrix is an M-matrix and Theta stays positive.
// A cell without the phase (eps below dilute_fraction) holds the floor.
TwoFluidModel::GranularEnergySolve TwoFluidModel::solve_granular_energy(double dt, Vec old_fractions, Vec old_theta, double relaxation,
                                                                        bool with_budget) {
  const int dim = grid_.dimension(), phases = grid_.phases();
  DM pdm = grid_.phase_dm(), cdm = grid_.cell_dm();
  QS_CHECK(DMGlobalToLocal(pdm, state_.fractions, INSERT_VALUES, local_fractions_));
  QS_CHECK(DMGlobalToLocal(pdm, old_fractions, INSERT_VALUES, local_old_fractions_));
  QS_CHECK(DMGlobalToLocal(pdm, old_theta, INSERT_VALUES, local_old_theta_));
  QS_CHECK(DMGlobalToLocal(pdm, conductivity_, INSERT_VALUES, local_conductivity_));
  for (int a = 0; a < dim; ++a) QS_CHECK(DMGlobalToLocal(pdm, state_.velocity[a], INSERT_VALUES, local_velocity_[a]));
  constexpr double floor = granular_temperature_floor;
  auto holds_phase = [](double eps_m) { return eps_m > dilute_fraction; };
  double budget[4] = {0, 0, 0, 0};  // accumulation, sources, sinks, outflow (this rank)
  double change[2] = {0, 0};        // largest |change| and largest Theta, of the phase being solved
  double largest_relative = 0;
  for (int m = 1; m < phases; ++m) {
    const double rho = phases_.density(m);
    {
      FieldView eps(pdm, local_fractions_, true), eps_old(pdm, local_old_fractions_, true), theta_old(pdm, local_old_theta_, true);
      FieldView kappa(pdm, local_conductivity_, true), source(pdm, energy_source_, false), rate(pdm, energy_rate_, false);
      std::array<std::optional<FieldView>, 3> u;
      for (int a = 0; a < dim; ++a) u[a].emplace(pdm, local_velocity_[a], true);
      FieldView rhs(cdm, solids_rhs_, false, true);
      assemble_cell_equation(grid_, *solids_entries_, rhs, floor, [&](const GridIndex& c, CellEquationRow& row) {
        const PetscInt P = eps.position(c);
        if (!holds_phase(eps.at(P, m))) return false;
        const double volume = grid_.volume(c);
        double diagonal = 1.5 * rho * eps.at(P, m) * volume / dt + rate(c, m) * volume;
        double right = 1.5 * rho * eps_old.at(P, m) * theta_old.at(P, m) * volume / dt + source(c, m) * volume;
        for_each_face_of_cell(grid_, c, [&](const CellFace& f) {
          const FaceMassFlux flux = face_mass_flux(grid_, scene::Convection::upwind, eps, *u[f.axis], c, P, f, m, rho);
          const double outward = 1.5 * f.side * flux.upwind;
          if (outward > 0.0) diagonal += outward;
          else if (f.beyond) right -= outward * floor;
          else row.add_neighbour(f, outward);
          if (f.beyond) return;
          const double k_c = kappa.at(P, m), k_nb = kappa.at(flux.across, m);
          if (k_c <= 0.0 || k_nb <= 0.0) return;
          const double distance = 0.5 * (grid_.width(f.axis, c[f.axis]) + grid_.width(f.axis, f.neighbour[f.axis]));
          const double conductance = 2.0 * k_c * k_nb / (k_c + k_nb) * f.area / distance;
          diagonal += conductance;
          row.add_neighbour(f, -conductance);
        });
        row.add_diagonal(diagonal);
        row.add_rhs(right);
        return true;
      });
    }
    solve_cell_equation("the granular energy equation's solve");
    change[0] = change[1] = 0;
    {
      FieldView solved(cdm, solids_correction_, false);
      FieldView theta(pdm, granular_temperature_, false, true);
      FieldView eps(pdm, state_.fractions, false), eps_old(pdm, old_fractions, false), theta_old(pdm, old_theta, false);
      FieldView source(pdm, energy_source_, false), rate(pdm, energy_rate_, false);
      for_each_owned(grid_, [&](const GridIndex& c) {
        const double current = theta(c, m);
        const double next = std::max(current + relaxation * (solved(c) - current), floor);
        theta(c, m) = next;
        change[0] = std::max(change[0], std::abs(next - current));
        change[1] = std::max(change[1], next);
        if (!with_budget || !grid_.is_cell(c) || !holds_phase(eps(c, m))) return;
        const double volume = grid_.volume(c);
        budget[0] += 1.5 * rho * (eps(c, m) * next - eps_old(c, m) * theta_old(c, m)) * volume / dt;
        budget[1] += source(c, m) * volume;
        budget[2] += rate(c, m) * next * volume;
      });
    }
    double global[2];
    QS_CHECK(MPI_Allreduce(change, global, 2, MPI_DOUBLE, MPI_MAX, grid_.comm()));
    if (global[1] > 0) largest_relative = std::max(largest_relative, global[0] / global[1]);
    if (!with_budget) continue;
    // The energy carried out of the cells holding the phase, at the new Theta: through the box's
    // sides, and into cells without it (whose rows hold the floor instead of a balance).
    QS_CHECK(DMGlobalToLocal(pdm, granular_temperature_, INSERT_VALUES, local_theta_));
    {
      FieldView eps(pdm, local_fractions_, true), theta(pdm, local_theta_, true);
      std::array<std::optional<FieldView>, 3> u;
      for (int a = 0; a < dim; ++a) u[a].emplace(pdm, local_velocity_[a], true);
      for_each_owned(grid_, [&](const GridIndex& c) {
        const PetscInt P = eps.position(c);
        if (!grid_.is_cell(c) || !holds_phase(eps.at(P, m))) return;
        for_each_face_of_cell(grid_, c, [&](const CellFace& f) {
          const PetscInt across = P + f.side * eps.step(f.axis);
          if (!f.beyond && holds_phase(eps.at(across, m))) return;
          const FaceMassFlux flux = face_mass_flux(grid_, scene::Convection::upwind, eps, *u[f.axis], c, P, f, m, rho);
          const double outward = 1.5 * f.side * flux.upwind;
          budget[3] += outward * (outward > 0.0 ? theta.at(P, m) : f.beyond ? floor : theta.at(across, m));
        });
      });
    }
  }
  GranularEnergySolve result;
  result.largest_change = largest_relative;
  if (with_budget) {
    double global[4];
    QS_CHECK(MPI_Allreduce(budget, global, 4, MPI_DOUBLE, MPI_SUM, grid_.comm()));
    result.budget = {global[0], global[1], global[2], global[3]};
  }
  return result;
}

TwoFluidModel::GranularEnergyBudget TwoFluidModel::step_granular_energy(double dt) {
  if (!transported_theta_) throw std::logic_error("TwoFluidModel::step_granular_energy: the scene's granular temperature is not transported");
  QS_CHECK(VecCopy(granular_temperature_, old_granular_temperature_));
  return solve_granular_energy(dt, state_.fractions, old_granular_temperature_, 1.0, true).budget;
}

std::vector<io::CheckpointVector> TwoFluidModel::checkpoint_vectors() {
  static constexpr std::array<const char*, 3> axis{"x", "y", "z"};
  std::vector<io::CheckpointVector> vectors{{"pressure", state_.pressure}, {"fractions", state_.fractions}};
  for (int a = 0; a < grid_.dimension(); ++a) {
    vectors.push_back({std::string("velocity_") + axis[static_cast<std::size_t>(a)], state_.velocity[a]});
    vectors.push_back({std::string("previous_velocity_") + axis[static_cast<std::size_t>(a)], previous_velocity_[a]});
  }
  if (transported_theta_) vectors.push_back({"granular_temperature", granular_temperature_});
  return vectors;
}

void TwoFluidModel::save(io::CheckpointRecord& record) {
  record.set("previous_dt", previous_dt_);
  flow_.renew_factorisations();
}

void TwoFluidModel::restore(const io::CheckpointRecord& record) {
  previous_dt_ = record.number("previous_dt");
}

StepReport TwoFluidModel::advance(double dt) {
  StepReport report;
  old_.copy_from(state_);
  if (transported_theta_) QS_CHECK(VecCopy(granular_temperature_, old_granular_temperature_));
  if (scene_.numerics.extrapolate_first_iterate && previous_dt_ > 0) {
    // u = u^n + (dt / dt_prev) (u^n - u^(n-1)): a step whose flow changes smoothly starts closer
    // to its answer (the jet benchmark: 9.8 instead of 10.6 outer iterations a step). The ratio
    // is capped so that a step much longer than the last does not extrapolate far. Fractions
    // are not extrapolated (they must stay in bounds), nor the pressure (no gain measured).
    const double ratio = std::min(dt / previous_dt_, 2.0);
    for (int a = 0; a < grid_.dimension(); ++a) {
      QS_CHECK(VecAXPY(state_.velocity[a], ratio, old_.velocity[a]));
      QS_CHECK(VecAXPY(state_.velocity[a], -ratio, previous_velocity_[a]));
    }
    flow_.apply_boundary_values(state_);
  }
  flow_.begin_step();
  const bool solids_move = !physics_.fluid_only;
  const double tolerance = scene_.numerics.tolerance;
  numerics::OuterIteration outer_iteration(scene_.numerics.max_outer_iterations, tolerance);
  if (anderson_) anderson_->restart();
  combined_ = false;
  double previous_worst = 0;
  double previous_distance = 0;
  const bool coupled = scene_.numerics.coupling == scene::OuterCoupling::coupled;
  double damping = 1.0;  // the coupled iteration's fraction of the correction taken
  try {
    for (int outer = 1;; ++outer) {
      report.outer_iterations = outer;
      if (anderson_) pack(state_, iterate_);
      // The solids stress relaxed from the second iteration on: Schaeffer's mu ~ 1/sqrt(I2D), and
      // the algebraic Theta ~ D:D, fed back through the strain rate they produce make the lagged
      // coefficients flip between high and low on alternate iterations where a bed yields or
      // loosens (the outer iteration then stalls with a period-2 residual). The first iteration
      // takes the closures' values at the start-of-step state, so a step and its retry start alike.
      const auto& factors = scene_.numerics.under_relaxation;
      update_coefficients(outer == 1 ? CoefficientRelaxation{}
                                     : CoefficientRelaxation{factors.frictional_viscosity, factors.granular_temperature});
      const OuterIterationReport flow = coupled ? flow_.iterate_coupled(state_, old_, coefficients_, solids_stiffness_, frictional_stiffness_, dt, damping)
                                                : flow_.iterate(state_, old_, coefficients_, dt);
      report.momentum_residual = flow.momentum_residual;
      report.continuity_residual = flow.continuity_residual;
      report.linear_iterations += flow.momentum_iterations + flow.pressure_iterations + flow.coupled_iterations;
      if (coupled) {
        report.solids_residual = flow.solids_residual;
        report.clipped_fractions += flow.clipped_fractions;
      } else if (solids_move) {
        const SolidsCorrection solids = correct_solids_fractions(dt);
        report.solids_residual = solids.residual;
        report.clipped_fractions += solids.clipped_fractions;
        flow_.apply_boundary_values(state_);  // the fractions changed after the flow's own update
      }
      if (monitor_)
        QS_CHECK(PetscPrintf(grid_.comm(), "  outer %d: momentum %.3e continuity %.3e solids %.3e%s\n", outer,
                             report.momentum_residual, report.continuity_residual, report.solids_residual,
                             coupled ? (" largest fraction change " + formatted("%.3e", flow.largest_fraction_change)).c_str() : ""));
      if (!fractions_in_bounds(&report.failure)) {
        report.failure_kind = numerics::StepFailure::fraction_out_of_bounds;
        break;
      }
      // The transported Theta at the new iterate, relaxed as the algebraic one is from the second
      // iteration on; the step waits for its change too (relative to its largest value).
      double theta_change = 0;
      if (transported_theta_) {
        theta_change =
            solve_granular_energy(dt, old_.fractions, old_granular_temperature_, outer == 1 ? 1.0 : factors.granular_temperature, false)
                .largest_change;
        if (monitor_) QS_CHECK(PetscPrintf(grid_.comm(), "    granular temperature: largest change %.3e of its largest value\n", theta_change));
      }
      // The coupled iteration's residuals fall fast where the sweeps' crawl, and its last
      // corrections can still move a fraction by 1e-3 when they pass (the coarse leaking pipe at
      // dt = 1e-3 s): step after step that moved its loose pocket's edge, 0.34 in porosity at 0.1 s
      // against a run at tolerance 1e-6. Its step also waits for the correction's largest
      // fraction change to fall below 10 x tolerance: 0.012 then (anderson's 0.015), for 10.6
      // outer iterations a step instead of 8.5 over the first 45 ms (with 1 x tolerance: 16.1).
      const bool settled = (!coupled || flow.largest_fraction_change < coupled_fraction_change_factor * tolerance) &&
                           theta_change < coupled_fraction_change_factor * tolerance;
      const numerics::OuterIteration::Verdict verdict =
          outer_iteration.judge(outer, {report.momentum_residual, report.continuity_residual, report.solids_residual}, settled);
      if (verdict == numerics::OuterIteration::Verdict::converged) {
        report.converged = true;
        for (int a = 0; a < grid_.dimension(); ++a) QS_CHECK(VecCopy(old_.velocity[a], previous_velocity_[a]));
        previous_dt_ = dt;
        return report;
      }
      if (verdict == numerics::OuterIteration::Verdict::failed) {
        report.failure = outer_iteration.failure();
        report.failure_kind = outer_iteration.failure_kind();
        break;
      }
      const double worst = outer_iteration.worst();
      // The next iterate: the sweep's result, or Anderson's combination of the last sweeps.
      if (anderson_) accelerate(outer == 1, outer > 1 && worst > previous_worst);
      // The coupled iteration is Newton's on the frozen coefficients; where a coefficient or an
      // upwind direction switches between iterates (a bed at its yield, a flux reversing) the full
      // correction can cycle: after an iteration whose worst residual rose, half of it is taken,
      // and the fraction grows back while the residual falls. The distance measured is the worst
      // residual or the fraction change, whichever is further from passing: a cell at a loose
      // pocket's edge can swing its fraction by +-2e-3 on alternate iterations while every
      // residual falls (the coarse leaking pipe at 27 kPa; 10.5 outer iterations a step over its
      // first 20 ms with the residuals alone, 8.9 with both).
      if (coupled) {
        const double distance = std::max(worst / tolerance, flow.largest_fraction_change / (coupled_fraction_change_factor * tolerance));
        if (outer > 1) damping = distance > previous_distance ? std::max(0.5 * damping, 1.0 / 64.0) : std::min(1.0, 1.5 * damping);
        previous_distance = distance;
      }
      previous_worst = worst;
    }
  } catch (const NumericalFailure& failure) {
    report.failure = failure.what();
    report.failure_kind = numerics::StepFailure::residual_grew;  // a linear solve that diverged
  }
  state_.copy_from(old_);
  if (transported_theta_) QS_CHECK(VecCopy(old_granular_temperature_, granular_temperature_));
  return report;
}

void TwoFluidModel::set_patch_pressure(int patch, double pressure) { flow_.set_patch_pressure(patch, pressure, state_); }

double TwoFluidModel::mass(int phase) const {
  const double rho = phases_.density(phase);
  double total = 0;
  {
    FieldView eps(grid_.phase_dm(), state_.fractions, false);
    for_each_owned(grid_, [&](const GridIndex& c) {
      if (grid_.is_cell(c)) total += rho * eps(c, phase) * grid_.volume(c);
    });
  }
  double global = 0;
  QS_CHECK(MPI_Allreduce(&total, &global, 1, MPI_DOUBLE, MPI_SUM, grid_.comm()));
  return global;
}

}  // namespace quicksand::tfm
