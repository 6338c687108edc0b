#include "quicksand/coupling/cfd_dem.hpp"

#include <stdexcept>
#include <string>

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
  // The particles in the cells from the start: the fluid's state at t = 0, and the run's outputs
  // there, hold the bed (the first step deposits them again, where they still are).
  fluid_.deposit(particle_view());
  sorts_located_ = dem_.statistics().sorts;
}

namespace {

// Per-sphere arrays flattened for the record: vectors as x, y, z of sphere 0 first.
std::vector<double> flat(const std::vector<dem::Vector3>& vectors) {
  std::vector<double> out;
  out.reserve(3 * vectors.size());
  for (const dem::Vector3& v : vectors) out.insert(out.end(), {v.x(), v.y(), v.z()});
  return out;
}
template <class T> std::vector<double> flat(const std::vector<T>& values) { return {values.begin(), values.end()}; }

std::vector<dem::Vector3> vectors_of(const io::CheckpointRecord& record, const std::string& name, std::size_t count) {
  const std::vector<double>& values = record.numbers(name);
  if (values.size() != 3 * count)
    throw std::runtime_error(record.file.string() + ": the checkpoint's " + name + " holds " + std::to_string(values.size()) +
                             " values for " + std::to_string(count) + " spheres");
  std::vector<dem::Vector3> out(count);
  for (std::size_t i = 0; i < count; ++i) out[i] = {values[3 * i], values[3 * i + 1], values[3 * i + 2]};
  return out;
}
template <class T> std::vector<T> values_of(const io::CheckpointRecord& record, const std::string& name, std::size_t count) {
  const std::vector<double>& values = record.numbers(name);
  if (values.size() != count)
    throw std::runtime_error(record.file.string() + ": the checkpoint's " + name + " holds " + std::to_string(values.size()) +
                             " values for " + std::to_string(count) + " spheres");
  std::vector<T> out(count);
  for (std::size_t i = 0; i < count; ++i) out[i] = static_cast<T>(values[i]);
  return out;
}

}  // namespace

void CfdDem::save(io::CheckpointRecord& record) {
  dem_.prepare_checkpoint();
  const dem::Particles& p = dem_.particles();
  record.set("dem.position", flat(p.position));
  record.set("dem.velocity", flat(p.velocity));
  record.set("dem.angular_velocity", flat(p.angular_velocity));
  record.set("dem.force", flat(p.force));
  record.set("dem.torque", flat(p.torque));
  record.set("dem.radius", flat(p.radius));
  record.set("dem.mass", flat(p.mass));
  record.set("dem.inertia", flat(p.inertia));
  record.set("dem.material", flat(p.material));
  record.set("dem.id", flat(p.id));
  const dem::ContactHistory history = dem_.contact_history();
  std::vector<double> pairs, walls;
  for (const auto& c : history.pairs)
    pairs.insert(pairs.end(), {static_cast<double>(c.first), static_cast<double>(c.second), c.spring.x(), c.spring.y(), c.spring.z()});
  for (const auto& c : history.walls)
    walls.insert(walls.end(), {static_cast<double>(c.sphere), static_cast<double>(c.wall), c.spring.x(), c.spring.y(), c.spring.z()});
  record.set("dem.pair_springs", std::move(pairs));
  record.set("dem.wall_springs", std::move(walls));
  std::vector<double> wall_positions;
  for (const dem::PlaneWall& wall : dem_.walls()) wall_positions.push_back(wall.position);
  record.set("dem.wall_positions", std::move(wall_positions));
  record.set("dem.time", dem_.time());
  const dem::DemStatistics& st = dem_.statistics();
  record.set("dem.statistics", std::vector<double>{static_cast<double>(st.steps), static_cast<double>(st.list_builds),
                                                   static_cast<double>(st.sorts), st.neighbour_seconds, st.contact_seconds,
                                                   st.integration_seconds});
  record.set("dem.list_builds", static_cast<double>(dem_.neighbour_list().builds()));
  record.set("dem.removed", static_cast<double>(removed_));
  // The energy budget's sums go on from where they stood (the scene's energy_budget is part of
  // the scene a restart must match, so a checkpoint has them where the run needs them).
  if (dem_.settings().energy_budget) record.set("dem.energy_budget", dem_.budget_state().to_values());
}

dem::Particles CfdDem::saved_particles(const io::CheckpointRecord& record) {
  const std::size_t n = record.numbers("dem.radius").size();
  dem::Particles p;
  p.position = vectors_of(record, "dem.position", n);
  p.velocity = vectors_of(record, "dem.velocity", n);
  p.angular_velocity = vectors_of(record, "dem.angular_velocity", n);
  p.force = vectors_of(record, "dem.force", n);
  p.torque = vectors_of(record, "dem.torque", n);
  p.radius = values_of<double>(record, "dem.radius", n);
  p.mass = values_of<double>(record, "dem.mass", n);
  p.inertia = values_of<double>(record, "dem.inertia", n);
  p.material = values_of<int>(record, "dem.material", n);
  p.id = values_of<std::int64_t>(record, "dem.id", n);
  return p;
}

dem::ContactHistory CfdDem::saved_contacts(const io::CheckpointRecord& record) {
  dem::ContactHistory history;
  const std::vector<double>& pairs = record.numbers("dem.pair_springs");
  const std::vector<double>& walls = record.numbers("dem.wall_springs");
  if (pairs.size() % 5 != 0 || walls.size() % 5 != 0)
    throw std::runtime_error(record.file.string() + ": the checkpoint's contact springs are not this version's");
  for (std::size_t k = 0; k < pairs.size(); k += 5)
    history.pairs.push_back({static_cast<std::int64_t>(pairs[k]), static_cast<std::int64_t>(pairs[k + 1]), {pairs[k + 2], pairs[k + 3], pairs[k + 4]}});
  for (std::size_t k = 0; k < walls.size(); k += 5)
    history.walls.push_back({static_cast<std::int64_t>(walls[k]), static_cast<int>(walls[k + 1]), {walls[k + 2], walls[k + 3], walls[k + 4]}});
  return history;
}

void CfdDem::resume(const io::CheckpointRecord& record) {
  dem::DemEngine::Resume saved;
  saved.time = record.number("dem.time");
  saved.wall_positions = record.numbers("dem.wall_positions");
  const std::vector<double>& st = record.numbers("dem.statistics");
  if (st.size() != 6) throw std::runtime_error(record.file.string() + ": the checkpoint's DEM statistics are not this version's");
  saved.statistics = {static_cast<long>(st[0]), static_cast<long>(st[1]), static_cast<long>(st[2]), st[3], st[4], st[5]};
  saved.list_builds = static_cast<long>(record.number("dem.list_builds"));
  const std::size_t n = dem_.particles().size();
  saved.force = vectors_of(record, "dem.force", n);
  saved.torque = vectors_of(record, "dem.torque", n);
  saved.springs = saved_contacts(record);
  if (dem_.settings().energy_budget) {
    try {
      saved.budget = dem::DemEngine::BudgetState::from_values(record.numbers("dem.energy_budget"));
    } catch (const std::invalid_argument& error) {
      throw std::runtime_error(record.file.string() + ": the checkpoint's DEM energy budget is not this version's (" + error.what() + ")");
    }
  }
  dem_.resume(saved);
  removed_ = static_cast<long>(record.number("dem.removed"));
  fluid_.restore();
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
