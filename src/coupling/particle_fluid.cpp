#include "quicksand/coupling/particle_fluid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "quicksand/closures/registry.hpp"
#include "quicksand/dem/from_scene.hpp"
#include "quicksand/fluid/field_view.hpp"
#include "quicksand/fluid/scene_settings.hpp"
#include "quicksand/fluid/initial_state.hpp"
#include "quicksand/numerics/outer_convergence.hpp"

namespace quicksand::coupling {
namespace {

FlowSettings particle_flow_settings(const scene::Scene& scene) {
  // The solid phase's density does not enter: its velocity is given (the particles'), so its
  // momentum is not solved.
  FlowSettings settings = flow_settings(scene, {scene.fluid.density, scene.solids.front().density});
  settings.solids_fixed = true;
  return settings;
}

MPI_Comm single_rank(MPI_Comm comm) {
  int ranks = 1;
  QS_CHECK(MPI_Comm_size(comm, &ranks));
  if (ranks != 1) throw std::invalid_argument("CFD-DEM runs on one MPI rank (this run has " + std::to_string(ranks) + ")");
  return comm;
}

const scene::Scene& three_dimensional(const scene::Scene& scene) {
  if (scene.domain.dimension != 3) throw std::invalid_argument("CFD-DEM needs a 3D domain (the particles are spheres)");
  if (scene.solids.empty()) throw std::invalid_argument("CFD-DEM needs a solid phase (the particles' material)");
  return scene;
}

}  // namespace

ParticleFluid::ParticleFluid(MPI_Comm comm, const scene::Scene& scene)
    : scene_(three_dimensional(scene)),
      grains_(dem::grain_shape(scene)),
      grid_(single_rank(comm), scene, 2),
      flow_(grid_, particle_flow_settings(scene)),
      state_(grid_),
      old_(grid_),
      coefficients_(grid_),
      layout_(scene.mesh, scene.domain.periodic),
      drag_law_(closures::make_drag(scene.closures.drag.model, scene.closures.drag.parameters)) {
  const std::size_t cells = layout_.cell_count();
  solids_.assign(cells, 0.0);
  drag_.assign(cells, 0.0);
  solid_velocity_.assign(3 * cells, 0.0);
  fluid_fraction_.assign(cells, 1.0);
  fluid_velocity_.assign(3 * cells, 0.0);
  pressure_gradient_.assign(3 * cells, 0.0);
  pressure_.assign(cells, 0.0);
  // A structure with water loads is impervious: the fluid meets it through its loads alone. Left
  // empty where there is none (every sphere in the fluid, its material unread).
  const auto loaded = [](const scene::Structure& structure) { return !structure.upstream_patch.empty(); };
  if (std::any_of(scene.dem.structures.begin(), scene.dem.structures.end(), loaded)) {
    kept_out_materials_.assign(scene.solids.size(), false);
    for (const scene::Structure& structure : scene.dem.structures) kept_out_materials_.push_back(loaded(structure));
  }
  QS_CHECK(DMCreateLocalVector(grid_.cell_dm(), local_pressure_.out()));
  for (int a = 0; a < 3; ++a) QS_CHECK(DMCreateLocalVector(grid_.phase_dm(), local_velocity_[a].out()));
  for (Vec v : {coefficients_.viscosity.get(), coefficients_.second_viscosity.get(), coefficients_.drag.get(),
                coefficients_.solids_pressure.get(), coefficients_.frictional_pressure.get()})
    QS_CHECK(VecSet(v, 0.0));
  // The fluid at rest with its hydrostatic pressure, as the two-fluid model starts.
  const InitialState start = initial_state(scene);
  QS_CHECK(DMCreateGlobalVector(grid_.cell_dm(), hydrostatic_.out()));
  QS_CHECK(VecSet(hydrostatic_, 0.0));
  {
    FieldView p(grid_.cell_dm(), state_.pressure, false, true);
    FieldView hydrostatic(grid_.cell_dm(), hydrostatic_, false, true);
    for (std::size_t c = 0; c < cells; ++c) {
      p(point_of(c)) = start.pressure[c];
      hydrostatic(point_of(c)) = start.hydrostatic_pressure[c];
    }
  }
  write_deposit();
  old_.copy_from(state_);
  update_cell_fields();
}

GridIndex ParticleFluid::point_of(std::size_t cell) const {
  const std::size_t nx = layout_.cells(0), ny = layout_.cells(1);
  const auto i = static_cast<PetscInt>(cell % nx), j = static_cast<PetscInt>((cell / nx) % ny), k = static_cast<PetscInt>(cell / (nx * ny));
  return {i + grid_.first_cell(0), j + grid_.first_cell(1), k + grid_.first_cell(2)};
}

double ParticleFluid::particle_drag(std::size_t i, const ParticleView& particles, const std::array<double, 3>& u, double eps_f) const {
  const double r = particles.spheres.radius[i];
  const double volume = grains_.volume(r);
  const Eigen::Vector3d& v = particles.velocity[i];
  const double slip = std::sqrt((u[0] - v.x()) * (u[0] - v.x()) + (u[1] - v.y()) * (u[1] - v.y()) + (u[2] - v.z()) * (u[2] - v.z()));
  const double eps_s = 1.0 - eps_f;
  const double beta = drag_law_->beta({eps_f, eps_s, slip, 2.0 * r, scene_.fluid.density, scene_.fluid.viscosity});
  return beta * volume / eps_s;
}

std::vector<io::CheckpointVector> ParticleFluid::checkpoint_vectors() {
  return {{"pressure", state_.pressure}, {"fractions", state_.fractions}, {"velocity_x", state_.velocity[0]},
          {"velocity_y", state_.velocity[1]}, {"velocity_z", state_.velocity[2]}};
}

void ParticleFluid::restore() {
  // The saved state is the end of a step: the next deposit's fractions change from it.
  old_.copy_from(state_);
  deposited_ = true;
  update_cell_fields();
}

void ParticleFluid::set_patch_pressure(int patch, double pressure) { flow_.set_patch_pressure(patch, pressure, state_); }

void ParticleFluid::locate(const Spheres& spheres) {
  // With headroom above the mesh, the spheres above it are out of the fluid.
  const double roof = scene_.dem.headroom > 0.0 ? scene_.domain.origin[2] + scene_.domain.length[2] : std::numeric_limits<double>::infinity();
  shares_.update(layout_, spheres, scene_.dem.void_fraction, roof, kept_out_materials_, grains_.is_disc());
  at_particles_stale_ = true;
}

void ParticleFluid::deposit(const ParticleView& particles) {
  const std::size_t cells = layout_.cell_count(), n = particles.size();
  locate(particles.spheres);
  // The solid fraction first: the drag law reads each particle's fluid fraction.
  // Scratch kept between deposits (it grows to the particle count once).
  std::vector<double>& per_particle = particle_scratch_;
  per_particle.resize(n);
  for (std::size_t i = 0; i < n; ++i) per_particle[i] = grains_.volume(particles.spheres.radius[i]);
  std::fill(solids_.begin(), solids_.end(), 0.0);
  shares_.deposit(per_particle, solids_);
  capped_cells_ = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    solids_[c] /= layout_.volume(c);
    if (solids_[c] > 1.0 - least_fluid_fraction()) {
      solids_[c] = 1.0 - least_fluid_fraction();
      ++capped_cells_;
    }
  }
  // K_i at the fluid state gathered to each particle (the fluid fraction of the new deposit).
  std::vector<double>& fluid_fraction = cell_scratch_;
  fluid_fraction.resize(cells);
  for (std::size_t c = 0; c < cells; ++c) fluid_fraction[c] = 1.0 - solids_[c];
  std::vector<double>& drag = particle_drag_;
  drag.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::array<double, 3> u{};
    for (int a = 0; a < 3; ++a)
      u[static_cast<std::size_t>(a)] = shares_.gather(i, std::span<const double>(fluid_velocity_).subspan(static_cast<std::size_t>(a) * cells, cells));
    drag[i] = shares_.in_fluid(i) ? particle_drag(i, particles, u, shares_.gather(i, fluid_fraction)) : 0.0;
  }
  std::fill(drag_.begin(), drag_.end(), 0.0);
  shares_.deposit(drag, drag_);
  // The drag-weighted mean velocity: what makes sum_i K_i (u_f - v_i) = K_cell V (u_f - v_s).
  for (std::size_t a = 0; a < 3; ++a) {
    for (std::size_t i = 0; i < n; ++i) per_particle[i] = drag[i] * particles.velocity[i][static_cast<Eigen::Index>(a)];
    std::span<double> weighted(solid_velocity_.data() + a * cells, cells);
    std::fill(weighted.begin(), weighted.end(), 0.0);
    shares_.deposit(per_particle, weighted);
    for (std::size_t c = 0; c < cells; ++c) weighted[c] = drag_[c] > 0 ? weighted[c] / drag_[c] : 0.0;
  }
  for (std::size_t c = 0; c < cells; ++c) drag_[c] /= layout_.volume(c);
  write_deposit();
  if (!deposited_) {
    // The first deposit: the step starts from it too (no fraction change to carry).
    old_.copy_from(state_);
    deposited_ = true;
  }
}

