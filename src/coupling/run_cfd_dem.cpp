#include "quicksand/coupling/run_cfd_dem.hpp"

#include "quicksand/io/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include "quicksand/coupling/cfd_dem.hpp"
#include "quicksand/dem/from_scene.hpp"
#include "quicksand/errors.hpp"
#include "quicksand/format.hpp"
#include "quicksand/io/field_writer.hpp"
#include "quicksand/io/run_output.hpp"
#include "quicksand/numerics/time_step_controller.hpp"
#include "quicksand/protocol/pressure_protocol.hpp"
#include "quicksand/run/run.hpp"

namespace quicksand::coupling {
namespace {


constexpr double pi = 3.14159265358979323846;

// CFD-DEM's fluid as the outputs read it: the deposit is its solid phase, K its drag; the
// particles carry their stress by contacts, so there is no solids pressure or granular temperature.
class ParticleFluidFields final : public io::FlowFields {
 public:
  explicit ParticleFluidFields(const ParticleFluid& fluid) : fluid_(fluid) {}
  const StaggeredGrid& grid() const override { return fluid_.grid(); }
  const FlowState& state() const override { return fluid_.state(); }
  Vec hydrostatic_pressure() const override { return fluid_.hydrostatic_pressure(); }
  void update_coefficients() override {}  // the deposit's, set with it
  Vec solids_pressure() const override { return nullptr; }
  Vec drag() const override { return fluid_.coefficients().drag; }
  Vec granular_temperature() const override { return nullptr; }

 private:
  const ParticleFluid& fluid_;
};

// An output every `every` seconds, on the first step at or after each multiple.
constexpr const char* engine_name = "CFD-DEM";

struct Schedule {
  double every;
  double next;
  bool due(double time) {
    if (time + 1e-9 * every < next) return false;
    next = (std::floor(time / every + 1e-9) + 1.0) * every;
    return true;
  }
};

// What the bed looks like now: its height and porosity from the solids' centroid (as the
// two-fluid model reads its cells), and the fastest sphere.
run::BedReading bed_state(const dem::Particles& p, const scene::Scene& scene) {
  double volume = 0.0, moment = 0.0, fastest = 0.0;
  // The bed is the grains: a structure's spheres (materials after the solid phases') are not sand.
  const int grains = static_cast<int>(scene.solids.size());
  const dem::GrainShape shape = dem::grain_shape(scene);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.material[i] >= grains) continue;
    const double v = shape.volume(p.radius[i]);
    volume += v;
    moment += v * p.position[i].z();
    fastest = std::max(fastest, p.velocity[i].norm());
  }
  run::BedReading bed;
  const double bottom = scene.domain.origin[2];
  bed.height = volume > 0.0 ? protocol::bed_height(bottom, moment / volume) : 0.0;
  bed.porosity = bed.height > 0.0 ? protocol::bed_porosity(volume, scene.domain.length[0] * scene.domain.length[1], bed.height) : 1.0;
  bed.fastest_speed = fastest;
  return bed;
}

// The energy budget's columns of dem.csv and protocol.csv (with [dem] energy_budget), and their
// values now: the springs' stored energies, then the sums since the run began (DemEngine's
// EnergyBudget): the work done on the particles, the contacts' dissipation, what the particles
// taken out carried away, and the balance's residual, work - (change of kinetic and stored
// energy) - dissipation - taken out, the integrator's error.
std::vector<io::CsvColumn> energy_columns() {
  return {{"elastic_energy_normal", "J"},         {"elastic_energy_tangential", "J"}, {"work_gravity", "J"},
          {"work_fluid", "J"},                    {"work_walls", "J"},                {"dissipation_normal_damping", "J"},
          {"dissipation_tangential", "J"},        {"dissipation_rolling", "J"},       {"energy_taken_out", "J"},
          {"energy_balance_residual", "J"}};
}
std::vector<double> energy_values(const dem::DemEngine& engine) {
  const dem::EnergyBudget b = engine.energy_budget();
  const double normal = engine.normal_elastic_energy(), tangential = engine.tangential_elastic_energy();
  const double mechanical = engine.translational_kinetic_energy() + engine.rotational_kinetic_energy() + normal + tangential;
  return {normal, tangential, b.gravity_work, b.external_work, b.wall_work, b.normal_damping, b.tangential_dissipation,
          b.rolling_dissipation, b.removed, b.residual(mechanical)};
}

