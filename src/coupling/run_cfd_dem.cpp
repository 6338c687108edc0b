#include "quicksand/coupling/run_cfd_dem.hpp"

#include "quicksand/io/checkpoint.hpp"

#include <algorithm>
#include <chrono>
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
#include "quicksand/protocol/stepped_pressure.hpp"

namespace quicksand::coupling {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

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
struct BedState {
  double height = 0, porosity = 0, fastest_speed = 0;
};
BedState bed_state(const dem::Particles& p, const scene::Scene& scene) {
  double volume = 0.0, moment = 0.0, fastest = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v = 4.0 / 3.0 * pi * p.radius[i] * p.radius[i] * p.radius[i];
    volume += v;
    moment += v * p.position[i].z();
    fastest = std::max(fastest, p.velocity[i].norm());
  }
  BedState bed;
  const double bottom = scene.domain.origin[2];
  bed.height = volume > 0.0 ? protocol::bed_height(bottom, moment / volume) : 0.0;
  bed.porosity = bed.height > 0.0 ? protocol::bed_porosity(volume, scene.domain.length[0] * scene.domain.length[1], bed.height) : 1.0;
  bed.fastest_speed = fastest;
  return bed;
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
    dem_.emplace(directory / "dem.csv", columns, restart);
    for (const scene::MeasurementRegion& region : scene.dem.measurement_regions)
      regions_.emplace_back(directory / ("region_" + io::file_name_safe(region.name) + ".csv"),
                            std::vector<io::CsvColumn>{{"spheres", "1"}, {"mean_effective_stress", "Pa"},
                                                       {"effective_stress_xx", "Pa"}, {"effective_stress_yy", "Pa"},
                                                       {"effective_stress_zz", "Pa"}},
                            restart);
  }

  void write(const CfdDem& coupled, double initial_height) {
    const dem::DemEngine& engine = coupled.dem();
    const BedState bed = bed_state(engine.particles(), scene_);
    row_ = {static_cast<double>(engine.particles().size()), static_cast<double>(coupled.removed()), engine.coordination_number(),
            engine.translational_kinetic_energy(), engine.rotational_kinetic_energy(),
            bed.fastest_speed, bed.height, bed.height / initial_height - 1.0, bed.porosity,
            static_cast<double>(coupled.fluid().capped_cells())};
    const bool measured = engine.measured() && engine.measured_time() == engine.time();
    for (std::size_t w = 0; w < engine.walls().size(); ++w)
      row_.push_back(measured ? engine.wall_forces()[w][engine.walls()[w].axis] : std::numeric_limits<double>::quiet_NaN());
    dem_->write(engine.time(), row_);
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
  std::vector<io::MonitorWriter> regions_;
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

CfdDemSummary run_cfd_dem(const scene::Scene& scene, const RunOptions& options) {
  const Clock::time_point started = Clock::now();
  MPI_Comm comm = PETSC_COMM_WORLD;
  int ranks = 1;
  QS_CHECK(MPI_Comm_size(comm, &ranks));
  if (ranks != 1)
    throw InputError({"command line"}, "mpirun -n", std::to_string(ranks), "CFD-DEM runs on one MPI rank",
                     "one rank (quicksand run without mpirun), or --model tfm");
  const bool talk = !options.quiet;
  const std::string file = scene.file.string();
  if (scene.domain.dimension != 3)
    throw InputError({file}, "domain.dimension", std::to_string(scene.domain.dimension), "CFD-DEM's particles are spheres in a 3D box",
                     "dimension = 3, or --model tfm");

  scene::TimeControl time = scene.time;
  if (options.end_time) time.end = *options.end_time;
  const io::OutputDirectoryLock output_lock = io::prepare_output_directory(scene, options, comm);
  std::optional<io::CheckpointRecord> checkpoint;
  if (options.restart) checkpoint = io::read_run_checkpoint(scene, engine_name, time.end, comm);

  // The DEM step, before anything is made: dt_fluid split into equal steps no longer than the
  // stable one of the smallest sphere the sizes allow (what quicksand check prints).
  dem::DemSettings settings;
  try {
    settings = dem::dem_settings(scene);
  } catch (const std::invalid_argument& error) {
    throw InputError({file}, "closures.contact", "", error.what(), "a scene the DEM engine can run");
  }
  settings.threads = options.threads;
  const double contact_time = dem::scene_contact_time(scene, settings);
  const double stable = settings.time_step_safety * contact_time;
  const double wanted = scene.dem.time_step > 0.0 ? scene.dem.time_step : stable;
  if (wanted > stable * (1.0 + 1e-12))
    throw InputError({file}, "dem.time_step", formatted("%g", wanted), "above the largest stable DEM step " + formatted("%.4g", stable) + " s (" +
                         formatted("%g", settings.time_step_safety) + " x the contact time " + formatted("%.4g", contact_time) + " s)",
                     "a step of at most " + formatted("%.4g", stable) + " s, or 0 for that step");
  const long substeps = scene.dem.substeps > 0 ? scene.dem.substeps : std::max(1L, static_cast<long>(std::ceil(time.dt / wanted * (1.0 - 1e-12))));
  settings.time_step = time.dt / static_cast<double>(substeps);
  if (settings.time_step > stable * (1.0 + 1e-12))
    throw InputError({file}, "dem.substeps", std::to_string(substeps),
                     "time.dt / substeps = " + formatted("%.4g", settings.time_step) + " s is above the largest stable DEM step " +
                         formatted("%.4g", stable) + " s",
                     "at least " + std::to_string(static_cast<long>(std::ceil(time.dt / stable))) + " substeps, or 0 to choose");

  // The particles at t = 0, or at the checkpoint's time.
  const std::filesystem::path packing_file = packing_path(scene);
  if (talk) std::cout << "quicksand run: " << (scene.title.empty() ? file : scene.title) << "\n" << std::flush;
  dem::ScenePacking packing;
  if (checkpoint) {
    try {
      packing.particles = CfdDem::saved_particles(*checkpoint);
      CfdDem::saved_contacts(*checkpoint);  // read here for its message; resume() sets the springs
    } catch (const std::runtime_error& error) {
      throw InputError({file}, "--restart", checkpoint->file.string(), std::string("cannot restart from it: ") + error.what(),
                       "the checkpoint.h5 of a CFD-DEM run of this scene");
    }
    packing.loaded = true;
    if (talk)
      std::cout << "  restarted from " << checkpoint->file.string() << " at t = " << formatted("%.9g", checkpoint->number("time")) << " s: "
                << packing.particles.size() << " spheres\n";
  } else {
    packing = dem::scene_packing(scene, packing_file);
  }
  if (talk && !checkpoint) {
    if (packing.loaded)
      std::cout << "  packing: " << packing.particles.size() << " spheres read from " << packing_file.string() << "\n";
    else
      std::cout << "  packing: " << packing.particles.size() << " spheres inserted and settled in " << formatted("%.3g", packing.settle_time)
                << " s (" << packing.settle_steps << " steps, " << formatted("%.3g", packing.settle_seconds) << " s of wall time), saved to "
                << packing_file.string() << "\n";
  }

  std::unique_ptr<CfdDem> made;
  try {
    made = std::make_unique<CfdDem>(comm, scene, settings, packing.particles, packing.history);
  } catch (const std::invalid_argument& error) {
    throw InputError({file}, "dem", "", std::string("the CFD-DEM run cannot start: ") + error.what(), "see the message");
  }
  CfdDem& coupled = *made;
  std::optional<io::OutputRestart> output_restart;
  if (checkpoint) {
    io::read_checkpoint_vectors(checkpoint->file, comm, coupled.checkpoint_vectors());
    coupled.resume(*checkpoint);
    output_restart = io::OutputRestart{checkpoint->number("time"), static_cast<long>(checkpoint->number("step"))};
  }
  const double start_time = output_restart ? output_restart->time : 0.0;
  const long steps_before = output_restart ? output_restart->step : 0;
  ParticleFluidFields fields(coupled.fluid());
  io::RunOutput output(fields, scene, output_restart);
  io::ParticleWriter particle_writer(scene.output.directory, "particles");
  if (output_restart) particle_writer.keep_earlier_outputs(output_restart->step);
  DemMonitors dem_monitors(scene, coupled.dem(), output_restart ? std::optional<io::CsvRestart>(io::CsvRestart{start_time}) : std::nullopt);
  // The heave's reference is the bed at t = 0: a checkpoint keeps it.
  const double initial_height =
      checkpoint ? checkpoint->number("dem.initial_height") : bed_state(coupled.dem().particles(), scene).height;

  std::optional<protocol::SteppedPressure> steps;
  std::optional<protocol::ProtocolWriter> protocol_writer;
  OwnedVec local_fractions;
  QS_CHECK(DMCreateLocalVector(fields.grid().phase_dm(), local_fractions.out()));
  if (scene.protocol.enabled) {
    steps.emplace(scene.protocol, 0.0);
    if (checkpoint) steps->restore(*checkpoint);
    coupled.fluid().set_patch_pressure(scene.protocol.patch_index, steps->pressure());
    const std::vector<io::CsvColumn> extra{{"coordination_number", "1"}, {"kinetic_energy_translational", "J"},
                                           {"kinetic_energy_rotational", "J"}};
    if (checkpoint)
      protocol_writer.emplace(scene.output.directory / "protocol.csv", extra, steps->step());
    else
      protocol_writer.emplace(scene.output.directory / "protocol.csv", extra);
  }

  if (talk) {
    std::cout << "  CFD-DEM, " << scene.mesh.cell_count() << " fluid cells (" << scene.mesh.axes[0].cells() << " x " << scene.mesh.axes[1].cells()
              << " x " << scene.mesh.axes[2].cells() << "), " << packing.particles.size() << " spheres, bed "
              << formatted("%.4g", initial_height) << " m at porosity " << formatted("%.3f", bed_state(coupled.dem().particles(), scene).porosity)
              << "\n  t = " << start_time << " -> " << time.end << " s, fluid dt = " << time.dt << " s, " << substeps << " DEM steps of "
              << formatted("%.3g", settings.time_step) << " s each (stable " << formatted("%.3g", stable) << " s), " << settings.threads
              << " thread" << (settings.threads == 1 ? "" : "s") << "\n  output: " << scene.output.directory.string() << ", fields every "
              << scene.output.fields_every << " s:";
    for (const auto& q : output.field_quantities()) std::cout << " " << q.name;
    if (!output.omitted_quantities().empty()) {
      std::cout << " (no";
      for (const auto& name : output.omitted_quantities()) std::cout << " " << name;
      std::cout << " in CFD-DEM)";
    }
    std::cout << "; particles with the fields; dem.csv every " << scene.dem.monitor_every << " s";
    if (steps) std::cout << "; protocol on " << scene.protocol.patch << ", " << scene.protocol.pressures.size() << " steps";
    std::cout << "\n" << std::flush;
  }

  long step = steps_before;  // fluid steps of the whole run: they name the outputs
  auto write_state = [&](double t) {
    output.write_fields(fields, t, step);
    write_particles(particle_writer, coupled.dem().particles(), coupled.dem().settings().domain, t, step);
  };
  auto save_checkpoint = [&] {
    io::CheckpointRecord record = io::run_checkpoint_record(scene, engine_name, coupled.time());
    record.set("step", static_cast<double>(step));
    record.set("dem.initial_height", initial_height);
    if (steps) steps->save(record);
    coupled.save(record);
    io::write_checkpoint(io::checkpoint_path(scene.output.directory), comm, record, coupled.checkpoint_vectors());
  };
  if (!checkpoint) {
    write_state(0.0);
    for (std::size_t p = 0; p < scene.output.probes.size(); ++p) output.write_probe(fields, p, 0.0);
    output.write_monitors(fields, 0.0, true);
    dem_monitors.write(coupled, initial_height);
  }
  const double setup_seconds = seconds_since(started);

  // Each schedule's next time after the start (t = 0, or the checkpoint's).
  auto schedule = [&](double every) { return Schedule{every, (std::floor(start_time / every + 1e-9) + 1.0) * every}; };
  Schedule field_schedule = schedule(scene.output.fields_every);
  Schedule dem_schedule = schedule(scene.dem.monitor_every);
  Schedule checkpoint_schedule = schedule(scene.output.checkpoint_every);
  std::vector<Schedule> probe_schedules;
  for (const auto& probe : scene.output.probes) probe_schedules.push_back(schedule(probe.every));

  const Clock::time_point loop_started = Clock::now();
  const numerics::ProgressLine progress(time.end, start_time);
  double last_progress = -1.0;
  long outer_iterations = 0, most_capped = 0;
  double particle_steps = 0.0;  // sum over DEM steps of the spheres stepped
  auto summarise = [&]() {
    CfdDemSummary s;
    s.particles = static_cast<long>(coupled.dem().particles().size());
    s.removed = coupled.removed();
    s.cells = scene.mesh.cell_count();
    s.fluid_steps = step - steps_before;
    s.dem_steps = coupled.dem().statistics().steps;
    s.substeps = substeps;
    s.fluid_dt = time.dt;
    s.dem_dt = settings.time_step;
    s.outer_iterations_per_step = s.fluid_steps > 0 ? static_cast<double>(outer_iterations) / static_cast<double>(s.fluid_steps) : 0.0;
    s.most_capped_cells = most_capped;
    s.start_time = start_time;
    s.end_time = coupled.time();
    s.setup_seconds = setup_seconds;
    s.wall_seconds = seconds_since(loop_started);
    const dem::DemStatistics& d = coupled.dem().statistics();
    s.dem_seconds = d.contact_seconds + d.neighbour_seconds + d.integration_seconds;
    s.particle_steps_per_second = s.wall_seconds > 0 ? static_cast<double>(particle_steps) / s.wall_seconds : 0.0;
    s.wall_per_simulated_second = s.end_time > start_time ? s.wall_seconds / (s.end_time - start_time) : 0.0;
    s.packing_loaded = packing.loaded;
    s.field_outputs = output.field_outputs();
    s.protocol = steps ? steps->outcome() : std::string();
    return s;
  };

  while (coupled.time() < time.end * (1.0 - 1e-12)) {
    // The last fluid step takes only the DEM steps that reach the end (at most one DEM step past
    // it, where time.dt does not divide the run): a run stops at --end, not a fluid step later.
    const double remaining = time.end - coupled.time();
    const long dem_steps =
        remaining < time.dt * (1.0 - 1e-12)
            ? std::clamp(static_cast<long>(std::ceil(remaining / settings.time_step * (1.0 - 1e-9))), 1L, substeps)
            : substeps;
    const double t_next = coupled.time() + static_cast<double>(dem_steps) * settings.time_step;
    const bool measure = t_next + 1e-9 * dem_schedule.every >= dem_schedule.next;
    particle_steps += static_cast<double>(coupled.dem().particles().size()) * static_cast<double>(dem_steps);
    const FluidStepReport report = coupled.advance(dem_steps, measure);
    outer_iterations += report.outer_iterations;
    if (!report.converged) {
      // Nothing moved: the state of the last step is the last good one.
      if (output.last_field_time() != coupled.time()) write_state(coupled.time());
      throw CfdDemGaveUp("the fluid step at t = " + formatted("%.6g", coupled.time()) + " s did not converge (" + report.failure + ")",
                         summarise());
    }
    ++step;
    if (coupled.fluid().capped_cells() > 0 && most_capped == 0)
      std::cerr << "quicksand run: warning: at t = " << formatted("%.6g", coupled.time()) << " s the particles' deposit in "
                << coupled.fluid().capped_cells() << " fluid cell" << (coupled.fluid().capped_cells() == 1 ? "" : "s")
                << " was above a solids fraction of " << formatted("%g", 1.0 - ParticleFluid::least_fluid_fraction)
                << " and was held there (spheres overlapping, or cells too small for them); the summary gives the most in one step"
                << std::endl;
    most_capped = std::max(most_capped, coupled.fluid().capped_cells());
    const double t = coupled.time();
    if (field_schedule.due(t)) write_state(t);
    for (std::size_t p = 0; p < probe_schedules.size(); ++p)
      if (probe_schedules[p].due(t)) output.write_probe(fields, p, t);
    output.write_monitors(fields, t);
    if (dem_schedule.due(t)) dem_monitors.write(coupled, initial_height);

    if (steps) {
      const auto discharge = [&] {
        QS_CHECK(DMGlobalToLocal(fields.grid().phase_dm(), fields.state().fractions, INSERT_VALUES, local_fractions));
        return io::discharge_velocity(fields, local_fractions, scene.protocol.patch_index);
      };
      const BedState bed = bed_state(coupled.dem().particles(), scene);
      const protocol::Observation seen{t, bed.fastest_speed,
                                       discharge(),
                                       bed.height / initial_height - 1.0};
      const protocol::Decision decision = steps->observe(seen);
      if (decision != protocol::Decision::hold) {
        const protocol::StepRecord& record = steps->last_record();
        const dem::DemEngine& engine = coupled.dem();
        protocol_writer->write(record,
                               protocol::hydraulic_gradient(record.pressure, scene.fluid.density, std::abs(scene.domain.gravity[2]), initial_height),
                               bed.porosity,
                               {engine.coordination_number(), engine.translational_kinetic_energy(), engine.rotational_kinetic_energy()});
        if (talk) std::cout << "  protocol: " << steps->describe_last() << std::endl;
        if (decision == protocol::Decision::finished) break;
        coupled.fluid().set_patch_pressure(scene.protocol.patch_index, steps->pressure());
      }
    }
    // After the step's outputs and the protocol's decision: a restart continues with the next step.
    if (checkpoint_schedule.due(t) && coupled.time() < time.end * (1.0 - 1e-12)) save_checkpoint();
    if (talk) {
      const double wall = seconds_since(loop_started);
      if (last_progress < 0.0 || wall - last_progress >= 1.0) {
        last_progress = wall;
        std::cout << progress.format(t, time.dt, report.outer_iterations, wall) << "  KE "
                  << formatted("%.2e", coupled.dem().translational_kinetic_energy()) << " J" << std::endl;
      }
    }
  }
  if (output.last_field_time() != coupled.time()) write_state(coupled.time());
  save_checkpoint();  // the run can be continued to a later end
  return summarise();
}

}  // namespace quicksand::coupling