void ParticleFluid::write_deposit() {
  const std::size_t cells = layout_.cell_count();
  const double mu_f = scene_.fluid.viscosity;
  {
    FieldView eps(grid_.phase_dm(), state_.fractions, false, true);
    FieldView viscosity(grid_.phase_dm(), coefficients_.viscosity, false, true);
    FieldView second_viscosity(grid_.phase_dm(), coefficients_.second_viscosity, false, true);
    FieldView beta(grid_.phase_dm(), coefficients_.drag, false, true);
    for (std::size_t c = 0; c < cells; ++c) {
      const GridIndex g = point_of(c);
      eps(g, 1) = solids_[c];
      eps(g, 0) = 1.0 - solids_[c];
      viscosity(g, 0) = fluid_viscosity(eps(g, 0), mu_f);
      second_viscosity(g, 0) = fluid_second_viscosity(eps(g, 0), mu_f);
      beta(g, 1) = drag_[c];
    }
  }
  // The solid's velocity on each face between two cells: the cells' velocities weighted by
  // their drag (a face between a particle cell and an empty one takes the particles' velocity).
  for (int a = 0; a < 3; ++a) {
    FieldView u(grid_.phase_dm(), state_.velocity[a], false, true);
    // From a cell's natural index to its neighbour's along a.
    const std::size_t stride = a == 0 ? 1 : a == 1 ? layout_.cells(0) : layout_.cells(0) * layout_.cells(1);
    for (std::size_t c = 0; c < cells; ++c) {
      const GridIndex g = point_of(c);
      std::size_t c_next = c + stride;
      if (g[a] == grid_.last_cell(a)) {
        if (!grid_.periodic(a)) continue;  // the face of the box: the boundary conditions hold it
        c_next = c - (layout_.cells(a) - 1) * stride;
      }
      const double k0 = drag_[c], k1 = drag_[c_next];
      const double v0 = solid_velocity_[static_cast<std::size_t>(a) * cells + c], v1 = solid_velocity_[static_cast<std::size_t>(a) * cells + c_next];
      u(g, 1) = k0 + k1 > 0 ? (k0 * v0 + k1 * v1) / (k0 + k1) : 0.0;
    }
  }
  flow_.apply_boundary_values(state_);
}