// dem.csv and the measurement regions' files.
class DemMonitors {
 public:
  // With `restart`, the files of a checkpointed run continue, their rows after its time dropped.
  DemMonitors(const scene::Scene& scene, const dem::DemEngine& engine, std::optional<io::CsvRestart> restart) : scene_(scene) {
    const auto& directory = scene.output.directory;
    std::vector<io::CsvColumn> columns{{"spheres", "1"}, {"spheres_out", "1"}, {"coordination_number", "1"}, {"kinetic_energy_translational", "J"},
                                       {"kinetic_energy_rotational", "J"}, {"fastest_speed", "m/s"},
                                       {"bed_height", "m"}, {"heave", "1"}, {"porosity", "1"}, {"capped_cells", "1"}};
    for (const dem::PlaneWall& wall : engine.walls())
      columns.push_back({std::string("wall_") + "xyz"[wall.axis] + (wall.high_side ? "+" : "-") + "_force", "N"});
    if (engine.settings().energy_budget)
      for (const io::CsvColumn& column : energy_columns()) columns.push_back(column);
    dem_.emplace(directory / "dem.csv", columns, restart);
    for (const scene::MeasurementRegion& region : scene.dem.measurement_regions)
      regions_.emplace_back(directory / ("region_" + io::file_name_safe(region.name) + ".csv"),
                            std::vector<io::CsvColumn>{{"spheres", "1"}, {"mean_effective_stress", "Pa"},
                                                       {"effective_stress_xx", "Pa"}, {"effective_stress_yy", "Pa"},
                                                       {"effective_stress_zz", "Pa"}},
                            restart);
    // Each structure's rigid motion, absolute (settlement and tilt are against its first row).
    for (const scene::Structure& structure : scene.dem.structures)
      structures_.emplace_back(directory / ("structure_" + io::file_name_safe(structure.name) + ".csv"),
                               std::vector<io::CsvColumn>{{"x", "m"}, {"y", "m"}, {"z", "m"},
                                                          {"orientation_w", "1"}, {"orientation_x", "1"}, {"orientation_y", "1"}, {"orientation_z", "1"},
                                                          {"velocity_x", "m/s"}, {"velocity_y", "m/s"}, {"velocity_z", "m/s"},
                                                          {"angular_velocity_x", "rad/s"}, {"angular_velocity_y", "rad/s"}, {"angular_velocity_z", "rad/s"},
                                                          {"force_x", "N"}, {"force_y", "N"}, {"force_z", "N"},
                                                          {"torque_x", "N m"}, {"torque_y", "N m"}, {"torque_z", "N m"}},
                               restart);
  }

