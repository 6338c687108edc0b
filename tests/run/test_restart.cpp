// Checkpoint and restart of two-fluid runs, as a user meets them: a run stopped at a checkpoint
// and continued with --restart writes the files of the uninterrupted run bit for bit, with each
// outer coupling; a run killed with SIGKILL at any moment continues from its last checkpoint to
// the same end state, every file it lists readable; a restart that cannot be honoured (no
// checkpoint, another scene, a checkpoint at the end, CFD-DEM) is refused with exit code 2.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "../support/run_program.hpp"
#include "../support/temporary_directory.hpp"
#include "quicksand/io/field_writer.hpp"

using namespace quicksand;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// Water forced in through the left half of the bottom of a packed sand bed: the bed loosens over
// the inlet, so the fields change from step to step and along both axes. Steps of 5 ms grow and
// land on the 10 ms outputs and checkpoints. A coupling named "<coupling>, pde" takes the
// transported granular temperature (part of the checkpoint then) with that coupling.
std::string seepage_scene(const fs::path& output, std::string coupling, int nx = 4, int ny = 8, double end = 0.04,
                          double checkpoint_every = 0.01) {
  const std::string pde_suffix = ", pde";
  const bool pde = coupling.size() > pde_suffix.size() && coupling.ends_with(pde_suffix);
  if (pde) coupling.resize(coupling.size() - pde_suffix.size());
  return R"(title = "seepage into a packed bed"
[domain]
dimension = 2
length = [0.02, 0.04]
[mesh]
cells = [)" + std::to_string(nx) + ", " + std::to_string(ny) + R"(]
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
granular_temperature = ")" + std::string(pde ? "pde" : "algebraic") + R"("
[initial]
bed_state = "equilibrium"
[[initial.regions]]
min = [0.0, 0.0]
max = [0.02, 0.02]
eps_s = [0.64]
[[boundaries]]
name = "inlet"
type = "velocity-inflow"
side = "y-"
x_range = [0.0, 0.01]
velocity = 0.01
eps_s = [0.0]
[[boundaries]]
name = "top"
type = "pressure-outflow"
side = "y+"
pressure = 0.0
pressure_reference = "gauge"
[time]
end = )" + std::to_string(end) + R"(
dt = 0.002
dt_max = 0.005
[numerics]
coupling = ")" + coupling + R"("
[output]
directory = ")" + output.generic_string() + R"("
fields_every = 0.01
checkpoint_every = )" + std::to_string(checkpoint_every) + R"(
fields = ["eps_f", "eps_s", "p", "p_excess", "u_f", "u_s", "theta"]
[[output.probes]]
name = "centre"
from = [0.01, 0.0]
to = [0.01, 0.04]
points = 5
every = 0.005
fields = ["p_excess", "eps_f"]
[[output.monitors]]
name = "outflow"
patch = "top"
)";
}

fs::path write_scene(const fs::path& directory, const std::string& name, const std::string& text) {
  const fs::path file = directory / name;
  std::ofstream(file) << text;
  return file;
}

