// `quicksand run` as a user calls it: a small packed bed at rest runs to its end and writes its
// fields, probes and monitors; a small CFD-DEM column makes its packing, runs, writes the same
// fluid files and its particles and DEM monitors, and starts again from the saved packing; what
// would overwrite an earlier run, or a bad scene, is refused with exit code 2 before anything is
// written; a run that cannot go on stops with exit code 3 and its last good state on disk.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/csv.hpp"
#include "../support/run_program.hpp"
#include "../support/temporary_directory.hpp"
#include "quicksand/io/field_writer.hpp"

using namespace quicksand;
using testing::csv_column;
using testing::csv_rows;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// A 4 x 8 bed of sand, packed in the lower half and carrying its buoyant weight, under clear water
// that leaves through the top: nothing moves.
std::string bed_scene(const fs::path& output, const std::string& extra = "") {
  return R"(title = "packed bed at rest"
[domain]
dimension = 2
length = [0.02, 0.04]
[mesh]
cells = [4, 8]
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
name = "sand"
diameter = 0.9e-3
density = 2680.0
restitution = 0.6
friction_angle = 30.0
[closures]
drag = "syamlal-obrien"
eps_star = 0.36
[initial]
bed_state = "equilibrium"
[[initial.regions]]
min = [0.0, 0.0]
max = [0.02, 0.02]
eps_s = [0.64]
[[boundaries]]
name = "top"
type = "pressure-outflow"
side = "y+"
pressure = 0.0
pressure_reference = "gauge"
)" + extra + R"(
[output]
directory = ")" + output.generic_string() + R"("
fields_every = 0.01
fields = ["eps_f", "eps_s", "p_excess", "u_f", "theta"]
[[output.probes]]
name = "centre"
from = [0.01, 0.0]
to = [0.01, 0.04]
points = 5
fields = ["p_excess", "eps_f"]
[[output.monitors]]
name = "outflow"
patch = "top"
)";
}

const char* const bed_time = R"(
[time]
end = 0.02
dt = 0.005
[numerics]
tolerance = 1.0e-6
linear_tolerance = 1.0e-8   # inner solves well below the outer tolerance: serial and 2-rank runs take the same steps
)";

fs::path write_scene(const fs::path& directory, const std::string& name, const std::string& text) {
  const fs::path file = directory / name;
  std::ofstream(file) << text;
  return file;
}

// The outputs with this extension, the checkpoint (checkpoint.h5, a run's state to restart from)
// left out.
std::vector<fs::path> files_in(const fs::path& directory, const std::string& extension) {
  std::vector<fs::path> files;
  if (!fs::is_directory(directory)) return files;
  for (const auto& entry : fs::directory_iterator(directory))
    if (entry.path().extension() == extension && entry.path().filename() != "checkpoint.h5") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string first_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  return line;
}

}  // namespace

