#include "quicksand/coupling/cfd_dem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace quicksand::coupling {

CfdDem::CfdDem(MPI_Comm comm, const scene::Scene& scene, dem::DemSettings settings, dem::Particles particles,
               const dem::ContactHistory& history, std::vector<dem::Clump> clumps)
    : fluid_(comm, scene), dem_(std::move(settings), std::move(particles), std::move(clumps)), scene_(scene) {
  for (int a = 0; a < 3; ++a) {
    periodic_[static_cast<std::size_t>(a)] = scene.domain.periodic[static_cast<std::size_t>(a)];
    low_[a] = scene.domain.origin[static_cast<std::size_t>(a)];
    high_[a] = low_[a] + scene.domain.length[static_cast<std::size_t>(a)] + (a == 2 ? scene.dem.headroom : 0.0);
  }
  if (!history.pairs.empty() || !history.walls.empty()) dem_.restore_contact_history(history);
  dem_.set_external_force([this](const dem::Particles& p, std::vector<dem::Vector3>& force) {
    // The fluid's shares of the particles are by index: after a neighbour-list sort has
    // reordered the arrays, the particles are located again.
    if (dem_.statistics().sorts != sorts_located_) {
      fluid_.locate({p.position, p.radius, p.material});
      sorts_located_ = dem_.statistics().sorts;
    }
    fluid_force_.resize(p.size());
    fluid_.forces({{p.position, p.radius, p.material}, p.velocity}, fluid_force_);
    if (loaded_structures_.empty()) {
      for (std::size_t i = 0; i < p.size(); ++i) force[i] += fluid_force_[i];
      return;
    }
    // A structure with water loads takes the water's action through them alone (not the still
    // water's buoyancy that the fluid gives the spheres above the mesh).
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto loaded = std::find_if(loaded_structures_.begin(), loaded_structures_.end(),
                                       [&](const LoadedStructure& l) { return l.material == p.material[i]; });
      force[i] += loaded == loaded_structures_.end() ? fluid_force_[i]
                                                     : loaded->load_of_shell[static_cast<std::size_t>(p.id[i] - loaded->first_id)];
    }
  });
  for (std::size_t s = 0; s < scene.dem.structures.size(); ++s) {
    if (scene.dem.structures[s].upstream_patch.empty()) continue;
    LoadedStructure loaded;
    loaded.structure = s;
    loaded.shell = dem::box_shell(scene.dem.structures[s]);
    loaded.material = static_cast<int>(scene.solids.size() + s);
    const dem::Particles& p = dem_.particles();
    std::size_t members = 0;
    loaded.first_id = std::numeric_limits<std::int64_t>::max();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.material[i] == loaded.material) {
        loaded.first_id = std::min(loaded.first_id, p.id[i]);
        ++members;
      }
    if (members != loaded.shell.centres.size())
      throw std::invalid_argument("structure \"" + scene.dem.structures[s].name + "\" has " + std::to_string(members) +
                                  " spheres among the particles, and its shell " + std::to_string(loaded.shell.centres.size()));
    loaded.member_of_shell.resize(members);
    loaded.load_of_shell.assign(members, dem::Vector3::Zero());
    loaded_structures_.push_back(std::move(loaded));
  }
  update_structure_loads();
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

// The values of `name`, which must hold `per` for each of `count` things (`what`).
const std::vector<double>& sized(const io::CheckpointRecord& record, const std::string& name, std::size_t per, std::size_t count,
                                 const std::string& what) {
  const std::vector<double>& values = record.numbers(name);
  if (values.size() != per * count)
    throw std::runtime_error(record.file.string() + ": the checkpoint's " + name + " holds " + std::to_string(values.size()) +
                             " values for " + std::to_string(count) + " " + what + " (" + std::to_string(per) + " each)");
  return values;
}
dem::Vector3 vector_at(const std::vector<double>& values, std::size_t k) { return {values[3 * k], values[3 * k + 1], values[3 * k + 2]}; }