  void write(const CfdDem& coupled, double initial_height) {
    const dem::DemEngine& engine = coupled.dem();
    const run::BedReading bed = bed_state(engine.particles(), scene_);
    row_ = {static_cast<double>(engine.particles().size()), static_cast<double>(coupled.removed()), engine.coordination_number(),
            engine.translational_kinetic_energy(), engine.rotational_kinetic_energy(),
            bed.fastest_speed, bed.height, bed.height / initial_height - 1.0, bed.porosity,
            static_cast<double>(coupled.fluid().capped_cells())};
    const bool measured = engine.measured() && engine.measured_time() == engine.time();
    for (std::size_t w = 0; w < engine.walls().size(); ++w)
      row_.push_back(measured ? engine.wall_forces()[w][engine.walls()[w].axis] : std::numeric_limits<double>::quiet_NaN());
    if (engine.settings().energy_budget)
      for (double value : energy_values(engine)) row_.push_back(value);
    dem_->write(engine.time(), row_);
    for (std::size_t c = 0; c < structures_.size(); ++c) {
      const dem::ClumpState& body = engine.clumps().at(c);
      const dem::Vector3 x = engine.settings().domain.wrap(body.position), w = body.angular_velocity();
      const Eigen::Quaterniond& q = body.orientation;
      structures_[c].write(engine.time(), std::vector<double>{x.x(), x.y(), x.z(), q.w(), q.x(), q.y(), q.z(), body.velocity.x(), body.velocity.y(),
                                           body.velocity.z(), w.x(), w.y(), w.z(), body.force.x(), body.force.y(), body.force.z(),
                                           body.torque.x(), body.torque.y(), body.torque.z()});
    }
    if (!measured) return;
    if (regions_.empty()) return;
    const dem::Particles& p = engine.particles();
    wrapped_.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      const dem::Vector3 x = engine.settings().domain.wrap(p.position[i]);
      wrapped_[i] = {x.x(), x.y(), x.z()};
    }
    for (std::size_t r = 0; r < regions_.size(); ++r) {
      const scene::MeasurementRegion& region = scene_.dem.measurement_regions[r];
      Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
      long count = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (!region.contains(wrapped_[i])) continue;
        sum += engine.stress_moments()[i];
        ++count;
      }
      const Eigen::Matrix3d stress = -sum / region.volume();  // compression positive
      const std::vector<double> values{static_cast<double>(count), stress.trace() / 3.0, stress(0, 0), stress(1, 1), stress(2, 2)};
      regions_[r].write(engine.time(), values);
    }
  }

 private:
  const scene::Scene& scene_;
  std::optional<io::MonitorWriter> dem_;
  std::vector<io::MonitorWriter> regions_, structures_;
  std::vector<double> row_;
  std::vector<scene::Vector> wrapped_;  // the spheres' centres in the periodic box
};

void write_particles(io::ParticleWriter& writer, const dem::Particles& p, const dem::Domain& domain, double time, long step) {
  const std::size_t n = p.size();
  std::vector<double> positions(3 * n), velocity(3 * n), spin(3 * n), radius(n), id(n), material(n);
  for (std::size_t i = 0; i < n; ++i) {
    const dem::Vector3 x = domain.wrap(p.position[i]);
    for (int a = 0; a < 3; ++a) {
      positions[3 * i + static_cast<std::size_t>(a)] = x[a];
      velocity[3 * i + static_cast<std::size_t>(a)] = p.velocity[i][a];
      spin[3 * i + static_cast<std::size_t>(a)] = p.angular_velocity[i][a];
    }
    radius[i] = p.radius[i];
    id[i] = static_cast<double>(p.id[i]);
    material[i] = p.material[i];
  }
  io::ParticleSnapshot snapshot = writer.begin(time, step, positions);
  snapshot.add_scalar_field("radius", "m", radius)
      .add_vector_field("velocity", "m/s", velocity)
      .add_vector_field("angular_velocity", "rad/s", spin)
      .add_scalar_field("id", "1", id)
      .add_scalar_field("material", "1", material);
  snapshot.finish();
}

std::filesystem::path packing_path(const scene::Scene& scene) {
  const std::filesystem::path& given = scene.dem.packing.file;
  if (given.empty()) return scene.output.directory / "packing.txt";
  return given.is_absolute() ? given : scene.file.parent_path() / given;
}

}  // namespace

std::string CfdDemSummary::text() const {
  return std::to_string(particles) + " particles" + (packing_loaded ? " (packing read)" : " (packing made)") +
         (removed > 0 ? ", " + std::to_string(removed) + " gone out" : std::string()) + ", " +
         std::to_string(cells) + " fluid cells, " + std::to_string(fluid_steps) + " fluid steps of " + formatted("%.3g", fluid_dt) +
         " s, " + std::to_string(dem_steps) + " DEM steps of " + formatted("%.3g", dem_dt) + " s (" + std::to_string(substeps) +
         " a fluid step), " + formatted("%.1f", outer_iterations_per_step) + " outer iterations per fluid step, at most " +
         std::to_string(most_capped_cells) + " capped cells, t = " + formatted("%g", start_time) + " -> " + formatted("%g", end_time) +
         " s, wall " + formatted("%.3g", wall_seconds) + " s (set-up " + formatted("%.2g", setup_seconds) + " s; DEM " +
         formatted("%.0f", wall_seconds > 0 ? 100.0 * dem_seconds / wall_seconds : 0.0) + "%), " +
         formatted("%.3g", particle_steps_per_second) + " particle-steps per s, " + formatted("%.3g", wall_per_simulated_second) +
         " wall s per simulated s" + (protocol.empty() ? "" : ", protocol: " + protocol);
}