TEST_CASE("quicksand run writes the fields, probes and monitors of a packed bed at rest", "[run]") {
  testing::TemporaryDirectory work("quicksand_run");
  const fs::path out = work.path() / "out";
  const fs::path scene = write_scene(work.path(), "bed.toml", bed_scene(out, bed_time));

  const testing::ProgramResult run = testing::run_quicksand("run \"" + scene.string() + "\"");
  INFO(run.out << run.err);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.out, Contains("summary: 32 cells, 4 steps (0 retried)"));
  CHECK_THAT(run.out, Contains("us per cell per step"));
  CHECK_THAT(run.out, Contains("t = 0.020000 s / 0.02 s (100.0%)"));

  {  // fields at t = 0, 0.01 and 0.02, interior cells only, in the XDMF index
    const std::string xmf = testing::read_text(out / "fields.xmf");
    for (const char* t : {"<Time Value=\"0\"/>", "<Time Value=\"0.01\"/>", "<Time Value=\"0.02\"/>"})
      CHECK_THAT(xmf, Contains(t));
    const auto h5 = files_in(out, ".h5");
    REQUIRE(h5.size() == 3);
    CHECK(fs::exists(out / "checkpoint.h5"));  // at 0.01 s, replaced by the one at the end
    CHECK_FALSE(fs::exists(out / "checkpoint.h5.part"));
    const double times[] = {0.0, 0.01, 0.02};
    for (std::size_t n = 0; n < h5.size(); ++n) {
      CHECK(io::read_attribute_double(h5[n], "time") == Approx(times[n]).margin(1e-12));
      CHECK_THAT(xmf, Contains(h5[n].filename().string()));
      const io::StoredField eps_f = io::read_field(h5[n], "eps_f");
      REQUIRE(eps_f.shape == std::vector<std::size_t>{8, 4});
      // x fastest from the bottom: packed sand below, clear water above.
      CHECK(eps_f.values.front() < 0.4);
      CHECK(eps_f.values.back() == Approx(1.0));
      const io::StoredField eps_s = io::read_field(h5[n], "eps_s_sand");
      for (std::size_t c = 0; c < eps_f.values.size(); ++c) CHECK(eps_f.values[c] + eps_s.values[c] == Approx(1.0));
      // Face velocities per axis, raw on the faces and averaged to the cells.
      CHECK(io::read_field(h5[n], "u_f_x_xface").shape == std::vector<std::size_t>{8, 5});
      CHECK(io::read_field(h5[n], "u_f_y_yface").shape == std::vector<std::size_t>{9, 4});
      CHECK(io::read_field(h5[n], "u_f_y").shape == std::vector<std::size_t>{8, 4});
      CHECK(io::read_field(h5[n], "p_excess").units == "Pa");
      // The algebraic granular temperature of a bed at rest: no strain, no fluctuation.
      const io::StoredField theta = io::read_field(h5[n], "theta_sand");
      CHECK(theta.units == "m2/s2");
      for (double value : theta.values) CHECK((value >= 0.0 && value < 1e-12));
    }
  }

  {  // one CSV per probe and field, a block of points per output time
    const fs::path probe = out / "probe_centre_eps_f.csv";
    REQUIRE(fs::exists(out / "probe_centre_p_excess.csv"));
    CHECK(first_line(probe) == "time [s],arc_length [m],x [m],y [m],z [m],eps_f [1]");
    const auto rows = csv_rows(probe);
    REQUIRE(rows.size() == 15);
    for (std::size_t r = 0; r < rows.size(); ++r) CHECK(rows[r][0] == Approx(0.01 * static_cast<double>(r / 5)).margin(1e-12));
    CHECK(rows[0][5] < 0.4);  // the bottom of the bed
    CHECK(rows[4][5] == Approx(1.0));  // clear water at the top
  }

  {  // the monitor records no flow through the outflow of a bed at rest, every step
    const fs::path monitor = out / "monitor_outflow.csv";
    CHECK(first_line(monitor) ==
          "time [s],fluid_mass_flow [kg/(m s)],fluid_volume_flow [m2/s],solids_mass_flow [kg/(m s)]");
    const auto rows = csv_rows(monitor);
    REQUIRE(rows.size() == 5);  // t = 0 and four steps
    for (const auto& row : rows) {
      CHECK(std::abs(row[1]) < 1e-9);
      CHECK(std::abs(row[3]) < 1e-9);
    }
    CHECK(rows.back()[0] == Approx(0.02));
  }

  {  // a second run into the same directory is refused and writes nothing; --overwrite replaces it
    std::vector<std::pair<fs::path, fs::file_time_type>> before;
    for (const auto& entry : fs::directory_iterator(out)) before.emplace_back(entry.path(), fs::last_write_time(entry.path()));
    const testing::ProgramResult again = testing::run_quicksand("run \"" + scene.string() + "\"");
    CHECK(again.exit_code == 2);
    CHECK_THAT(again.err, Contains("[output.directory]"));
    CHECK_THAT(again.err, Contains("earlier run (fields.xmf)"));
    CHECK_THAT(again.err, Contains("--overwrite"));
    std::size_t count = 0;
    for (const auto& entry : fs::directory_iterator(out)) {
      ++count;
      const auto was = std::find_if(before.begin(), before.end(), [&](const auto& b) { return b.first == entry.path(); });
      REQUIRE(was != before.end());
      CHECK(fs::last_write_time(entry.path()) == was->second);
    }
    CHECK(count == before.size());

    // A shorter run: the earlier run's later fields go, and so do its CSVs the new run does not
    // write (a probe since removed from the scene); a file of the user's stays. An end between
    // outputs is written too.
    { std::ofstream(out / "probe_removed_eps_f.csv") << "time [s]\n0\n"; }
    { std::ofstream(out / "notes.txt") << "the user's\n"; }
    const testing::ProgramResult replaced =
        testing::run_quicksand("run \"" + scene.string() + "\" --overwrite --end 0.015 --quiet");
    INFO(replaced.err);
    CHECK(replaced.exit_code == 0);
    CHECK_THAT(replaced.out, !Contains("t = 0.0"));  // quiet: no progress lines
    CHECK_THAT(replaced.out, Contains("summary: 32 cells, 3 steps"));
    const auto h5 = files_in(out, ".h5");
    REQUIRE(h5.size() == 3);
    CHECK(io::read_attribute_double(h5.back(), "time") == Approx(0.015));
    CHECK(csv_rows(out / "monitor_outflow.csv").size() == 4);
    CHECK_FALSE(fs::exists(out / "probe_removed_eps_f.csv"));
    CHECK(fs::exists(out / "notes.txt"));
  }
}

