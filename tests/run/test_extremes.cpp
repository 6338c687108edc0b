// Two-fluid runs at the extremes a demanding user reaches: steps 10 and 100 times the usual with
// the adaptive control on and off, 190 kPa on the coarse leaking pipe, 0.1 mm grains, 3 mm
// grains beside 0.5 mm ones, a bed at its packing limit everywhere, no solids at all, a fully
// fluidized bed, and a box periodic on every side. Each runs a few steps and either finishes
// (exit 0) or stops cleanly (exit 3, the reason on stderr, its last good state on disk); never
// another exit code, a signal, or a NaN or inf in a file it wrote.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <system_error>
#include <vector>

#include "../support/run_program.hpp"
#include "../support/temporary_directory.hpp"
#include "quicksand/io/field_writer.hpp"

using namespace quicksand;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// A 0.02 x 0.04 m box, sand packed in its lower half, water forced in through the left half of
// the bottom and leaving through the top. Each case edits this text.
const std::string seepage_bed = R"(title = "extreme"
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
end = 0.02
dt = 0.002
dt_max = 0.005
[output]
fields_every = 0.01
[[output.monitors]]
name = "outflow"
patch = "top"
)";

std::string replaced(std::string text, const std::string& what, const std::string& by) {
  const std::size_t at = text.find(what);
  REQUIRE(at != std::string::npos);
  return text.replace(at, what.size(), by);
}

// Every number in the run's CSVs and in every field its .xmf lists is finite.
void require_finite_outputs(const fs::path& directory) {
  for (const auto& entry : fs::directory_iterator(directory)) {
    if (entry.path().extension() != ".csv") continue;
    const std::string text = testing::read_text(entry.path());
    INFO(entry.path().filename().string());
    CHECK(text.find("nan") == std::string::npos);
    CHECK(text.find("inf") == std::string::npos);
  }
  const std::string xmf = testing::read_text(directory / "fields.xmf");
  const std::regex item(R"((fields_[0-9]{6}\.h5):/fields/([A-Za-z0-9_]+))");
  int fields = 0;
  for (auto it = std::sregex_iterator(xmf.begin(), xmf.end(), item); it != std::sregex_iterator(); ++it, ++fields) {
    const io::StoredField field = io::read_field(directory / (*it)[1].str(), (*it)[2].str());
    bool finite = true;
    for (double v : field.values) finite = finite && std::isfinite(v);
    INFO((*it)[0]);
    CHECK(finite);
  }
  CHECK(fields > 0);
}

// The bed with steps of dt (adaptive up to dt, or fixed) over `end`, writing its fields at the
// end only, so that no output time shortens the steps.
std::string with_steps(double dt, bool adaptive, double end) {
  const std::string time = "[time]\nend = " + std::to_string(end) + "\ndt = " + std::to_string(dt) + "\ndt_max = " + std::to_string(dt) +
                           "\nadaptive = " + (adaptive ? "true" : "false") + "\n";
  return replaced(replaced(seepage_bed, "[time]\nend = 0.02\ndt = 0.002\ndt_max = 0.005\n", time), "fields_every = 0.01",
                  "fields_every = " + std::to_string(end));
}

struct Extreme {
  std::string name;
  std::string scene;        // without [output] directory
  std::string options;      // for quicksand run
};

}  // namespace