namespace {

// CFD-DEM as a run's engine: fluid steps of the scene's fixed dt, each filled by whole DEM steps
// with the fluid held (the last one only as many as reach the end), and no retry: a fluid step
// that does not converge ends the run.
class CfdDemEngine final : public run::Engine {
 public:
  CfdDemEngine(MPI_Comm comm, const scene::Scene& scene, const RunOptions& options, const run::Start& start)
      : scene_(scene), time_(start.time), talk_(start.talk), start_time_(start.checkpoint ? start.checkpoint->number("time") : 0.0) {
    const std::string file = scene.file.string();
    // The DEM step, before anything is made: dt_fluid split into equal steps no longer than the
    // stable one of the smallest sphere the sizes allow (what quicksand check prints).
    try {
      settings_ = dem::dem_settings(scene);
    } catch (const std::invalid_argument& error) {
      throw InputError({file}, "closures.contact", "", error.what(), "a scene the DEM engine can run");
    }
    settings_.threads = options.threads;
    const double contact_time = dem::scene_contact_time(scene, settings_);
    stable_ = settings_.time_step_safety * contact_time;
    const double wanted = scene.dem.time_step > 0.0 ? scene.dem.time_step : stable_;
    if (wanted > stable_ * (1.0 + 1e-12))
      throw InputError({file}, "dem.time_step", formatted("%g", wanted),
                       "above the largest stable DEM step " + formatted("%.4g", stable_) + " s (" +
                           formatted("%g", settings_.time_step_safety) + " x the contact time " + formatted("%.4g", contact_time) + " s)",
                       "a step of at most " + formatted("%.4g", stable_) + " s, or 0 for that step");
    substeps_ = scene.dem.substeps > 0 ? scene.dem.substeps : std::max(1L, static_cast<long>(std::ceil(time_.dt / wanted * (1.0 - 1e-12))));
    settings_.time_step = time_.dt / static_cast<double>(substeps_);
    if (settings_.time_step > stable_ * (1.0 + 1e-12))
      throw InputError({file}, "dem.substeps", std::to_string(substeps_),
                       "time.dt / substeps = " + formatted("%.4g", settings_.time_step) + " s is above the largest stable DEM step " +
                           formatted("%.4g", stable_) + " s",
                       "at least " + std::to_string(static_cast<long>(std::ceil(time_.dt / stable_))) + " substeps, or 0 to choose");

    // The particles at t = 0, or at the checkpoint's time.
    const std::filesystem::path packing_file = packing_path(scene);
    if (talk_) std::cout << "quicksand run: " << (scene.title.empty() ? file : scene.title) << "\n" << std::flush;
    if (start.checkpoint) {
      const io::CheckpointRecord& checkpoint = *start.checkpoint;
      try {
        packing_.particles = CfdDem::saved_particles(checkpoint);
        CfdDem::saved_contacts(checkpoint);  // read here for their messages; resume() sets the springs and clumps
        CfdDem::saved_clumps(checkpoint, packing_.particles.size());
      } catch (const std::runtime_error& error) {
        throw InputError({file}, "--restart", checkpoint.file.string(), std::string("cannot restart from it: ") + error.what(),
                         "the checkpoint.h5 of a CFD-DEM run of this scene");
      }
      packing_.loaded = true;
      if (talk_)
        std::cout << "  restarted from " << checkpoint.file.string() << " at t = " << formatted("%.9g", start_time_) << " s: "
                  << packing_.particles.size() << " spheres\n";
    } else {
      packing_ = dem::scene_packing(scene, packing_file);
      if (talk_) {
        std::string grains = std::string(" ") + dem::grain_shape(scene).name() + "s";
        if (!packing_.clusters.empty()) {
          std::size_t members = 0;
          for (const dem::Clump& cluster : packing_.clusters) members += cluster.members.size();
          grains += " (" + std::to_string(members) + " of them in " + std::to_string(packing_.clusters.size()) + " clusters)";
        }
        if (packing_.loaded)
          std::cout << "  packing: " << packing_.particles.size() << grains << " read from " << packing_file.string() << "\n";
        else
          std::cout << "  packing: " << packing_.particles.size() << grains << " inserted and settled in " << formatted("%.3g", packing_.settle_time)
                    << " s (" << packing_.settle_steps << " steps, " << formatted("%.3g", packing_.settle_seconds)
                    << " s of wall time)"
                    << (packing_.lid_travel > 0.0 ? ", compacted by a lid " + formatted("%.3g", packing_.lid_travel * 1e3) + " mm (carrying at most " +
                                                        formatted("%.3g", packing_.lid_force) + " N)"
                                                  : std::string())
                    << ", saved to " << packing_file.string() << "\n";
      }
    }
    try {
      // The structures' clumps from their spheres at t = 0, the clustered grains' from the packing; a
      // restart takes them from its checkpoint.
      std::vector<dem::Clump> clumps = start.checkpoint ? std::vector<dem::Clump>{} : dem::structure_clumps(scene, packing_.particles);
      if (!start.checkpoint) clumps.insert(clumps.end(), packing_.clusters.begin(), packing_.clusters.end());
      coupled_ = std::make_unique<CfdDem>(comm, scene, settings_, packing_.particles, packing_.history, std::move(clumps));
    } catch (const std::invalid_argument& error) {
      throw InputError({file}, "dem", "", std::string("the CFD-DEM run cannot start: ") + error.what(), "see the message");
    }
    if (start.checkpoint) {
      io::read_checkpoint_vectors(start.checkpoint->file, comm, coupled_->checkpoint_vectors());
      coupled_->resume(*start.checkpoint);
    }
    fields_.emplace(coupled_->fluid());
    particle_writer_.emplace(scene.output.directory, "particles");
    if (start.checkpoint) particle_writer_->keep_earlier_outputs(static_cast<long>(start.checkpoint->number("step")));
    dem_monitors_.emplace(scene, coupled_->dem(), start.checkpoint ? std::optional<io::CsvRestart>(io::CsvRestart{start_time_}) : std::nullopt);
    dem_schedule_ = schedule(scene.dem.monitor_every);
    QS_CHECK(DMCreateLocalVector(fields_->grid().phase_dm(), local_fractions_.out()));
  }