// A count or an index as the record holds it: a whole number in [low, high).
std::size_t whole_number(const io::CheckpointRecord& record, const std::string& name, double value, double low, double high,
                         const std::string& what) {
  if (!(value >= low && value < high && value == std::floor(value))) {
    std::ostringstream text;
    text.precision(17);
    text << value;
    throw std::runtime_error(record.file.string() + ": the checkpoint's " + name + " holds " + text.str() + " as " + what);
  }
  return static_cast<std::size_t>(value);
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
  // The clumps whole, as the engine resumes them (the datasets are listed in cfd_dem.hpp); none
  // written without clumps, as a checkpoint of a run without them always was.
  const std::vector<dem::ClumpState>& clumps = dem_.clumps();
  if (clumps.empty()) return;
  std::vector<double> member_count, members, body_offsets, offsets, images, mass, member_mass, moments, orientation, position,
      velocity, angular_momentum, force, torque, member_mass_moment;
  const auto add = [](std::vector<double>& out, const dem::Vector3& v) { out.insert(out.end(), {v.x(), v.y(), v.z()}); };
  for (const dem::ClumpState& c : clumps) {
    member_count.push_back(static_cast<double>(c.members.size()));
    for (std::size_t k = 0; k < c.members.size(); ++k) {
      members.push_back(static_cast<double>(c.members[k]));
      add(body_offsets, c.body_offsets[k]);
      add(offsets, c.offsets[k]);
      add(images, c.images[k]);
    }
    mass.push_back(c.mass);
    member_mass.push_back(c.member_mass);
    add(moments, c.principal_moments);
    orientation.insert(orientation.end(), {c.orientation.w(), c.orientation.x(), c.orientation.y(), c.orientation.z()});
    add(position, c.position);
    add(velocity, c.velocity);
    add(angular_momentum, c.angular_momentum);
    add(force, c.force);
    add(torque, c.torque);
    add(member_mass_moment, c.member_mass_moment);
  }
  record.set("dem.clump_member_count", std::move(member_count));
  record.set("dem.clump_members", std::move(members));
  record.set("dem.clump_body_offsets", std::move(body_offsets));
  record.set("dem.clump_offsets", std::move(offsets));
  record.set("dem.clump_images", std::move(images));
  record.set("dem.clump_mass", std::move(mass));
  record.set("dem.clump_member_mass", std::move(member_mass));
  record.set("dem.clump_principal_moments", std::move(moments));
  record.set("dem.clump_orientation", std::move(orientation));
  record.set("dem.clump_position", std::move(position));
  record.set("dem.clump_velocity", std::move(velocity));
  record.set("dem.clump_angular_momentum", std::move(angular_momentum));
  record.set("dem.clump_force", std::move(force));
  record.set("dem.clump_torque", std::move(torque));
  record.set("dem.clump_member_mass_moment", std::move(member_mass_moment));
}

