// Momentum of every phase and the fluid pressure correction on the staggered grid
// (tfm-numerics.md sections 2, 3 and 6; Patankar 1980, Numerical Heat Transfer and Fluid Flow;
// Syamlal 1998, MFIX Documentation: Numerical Technique).
//
// Face g along axis a lies between cells g and g+1. Its momentum control volume spans from the
// centre of cell g to the centre of cell g+1. Convection is first-order upwind in the matrix
// (bounded), diffusion central; the transient term is written in MFiX's non-conservative form
// (the continuity equation subtracted), so that a_P = sum a_nb + rho eps^n V / dt.
// The phases of one face are coupled only by the drag, at that face: they form one dense block,
// and the whole axis is one block-sparse system, so the drag is fully implicit however stiff.
#include "quicksand/fluid/flow_solver.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>

#include "quicksand/fluid/field_view.hpp"
#include "quicksand/fluid/cell_equation.hpp"
#include "quicksand/fluid/cell_face_tvd.hpp"
#include "quicksand/numerics/limiters.hpp"
#include "quicksand/fluid/initial_state.hpp"

namespace quicksand {
namespace {

constexpr int max_phases = FlowSolver::max_phases;
// Row-major, as PETSc reads a block.
using Block = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, max_phases, max_phases>;
using Column = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, max_phases, 1>;

// Where a phase is (nearly) absent, its momentum equation keeps at least the inertia of this
// fraction: the equation stays regular and its velocity continuous as the phase empties or
// fills a face (switching such faces to a fixed velocity makes the outer iteration cycle).
constexpr double least_fraction = 1e-6;

// A continuity imbalance this small relative to the mass flowing through the cells is round-off.
constexpr double round_off_imbalance = 1e-12;

// The average over a face's control volume, half of each cell (widths w0 and w1): what the
// volume integrals of the transient, gravity, drag and buoyancy terms need, and what keeps a
// packed bed on a graded grid in exact balance with the start-up state.
double to_face(double value0, double value1, double w0, double w1) { return (w0 * value0 + w1 * value1) / (w0 + w1); }

// The inverse of a face's phase-coupling block: closed form for one fluid and one solid (the
// common case, and the cost of a general LU is most of the assembly of a small block), LU otherwise.
Block small_inverse(const Block& block) {
  if (block.rows() == 1) return Block::Constant(1, 1, 1.0 / block(0, 0));
  if (block.rows() == 2) {
    const double determinant = block(0, 0) * block(1, 1) - block(0, 1) * block(1, 0);
    Block inverse(2, 2);
    inverse << block(1, 1) / determinant, -block(0, 1) / determinant, -block(1, 0) / determinant, block(0, 0) / determinant;
    return inverse;
  }
  return block.partialPivLu().inverse();
}

// Harmonic mean of transport coefficients: a face is as conductive as its weaker side.
double harmonic(double a, double b) { return a > 0.0 && b > 0.0 ? 2.0 * a * b / (a + b) : 0.0; }

}  // namespace

FlowState::FlowState(const StaggeredGrid& grid) {
  QS_CHECK(DMCreateGlobalVector(grid.cell_dm(), pressure.out()));
  QS_CHECK(DMCreateGlobalVector(grid.phase_dm(), fractions.out()));
  for (auto& v : velocity) QS_CHECK(DMCreateGlobalVector(grid.phase_dm(), v.out()));
  QS_CHECK(PetscObjectSetName((PetscObject)pressure.get(), "p"));
  QS_CHECK(PetscObjectSetName((PetscObject)fractions.get(), "eps"));
}

void FlowState::copy_from(const FlowState& other) {
  QS_CHECK(VecCopy(other.pressure, pressure));
  QS_CHECK(VecCopy(other.fractions, fractions));
  for (int a = 0; a < 3; ++a) QS_CHECK(VecCopy(other.velocity[a], velocity[a]));
}

FlowCoefficients::FlowCoefficients(const StaggeredGrid& grid) {
  QS_CHECK(DMCreateGlobalVector(grid.phase_dm(), viscosity.out()));
  QS_CHECK(DMCreateGlobalVector(grid.phase_dm(), second_viscosity.out()));
  QS_CHECK(DMCreateGlobalVector(grid.phase_dm(), drag.out()));
  QS_CHECK(DMCreateGlobalVector(grid.phase_dm(), solids_pressure.out()));
  QS_CHECK(DMCreateGlobalVector(grid.cell_dm(), frictional_pressure.out()));
  QS_CHECK(VecSet(frictional_pressure, 0.0));  // a scene without friction never sets it
  const int solids = grid.phases() - 1;
  solids_drag.resize(static_cast<std::size_t>(solids * (solids - 1) / 2));
  for (auto& v : solids_drag) QS_CHECK(DMCreateGlobalVector(grid.cell_dm(), v.out()));
}

std::size_t FlowCoefficients::pair_index(int m, int l, int phases) {
  // Pairs (m, l), 1 <= m < l < phases, row by row.
  const int solids = phases - 1, i = m - 1, j = l - 1;
  return static_cast<std::size_t>(i * solids - i * (i + 1) / 2 + (j - i - 1));
}

FlowSolver::FlowSolver(const StaggeredGrid& grid, FlowSettings settings) : grid_(grid), settings_(std::move(settings)) {
  if (grid.phases() > max_phases) throw std::invalid_argument("at most " + std::to_string(max_phases - 1) + " solid phases");
  for (const auto& patch : grid.scene().patches)
    if (patch.type == scene::PatchType::pressure_inflow || patch.type == scene::PatchType::pressure_outflow) closed_box_ = false;

  QS_CHECK(DMSetMatType(grid.phase_matrix_dm(), MATBAIJ));
  QS_CHECK(DMCreateMatrix(grid.phase_matrix_dm(), momentum_matrix_.out()));
  QS_CHECK(DMCreateMatrix(grid.cell_matrix_dm(), pressure_matrix_.out()));
  QS_CHECK(MatSetOption(momentum_matrix_, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
  momentum_entries_.emplace(momentum_matrix_, grid.phase_matrix_dm());
  pressure_entries_.emplace(pressure_matrix_, grid.cell_matrix_dm());
  QS_CHECK(DMCreateGlobalVector(grid.phase_dm(), momentum_rhs_.out()));
  QS_CHECK(DMCreateGlobalVector(grid.phase_dm(), momentum_residual_.out()));
  QS_CHECK(DMCreateGlobalVector(grid.phase_dm(), momentum_diagonal_.out()));
  QS_CHECK(DMCreateGlobalVector(grid.cell_dm(), pressure_rhs_.out()));
  QS_CHECK(DMCreateGlobalVector(grid.cell_dm(), pressure_correction_.out()));
  for (int a = 0; a < 3; ++a) {
    QS_CHECK(DMCreateGlobalVector(grid.phase_dm(), d_[a].out()));
    QS_CHECK(DMCreateGlobalVector(grid.phase_dm(), solids_response_[a].out()));
    QS_CHECK(DMCreateLocalVector(grid.phase_dm(), local_velocity_[a].out()));
    QS_CHECK(DMCreateLocalVector(grid.phase_dm(), local_old_velocity_[a].out()));
    QS_CHECK(DMCreateLocalVector(grid.phase_dm(), local_d_[a].out()));
    QS_CHECK(DMCreateLocalVector(grid.phase_dm(), local_deferred_[a].out()));
  }
  for (OwnedVec* v : {&local_fractions_, &local_old_fractions_, &local_viscosity_, &local_second_viscosity_, &local_drag_,
                       &local_solids_pressure_})
    QS_CHECK(DMCreateLocalVector(grid.phase_dm(), v->out()));
  QS_CHECK(DMCreateLocalVector(grid.cell_dm(), local_pressure_.out()));
  QS_CHECK(DMCreateLocalVector(grid.cell_dm(), local_frictional_pressure_.out()));
  QS_CHECK(DMCreateLocalVector(grid.cell_dm(), local_pressure_correction_.out()));
  const int solids = grid.phases() - 1;
  local_solids_drag_.resize(static_cast<std::size_t>(solids * (solids - 1) / 2));
  for (auto& v : local_solids_drag_) QS_CHECK(DMCreateLocalVector(grid.cell_dm(), v.out()));

  // Every system has its own options prefix: -momentum_ksp_type, -pressure_pc_type, ...
  QS_CHECK(KSPCreate(grid.comm(), momentum_ksp_.out()));
  QS_CHECK(KSPSetOptionsPrefix(momentum_ksp_, "momentum_"));
  QS_CHECK(KSPSetType(momentum_ksp_, KSPBCGS));
  PC pc = nullptr;
  QS_CHECK(KSPGetPC(momentum_ksp_, &pc));
  QS_CHECK(PCSetType(pc, PCBJACOBI));
  QS_CHECK(KSPSetTolerances(momentum_ksp_, settings_.linear_tolerance, 1e-30, PETSC_DEFAULT, 1000));
  // Start from the current iterate and ask for a reduction of its residual (MFiX's LEQ_TOL),
  // not of |b|: near convergence the outer iterate already satisfies |M u - b| < tol |b|, and a
  // test against |b| would stop the inner solve before it starts.
  QS_CHECK(KSPSetInitialGuessNonzero(momentum_ksp_, PETSC_TRUE));
  QS_CHECK(KSPConvergedDefaultSetUIRNorm(momentum_ksp_));
  QS_CHECK(KSPSetFromOptions(momentum_ksp_));

  QS_CHECK(KSPCreate(grid.comm(), pressure_ksp_.out()));
  QS_CHECK(KSPSetOptionsPrefix(pressure_ksp_, "pressure_"));
  QS_CHECK(KSPSetType(pressure_ksp_, KSPCG));
  QS_CHECK(KSPGetPC(pressure_ksp_, &pc));
  QS_CHECK(PCSetType(pc, PCHYPRE));
  QS_CHECK(PCHYPRESetType(pc, "boomeramg"));
  QS_CHECK(KSPSetTolerances(pressure_ksp_, settings_.linear_tolerance, 1e-30, PETSC_DEFAULT, 1000));
  QS_CHECK(KSPSetFromOptions(pressure_ksp_));

  if (closed_box_) {
    // The constant over the interior cells (boundary cells hold p' = 0 by their identity rows).
    Vec constant = nullptr;
    QS_CHECK(DMCreateGlobalVector(grid.cell_dm(), &constant));
    {
      FieldView view(grid.cell_dm(), constant, false, true);
      for_each_owned(grid, [&](const GridIndex& c) { view(c) = grid.is_cell(c) ? 1.0 : 0.0; });
    }
    QS_CHECK(VecNormalize(constant, nullptr));
    QS_CHECK(MatNullSpaceCreate(grid.comm(), PETSC_FALSE, 1, &constant, &pressure_null_space_));
    QS_CHECK(VecDestroy(&constant));
  }
  if (settings_.coupled) create_coupled_system();
}

FlowSolver::~FlowSolver() {
  if (pressure_null_space_ != nullptr) MatNullSpaceDestroy(&pressure_null_space_);
}

void FlowSolver::set_patch_pressure(int patch, double pressure, FlowState& state) {
  scene::Patch changed = grid_.scene().patches.at(static_cast<std::size_t>(patch));
  changed.pressure = pressure;
  settings_.patch_pressure.at(static_cast<std::size_t>(patch)) = pressure_datum(grid_.scene(), changed);
  apply_boundary_values(state);
}

void FlowSolver::apply_boundary_values(FlowState& state) const {
  const int dim = grid_.dimension(), phases = grid_.phases();
  const auto& scene = grid_.scene();
  FieldView eps(grid_.phase_dm(), state.fractions, false, true);
  FieldView p(grid_.cell_dm(), state.pressure, false, true);
  // Boundary cells take the values of their interior neighbour (zero gradient), except that a
  // pressure patch imposes its pressure and a velocity inflow its fractions.
  for_each_owned(grid_, [&](const GridIndex& g) {
    int outside_axes = 0, axis = -1;
    for (int a = 0; a < dim; ++a)
      if (!grid_.periodic(a) && (g[a] == 0 || g[a] == grid_.points(a) - 1)) {
        ++outside_axes;
        axis = a;
      }
    if (outside_axes != 1) return;  // interior cells, and the corners nobody reads
    const bool low = g[axis] == 0;
    const GridIndex inner = shifted(g, axis, low ? 1 : -1);
    const GridIndex face = low ? g : inner;
    // The interior neighbour is owned by this rank too: a DMDA gives every rank at least as many
    // points along an axis as its stencil width (2), so boundary cell 0 and cell 1 (and n and
    // n+1) never fall on different ranks.
    const int patch_index = grid_.patch_index(axis, face);
    const scene::Patch* patch = patch_index < 0 ? nullptr : &scene.patches[static_cast<std::size_t>(patch_index)];
    for (int m = 0; m < phases; ++m) eps(g, m) = eps(inner, m);
    p(g) = p(inner);
    if (patch != nullptr && (patch->type == scene::PatchType::pressure_inflow || patch->type == scene::PatchType::pressure_outflow)) {
      // p = datum + rho_f g . x on the patch, at the face between this boundary cell and the
      // inner one: the pressure acts where the patch is (the face's momentum control volume is
      // the inner half cell, see assemble_momentum).
      double hydrostatic = 0;
      for (int a = 0; a < dim; ++a) {
        const double x = a == axis ? grid_.centre(a, inner[a]) + (low ? -0.5 : 0.5) * grid_.width(a, inner[a]) : grid_.centre(a, g[a]);
        hydrostatic += settings_.density[0] * settings_.gravity[a] * x;
      }
      p(g) = settings_.patch_pressure.at(static_cast<std::size_t>(patch_index)) + hydrostatic;
    }
    if (patch != nullptr && patch->type == scene::PatchType::velocity_inflow) {
      double solids = 0;
      for (int m = 1; m < phases; ++m) solids += eps(g, m) = patch->eps_s.at(static_cast<std::size_t>(m - 1));
      eps(g, 0) = 1.0 - solids;
    }
  });
  // Fixed faces: walls hold every phase still; an inflow fixes its velocity; a screen holds the solids.
  for (int a = 0; a < dim; ++a) {
    FieldView u(grid_.phase_dm(), state.velocity[a], false, true);
    for_each_owned(grid_, [&](const GridIndex& g) {
      if (!grid_.is_low_boundary_face(a, g) && !grid_.is_high_boundary_face(a, g)) return;
      for (int b = 0; b < dim; ++b)
        if (b != a && (g[b] < grid_.first_cell(b) || g[b] > grid_.last_cell(b))) return;
      const scene::Patch* patch = grid_.patch(a, g);
      const double inward = grid_.is_low_boundary_face(a, g) ? 1.0 : -1.0;
      switch (grid_.boundary(a, g)) {
        case BoundaryKind::wall:
          for (int m = 0; m < phases; ++m) u(g, m) = 0.0;
          break;
        case BoundaryKind::velocity_inflow:
          u(g, 0) = inward * patch->velocity;
          for (int m = 1; m < phases; ++m) u(g, m) = patch->eps_s.at(static_cast<std::size_t>(m - 1)) > 0 ? inward * patch->velocity : 0.0;
          break;
        case BoundaryKind::pressure:
          if (patch->type == scene::PatchType::pressure_inflow && !patch->solids_pass)
            for (int m = 1; m < phases; ++m) u(g, m) = 0.0;
          break;
        case BoundaryKind::interior:
          break;
      }
    });
  }
}

void FlowSolver::assemble_momentum(int a, double dt) {
  const int dim = grid_.dimension(), phases = grid_.phases();
  const auto& scene = grid_.scene();
  // The coupled iteration takes the whole correction: its momentum rows are not relaxed.
  const double relax = settings_.coupled ? 1.0 : settings_.momentum_relaxation;
  DM dm = grid_.phase_dm();
  // Every local vector of the phase DM shares one layout, and every local vector of the cell DM
  // another: a point's position is found once per face and serves all the fields (P0 and P1 for
  // the cells on either side of the face, cell0 and cell1 in the cell DM).
  FieldView eps(dm, local_fractions_, true), eps_old(dm, local_old_fractions_, true);
  FieldView mu(dm, local_viscosity_, true), beta(dm, local_drag_, true), p_s(dm, local_solids_pressure_, true);
  FieldView lambda(dm, local_second_viscosity_, true);
  FieldView p(grid_.cell_dm(), local_pressure_, true), frictional_p(grid_.cell_dm(), local_frictional_pressure_, true);
  std::array<std::optional<FieldView>, 3> u;
  for (int b = 0; b < dim; ++b) u[b].emplace(dm, local_velocity_[b], true);
  FieldView u_old(dm, local_old_velocity_[a], true);
  FieldView rhs(dm, momentum_rhs_, false, true);
  FieldView d(dm, d_[a], false, true);
  FieldView e(dm, solids_response_[a], false, true);
  FieldView& ua = *u[a];
  std::array<std::optional<FieldView>, FlowSolver::max_solids_pairs> solids_drag;
  for (std::size_t pair = 0; pair < local_solids_drag_.size(); ++pair) solids_drag[pair].emplace(grid_.cell_dm(), local_solids_drag_[pair], true);
  std::array<PetscInt, 3> step{};  // phase-DM positions from a point to its neighbour along each axis
  for (int b = 0; b < dim; ++b) step[b] = eps.step(b);
  const PetscInt step_a = step[a];
  const scene::Convection scheme = settings_.convection;
  const bool tvd = scheme != scene::Convection::upwind;
  // Is face index k along axis b one that carries a velocity (a face between two cells, or a
  // face of the box)? Only stencils made of such faces are limited; elsewhere upwind stands.
  auto real_face = [&](int b, PetscInt k) { return grid_.periodic(b) || (k >= 0 && k <= grid_.last_cell(b)); };
  auto face_position = [&](int b, PetscInt k) { return grid_.centre(b, k) + 0.5 * grid_.width(b, k); };

  // The deferred corrections, one per control-volume face: D_b(g) for the face on the +b side of
  // the control volume of face g (along a: the centre of cell g+1; across: the b-face of cells g
  // and g+1). The control volume of g takes -D_b(g) on its +b side and +D_b(g - e_b) on its -b side.
  std::array<std::optional<FieldView>, 3> deferred;
  if (tvd) {
    for (int b = 0; b < dim; ++b) {
      QS_CHECK(VecSet(local_deferred_[b], 0.0));
      deferred[b].emplace(dm, local_deferred_[b], true, true);
    }
    for (PetscInt k = grid_.begin(2) - (dim == 3 ? 1 : 0); k < grid_.end(2); ++k)
      for (PetscInt j = grid_.begin(1) - 1; j < grid_.end(1); ++j)
        for (PetscInt i = grid_.begin(0) - 1; i < grid_.end(0); ++i) {
          const GridIndex g{i, j, k};
          if (!ua.contains(g) || !eps.contains_along(a, g[a] + 1)) continue;
          const PetscInt P0 = eps.position(g), P1 = P0 + step_a;
          const double w0 = grid_.width(a, g[a]), w1 = grid_.width(a, g[a] + 1);
          const double area = grid_.face_area(a, g);
          // The four faces along a around the control-volume face at the centre of cell g+1: their
          // geometry, shared by the phases, where all four are faces the velocity lives on.
          const PetscInt west = g[a];
          bool along_valid = true;
          for (PetscInt q = west - 1; q <= west + 2; ++q) along_valid = along_valid && real_face(a, q) && ua.contains_along(a, q);
          const numerics::FaceStencil along_geometry{0, 0, 0, 0, face_position(a, west - 1), face_position(a, west),
                                                     face_position(a, west + 1), face_position(a, west + 2), grid_.centre(a, west + 1)};
          for (int m = 0; m < phases; ++m) {
            const double rho = settings_.density[static_cast<std::size_t>(m)];
            // Along a: the face at the centre of cell g+1, flux rho eps u A with u the mean of faces g and g+1.
            if (along_valid) {
              numerics::FaceStencil along = along_geometry;
              along.phi_w2 = ua.at(P0 - step_a, m);
              along.phi_w = ua.at(P0, m);
              along.phi_e = ua.at(P1, m);
              along.phi_e2 = ua.at(P1 + step_a, m);
              const double flux = rho * eps.at(P1, m) * 0.5 * (ua.at(P0, m) + ua.at(P1, m)) * area;
              deferred[a]->at(P0, m) = numerics::deferred_correction(scheme, along, flux);
            }
            // Across b: the CV face on the high b-face of cells g and g+1, whose stencil is the
            // velocities u_a at the four cells along b around it.
            for (int b = 0; b < dim; ++b) {
              if (b == a || !eps.contains_along(b, g[b] + 1)) continue;
              const FieldView& ub = *u[b];
              const int third = 3 - a - b;
              const double third_width = dim == 3 ? grid_.width(third, g[third]) : 1.0;
              const double wb = grid_.width(b, g[b]), wb_across = grid_.width(b, g[b] + 1);
              const double eps_b0 = to_face(eps.at(P0, m), eps.at(P0 + step[b], m), wb, wb_across);
              const double eps_b1 = to_face(eps.at(P1, m), eps.at(P1 + step[b], m), wb, wb_across);
              const double flux = rho * (eps_b0 * ub.at(P0, m) * 0.5 * w0 + eps_b1 * ub.at(P1, m) * 0.5 * w1) * third_width;
              deferred[b]->at(P0, m) = cell_face_correction(grid_, scheme, ua, b, g, P0, m, flux);
            }
          }
        }
  }

  // tr(D) = div u of phase m in the interior cell c (at position P), from its faces.
  auto dilatation = [&](const GridIndex& c, PetscInt P, int m) {
    double rate = 0;
    for (int b = 0; b < dim; ++b) rate += (u[b]->at(P, m) - u[b]->at(P - step[b], m)) / grid_.width(b, c[b]);
    return rate;
  };

  // Solid m's share of the solids volume in the cell at position P, eps_m / sum of eps_l (zero in
  // a cell with almost no solids, where the mixture holds no frictional pressure either).
  auto solids_share = [&](PetscInt P, int m) {
    double total = 0;
    for (int l = 1; l < phases; ++l) total += std::max(eps.at(P, l), 0.0);
    return total > least_fraction ? std::max(eps.at(P, m), 0.0) / total : 0.0;
  };

  std::optional<FieldView> coupled_stiffness, coupled_frictional_stiffness;
  if (assembling_coupled_) {
    coupled_stiffness.emplace(dm, local_stiffness_, true);
    coupled_frictional_stiffness.emplace(grid_.cell_dm(), local_frictional_stiffness_, true);
  }
  StencilMatrix::Assembly matrix(*momentum_entries_);
  const double gravity_magnitude = std::sqrt(settings_.gravity[0] * settings_.gravity[0] + settings_.gravity[1] * settings_.gravity[1] +
                                             settings_.gravity[2] * settings_.gravity[2]);
  Block diagonal(phases, phases);
  for_each_owned(grid_, [&](const GridIndex& g) {
    Column b_vector = Column::Zero(phases);
    Column d_rhs = Column::Zero(phases);
    bool solved = grid_.is_cell(g) && (g[a] < grid_.last_cell(a) || grid_.periodic(a));  // an interior face
    bool open_low = false, open_high = false;
    if (!solved && (grid_.is_low_boundary_face(a, g) || grid_.is_high_boundary_face(a, g))) {
      bool tangential_inside = true;
      for (int b = 0; b < dim; ++b)
        if (b != a && (g[b] < grid_.first_cell(b) || g[b] > grid_.last_cell(b))) tangential_inside = false;
      if (tangential_inside && grid_.boundary(a, g) == BoundaryKind::pressure) {
        solved = true;
        open_low = grid_.is_low_boundary_face(a, g);
        open_high = !open_low;
      }
    }
    const PetscInt P0 = eps.position(g), P1 = P0 + step_a;
    const PetscInt out = rhs.position(g);  // in the global vectors rhs, d and e
    if (!solved) {
      // A fixed value: walls, inflows, and the grid points that are not faces at all.
      for (int m = 0; m < phases; ++m) {
        matrix.at(g, StencilMatrix::diagonal_slot, m, m) += 1.0;
        rhs.at(out, m) = ua.at(P0, m);
        d.at(out, m) = 0.0;
        e.at(out, m) = 0.0;
        if (assembling_coupled_) {
          coupled_row_begin(g, coupled_velocity(m, a));
          coupled_row_add(g, coupled_velocity(m, a), 1.0);
          coupled_row_end();
        }
      }
      return;
    }
    const scene::Patch* open_patch = (open_low || open_high) ? grid_.patch(a, g) : nullptr;
    const PetscInt cell0 = p.position(g), cell1 = cell0 + p.step(a);
    // A face on an open side of the box is the patch itself: its boundary cell holds the patch's
    // pressure at the face (apply_boundary_values), and its control volume is the half of the
    // inner cell between the face and that cell's centre. (Over the boundary cell's half as well,
    // the patch's pressure would act half a cell outside the box, and a bed on the patch would
    // carry that half cell's drag too: a Terzaghi onset 1 + dy / (2 h) too high.)
    const double w0 = open_low ? 0.0 : grid_.width(a, g[a]), w1 = open_high ? 0.0 : grid_.width(a, g[a] + 1);
    const double delta = open_low || open_high ? 0.5 * (w0 + w1) : grid_.centre_distance(a, g[a]);
    const double area = grid_.face_area(a, g);
    const double volume = delta * area;
    diagonal.setZero();

    // The control volume's sides across each other axis b (slot 2 b for +b, 2 b + 1 for -b), the
    // same for every phase: their geometry, and whether the box ends there (and how).
    struct Side {
      bool present = false;  // an axis of this problem other than a (the rest is set where it is)
      int axis, sign;
      PetscInt face0, face1, across0, across1;  // positions relative to P0
      double wb, wb_across, third_width, gap;
      bool beyond, wall;
      scene::Slip slip_fluid, slip_solids;
    };
    std::array<Side, 6> sides;
    // Neighbour coefficients a_nb per phase, one slot per direction as above (2 a and 2 a + 1 along
    // a); neighbours beyond the box are not unknowns and enter through the boundary terms instead.
    std::array<bool, 6> used{};
    std::array<std::array<double, max_phases>, 6> neighbour_coefficient;  // the first `phases` entries of the used slots
    auto use_slot = [&](int slot) {
      used[static_cast<std::size_t>(slot)] = true;
      std::fill_n(neighbour_coefficient[static_cast<std::size_t>(slot)].begin(), phases, 0.0);
    };
    if (!open_high) use_slot(2 * a);
    if (!open_low) use_slot(2 * a + 1);
    for (int b = 0; b < dim; ++b) {
      if (b == a) continue;
      const int third = 3 - a - b;  // the remaining axis in 3D
      for (int sign : {+1, -1}) {
        const int slot = 2 * b + (sign > 0 ? 0 : 1);
        Side& s = sides[static_cast<std::size_t>(slot)];
        s.present = true;
        s.axis = b;
        s.sign = sign;
        // The b-face between cells (g, g+sign) along b is b-face index g_b (sign +1) or g_b - 1.
        s.face0 = sign > 0 ? 0 : -step[b];
        s.face1 = s.face0 + step_a;
        s.across0 = sign * step[b];
        s.across1 = s.across0 + step_a;
        s.wb = grid_.width(b, g[b]);
        s.wb_across = grid_.width(b, g[b] + sign);
        s.third_width = dim == 3 ? grid_.width(third, g[third]) : 1.0;
        s.gap = grid_.centre_distance(b, sign > 0 ? g[b] : g[b] - 1);
        const PetscInt across = g[b] + sign;
        s.beyond = !grid_.periodic(b) && (across < grid_.first_cell(b) || across > grid_.last_cell(b));
        s.wall = false;
        if (s.beyond) {
          const GridIndex boundary_face = sign > 0 ? g : shifted(g, b, -1);
          const scene::Patch* patch = grid_.patch(b, boundary_face);
          s.wall = grid_.boundary(b, boundary_face) == BoundaryKind::wall;
          const scene::Walls slip = patch != nullptr ? patch->slip : scene.walls;
          s.slip_fluid = slip.fluid;
          s.slip_solids = slip.solids;
        } else {
          use_slot(slot);
        }
      }
    }
    auto add_neighbour = [&](int slot, int m, double value) {
      neighbour_coefficient[static_cast<std::size_t>(slot)][static_cast<std::size_t>(m)] = value;
    };
    Column a_p = Column::Zero(phases);
    Column share_faces = Column::Zero(phases);  // each solid's share of the face's solids volume
    std::array<bool, max_phases> fixed_row{};

    for (int m = 0; m < phases; ++m) {
      const double rho = settings_.density[static_cast<std::size_t>(m)];
      const double eps_face = to_face(eps.at(P0, m), eps.at(P1, m), w0, w1);
      const double eps_face_old = to_face(eps_old.at(P0, m), eps_old.at(P1, m), w0, w1);
      if (fixed_phase(m) ||
          (m > 0 && open_patch != nullptr && open_patch->type == scene::PatchType::pressure_inflow && !open_patch->solids_pass)) {
        fixed_row[static_cast<std::size_t>(m)] = true;
        diagonal(m, m) = 1.0;
        b_vector(m) = fixed_phase(m) ? ua.at(P0, m) : 0.0;
        continue;
      }
      double sum_nb = 0, correction = 0;
      // The cross terms of the transposed viscous stress, d/dx_b (mu du_b/dx_a) for b != a, from
      // the current iterate on the right-hand side (MFiX's explicit part of tau); the matrix
      // holds div(mu grad u_a) and the transposed normal term. They vanish for a uniform
      // viscosity and a solenoidal field, not where a packed bed's frictional viscosity or a
      // phase's fraction varies.
      double transposed_stress = 0;
      // Along the axis: the control-volume faces are the centres of cells g and g+1.
      {
        const double u_here = ua.at(P0, m);
        const double u_east = 0.5 * (u_here + (open_high ? u_here : ua.at(P1, m)));
        const double u_west = 0.5 * ((open_low ? u_here : ua.at(P0 - step_a, m)) + u_here);
        const double flux_east = rho * eps.at(P1, m) * u_east * area;
        const double flux_west = rho * eps.at(P0, m) * u_west * area;
        // The normal viscous stress is 2 mu du_a/dx_a (grad u and its transpose agree on the
        // diagonal), implicit like the rest of the diffusion along a.
        const double diffusion_east = 2.0 * mu.at(P1, m) * area / w1;
        const double diffusion_west = 2.0 * mu.at(P0, m) * area / w0;
        // An open boundary face has no neighbour beyond it: zero gradient, no coupling.
        if (!open_high) {
          const double coefficient = diffusion_east + std::max(-flux_east, 0.0);
          sum_nb += coefficient;
          add_neighbour(2 * a, m, coefficient);
        }
        if (!open_low) {
          const double coefficient = diffusion_west + std::max(flux_west, 0.0);
          sum_nb += coefficient;
          add_neighbour(2 * a + 1, m, coefficient);
        }
        // TVD by deferred correction: what the limited face value adds to the upwind flux, from
        // the previous iterate, on the right-hand side (the east CV face takes it out of this
        // control volume, the west one brings it in). An open low boundary face has no control
        // volume below it (its west CV face is the boundary cell's centre, zero gradient), and
        // the point below it is not in the local arrays.
        if (tvd) correction += (open_low ? 0.0 : deferred[a]->at(P0 - step_a, m)) - deferred[a]->at(P0, m);
      }
      // Across: for each other axis b, the control volume's faces lie on the b-faces of cells g
      // and g+1, half of each.
      for (int slot = 0; slot < 6; ++slot) {
        const Side& s = sides[static_cast<std::size_t>(slot)];
        if (!s.present) continue;
        const FieldView& ub = *u[s.axis];
        const double u_face0 = ub.at(P0 + s.face0, m), u_face1 = ub.at(P0 + s.face1, m);
        const double eps_b0 = to_face(eps.at(P0, m), eps.at(P0 + s.across0, m), s.wb, s.wb_across);
        const double eps_b1 = to_face(eps.at(P1, m), eps.at(P0 + s.across1, m), s.wb, s.wb_across);
        const double flux = rho * (eps_b0 * u_face0 * 0.5 * w0 + eps_b1 * u_face1 * 0.5 * w1) * s.third_width;
        const double outward_flux = s.sign * flux;
        if (tvd) correction -= s.sign > 0 ? deferred[s.axis]->at(P0, m) : -deferred[s.axis]->at(P0 - step[s.axis], m);
        const double mu0 = mu.at(P0, m), mu1 = mu.at(P1, m);
        if (s.beyond) {
          // The box's side along b: a wall holds a no-slip phase at rest half a cell away; a
          // free-slip wall and an open side leave the gradient zero.
          const scene::Slip phase_slip = m == 0 ? s.slip_fluid : s.slip_solids;
          const double mu_wall = 0.5 * (mu0 + mu1);
          if (s.wall && phase_slip == scene::Slip::no_slip) a_p(m) += mu_wall * delta * s.third_width / (0.5 * s.wb);
          // The transposed stress on the box's side: zero at a wall (u_b = 0 on both faces), the
          // boundary faces' own velocities on an inflow or an open side.
          transposed_stress += s.sign * mu_wall * (u_face1 - u_face0) * s.third_width;
          continue;
        }
        const double mu_edge = harmonic(harmonic(mu0, mu1), harmonic(mu.at(P0 + s.across0, m), mu.at(P0 + s.across1, m)));
        // mu du_b/dx_a on the edge, over the control volume's b-face (delta x third width).
        transposed_stress += s.sign * mu_edge * (u_face1 - u_face0) * s.third_width;
        const double diffusion = mu_edge * delta * s.third_width / s.gap;
        const double coefficient = diffusion + std::max(-outward_flux, 0.0);
        sum_nb += coefficient;
        add_neighbour(slot, m, coefficient);
      }
      // a_P = sum a_nb + rho eps^n V/dt (+ the wall terms above)
      const double transient = rho * std::max(eps_face_old, least_fraction) * volume / dt;
      a_p(m) += sum_nb + transient;
      // b = rho eps^n V u^n/dt + eps rho g V - eps A (p_E - p_W) - A (p_s,E - p_s,W)
      double source = transient * u_old.at(P0, m) + eps_face * rho * settings_.gravity[a] * volume -
                      eps_face * area * (p.at(cell1) - p.at(cell0));
      if (m == 0 && open_patch != nullptr && open_patch->total_pressure) {
        // A total-pressure inflow: the boundary cell holds the upstream total pressure P, and the
        // static pressure at the patch is P - rho s^2 / 2 for the inflowing speed s. Linearised
        // about the current iterate s*: P + rho s*^2 / 2 - rho s* s, whose last part goes to
        // the diagonal (implicit: a lagged one lets the jet's speed oscillate from one iteration
        // to the next, its feedback being of order one where drag is weak).
        const double inward = open_low ? 1.0 : -1.0;
        const double speed = inward * ua.at(P0, m);
        if (speed > 0) {
          a_p(m) += eps_face * area * rho * speed;
          source += inward * eps_face * area * 0.5 * rho * speed * speed;
        }
      }
      if (m > 0) {
        // -grad p_kinetic,m - (eps_m / eps_s) grad P: the frictional pressure P of the mixture
        // pushes each solid by its share of the solids volume (so a layered bed of two mixtures
        // rests: a share that jumps at the layers' interface exerts no force), the kinetic
        // pressure of each solid by its own gradient.
        // The face's share is the ratio of the face fractions, so that a bed whose P carries the
        // mixture's weight, dP = eps_s,face (rho_s - rho_f) g dy, carries each solid's too.
        double solids_face = 0;
        for (int l = 1; l < phases; ++l) solids_face += std::max(to_face(eps.at(P0, l), eps.at(P1, l), w0, w1), 0.0);
        const double share_face = solids_face > least_fraction ? std::max(eps_face, 0.0) / solids_face : 0.0;
        share_faces(m) = share_face;
        const double kinetic0 = p_s.at(P0, m) - solids_share(P0, m) * frictional_p.at(cell0);
        const double kinetic1 = p_s.at(P1, m) - solids_share(P1, m) * frictional_p.at(cell1);
        source -= area * ((kinetic1 - kinetic0) + share_face * (frictional_p.at(cell1) - frictional_p.at(cell0)));
      }
      if (m == 0 && settings_.fluid_body_force) {
        std::array<double, 3> x{};
        for (int b = 0; b < dim; ++b) x[b] = b == a ? grid_.centre(a, g[a]) + 0.5 * w0 : grid_.centre(b, g[b]);
        source += settings_.fluid_body_force(x)[a] * volume;
      }
      // The bulk part of the stress, lambda tr(D) I: its difference across the face, from the
      // current iterate (explicit, as MFiX takes it). Between two interior cells only: an open
      // boundary face has no tr(D) beyond it, and takes the zero gradient.
      double bulk_stress = 0;
      if (!open_low && !open_high)
        bulk_stress = area * (lambda.at(P1, m) * dilatation(shifted(g, a, 1), P1, m) - lambda.at(P0, m) * dilatation(g, P0, m));
      b_vector(m) = source + correction + transposed_stress + bulk_stress;
      d_rhs(m) = eps_face * area;
      // The weight on the face: the scale of the momentum residual of a phase at rest.
      momentum_weight_ += eps_face * rho * gravity_magnitude * volume;
    }
    // Under-relaxation (Patankar): a_P/alpha on the diagonal, (1 - alpha)/alpha a_P u* in b.
    for (int m = 0; m < phases; ++m) {
      if (fixed_row[static_cast<std::size_t>(m)]) continue;
      const double a_relaxed = a_p(m) / relax;
      diagonal(m, m) += a_relaxed;
      b_vector(m) += (a_relaxed - a_p(m)) * ua.at(P0, m);
    }
    // Drag between the fluid and each solid, at this face: +beta V on both diagonals, -beta V off.
    for (int m = 1; m < phases; ++m) {
      const double beta_face = to_face(beta.at(P0, m), beta.at(P1, m), w0, w1) * volume;
      if (beta_face == 0.0) continue;
      const bool fluid_free = !fixed_row[0];
      const bool solid_free = !fixed_row[static_cast<std::size_t>(m)];
      if (fluid_free) {
        diagonal(0, 0) += beta_face;
        if (solid_free) diagonal(0, m) -= beta_face;
        else b_vector(0) += beta_face * ua.at(P0, m);  // a fixed solid's velocity is known
      }
      if (solid_free) {
        diagonal(m, m) += beta_face;
        diagonal(m, 0) -= beta_face;
      }
    }
    // Drag between solids m and l (several solid phases), the same way.
    for (int m = 1; m < phases; ++m)
      for (int l = m + 1; l < phases; ++l) {
        if (fixed_row[static_cast<std::size_t>(m)] || fixed_row[static_cast<std::size_t>(l)]) continue;
        const FieldView& F = *solids_drag[FlowCoefficients::pair_index(m, l, phases)];
        const double coupling = to_face(F.at(cell0), F.at(cell1), w0, w1) * volume;
        diagonal(m, m) += coupling;
        diagonal(l, l) += coupling;
        diagonal(m, l) -= coupling;
        diagonal(l, m) -= coupling;
      }
    // The block row: the phase-coupling block on the diagonal, and each neighbour's coefficient
    // on its block's diagonal (neighbours couple a phase only to itself). Slot s of this loop is
    // the stencil's neighbour slot 1 + s.
    for (int r = 0; r < phases; ++r)
      for (int q = 0; q < phases; ++q) matrix.at(g, StencilMatrix::diagonal_slot, r, q) += diagonal(r, q);
    for (int slot = 0; slot < 6; ++slot) {
      if (!used[static_cast<std::size_t>(slot)]) continue;
      for (int m = 0; m < phases; ++m)
        matrix.at(g, 1 + slot, m, m) -= neighbour_coefficient[static_cast<std::size_t>(slot)][static_cast<std::size_t>(m)];
    }
    for (int m = 0; m < phases; ++m) rhs.at(out, m) = b_vector(m);
    // d = M^-1 (A eps_face): how each phase's velocity answers a unit pressure difference; and
    // how each solid answers a unit difference of its own solids pressure, [M^-1 A e_m]_m.
    // The block is small (phases x phases) and regular: its inverse serves both.
    const Block inverse = small_inverse(diagonal);
    const Column response = inverse * d_rhs;
    for (int m = 0; m < phases; ++m) d.at(out, m) = response(m);
    e.at(out, 0) = 0.0;
    for (int m = 1; m < phases; ++m) e.at(out, m) = fixed_row[static_cast<std::size_t>(m)] ? 0.0 : inverse(m, m) * area;
    if (assembling_coupled_) {
      // The same rows in the coupled system, with the pressure and the solids' own pressure
      // (p_s,m + K_m eps'_m, K from the closures) as unknowns beside the velocities:
      //   M u' + eps A (p'_1 - p'_0) + A (K_1 eps'_1 - K_0 eps'_0) = -(M u - b).
      const GridIndex above = shifted(g, a, 1);
      const FieldView &K = *coupled_stiffness, &K_P = *coupled_frictional_stiffness;
      for (int m = 0; m < phases; ++m) {
        coupled_row_begin(g, coupled_velocity(m, a));
        for (int q = 0; q < phases; ++q)
          if (diagonal(m, q) != 0.0) coupled_row_add(g, coupled_velocity(q, a), diagonal(m, q));
        for (int slot = 0; slot < 6; ++slot) {
          if (!used[static_cast<std::size_t>(slot)]) continue;
          const double coefficient = neighbour_coefficient[static_cast<std::size_t>(slot)][static_cast<std::size_t>(m)];
          if (coefficient == 0.0) continue;
          coupled_row_add(shifted(g, slot / 2, slot % 2 == 0 ? 1 : -1), coupled_velocity(m, a), -coefficient);
        }
        if (!fixed_row[static_cast<std::size_t>(m)]) {
          coupled_row_add(g, coupled_pressure(), -d_rhs(m));
          coupled_row_add(above, coupled_pressure(), d_rhs(m));
          // A (p_s,m(1) - p_s,m(0)) with p_s,m = kinetic_m + share P(eps_s): the kinetic part in
          // the solid's own fraction, the mixture's frictional P in every solid's (K_P: dP/d eps_s;
          // K slot m: share dP/d eps_s plus the kinetic dp/d eps_m).
          if (m > 0) {
            for (int l = 1; l < phases; ++l) {
              double k0 = share_faces(m) * K_P.at(cell0), k1 = share_faces(m) * K_P.at(cell1);
              if (l == m) {
                k0 += K.at(P0, m) - solids_share(P0, m) * K_P.at(cell0);
                k1 += K.at(P1, m) - solids_share(P1, m) * K_P.at(cell1);
              }
              if (k0 != 0.0) coupled_row_add(g, coupled_fraction(l), -area * k0);
              if (k1 != 0.0) coupled_row_add(above, coupled_fraction(l), area * k1);
            }
          }
        }
        coupled_row_end();
      }
    }
  });
  matrix.finish();
}

void FlowSolver::assemble_pressure_correction(double dt) {
  const int dim = grid_.dimension();
  const double rho_f = settings_.density[0];
  DM dm = grid_.phase_dm();
  FieldView eps(dm, local_fractions_, true), eps_old(dm, local_old_fractions_, true);
  std::array<std::optional<FieldView>, 3> u, d;
  for (int a = 0; a < dim; ++a) {
    u[a].emplace(dm, local_velocity_[a], true);
    d[a].emplace(dm, local_d_[a], true);
  }
  FieldView rhs(grid_.cell_dm(), pressure_rhs_, false, true);
  double reference = 0;
  // Boundary cells: p' = 0 (a pressure patch holds its pressure; elsewhere nothing couples), so a
  // face on the box's side drops its column and the matrix stays symmetric.
  assemble_cell_equation(grid_, *pressure_entries_, rhs, 0.0, [&](const GridIndex& c, CellEquationRow& row) {
    // (eps_f - eps_f^n) rho_f V/dt + sum over faces of the outflowing rho_f eps_f,upwind u_f A = 0,
    // with u_f = u_f* + d_f (p'_c - p'_nb) on each face.
    const PetscInt P = eps.position(c);  // in the phase DM's local vectors (one layout)
    double imbalance = rho_f * (eps.at(P) - eps_old.at(P)) * grid_.volume(c) / dt;
    double throughput = 0;
    for_each_face_of_cell(grid_, c, [&](const CellFace& f) {
      const FaceMassFlux flux = face_mass_flux(grid_, settings_.fraction_convection, eps, *u[f.axis], c, P, f, 0, rho_f);
      imbalance += f.side * (flux.upwind + flux.correction);
      throughput += std::abs(flux.upwind);
      const double coefficient = rho_f * flux.eps_upwind * d[f.axis]->at(flux.face) * f.area;
      row.add_diagonal(coefficient);
      row.add_neighbour(f, -coefficient);
    });
    if (row.diagonal() == 0.0) row.add_diagonal(1.0);  // a cell no face's velocity answers: p' = 0
    row.add_rhs(-imbalance);
    // The scale of the imbalance: the mass flowing through the cell, plus a thousandth of the
    // cell's mass per step, so that a fluid at rest (no throughput) converges on round-off too.
    reference += throughput + 1e-3 * rho_f * eps.at(P) * grid_.volume(c) / dt;
    return true;
  });
  QS_CHECK(MPI_Allreduce(&reference, &continuity_reference_, 1, MPI_DOUBLE, MPI_SUM, grid_.comm()));
}

void FlowSolver::correct(FlowState& state) {
  const int dim = grid_.dimension(), phases = grid_.phases();
  QS_CHECK(DMGlobalToLocal(grid_.cell_dm(), pressure_correction_, INSERT_VALUES, local_pressure_correction_));
  FieldView correction(grid_.cell_dm(), local_pressure_correction_, true);
  {
    FieldView p(grid_.cell_dm(), state.pressure, false, true);
    for_each_owned(grid_, [&](const GridIndex& c) {
      if (grid_.is_cell(c)) p(c) += settings_.pressure_relaxation * correction(c);
    });
  }
  for (int a = 0; a < dim; ++a) {
    FieldView u(grid_.phase_dm(), state.velocity[a], false, true);
    FieldView d(grid_.phase_dm(), d_[a], false, false);
    for_each_owned(grid_, [&](const GridIndex& g) {
      // u = u* + d (p'_g - p'_g+1); d is zero on fixed faces.
      const GridIndex next = shifted(g, a, 1);
      if (!correction.contains(next)) return;
      const double difference = correction(g) - correction(next);
      for (int m = 0; m < phases; ++m) u(g, m) += d(g, m) * difference;
    });
  }
}

void FlowSolver::scatter_iterate(const FlowState& state, const FlowState& old, const FlowCoefficients& k) {
  const int dim = grid_.dimension();
  DM dm = grid_.phase_dm();
  auto to_local = [](DM from, Vec global, Vec local) { QS_CHECK(DMGlobalToLocal(from, global, INSERT_VALUES, local)); };
  to_local(dm, state.fractions, local_fractions_);
  to_local(dm, old.fractions, local_old_fractions_);
  to_local(dm, k.viscosity, local_viscosity_);
  to_local(dm, k.second_viscosity, local_second_viscosity_);
  to_local(dm, k.drag, local_drag_);
  for (std::size_t pair = 0; pair < local_solids_drag_.size(); ++pair)
    to_local(grid_.cell_dm(), k.solids_drag[pair], local_solids_drag_[pair]);
  to_local(dm, k.solids_pressure, local_solids_pressure_);
  to_local(grid_.cell_dm(), k.frictional_pressure, local_frictional_pressure_);
  to_local(grid_.cell_dm(), state.pressure, local_pressure_);
  for (int a = 0; a < dim; ++a) {
    to_local(dm, state.velocity[a], local_velocity_[a]);
    to_local(dm, old.velocity[a], local_old_velocity_[a]);
  }
}

void FlowSolver::add_momentum_residual(Vec velocity, double& residual, double& scale) {
  // The residual of the current iterate in this iteration's equations (MFiX's normalisation):
  // sum |M u - b| over sum |diag(M) u|.
  QS_CHECK(MatMult(momentum_matrix_, velocity, momentum_residual_));
  QS_CHECK(VecAXPY(momentum_residual_, -1.0, momentum_rhs_));
  PetscReal norm = 0;
  QS_CHECK(VecNorm(momentum_residual_, NORM_1, &norm));
  residual += norm;
  QS_CHECK(MatGetDiagonal(momentum_matrix_, momentum_diagonal_));
  QS_CHECK(VecPointwiseMult(momentum_diagonal_, momentum_diagonal_, velocity));
  QS_CHECK(VecNorm(momentum_diagonal_, NORM_1, &norm));
  scale += norm;
}

double FlowSolver::normalised_momentum_residual(double residual, double scale) const {
  // sum |M u - b| over sum |diag(M) u| (MFiX), plus the weight of the phases so that a state
  // at rest is measured against the forces it balances.
  double weight = 0;
  QS_CHECK(MPI_Allreduce(&momentum_weight_, &weight, 1, MPI_DOUBLE, MPI_SUM, grid_.comm()));
  scale += weight;
  return scale > 0 ? residual / scale : residual;
}

OuterIterationReport FlowSolver::iterate(FlowState& state, const FlowState& old, const FlowCoefficients& k, double dt) {
  const int dim = grid_.dimension();
  DM dm = grid_.phase_dm();
  scatter_iterate(state, old, k);

  OuterIterationReport report;
  double residual = 0, scale = 0;
  momentum_weight_ = 0;
  for (int a = 0; a < dim; ++a) {
    assemble_momentum(a, dt);
    add_momentum_residual(state.velocity[a], residual, scale);
    QS_CHECK(KSPSetOperators(momentum_ksp_, momentum_matrix_, momentum_matrix_));
    QS_CHECK(KSPSolve(momentum_ksp_, momentum_rhs_, state.velocity[a]));
    KSPConvergedReason reason;
    QS_CHECK(KSPGetConvergedReason(momentum_ksp_, &reason));
    if (reason < 0) throw NumericalFailure("the momentum solve along axis " + std::to_string(a) + " diverged (KSP reason " +
                                           std::to_string(static_cast<int>(reason)) + ")");
    PetscInt iterations = 0;
    QS_CHECK(KSPGetIterationNumber(momentum_ksp_, &iterations));
    report.momentum_iterations += iterations;
  }
  report.momentum_residual = normalised_momentum_residual(residual, scale);

  for (int a = 0; a < dim; ++a) {
    QS_CHECK(DMGlobalToLocal(dm, state.velocity[a], INSERT_VALUES, local_velocity_[a]));
    QS_CHECK(DMGlobalToLocal(dm, d_[a], INSERT_VALUES, local_d_[a]));
  }
  assemble_pressure_correction(dt);
  PetscReal imbalance = 0;
  QS_CHECK(VecNorm(pressure_rhs_, NORM_1, &imbalance));
  report.continuity_residual = continuity_reference_ > 0 ? imbalance / continuity_reference_ : imbalance;
  if (closed_box_) {
    QS_CHECK(MatSetNullSpace(pressure_matrix_, pressure_null_space_));
    QS_CHECK(MatNullSpaceRemove(pressure_null_space_, pressure_rhs_));
  }
  QS_CHECK(KSPSetOperators(pressure_ksp_, pressure_matrix_, pressure_matrix_));
  // Within a step the hierarchy of an earlier iteration usually serves; if it no longer does,
  // the solve is repeated with a fresh one.
  const bool reuse = !rebuild_pressure_preconditioner_;
  rebuild_pressure_preconditioner_ = false;
  KSPConvergedReason reason;
  PetscReal rtol, abstol, dtol;
  PetscInt max_iterations;
  QS_CHECK(KSPGetTolerances(pressure_ksp_, &rtol, &abstol, &dtol, &max_iterations));
  for (bool reusing : {reuse, false}) {
    // A stale hierarchy that needs more than 50 iterations costs more than a new one.
    QS_CHECK(KSPSetTolerances(pressure_ksp_, rtol, abstol, dtol, reusing ? std::min<PetscInt>(50, max_iterations) : max_iterations));
    QS_CHECK(KSPSetReusePreconditioner(pressure_ksp_, reusing ? PETSC_TRUE : PETSC_FALSE));
    QS_CHECK(VecSet(pressure_correction_, 0.0));
    QS_CHECK(KSPSolve(pressure_ksp_, pressure_rhs_, pressure_correction_));
    QS_CHECK(KSPGetConvergedReason(pressure_ksp_, &reason));
    if (reason >= 0 || !reusing) break;
  }
  QS_CHECK(KSPSetTolerances(pressure_ksp_, rtol, abstol, dtol, max_iterations));
  if (reason < 0 && report.continuity_residual < round_off_imbalance) {
    // Nothing was left to correct but round-off (a fluid at rest, say), and CG on a right-hand
    // side of noise broke down (in a closed box, as an indefinite preconditioner): p' = 0.
    QS_CHECK(VecSet(pressure_correction_, 0.0));
    reason = KSP_CONVERGED_ATOL;
  }
  if (reason < 0)
    throw NumericalFailure("the pressure correction diverged (KSP reason " + std::to_string(static_cast<int>(reason)) + ")");
  QS_CHECK(KSPGetIterationNumber(pressure_ksp_, &report.pressure_iterations));
  correct(state);
  apply_boundary_values(state);
  return report;
}

}  // namespace quicksand