  io::FlowFields& fields() override { return *fields_; }
  double time() const override { return coupled_->time(); }
  bool finished() const override { return coupled_->time() >= time_.end * (1.0 - 1e-12); }
  std::size_t add_output_schedule(double every) override {
    schedules_.push_back(schedule(every));
    return schedules_.size() - 1;
  }
  bool output_due(std::size_t index) override { return schedules_[index].due(coupled_->time()); }

  run::StepTaken step() override {
    // The last fluid step takes only the DEM steps that reach the end (at most one DEM step past
    // it, where time.dt does not divide the run): a run stops at --end, not a fluid step later.
    const double remaining = time_.end - coupled_->time();
    const long dem_steps = remaining < time_.dt * (1.0 - 1e-12)
                               ? std::clamp(static_cast<long>(std::ceil(remaining / settings_.time_step * (1.0 - 1e-9))), 1L, substeps_)
                               : substeps_;
    const double t_next = coupled_->time() + static_cast<double>(dem_steps) * settings_.time_step;
    const bool measure = t_next + 1e-9 * dem_schedule_.every >= dem_schedule_.next;
    particle_steps_ += static_cast<double>(coupled_->dem().particles().size()) * static_cast<double>(dem_steps);
    const FluidStepReport report = coupled_->advance(dem_steps, measure);
    outer_iterations_ += report.outer_iterations;
    // Nothing moved: the state of the last step is the last good one.
    if (!report.converged)
      return {true, "the fluid step at t = " + formatted("%.6g", coupled_->time()) + " s did not converge (" + report.failure + ")",
              time_.dt, report.outer_iterations};
    ++fluid_steps_;
    const long capped = coupled_->fluid().capped_cells();
    if (capped > 0 && most_capped_ == 0)
      std::cerr << "quicksand run: warning: at t = " << formatted("%.6g", coupled_->time()) << " s the particles' deposit in " << capped
                << " fluid cell" << (capped == 1 ? "" : "s") << " was above a solids fraction of "
                << formatted("%g", 1.0 - coupled_->fluid().least_fluid_fraction())
                << " and was held there (grains overlapping, or cells too small for them); the summary gives the most in one step"
                << std::endl;
    most_capped_ = std::max(most_capped_, capped);
    return {false, {}, static_cast<double>(dem_steps) * settings_.time_step, report.outer_iterations};
  }