std::vector<dem::ClumpState> CfdDem::saved_clumps(const io::CheckpointRecord& record, std::size_t spheres) {
  std::vector<dem::ClumpState> clumps;
  if (!record.has("dem.clump_member_count")) return clumps;
  const std::vector<double>& member_count = record.numbers("dem.clump_member_count");
  const std::size_t count = member_count.size();
  std::size_t members = 0;
  for (double m : member_count)
    members += whole_number(record, "dem.clump_member_count", m, 1.0, static_cast<double>(spheres) + 1.0, "a clump's member count");
  const std::vector<double>& indices = sized(record, "dem.clump_members", 1, members, "clump members");
  const std::vector<double>& body_offsets = sized(record, "dem.clump_body_offsets", 3, members, "clump members");
  const std::vector<double>& offsets = sized(record, "dem.clump_offsets", 3, members, "clump members");
  const std::vector<double>& images = sized(record, "dem.clump_images", 3, members, "clump members");
  const std::vector<double>& mass = sized(record, "dem.clump_mass", 1, count, "clumps");
  const std::vector<double>& member_mass = sized(record, "dem.clump_member_mass", 1, count, "clumps");
  const std::vector<double>& moments = sized(record, "dem.clump_principal_moments", 3, count, "clumps");
  const std::vector<double>& orientation = sized(record, "dem.clump_orientation", 4, count, "clumps");
  const std::vector<double>& position = sized(record, "dem.clump_position", 3, count, "clumps");
  const std::vector<double>& velocity = sized(record, "dem.clump_velocity", 3, count, "clumps");
  const std::vector<double>& angular_momentum = sized(record, "dem.clump_angular_momentum", 3, count, "clumps");
  const std::vector<double>& force = sized(record, "dem.clump_force", 3, count, "clumps");
  const std::vector<double>& torque = sized(record, "dem.clump_torque", 3, count, "clumps");
  const std::vector<double>& member_mass_moment = sized(record, "dem.clump_member_mass_moment", 3, count, "clumps");
  const auto refuse = [&](const std::string& name, std::size_t c, const std::string& problem) {
    throw std::runtime_error(record.file.string() + ": the checkpoint's " + name + ": clump " + std::to_string(c) + " " + problem);
  };
  std::vector<long> owner(spheres, -1);
  clumps.resize(count);
  std::size_t next = 0;  // the first member of clump c in the per-member datasets
  for (std::size_t c = 0; c < count; ++c) {
    dem::ClumpState& s = clumps[c];
    const std::size_t size = static_cast<std::size_t>(member_count[c]);
    for (std::size_t k = next; k < next + size; ++k) {
      const std::size_t i = whole_number(record, "dem.clump_members", indices[k], 0.0, static_cast<double>(spheres),
                                         "the index of one of " + std::to_string(spheres) + " spheres");
      if (owner[i] >= 0) refuse("dem.clump_members", c, "names sphere " + std::to_string(i) + " of clump " + std::to_string(owner[i]));
      owner[i] = static_cast<long>(c);
      s.members.push_back(i);
      s.body_offsets.push_back(vector_at(body_offsets, k));
      s.offsets.push_back(vector_at(offsets, k));
      s.images.push_back(vector_at(images, k));
    }
    next += size;
    s.mass = mass[c];
    s.member_mass = member_mass[c];
    if (!(s.mass > 0.0)) refuse("dem.clump_mass", c, "has a mass that is not positive");
    if (!(s.member_mass > 0.0)) refuse("dem.clump_member_mass", c, "has a members' mass that is not positive");
    s.principal_moments = vector_at(moments, c);
    if (!(s.principal_moments.minCoeff() > 0.0)) refuse("dem.clump_principal_moments", c, "has a principal moment that is not positive");
    s.orientation = Eigen::Quaterniond(orientation[4 * c], orientation[4 * c + 1], orientation[4 * c + 2], orientation[4 * c + 3]);
    if (!(std::abs(s.orientation.squaredNorm() - 1.0) < 1e-9)) refuse("dem.clump_orientation", c, "is not a unit quaternion");
    s.position = vector_at(position, c);
    s.velocity = vector_at(velocity, c);
    s.angular_momentum = vector_at(angular_momentum, c);
    s.force = vector_at(force, c);
    s.torque = vector_at(torque, c);
    s.member_mass_moment = vector_at(member_mass_moment, c);
  }
  return clumps;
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
  saved.clumps = saved_clumps(record, n);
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
  return {{p.position, p.radius, p.material}, p.velocity};
}