TEST_CASE("quicksand run refuses bad input with exit code 2, writing nothing", "[run]") {
  testing::TemporaryDirectory work("quicksand_run");
  const fs::path out = work.path() / "out";
  const fs::path scene = write_scene(work.path(), "bed.toml", bed_scene(out, bed_time));

  const testing::ProgramResult dem = testing::run_quicksand("run \"" + scene.string() + "\" --model cfd-dem");
  CHECK(dem.exit_code == 2);
  CHECK_THAT(dem.err, Contains("youngs_modulus"));

  const std::string dem_material = "\n[solids.dem]\nyoungs_modulus = 5.0e6\npoisson_ratio = 0.3\n";
  std::string dem_text = "model = \"cfd-dem\"\n" + bed_scene(out, bed_time);
  dem_text.insert(dem_text.find("[closures]"), dem_material);
  const fs::path dem_scene = write_scene(work.path(), "dem.toml", dem_text);
  const testing::ProgramResult dem_file = testing::run_quicksand("run \"" + dem_scene.string() + "\"");
  INFO(dem_file.err);
  CHECK(dem_file.exit_code == 2);
  CHECK_THAT(dem_file.err, Contains("[domain.dimension]"));
  CHECK_THAT(dem_file.err, Contains("3D"));

  const testing::ProgramResult bad =
      testing::run_quicksand(std::string("run \"") + QUICKSAND_TEST_DATA + "/bad_unknown_key.toml\"");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Contains("bad_unknown_key.toml:"));

  const testing::ProgramResult end = testing::run_quicksand("run \"" + scene.string() + "\" --end -1");
  CHECK(end.exit_code == 2);
  CHECK_THAT(end.err, Contains("--end"));
  const testing::ProgramResult option = testing::run_quicksand("run \"" + scene.string() + "\" --fast");
  CHECK(option.exit_code == 2);
  CHECK_THAT(option.err, Contains("unknown option \"--fast\""));
  const testing::ProgramResult missing = testing::run_quicksand("run");
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.err, Contains("usage: quicksand run SCENE.toml"));

  CHECK_FALSE(fs::exists(out));

  // An output directory the run cannot make (through a file) is refused before the first step,
  // naming output.directory, with exit code 2.
  const fs::path a_file = work.path() / "a_file";
  { std::ofstream(a_file) << "not a directory\n"; }
  const fs::path through_file = write_scene(work.path(), "through.toml", bed_scene(a_file / "out", bed_time));
  const testing::ProgramResult blocked = testing::run_quicksand("run \"" + through_file.string() + "\"");
  CHECK(blocked.exit_code == 2);
  CHECK_THAT(blocked.err, Contains("[output.directory]") && Contains("cannot be made or written in"));

  // A directory another run holds (its lock taken here by flock(1) for as long as the command
  // lasts) is refused, and nothing is written into it.
  const fs::path busy = work.path() / "busy";
  fs::create_directories(busy);
  const fs::path busy_scene = write_scene(work.path(), "busy.toml", bed_scene(busy, bed_time));
  const fs::path err = work.path() / "busy.err";
  const std::string command = "flock \"" + (busy / ".quicksand.lock").string() + "\" \"" + QUICKSAND_EXECUTABLE + "\" run \"" +
                              busy_scene.string() + "\" > /dev/null 2> \"" + err.string() + "\" < /dev/null";
  const int status = std::system(command.c_str());
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 2);
  CHECK_THAT(testing::read_text(err), Contains("[output.directory]") && Contains("another quicksand run is writing into it"));
  CHECK_FALSE(fs::exists(busy / "fields.xmf"));
}