  run::BedReading bed() override {
    run::BedReading bed = bed_state(coupled_->dem().particles(), scene_);
    if (scene_.protocol.enabled) {
      QS_CHECK(DMGlobalToLocal(fields_->grid().phase_dm(), fields_->state().fractions, INSERT_VALUES, local_fractions_));
      bed.discharge = io::discharge_velocity(*fields_, local_fractions_, scene_.protocol.patch_index);
    }
    return bed;
  }
  void set_patch_pressure(int patch, double pressure) override { coupled_->fluid().set_patch_pressure(patch, pressure); }
  std::vector<io::CsvColumn> protocol_columns() const override {
    std::vector<io::CsvColumn> columns{{"coordination_number", "1"}, {"kinetic_energy_translational", "J"}, {"kinetic_energy_rotational", "J"}};
    if (settings_.energy_budget)
      for (const io::CsvColumn& column : energy_columns()) columns.push_back(column);
    return columns;
  }
  std::vector<double> protocol_values() const override {
    const dem::DemEngine& engine = coupled_->dem();
    std::vector<double> values{engine.coordination_number(), engine.translational_kinetic_energy(), engine.rotational_kinetic_energy()};
    if (settings_.energy_budget)
      for (double value : energy_values(engine)) values.push_back(value);
    return values;
  }

  void write_state(double time, long step) override {
    write_particles(*particle_writer_, coupled_->dem().particles(), coupled_->dem().settings().domain, time, step);
  }
  void write_monitors(bool at_start, double initial_height) override {
    if (at_start || dem_schedule_.due(coupled_->time())) dem_monitors_->write(*coupled_, initial_height);
  }