FluidStepReport ParticleFluid::advance(double dt) {
  FluidStepReport report;
  flow_.begin_step();
  numerics::OuterIteration outer_iteration(scene_.numerics.max_outer_iterations, scene_.numerics.tolerance);
  try {
    for (int outer = 1;; ++outer) {
      report.outer_iterations = outer;
      const OuterIterationReport flow = flow_.iterate(state_, old_, coefficients_, dt);
      flow_.apply_boundary_values(state_);
      report.momentum_residual = flow.momentum_residual;
      report.continuity_residual = flow.continuity_residual;
      report.linear_iterations += flow.momentum_iterations + flow.pressure_iterations;
      const numerics::OuterIteration::Verdict verdict = outer_iteration.judge(outer, {report.momentum_residual, report.continuity_residual});
      if (verdict == numerics::OuterIteration::Verdict::converged) {
        report.converged = true;
        old_.copy_from(state_);
        update_cell_fields();
        return report;
      }
      if (verdict == numerics::OuterIteration::Verdict::failed) {
        report.failure = outer_iteration.failure();
        break;
      }
    }
  } catch (const NumericalFailure& failure) {
    report.failure = failure.what();
  }
  // Back to t_n, the deposit kept: the particles have not moved.
  state_.copy_from(old_);
  write_deposit();
  return report;
}