TEST_CASE("two-fluid runs at the extremes finish or stop cleanly, and write no NaN", "[run][extremes]") {
  const std::string example = testing::read_text(fs::path(QUICKSAND_SOURCE_DIR) / "examples/leaking_pipe_2d_coarse.toml");
  std::vector<Extreme> cases{
      {"steps 10x the usual, adaptive", with_steps(0.02, true, 0.1), ""},
      {"steps 100x the usual, adaptive", with_steps(0.2, true, 1.0), ""},
      {"steps 10x the usual, fixed", with_steps(0.02, false, 0.1), ""},
      {"steps 100x the usual, fixed", with_steps(0.2, false, 1.0), ""},
      {"0.1 mm grains", replaced(seepage_bed, "diameter = 0.9e-3", "diameter = 1.0e-4"), ""},
      {"3 mm grains beside 0.5 mm ones",
       replaced(replaced(replaced(replaced(seepage_bed, "name = \"sand\"\ndiameter = 0.9e-3", "name = \"gravel\"\ndiameter = 3.0e-3"),
                                  "friction_angle = 30.0\n",
                                  "friction_angle = 30.0\n[[solids]]\nname = \"fine\"\ndiameter = 0.5e-3\ndensity = 2680.0\nrestitution = 0.6\n"
                                  "friction_angle = 30.0\n"),
                         "eps_s = [0.64]", "eps_s = [0.32, 0.3]"),
                "eps_s = [0.0]", "eps_s = [0.0, 0.0]"),
       ""},
      {"a bed at its packing limit everywhere",
       replaced(replaced(seepage_bed, "max = [0.02, 0.02]", "max = [0.02, 0.04]"), "bed_state = \"equilibrium\"", "bed_state = \"as-filled\""), ""},
      {"no solids", replaced(seepage_bed, "eps_s = [0.64]", "eps_s = [0.0]"), ""},
      {"a fully fluidized bed", replaced(replaced(seepage_bed, "eps_s = [0.64]", "eps_s = [0.3]"), "velocity = 0.01", "velocity = 0.5"), ""},
      {"every side periodic",
       replaced(replaced(replaced(seepage_bed, "bed_state = \"equilibrium\"", "bed_state = \"as-filled\""), "length = [0.02, 0.04]",
                         "length = [0.02, 0.04]\nperiodic = [\"x\", \"y\"]"),
                seepage_bed.substr(seepage_bed.find("[[boundaries]]"), seepage_bed.find("[time]") - seepage_bed.find("[[boundaries]]")), ""),
       ""},
      {"190 kPa on the coarse leaking pipe", replaced(example, "pressure = 27.0e3 ", "pressure = 190.0e3 "), "--end 0.0005"},
  };
  // The periodic box has no patch for the monitor.
  cases[9].scene = replaced(cases[9].scene, "[[output.monitors]]\nname = \"outflow\"\npatch = \"top\"\n", "");

  testing::TemporaryDirectory work("quicksand_extremes");
  for (std::size_t n = 0; n < cases.size(); ++n) {
    const Extreme& c = cases[n];
    INFO(c.name);
    const fs::path output = work.path() / ("case_" + std::to_string(n));
    std::string scene = c.scene;
    // The scene's own [output] directory, if it has one, gives way to this case's.
    scene = std::regex_replace(scene, std::regex(R"(\ndirectory = [^\n]*)"), "");
    scene = replaced(scene, "[output]\n", "[output]\ndirectory = \"" + output.generic_string() + "\"\n");
    const fs::path file = work.path() / ("case_" + std::to_string(n) + ".toml");
    std::ofstream(file) << scene;
    const testing::ProgramResult run = testing::run_quicksand("run \"" + file.string() + "\" --quiet " + c.options);
    INFO(run.out << run.err);
    REQUIRE((run.exit_code == 0 || run.exit_code == 3));
    CHECK_THAT(run.out, Contains("summary:"));
    if (run.exit_code == 3) CHECK_THAT(run.err, Contains("quicksand run:"));
    require_finite_outputs(output);
  }
}

TEST_CASE("a run whose output directory is removed while it runs stops with exit code 2 naming output.directory", "[run][extremes]") {
  testing::TemporaryDirectory work("quicksand_removed");
  const fs::path output = work.path() / "out";
  // Small steps over a long time: the run is still going when its directory goes.
  std::string scene = replaced(with_steps(1e-4, false, 10.0), "fields_every = 10.000000", "fields_every = 0.001");
  scene = replaced(scene, "[output]\n", "[output]\ndirectory = \"" + output.generic_string() + "\"\n");
  const fs::path file = work.path() / "scene.toml";
  std::ofstream(file) << scene;
  const fs::path err = work.path() / "err.txt";
  const std::string command = "( \"" + std::string(QUICKSAND_EXECUTABLE) + "\" run \"" + file.string() + "\" --quiet 2>\"" +
                              err.string() + "\"; echo $? >\"" + (work.path() / "code.txt").string() + "\" ) &";
  REQUIRE(std::system(command.c_str()) == 0);
  for (int waited = 0; waited < 200 && !fs::exists(output / "fields_000020.h5"); ++waited)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  REQUIRE(fs::exists(output / "fields_000020.h5"));
  // The run keeps writing while the folder goes: remove until it is gone.
  for (int tries = 0; tries < 100 && fs::exists(output); ++tries) {
    std::error_code ignored;
    fs::remove_all(output, ignored);
  }
  for (int waited = 0; waited < 200 && !fs::exists(work.path() / "code.txt"); ++waited)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the code's line is written
  const std::string message = testing::read_text(err);
  INFO(message);
  CHECK(testing::read_text(work.path() / "code.txt") == "2\n");
  CHECK_THAT(message, Contains("[output.directory] \"" + output.string() + "\": the run's outputs can no longer be written"));
  // The file that could not be made, in the directory that went (the system's reason after it
  // depends on which call found it gone: HDF5's stat, or the open).
  CHECK_THAT(message, Contains("can no longer be written (") && Contains(output.string() + "/"));
  CHECK(message.find('\n') == message.size() - 1);
}