TEST_CASE("quicksand run passes the options after -- to PETSc", "[run]") {
  testing::TemporaryDirectory work("quicksand_run");
  const fs::path scene = write_scene(work.path(), "bed.toml", bed_scene(work.path() / "out", bed_time));
  const testing::ProgramResult run =
      testing::run_quicksand("run \"" + scene.string() + "\" --end 0.005 --quiet -- -pressure_ksp_monitor");
  INFO(run.err);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Contains("KSP Residual norm"));
}

TEST_CASE("quicksand run that cannot go on stops with exit code 3 and its last good state written", "[run]") {
  testing::TemporaryDirectory work("quicksand_run");
  const fs::path out = work.path() / "out";
  // Water forced in at the bottom, one outer iteration allowed and a fixed step: the first step fails.
  const std::string inflow = R"(
[[boundaries]]
name = "inlet"
type = "velocity-inflow"
side = "y-"
velocity = 0.01
eps_s = [0.0]
[time]
end = 0.02
dt = 0.005
adaptive = false
[numerics]
tolerance = 1.0e-12
max_outer_iterations = 1
)";
  const fs::path scene = write_scene(work.path(), "inflow.toml", bed_scene(out, inflow));
  const testing::ProgramResult run = testing::run_quicksand("run \"" + scene.string() + "\"");
  INFO(run.out << run.err);
  CHECK(run.exit_code == 3);
  CHECK_THAT(run.err, Contains("stopped at t = 0 s"));
  CHECK_THAT(run.err, Contains("the last good state, t = 0 s, is written"));
  CHECK_THAT(run.out, Contains("summary: 32 cells, 0 steps"));
  const auto h5 = files_in(out, ".h5");
  REQUIRE(h5.size() == 1);
  CHECK(io::read_attribute_double(h5.front(), "time") == 0.0);
}