void CfdDem::update_structure_loads() {
  if (loaded_structures_.empty()) return;
  // The pore pressure at the mesh's top (the ground): the top cell's, less the hydrostatic rise
  // over the half cell between its centre and the top.
  const std::vector<double>& z_nodes = scene_.mesh.axes[2].nodes;
  const double ground = z_nodes.back(), top_centre = 0.5 * (z_nodes[z_nodes.size() - 2] + z_nodes.back());
  const double water_weight = scene_.fluid.density * std::abs(scene_.domain.gravity[2]);
  const auto pressure_at_ground = [&](double x, double y) {
    return fluid_.pressure(fluid_.layout().cell_of({x, y, top_centre})) - water_weight * (ground - top_centre);
  };
  const dem::Particles& p = dem_.particles();
  for (LoadedStructure& loaded : loaded_structures_) {
    const scene::Structure& structure = scene_.dem.structures[loaded.structure];
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.material[i] == loaded.material) loaded.member_of_shell[static_cast<std::size_t>(p.id[i] - loaded.first_id)] = i;
    // The upstream water's pressure at the ground: the mean over the top cells under its patch.
    const scene::Patch& patch = scene_.patches.at(static_cast<std::size_t>(structure.upstream_patch_index));
    const std::vector<double>& x_nodes = scene_.mesh.axes[0].nodes;
    const std::vector<double>& y_nodes = scene_.mesh.axes[1].nodes;
    double sum = 0.0;
    long cells = 0;
    for (std::size_t j = 0; j + 1 < y_nodes.size(); ++j)
      for (std::size_t i = 0; i + 1 < x_nodes.size(); ++i) {
        const double x = 0.5 * (x_nodes[i] + x_nodes[i + 1]), y = 0.5 * (y_nodes[j] + y_nodes[j + 1]);
        if (x < patch.range_a[0] || x > patch.range_a[1] || y < patch.range_b[0] || y > patch.range_b[1]) continue;
        sum += pressure_at_ground(x, y);
        ++cells;
      }
    const double upstream_pressure = cells > 0 ? sum / static_cast<double>(cells) : 0.0;
    // The uplift as seed 002 takes it (its Fig. 6, the forces "calculated analytically"): the pore
    // pressure at the ground falling linearly under the base from the upstream water's at the heel
    // to the ground's beyond the toe (the top cells of the column past the structure's downstream
    // face, mean over y). Not the cells under the base themselves: under an impervious base their
    // pressure answers every vibration of the structure on the bed undrained, by hundreds of kPa
    // at the DEM's frequencies, and lifts a structure that the seepage does not.
    const double heel = structure.upstream_side < 0 ? structure.box.min[0] : structure.box.max[0];
    const double toe = structure.upstream_side < 0 ? structure.box.max[0] : structure.box.min[0];
    // Just past the toe, away from the upstream side (pressure_at_ground finds that point's cell).
    const double past_toe = toe - structure.upstream_side * 1e-9 * (x_nodes.back() - x_nodes.front());
    double beyond = 0.0;
    for (std::size_t j = 0; j + 1 < y_nodes.size(); ++j) beyond += pressure_at_ground(past_toe, 0.5 * (y_nodes[j] + y_nodes[j + 1]));
    const double toe_pressure = beyond / static_cast<double>(y_nodes.size() - 1);
    const auto linear_uplift = [&](double x, double) {
      const double s = std::clamp((x - heel) / (toe - heel), 0.0, 1.0);
      return upstream_pressure + (toe_pressure - upstream_pressure) * s;
    };
    member_loads_.clear();
    structure_water_loads(structure, loaded.shell, loaded.member_of_shell, p, linear_uplift, upstream_pressure, ground,
                          water_weight, member_loads_);
    std::fill(loaded.load_of_shell.begin(), loaded.load_of_shell.end(), dem::Vector3::Zero());
    for (const MemberLoad& load : member_loads_)
      loaded.load_of_shell[static_cast<std::size_t>(p.id[load.sphere] - loaded.first_id)] += load.force;
  }
}

FluidStepReport CfdDem::advance(long dem_steps, bool measure) {
  fluid_.deposit(particle_view());
  sorts_located_ = dem_.statistics().sorts;
  const FluidStepReport report = fluid_.advance(static_cast<double>(dem_steps) * dem_.time_step());
  if (!report.converged) return report;
  update_structure_loads();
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