  void print_header(const io::RunOutput& output, double start_time) const override {
    const run::BedReading bed = bed_state(coupled_->dem().particles(), scene_);
    std::cout << "  CFD-DEM, " << scene_.mesh.cell_count() << " fluid cells (" << scene_.mesh.axes[0].cells() << " x "
              << scene_.mesh.axes[1].cells() << " x " << scene_.mesh.axes[2].cells() << "), " << packing_.particles.size()
              << " " << dem::grain_shape(scene_).name() << "s, bed "
              << formatted("%.4g", bed.height) << " m at porosity " << formatted("%.3f", bed.porosity) << "\n  t = " << start_time
              << " -> " << time_.end
              << " s, fluid dt = " << time_.dt << " s, " << substeps_ << " DEM steps of " << formatted("%.3g", settings_.time_step)
              << " s each (stable " << formatted("%.3g", stable_) << " s), " << settings_.threads << " thread"
              << (settings_.threads == 1 ? "" : "s") << "\n  output: " << scene_.output.directory.string() << ", fields every "
              << scene_.output.fields_every << " s:";
    for (const auto& q : output.field_quantities()) std::cout << " " << q.name;
    if (!output.omitted_quantities().empty()) {
      std::cout << " (no";
      for (const auto& name : output.omitted_quantities()) std::cout << " " << name;
      std::cout << " in CFD-DEM)";
    }
    std::cout << "; particles with the fields; dem.csv every " << scene_.dem.monitor_every << " s";
    if (scene_.protocol.enabled) {
      std::cout << "; protocol on " << scene_.protocol.patch << ", ";
      if (scene_.protocol.kind == scene::ProtocolKind::ramped_pressure)
        std::cout << "ramped at " << scene_.protocol.rate << " Pa/s to " << scene_.protocol.end_pressure << " Pa";
      else
        std::cout << scene_.protocol.pressures.size() << " steps";
    }
    std::cout << "\n" << std::flush;
  }
  std::string summary(const run::RunTimes& times) const override {
    CfdDemSummary s;
    s.particles = static_cast<long>(coupled_->dem().particles().size());
    s.removed = coupled_->removed();
    s.cells = scene_.mesh.cell_count();
    s.fluid_steps = fluid_steps_;
    s.dem_steps = coupled_->dem().statistics().steps;
    s.substeps = substeps_;
    s.fluid_dt = time_.dt;
    s.dem_dt = settings_.time_step;
    s.outer_iterations_per_step = s.fluid_steps > 0 ? static_cast<double>(outer_iterations_) / static_cast<double>(s.fluid_steps) : 0.0;
    s.most_capped_cells = most_capped_;
    s.start_time = times.start_time;
    s.end_time = times.end_time;
    s.setup_seconds = times.setup_seconds;
    s.wall_seconds = times.loop_seconds;
    const dem::DemStatistics& d = coupled_->dem().statistics();
    s.dem_seconds = d.contact_seconds + d.neighbour_seconds + d.integration_seconds;
    s.particle_steps_per_second = s.wall_seconds > 0 ? particle_steps_ / s.wall_seconds : 0.0;
    s.wall_per_simulated_second = s.end_time > s.start_time ? s.wall_seconds / (s.end_time - s.start_time) : 0.0;
    s.packing_loaded = packing_.loaded;
    s.field_outputs = times.field_outputs;
    s.protocol = times.protocol;
    return s.text();
  }
  std::string progress_suffix() const override {
    return "  KE " + formatted("%.2e", coupled_->dem().translational_kinetic_energy()) + " J";
  }

  void save(io::CheckpointRecord& record) override { coupled_->save(record); }
  std::vector<io::CheckpointVector> checkpoint_vectors() override { return coupled_->checkpoint_vectors(); }

 private:
  // A schedule's next time after the start (t = 0, or the checkpoint's).
  Schedule schedule(double every) const { return Schedule{every, (std::floor(start_time_ / every + 1e-9) + 1.0) * every}; }

  const scene::Scene& scene_;
  scene::TimeControl time_;
  bool talk_;
  double start_time_;
  dem::DemSettings settings_;
  double stable_ = 0;
  long substeps_ = 1;
  dem::ScenePacking packing_;
  std::unique_ptr<CfdDem> coupled_;
  std::optional<ParticleFluidFields> fields_;
  std::optional<io::ParticleWriter> particle_writer_;
  std::optional<DemMonitors> dem_monitors_;
  Schedule dem_schedule_{1.0, 1.0};
  std::vector<Schedule> schedules_;
  OwnedVec local_fractions_;
  long fluid_steps_ = 0, outer_iterations_ = 0, most_capped_ = 0;
  double particle_steps_ = 0.0;  // sum over DEM steps of the spheres stepped
};

}  // namespace

std::string run_cfd_dem(const scene::Scene& scene, const RunOptions& options) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  int ranks = 1;
  QS_CHECK(MPI_Comm_size(comm, &ranks));
  if (ranks != 1)
    throw InputError({"command line"}, "mpirun -n", std::to_string(ranks), "CFD-DEM runs on one MPI rank",
                     "one rank (quicksand run without mpirun), or --model tfm");
  if (scene.domain.dimension != 3)
    throw InputError({scene.file.string()}, "domain.dimension", std::to_string(scene.domain.dimension),
                     "CFD-DEM's particles are spheres in a 3D box", "dimension = 3, or --model tfm");
  return run::run_scene(scene, options, engine_name,
                        [&](const run::Start& start) { return std::make_unique<CfdDemEngine>(comm, scene, options, start); });
}

}  // namespace quicksand::coupling