TEST_CASE("quicksand run on two MPI ranks writes the files of the serial run", "[run][mpi]") {
  // Open MPI's launcher (the flags below are its own); without it there is nothing to compare.
  if (std::system("mpiexec --version 2>/dev/null | grep -qiE 'open ?mpi|open-mpi|openrte'") != 0) {
    WARN("no Open MPI mpiexec on the PATH: the two-rank run is not checked");
    return;
  }
  testing::TemporaryDirectory work("quicksand_run");
  // Water forced in through the left half of the bottom: fields that vary along x and y, so a
  // gather in the wrong order cannot pass.
  const std::string seepage = R"(
[[boundaries]]
name = "inlet"
type = "velocity-inflow"
side = "y-"
x_range = [0.0, 0.01]
velocity = 0.002
eps_s = [0.0]
)" + std::string(bed_time);
  const fs::path serial = work.path() / "serial", parallel = work.path() / "parallel";
  const fs::path serial_scene = write_scene(work.path(), "serial.toml", bed_scene(serial, seepage));
  const fs::path parallel_scene = write_scene(work.path(), "parallel.toml", bed_scene(parallel, seepage));
  REQUIRE(testing::run_quicksand("run \"" + serial_scene.string() + "\" --quiet").exit_code == 0);
  const std::string launch = "mpiexec --allow-run-as-root --oversubscribe -n 2 \"" + std::string(QUICKSAND_EXECUTABLE) +
                             "\" run \"" + parallel_scene.string() + "\" --quiet >\"" + (work.path() / "mpi.out").string() +
                             "\" 2>&1 </dev/null";
  const int status = std::system(launch.c_str());
  INFO(testing::read_text(work.path() / "mpi.out"));
  REQUIRE(status == 0);
  CHECK_THAT(testing::read_text(work.path() / "mpi.out"), Contains("2 ranks"));

  const auto serial_h5 = files_in(serial, ".h5"), parallel_h5 = files_in(parallel, ".h5");
  REQUIRE(serial_h5.size() == 3);
  REQUIRE(parallel_h5.size() == serial_h5.size());
  // The bottom row of y-faces, x fastest: the inlet is the left two.
  const io::StoredField inlet = io::read_field(serial_h5.front(), "u_f_y_yface");
  REQUIRE(inlet.shape == std::vector<std::size_t>{9, 4});
  CHECK(inlet.values[0] == Approx(0.002));
  CHECK(inlet.values[1] == Approx(0.002));
  CHECK(inlet.values[2] == 0.0);
  CHECK(inlet.values[3] == 0.0);
  // The linear solvers' partitions differ, so the two agree to the solver tolerances.
  for (std::size_t n = 0; n < serial_h5.size(); ++n) {
    CHECK(serial_h5[n].filename() == parallel_h5[n].filename());
    for (const char* name : {"eps_f", "eps_s_sand", "p_excess", "u_f_x_xface", "u_f_y_yface"}) {
      INFO(serial_h5[n].filename().string() << " " << name);
      const io::StoredField a = io::read_field(serial_h5[n], name), b = io::read_field(parallel_h5[n], name);
      REQUIRE(a.shape == b.shape);
      double scale = 1e-30, difference = 0;
      for (std::size_t c = 0; c < a.values.size(); ++c) {
        scale = std::max(scale, std::abs(a.values[c]));
        difference = std::max(difference, std::abs(a.values[c] - b.values[c]));
      }
      CHECK(difference <= 1e-5 * scale);
    }
  }
  CHECK(testing::read_text(serial / "fields.xmf") == testing::read_text(parallel / "fields.xmf"));
  for (const char* csv : {"probe_centre_eps_f.csv", "probe_centre_p_excess.csv", "monitor_outflow.csv"}) {
    INFO(csv);
    const auto a = csv_rows(serial / csv), b = csv_rows(parallel / csv);
    REQUIRE(a.size() == b.size());
    std::vector<double> scale(a.front().size(), 1e-30);
    for (const auto& row : a)
      for (std::size_t c = 0; c < row.size(); ++c) scale[c] = std::max(scale[c], std::abs(row[c]));
    for (std::size_t r = 0; r < a.size(); ++r)
      for (std::size_t c = 0; c < a[r].size(); ++c) CHECK(std::abs(b[r][c] - a[r][c]) <= 1e-5 * scale[c]);
  }
  // Into the domain through the inlet, out through the top: 1000 kg/m3 x 0.002 m/s x 0.01 m.
  CHECK(csv_rows(parallel / "monitor_outflow.csv").back()[1] == Approx(-0.02).epsilon(1e-6));
}