std::vector<fs::path> field_outputs(const fs::path& directory) {
  std::vector<fs::path> files;
  const std::regex output(R"(fields_[0-9]{6}\.h5)");
  for (const auto& entry : fs::directory_iterator(directory))
    if (std::regex_match(entry.path().filename().string(), output)) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Every field output, every CSV and the .xmf's list of times: the same, value for value.
void require_same_files(const fs::path& expected, const fs::path& got) {
  const auto a = field_outputs(expected), b = field_outputs(got);
  REQUIRE(a.size() == b.size());
  for (std::size_t n = 0; n < a.size(); ++n) {
    REQUIRE(a[n].filename() == b[n].filename());
    CHECK(io::read_attribute_double(a[n], "time") == io::read_attribute_double(b[n], "time"));
    for (const char* name : {"eps_f", "eps_s_sand", "p", "p_excess", "u_f_x_xface", "u_f_y_yface", "u_s_sand_x_xface",
                             "u_s_sand_y_yface", "theta_sand"}) {
      INFO(a[n].filename().string() << " " << name);
      const io::StoredField x = io::read_field(a[n], name), y = io::read_field(b[n], name);
      REQUIRE(x.shape == y.shape);
      CHECK(x.values == y.values);  // bit for bit
    }
  }
  for (const char* csv : {"probe_centre_eps_f.csv", "probe_centre_p_excess.csv", "monitor_outflow.csv"}) {
    INFO(csv);
    // Written to 17 significant digits: equal text is equal doubles.
    CHECK(testing::read_text(expected / csv) == testing::read_text(got / csv));
  }
  const std::regex time_value(R"re(<Time Value="([^"]+)")re");
  auto times = [&](const fs::path& xmf) {
    std::vector<std::string> found;
    const std::string text = testing::read_text(xmf);
    for (auto it = std::sregex_iterator(text.begin(), text.end(), time_value); it != std::sregex_iterator(); ++it)
      found.push_back((*it)[1]);
    return found;
  };
  CHECK(times(expected / "fields.xmf") == times(got / "fields.xmf"));
}

// Every .h5 the .xmf names exists and reads.
void require_listed_files_read(const fs::path& directory) {
  const std::string xmf = testing::read_text(directory / "fields.xmf");
  const std::regex item(R"((fields_[0-9]{6}\.h5):/fields/([A-Za-z0-9_]+))");
  int items = 0;
  for (auto it = std::sregex_iterator(xmf.begin(), xmf.end(), item); it != std::sregex_iterator(); ++it, ++items) {
    INFO((*it)[0]);
    REQUIRE(fs::exists(directory / (*it)[1].str()));
    CHECK_FALSE(io::read_field(directory / (*it)[1].str(), (*it)[2].str()).values.empty());
  }
  CHECK(items > 0);
}

// `quicksand run SCENE --quiet`, killed with SIGKILL after `seconds` of wall time.
void run_killed_after(const fs::path& scene, double seconds) {
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execl(QUICKSAND_EXECUTABLE, "quicksand", "run", scene.c_str(), "--quiet", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
}

// A kill that came after the run's last checkpoint, the one at its end (on a loaded machine the
// killed run can outpace the timed one), left a finished run: its --restart is refused because
// there is nothing left to run, and its files are the whole run's.
bool run_had_finished(const testing::ProgramResult& restart) {
  return restart.exit_code == 2 && restart.err.find("not before the end") != std::string::npos;
}

}  // namespace

TEST_CASE("a two-fluid run continued from its checkpoint repeats the uninterrupted run bit for bit", "[run][restart]") {
  const std::string coupling = GENERATE(as<std::string>{}, "segregated", "anderson", "coupled", "anderson, pde");
  INFO("coupling = " << coupling);
  testing::TemporaryDirectory work("quicksand_restart");
  const fs::path whole = work.path() / "whole", pieces = work.path() / "pieces";
  const fs::path whole_scene = write_scene(work.path(), "whole.toml", seepage_scene(whole, coupling));
  const fs::path pieces_scene = write_scene(work.path(), "pieces.toml", seepage_scene(pieces, coupling));
  const testing::ProgramResult uninterrupted = testing::run_quicksand("run \"" + whole_scene.string() + "\" --quiet");
  INFO(uninterrupted.out << uninterrupted.err);
  REQUIRE(uninterrupted.exit_code == 0);

  // Stopped at the 20 ms checkpoint (an --end on a checkpoint time lands there as the whole run
  // does), then continued to the scene's end in two more pieces.
  REQUIRE(testing::run_quicksand("run \"" + pieces_scene.string() + "\" --quiet --end 0.02").exit_code == 0);
  const testing::ProgramResult second = testing::run_quicksand("run \"" + pieces_scene.string() + "\" --restart --end 0.03");
  INFO(second.out << second.err);
  REQUIRE(second.exit_code == 0);
  CHECK_THAT(second.out, Contains("restarted from") && Contains("at t = 0.02 s"));
  CHECK_THAT(second.out, Contains("t = 0.02 -> 0.03 s"));
  REQUIRE(testing::run_quicksand("run \"" + pieces_scene.string() + "\" --restart --quiet").exit_code == 0);
  require_same_files(whole, pieces);
  // The bed did move: the outputs compared are not a state at rest.
  const auto outputs = field_outputs(whole);
  REQUIRE(outputs.size() >= 3);
  const io::StoredField first = io::read_field(outputs.front(), "eps_f"), last = io::read_field(outputs.back(), "eps_f");
  double change = 0;
  for (std::size_t c = 0; c < first.values.size(); ++c) change = std::max(change, std::abs(last.values[c] - first.values[c]));
  CHECK(change > 1e-3);
}

TEST_CASE("a two-fluid run killed at any moment continues from its last checkpoint to the uninterrupted end", "[run][restart]") {
  testing::TemporaryDirectory work("quicksand_kill");
  // 16 x 32 cells over 0.1 s with a checkpoint every 5 ms: about a second of run for the kills
  // to fall into.
  auto scene = [&](const fs::path& output) { return seepage_scene(output, "anderson", 16, 32, 0.1, 0.005); };
  const fs::path whole = work.path() / "whole";
  const fs::path whole_scene = write_scene(work.path(), "whole.toml", scene(whole));
  const auto started = std::chrono::steady_clock::now();
  REQUIRE(testing::run_quicksand("run \"" + whole_scene.string() + "\" --quiet").exit_code == 0);
  const double run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  for (const double moment : {0.15, 0.45, 0.8}) {
    INFO("killed at " << moment << " of the run's wall time");
    const fs::path killed = work.path() / ("killed_" + std::to_string(static_cast<int>(100 * moment)));
    const fs::path killed_scene = write_scene(work.path(), killed.filename().string() + ".toml", scene(killed));
    run_killed_after(killed_scene, moment * run_seconds);
    // Whatever the kill left is readable, and a restart takes it to the end (a run killed before
    // its first checkpoint has none: it starts again).
    if (fs::exists(killed / "fields.xmf")) require_listed_files_read(killed);
    const bool has_checkpoint = fs::exists(killed / "checkpoint.h5");
    const testing::ProgramResult resumed =
        testing::run_quicksand("run \"" + killed_scene.string() + "\" --quiet " + (has_checkpoint ? "--restart" : "--overwrite"));
    INFO(resumed.out << resumed.err);
    REQUIRE((resumed.exit_code == 0 || run_had_finished(resumed)));
    require_same_files(whole, killed);
    require_listed_files_read(killed);
  }
}

TEST_CASE("a restart that cannot continue the run is refused with exit code 2, naming why", "[run][restart]") {
  testing::TemporaryDirectory work("quicksand_restart_refused");
  const fs::path output = work.path() / "out";
  const fs::path scene = write_scene(work.path(), "scene.toml", seepage_scene(output, "anderson", 4, 8, 0.02));

  const testing::ProgramResult nothing = testing::run_quicksand("run \"" + scene.string() + "\" --restart");
  CHECK(nothing.exit_code == 2);
  CHECK_THAT(nothing.err, Contains("output.directory") && Contains("holds no checkpoint.h5 to restart from"));

  REQUIRE(testing::run_quicksand("run \"" + scene.string() + "\" --quiet").exit_code == 0);
  // The run ended at its end: continuing needs a later one.
  const testing::ProgramResult at_end = testing::run_quicksand("run \"" + scene.string() + "\" --restart");
  CHECK(at_end.exit_code == 2);
  CHECK_THAT(at_end.err, Contains("the checkpoint is at t = 0.02 s, not before the end t = 0.02 s"));
  const testing::ProgramResult further = testing::run_quicksand("run \"" + scene.string() + "\" --restart --end 0.03");
  INFO(further.out << further.err);
  CHECK(further.exit_code == 0);
  CHECK_THAT(further.out, Contains("t = 0.02 -> 0.03 s"));

  // Another time step and another drag: both named, with their values then and now.
  std::string changed = seepage_scene(output, "anderson", 4, 8, 0.04);
  changed.replace(changed.find("dt = 0.002"), 10, "dt = 0.001");
  changed.replace(changed.find("\"syamlal-obrien\""), 16, "\"wen-yu\"");
  const fs::path other = write_scene(work.path(), "other.toml", changed);
  const testing::ProgramResult refused = testing::run_quicksand("run \"" + other.string() + "\" --restart");
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.err, Contains("the checkpoint was written by a run of another scene") && Contains("time.dt = 0.002 before, 0.001 now") &&
                              Contains("closures.drag") && Contains("wen-yu"));

  const testing::ProgramResult both = testing::run_quicksand("run \"" + scene.string() + "\" --restart --overwrite");
  CHECK(both.exit_code == 2);
  CHECK_THAT(both.err, Contains("give one of them"));
}

TEST_CASE("on two MPI ranks a restart repeats the two-rank run bit for bit, and the checkpoint reads on one rank", "[run][restart][mpi]") {
  if (std::system("mpiexec --version 2>/dev/null | grep -qiE 'open ?mpi|open-mpi|openrte'") != 0) {
    WARN("no Open MPI mpiexec on the PATH: the two-rank restart is not checked");
    return;
  }
  testing::TemporaryDirectory work("quicksand_restart_mpi");
  const fs::path whole = work.path() / "whole", pieces = work.path() / "pieces";
  const fs::path whole_scene = write_scene(work.path(), "whole.toml", seepage_scene(whole, "anderson", 4, 8, 0.03));
  const fs::path pieces_scene = write_scene(work.path(), "pieces.toml", seepage_scene(pieces, "anderson", 4, 8, 0.03));
  auto on_two_ranks = [&](const fs::path& scene, const std::string& options) {
    const std::string launch = "mpiexec --allow-run-as-root --oversubscribe -n 2 \"" + std::string(QUICKSAND_EXECUTABLE) + "\" run \"" +
                               scene.string() + "\" --quiet " + options + " >\"" + (work.path() / "mpi.out").string() + "\" 2>&1 </dev/null";
    const int status = std::system(launch.c_str());
    INFO(testing::read_text(work.path() / "mpi.out"));
    REQUIRE(status == 0);
  };
  on_two_ranks(whole_scene, "");
  on_two_ranks(pieces_scene, "--end 0.01");
  on_two_ranks(pieces_scene, "--restart");
  require_same_files(whole, pieces);
  const testing::ProgramResult serial = testing::run_quicksand("run \"" + pieces_scene.string() + "\" --restart --end 0.04");
  INFO(serial.out << serial.err);
  CHECK(serial.exit_code == 0);
  CHECK_THAT(serial.out, Contains("t = 0.03 -> 0.04 s") && Contains("1 rank"));
}

TEST_CASE("a stepped-pressure protocol continues from a checkpoint where it stood", "[run][restart]") {
  // The seepage column of seed 003 as a two-fluid run: six pressure steps, the bed failing in the
  // last; the checkpoint at 0.25 s falls in the protocol's second step.
  testing::TemporaryDirectory work("quicksand_restart_protocol");
  const std::string example = testing::read_text(fs::path(QUICKSAND_SOURCE_DIR) / "examples/upward_seepage_column.toml");
  const std::regex directory_line(R"(\ndirectory = [^\n]*)");
  auto scene = [&](const std::string& name) {
    return write_scene(work.path(), name + ".toml",
                       std::regex_replace(example, directory_line, "\ndirectory = \"" + (work.path() / name).generic_string() + "\""));
  };
  const fs::path whole = scene("whole"), pieces = scene("pieces");
  const testing::ProgramResult uninterrupted = testing::run_quicksand("run \"" + whole.string() + "\" --model tfm --quiet");
  INFO(uninterrupted.out << uninterrupted.err);
  REQUIRE(uninterrupted.exit_code == 0);
  CHECK_THAT(uninterrupted.out, Contains("protocol: the bed failed at step 5"));
  REQUIRE(testing::run_quicksand("run \"" + pieces.string() + "\" --model tfm --quiet --end 0.25").exit_code == 0);
  const testing::ProgramResult resumed = testing::run_quicksand("run \"" + pieces.string() + "\" --model tfm --quiet --restart");
  INFO(resumed.out << resumed.err);
  REQUIRE(resumed.exit_code == 0);
  CHECK_THAT(resumed.out, Contains("protocol: the bed failed at step 5"));
  for (const char* csv : {"protocol.csv", "monitor_discharge.csv", "probe_axis_eps_f.csv", "probe_axis_p_excess.csv"}) {
    INFO(csv);
    CHECK(testing::read_text(work.path() / "whole" / csv) == testing::read_text(work.path() / "pieces" / csv));
  }
}

namespace {

// A 4 x 4 mm periodic column of 1 mm spheres on a screen under water at rest, water forced up
// through it at 0.5 times its weight: the spheres move a little, the fluid and their contacts
// change step by step. With the DEM's energy budget, whose sums dem.csv writes and the
// checkpoint carries.
std::string column_scene(const fs::path& output, double end) {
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
pressure = 30.0
pressure_reference = "excess"
[[boundaries]]
name = "outlet"
type = "pressure-outflow"
side = "z+"
pressure = 0.0
pressure_reference = "gauge"
[time]
end = )" + std::to_string(end) + R"(
dt = 1.0e-4
[output]
directory = ")" + output.generic_string() + R"("
fields_every = 0.01
checkpoint_every = 0.01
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
energy_budget = true
[dem.packing]
rest_energy = 1.0e-6
[[dem.measurement_regions]]
name = "bed"
min = [0.0, 0.0, 0.0]
max = [0.004, 0.004, 0.008]
)";
}

// The CSVs and every particle and field output of two CFD-DEM runs: equal, value for value.
void require_same_cfd_dem_files(const fs::path& expected, const fs::path& got) {
  for (const char* csv : {"dem.csv", "region_bed.csv", "monitor_discharge.csv", "probe_axis_p_excess.csv", "probe_axis_eps_f.csv"}) {
    INFO(csv);
    CHECK(testing::read_text(expected / csv) == testing::read_text(got / csv));
  }
  std::vector<fs::path> outputs;
  for (const auto& entry : fs::directory_iterator(expected))
    if (entry.path().extension() == ".h5" && entry.path().filename() != "checkpoint.h5") outputs.push_back(entry.path().filename());
  CHECK(outputs.size() >= 6);
  for (const fs::path& name : outputs) {
    INFO(name.string());
    REQUIRE(fs::exists(got / name));
    const bool particles = name.string().rfind("particles_", 0) == 0;
    for (const char* field : particles ? std::vector<const char*>{"/particles/position", "velocity", "angular_velocity", "id"}
                                       : std::vector<const char*>{"eps_f", "p", "u_f_z_zface"}) {
      INFO(field);
      CHECK(io::read_field(expected / name, field).values == io::read_field(got / name, field).values);
    }
  }
}

}  // namespace

TEST_CASE("a CFD-DEM run continued from its checkpoint repeats the uninterrupted run bit for bit", "[run][restart][cfd-dem]") {
  testing::TemporaryDirectory work("quicksand_restart_cfd_dem");
  const fs::path whole = work.path() / "whole", pieces = work.path() / "pieces";
  const fs::path whole_scene = write_scene(work.path(), "whole.toml", column_scene(whole, 0.04));
  const fs::path pieces_scene = write_scene(work.path(), "pieces.toml", column_scene(pieces, 0.04));
  const testing::ProgramResult uninterrupted = testing::run_quicksand("run \"" + whole_scene.string() + "\" --quiet");
  INFO(uninterrupted.out << uninterrupted.err);
  REQUIRE(uninterrupted.exit_code == 0);
  // The same packing (the first run made and saved it), then the run in three pieces.
  fs::create_directories(pieces);
  fs::copy_file(whole / "packing.txt", pieces / "packing.txt");
  REQUIRE(testing::run_quicksand("run \"" + pieces_scene.string() + "\" --quiet --end 0.01").exit_code == 0);
  const testing::ProgramResult second = testing::run_quicksand("run \"" + pieces_scene.string() + "\" --restart --end 0.03");
  INFO(second.out << second.err);
  REQUIRE(second.exit_code == 0);
  CHECK_THAT(second.out, Contains("restarted from") && Contains("at t = 0.01 s"));
  REQUIRE(testing::run_quicksand("run \"" + pieces_scene.string() + "\" --restart --quiet").exit_code == 0);
  require_same_cfd_dem_files(whole, pieces);
  // The spheres did move between the outputs compared.
  const auto first = io::read_field(whole / "particles_000000.h5", "/particles/position"),
             last = io::read_field(whole / "particles_000400.h5", "/particles/position");
  double moved = 0;
  for (std::size_t c = 0; c < first.values.size(); ++c) moved = std::max(moved, std::abs(last.values[c] - first.values[c]));
  CHECK(moved > 1e-7);

  // A two-fluid checkpoint is not a CFD-DEM one.
  const testing::ProgramResult crossed = testing::run_quicksand("run \"" + pieces_scene.string() + "\" --model tfm --restart --end 0.05");
  CHECK(crossed.exit_code == 2);
  CHECK_THAT(crossed.err, Contains("written by a CFD-DEM run, and this is a two-fluid run"));
}

TEST_CASE("a CFD-DEM run killed at any moment continues from its last checkpoint to the uninterrupted end", "[run][restart][cfd-dem]") {
  testing::TemporaryDirectory work("quicksand_kill_cfd_dem");
  const fs::path whole = work.path() / "whole";
  const fs::path whole_scene = write_scene(work.path(), "whole.toml", column_scene(whole, 0.2));
  const auto started = std::chrono::steady_clock::now();
  REQUIRE(testing::run_quicksand("run \"" + whole_scene.string() + "\" --quiet").exit_code == 0);
  const double run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  for (const double moment : {0.3, 0.75}) {
    INFO("killed at " << moment << " of the run's wall time");
    const fs::path killed = work.path() / ("killed_" + std::to_string(static_cast<int>(100 * moment)));
    const fs::path killed_scene = write_scene(work.path(), killed.filename().string() + ".toml", column_scene(killed, 0.2));
    fs::create_directories(killed);
    fs::copy_file(whole / "packing.txt", killed / "packing.txt");
    run_killed_after(killed_scene, moment * run_seconds);
    const bool has_checkpoint = fs::exists(killed / "checkpoint.h5");
    const testing::ProgramResult resumed =
        testing::run_quicksand("run \"" + killed_scene.string() + "\" --quiet " + (has_checkpoint ? "--restart" : "--overwrite"));
    INFO(resumed.out << resumed.err);
    REQUIRE((resumed.exit_code == 0 || run_had_finished(resumed)));
    require_same_cfd_dem_files(whole, killed);
  }
}
