#include "quicksand/coupling/cfd_dem.hpp"

namespace quicksand::coupling {

CfdDem::CfdDem(MPI_Comm comm, const scene::Scene& scene, dem::DemSettings settings, dem::Particles particles,
               const dem::ContactHistory& history)
    : fluid_(comm, scene), dem_(std::move(settings), std::move(particles)) {
  for (int a = 0; a < 3; ++a) {
    periodic_[static_cast<std::size_t>(a)] = scene.domain.periodic[static_cast<std::size_t>(a)];
    low_[a] = scene.domain.origin[static_cast<std::size_t>(a)];
    high_[a] = low_[a] + scene.domain.length[static_cast<std::size_t>(a)];
  }
  if (!history.pairs.empty() || !history.walls.empty()) dem_.restore_contact_history(history);
  dem_.set_external_force([this](const dem::Particles& p, std::vector<dem::Vector3>& force) {
    // The fluid's shares of the particles are by index: after a neighbour-list sort has
    // reordered the arrays, the particles are located again.
    if (dem_.statistics().sorts != sorts_located_) {
      fluid_.locate({p.position, p.radius});
      sorts_located_ = dem_.statistics().sorts;
    }
    fluid_force_.resize(p.size());
    fluid_.forces({{p.position, p.radius}, p.velocity}, fluid_force_);
    for (std::size_t i = 0; i < p.size(); ++i) force[i] += fluid_force_[i];
  });
}

ParticleView CfdDem::particle_view() const {
  const dem::Particles& p = dem_.particles();
  return {{p.position, p.radius}, p.velocity};
}

FluidStepReport CfdDem::advance(long dem_steps, bool measure) {
  fluid_.deposit(particle_view());
  sorts_located_ = dem_.statistics().sorts;
  const FluidStepReport report = fluid_.advance(static_cast<double>(dem_steps) * dem_.time_step());
  if (!report.converged) return report;
  if (measure && dem_steps > 0) {
    dem_.run(dem_steps - 1);
    dem_.measure_next_forces();
    dem_.step();
  } else {
    dem_.run(dem_steps);
  }
  const dem::Particles& p = dem_.particles();
  std::vector<bool> outside(p.size(), false);
  bool any = false;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int a = 0; a < 3; ++a)
      if (!periodic_[static_cast<std::size_t>(a)] && (p.position[i][a] < low_[a] || p.position[i][a] > high_[a])) outside[i] = any = true;
  if (any) removed_ += static_cast<long>(dem_.remove_spheres(outside));
  return report;
}

}  // namespace quicksand::coupling