namespace {

// A 4 x 4 mm periodic column of 1 mm spheres on a screen, 2 mm fluid cells, water at rest above.
std::string column_scene(const fs::path& output) {
  return R"(title = "small CFD-DEM column"
model = "cfd-dem"
[domain]
dimension = 3
length = [0.004, 0.004, 0.008]
periodic = ["x", "y"]
[mesh]
cells = [2, 2, 4]
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
name = "sand"
diameter = 1.0e-3
density = 2650.0
restitution = 0.6
friction_angle = 30.0
[solids.dem]
youngs_modulus = 8.0e6
poisson_ratio = 0.3
friction_coefficient = 0.5
rolling_friction = 0.1
[closures]
drag = "di-felice"
contact = "hertz-mindlin"
rolling_resistance = "constant-directional-torque"
eps_star = 0.4
[initial]
[[initial.regions]]
min = [0.0, 0.0, 0.0]
max = [0.004, 0.004, 0.004]
eps_s = [0.6]
[[boundaries]]
name = "inlet"
type = "pressure-inflow"
side = "z-"
pressure = 0.0
pressure_reference = "excess"
[[boundaries]]
name = "outlet"
type = "pressure-outflow"
side = "z+"
pressure = 0.0
pressure_reference = "gauge"
[time]
end = 0.03
dt = 1.0e-4
[output]
directory = ")" + output.generic_string() + R"("
fields_every = 0.015
[[output.probes]]
name = "axis"
from = [0.002, 0.002, 0.0]
to = [0.002, 0.002, 0.008]
points = 9
fields = ["p_excess", "eps_f"]
[[output.monitors]]
name = "discharge"
patch = "outlet"
[dem]
monitor_every = 0.005
[dem.packing]
rest_energy = 1.0e-6
[[dem.measurement_regions]]
name = "bed"
min = [0.0, 0.0, 0.0]
max = [0.004, 0.004, 0.008]
[[dem.measurement_regions]]
name = "ball"
centre = [0.002, 0.002, 0.002]
radius = 0.0015
)";
}

}  // namespace