void ParticleFluid::update_cell_fields() {
  const std::size_t cells = layout_.cell_count();
  DM pdm = grid_.phase_dm(), cdm = grid_.cell_dm();
  QS_CHECK(DMGlobalToLocal(cdm, state_.pressure, INSERT_VALUES, local_pressure_));
  for (int a = 0; a < 3; ++a) QS_CHECK(DMGlobalToLocal(pdm, state_.velocity[a], INSERT_VALUES, local_velocity_[a]));
  FieldView p(cdm, local_pressure_, true);
  FieldView eps(pdm, state_.fractions, false);
  std::array<std::optional<FieldView>, 3> u;
  for (int a = 0; a < 3; ++a) u[static_cast<std::size_t>(a)].emplace(pdm, local_velocity_[a], true);
  for (std::size_t c = 0; c < cells; ++c) {
    const GridIndex g = point_of(c);
    fluid_fraction_[c] = eps(g, 0);
    pressure_[c] = p(g);
    for (int a = 0; a < 3; ++a) {
      const FieldView& ua = *u[static_cast<std::size_t>(a)];
      const std::size_t slot = static_cast<std::size_t>(a) * cells + c;
      fluid_velocity_[slot] = 0.5 * (ua(shifted(g, a, -1), 0) + ua(g, 0));
      // grad p from the cell's faces: the mean of the two face gradients where both faces lie
      // between cells of the fluid (or a pressure patch, whose boundary cell holds its pressure);
      // next to a wall the boundary cell only copies this one, so the inner face's gradient alone.
      double sum = 0;
      int faces = 0;
      for (int sign : {+1, -1}) {
        const GridIndex across = shifted(g, a, sign);
        const bool beyond = !grid_.periodic(a) && (across[a] < grid_.first_cell(a) || across[a] > grid_.last_cell(a));
        if (beyond && grid_.boundary(a, sign > 0 ? g : across) != BoundaryKind::pressure) continue;
        // A pressure patch's boundary cell holds its pressure at the patch, half a cell away.
        const double gap = beyond ? 0.5 * grid_.width(a, g[a]) : grid_.centre_distance(a, sign > 0 ? g[a] : across[a]);
        sum += sign * (p(across) - p(g)) / gap;
        ++faces;
      }
      pressure_gradient_[slot] = faces > 0 ? sum / faces : 0.0;
    }
  }
  at_particles_stale_ = true;
}

void ParticleFluid::forces(const ParticleView& particles, std::span<Eigen::Vector3d> force) {
  const std::size_t cells = layout_.cell_count();
  if (at_particles_stale_ || at_particles_.size() != particles.size()) {
    at_particles_.resize(particles.size());
    for (std::size_t i = 0; i < particles.size(); ++i) {
      std::array<double, 7>& at = at_particles_[i];
      for (std::size_t a = 0; a < 3; ++a) {
        at[a] = shares_.gather(i, std::span<const double>(fluid_velocity_).subspan(a * cells, cells));
        at[3 + a] = shares_.gather(i, std::span<const double>(pressure_gradient_).subspan(a * cells, cells));
      }
      at[6] = shares_.in_fluid(i) ? particle_drag(i, particles, {at[0], at[1], at[2]}, shares_.gather(i, fluid_fraction_)) : 0.0;
    }
    at_particles_stale_ = false;
  }
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (!shares_.in_fluid(i)) {
      // Above the mesh (dem.headroom): the water over the ground, at rest, buoys it.
      const double r = particles.spheres.radius[i];
      for (std::size_t a = 0; a < 3; ++a)
        force[i][static_cast<Eigen::Index>(a)] = -scene_.fluid.density * grains_.volume(r) * scene_.domain.gravity[a];
      continue;
    }
    const std::array<double, 7>& at = at_particles_[i];
    const std::array<double, 3> u{at[0], at[1], at[2]};
    const double K = at[6];
    const double volume = grains_.volume(particles.spheres.radius[i]);
    for (std::size_t a = 0; a < 3; ++a) {
      const auto axis = static_cast<Eigen::Index>(a);
      force[i][axis] = K * (u[a] - particles.velocity[i][axis]) - volume * at[3 + a];
    }
  }
}

double ParticleFluid::pressure(std::size_t cell) const { return pressure_[cell]; }

std::array<double, 3> ParticleFluid::fluid_velocity(std::size_t cell) const {
  const std::size_t cells = layout_.cell_count();
  return {fluid_velocity_[cell], fluid_velocity_[cells + cell], fluid_velocity_[2 * cells + cell]};
}

}  // namespace quicksand::coupling