TEST_CASE("quicksand run takes a CFD-DEM scene: packing, the fluid's files, particles and the bed's contact stress", "[run][cfd-dem]") {
  testing::TemporaryDirectory work("quicksand_run");
  const fs::path out = work.path() / "out";
  const fs::path scene = write_scene(work.path(), "column.toml", column_scene(out));
  const testing::ProgramResult first = testing::run_quicksand("run \"" + scene.string() + "\"");
  INFO(first.out << first.err);
  REQUIRE(first.exit_code == 0);
  CHECK_THAT(first.out, Contains("(packing made)"));
  // The two-fluid model's files under the same names, and the particles'.
  for (const char* name : {"fields.xmf", "probe_axis_p_excess.csv", "probe_axis_eps_f.csv", "monitor_discharge.csv", "particles.xmf",
                           "packing.txt", "dem.csv", "region_bed.csv"})
    CHECK(fs::exists(out / name));
  CHECK(files_in(out, ".h5").size() == 6);  // fields and particles at t = 0, 0.015 and 0.03 s
  const fs::path last_particles = out / "particles_000300.h5";
  REQUIRE(fs::exists(last_particles));
  const io::StoredField radius = io::read_field(last_particles, "radius");
  CHECK(radius.values.size() > 50);
  CHECK(radius.values.front() == Approx(0.5e-3));

  // The spheres' weight less their buoyancy, sum m g (1 - rho_f/rho_s), rests on the floor: the
  // fluid at rest gives each sphere -V grad p = its buoyancy. And taking each sphere's balance
  // against its height (tests/dem/test_packing.cpp), the bed's mean effective stress
  // sigma'_zz = sum_i m_i g' z_i / V over the measurement box, to the floor's contact points
  // (within a micrometre of z = 0) and the packing's residual motion: now and then a grain
  // perched on others topples (its speed grows e-fold in about sqrt(r / g') = 10 ms), and the
  // momentum it takes moves the floor's force by up to a fifth while it falls. So both are read
  // at the calmest sample (the least kinetic energy; every 5 ms), where the bed is at rest.
  const double volume_each = 4.0 / 3.0 * 3.14159265358979 * std::pow(0.5e-3, 3);
  const double buoyant_weight_each = (2650.0 - 1000.0) * volume_each * 9.81;
  const double spheres = static_cast<double>(radius.values.size());
  const std::vector<double> floor = csv_column(out / "dem.csv", "wall_z-_force");
  REQUIRE(floor.size() == 7);
  // t = 0: the settled packing already rests on the floor, to within its residual motion.
  CHECK(-floor.front() == Approx(spheres * buoyant_weight_each).epsilon(0.2));
  // The calmest of the samples with particle files (fields every 15 ms, at steps 150 and 300 of
  // 0.1 ms; dem.csv every 5 ms), after t = 0: the run starts its packing at rest, so t = 0's
  // kinetic energy is zero whatever residual motion the packing held.
  const std::vector<double> energy = csv_column(out / "dem.csv", "kinetic_energy_translational");
  const std::size_t calmest = energy.at(6) < energy.at(3) ? 6 : 3;
  CAPTURE(calmest, energy[calmest]);
  CHECK(-floor[calmest] == Approx(spheres * buoyant_weight_each).epsilon(0.02));
  // The fluid's state at t = 0 holds the bed already: the lower two cell layers (the spheres fill
  // 0-4.5 mm of 8) are packed, the top layer clear water.
  const io::StoredField start = io::read_field(out / "fields_000000.h5", "eps_f");
  REQUIRE(start.values.size() == 16);
  for (std::size_t c = 0; c < 4; ++c) CHECK(start.values[c] < 0.6);
  for (std::size_t c = 12; c < 16; ++c) CHECK(start.values[c] == 1.0);
  const io::StoredField position =
      io::read_field(out / (calmest == 3 ? "particles_000150.h5" : "particles_000300.h5"), "/particles/position");
  double moment = 0.0;
  for (std::size_t i = 0; i < radius.values.size(); ++i) moment += buoyant_weight_each * position.values[3 * i + 2];
  const std::vector<double> stress = csv_column(out / "region_bed.csv", "effective_stress_zz");
  REQUIRE(stress.size() == 7);  // dem.csv's rows, t = 0 included
  CHECK(stress[calmest] == Approx(moment / (0.004 * 0.004 * 0.008)).epsilon(0.02));
  CHECK(csv_column(out / "region_bed.csv", "spheres").back() == spheres);
  // The measurement sphere holds the spheres with their centre less than 1.5 mm from its own.
  long in_ball = 0;
  for (std::size_t i = 0; i < radius.values.size(); ++i) {
    const double dx = position.values[3 * i] - 0.002, dy = position.values[3 * i + 1] - 0.002, dz = position.values[3 * i + 2] - 0.002;
    if (dx * dx + dy * dy + dz * dz < 0.0015 * 0.0015) ++in_ball;
  }
  CHECK(in_ball > 0);
  CHECK(std::abs(csv_column(out / "region_ball.csv", "spheres").front() - static_cast<double>(in_ball)) <= 1.0);
  const std::vector<double> porosity = csv_column(out / "dem.csv", "porosity");
  CHECK(porosity.front() > 0.3);
  CHECK(porosity.front() < 0.5);

  // Again: the packing is read, and the run is the same.
  const testing::ProgramResult again = testing::run_quicksand("run \"" + scene.string() + "\" --overwrite");
  REQUIRE(again.exit_code == 0);
  CHECK_THAT(again.out, Contains("(packing read)"));
  CHECK(csv_column(out / "dem.csv", "wall_z-_force")[1] == floor[1]);

  // An end between two fluid steps (dt = 1e-4 s of 11 DEM steps, 9.09e-6 s each): the last one is
  // shortened to the 6 DEM steps that reach 2.5e-4 s, 28 in all, so the run stops there, at
  // 2.545e-4 s, not a fluid step later (it went on to 3e-4 s).
  const testing::ProgramResult short_run = testing::run_quicksand("run \"" + scene.string() + "\" --overwrite --end 0.00025 --quiet");
  INFO(short_run.out << short_run.err);
  REQUIRE(short_run.exit_code == 0);
  CHECK_THAT(short_run.out, Contains("3 fluid steps") && Contains("28 DEM steps") && Contains("-> 0.000254545 s"));

  // A scene whose sand or regions changed does not start from the old packing.
  std::string changed = column_scene(out);
  changed.replace(changed.find("rest_energy = 1.0e-6"), std::string("rest_energy = 1.0e-6").size(), "rest_energy = 1.0e-5");
  const fs::path changed_scene = write_scene(work.path(), "changed.toml", changed);
  const testing::ProgramResult stale = testing::run_quicksand("run \"" + changed_scene.string() + "\" --overwrite");
  CHECK(stale.exit_code == 2);
  CHECK_THAT(stale.err, Contains("[dem.packing.file]") && Contains("made from another scene") && Contains("\"packing\" differs"));
}
