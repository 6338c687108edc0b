// The ramped-pressure protocol (seed 002's rising head) in a run: the seepage column of seed 003
// as a two-fluid run, its inlet's excess pressure raised at a set rate instead of in steps.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../support/csv.hpp"
#include "../support/run_program.hpp"
#include "../support/temporary_directory.hpp"

using namespace quicksand;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// The example column with its [protocol] a ramp from 0 at 400 Pa/s to 400 Pa (i about 2.5), a
// record every 0.02 s, written to work/name.toml with its output in work/name/.
fs::path ramp_scene(const fs::path& work, const std::string& name) {
  std::string text =
      testing::with_output_directory(testing::read_text(fs::path(QUICKSAND_SOURCE_DIR) / "examples/upward_seepage_column.toml"), work / name);
  const std::size_t protocol = text.find("\n[protocol]");
  REQUIRE(protocol != std::string::npos);
  std::size_t end = text.find("\n[", protocol + 1);
  if (end == std::string::npos) end = text.size();
  text.replace(protocol, end - protocol,
               "\n[protocol]\nkind = \"ramped-pressure\"\npatch = \"inlet\"\nstart_pressure = 0.0\nrate = 400.0\nend_pressure = 400.0\n"
               "record_every = 0.02\nfailure_heave = 0.1\n");
  const fs::path file = work / (name + ".toml");
  std::ofstream(file) << text;
  return file;
}

}  // namespace

TEST_CASE("a ramped-pressure protocol raises the inlet at its rate, and the bed holds until past Terzaghi's gradient", "[run][protocol]") {
  testing::TemporaryDirectory work("quicksand_ramp");
  const fs::path scene = ramp_scene(work.path(), "ramp");
  const testing::ProgramResult run = testing::run_quicksand("run \"" + scene.string() + "\" --model tfm --quiet");
  INFO(run.out << run.err);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.out, Contains("protocol: the bed failed on the ramp at"));
  const fs::path csv = work.path() / "ramp" / "protocol.csv";
  const auto rows = testing::csv_rows(csv);
  auto column = [&](const std::string& name) { return testing::csv_column_index(csv, name); };
  REQUIRE(rows.size() >= 5);
  const std::size_t pressure = column("pressure"), end = column("time_end"), failed = column("failed"), gradient = column("gradient"),
                    heave = column("heave"), porosity = column("porosity");
  // Terzaghi's i_c = (G_s - 1)(1 - n) at the bed's porosity (G_s = 2.65), the gradient at which
  // the seepage force carries the bed's buoyant weight; the two-fluid column meets it within
  // 0.5% on its 4 mm cells (tests/solver).
  const double terzaghi = 1.65 * (1.0 - rows.front()[porosity]);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    CAPTURE(r, rows[r][end], rows[r][gradient], rows[r][heave]);
    // The pressure of a record is the ramp's at its time, to the CSV's digits.
    CHECK(rows[r][pressure] == Approx(400.0 * rows[r][end]).epsilon(1e-9));
    if (r + 1 < rows.size()) {
      CHECK(rows[r][failed] == 0.0);
      CHECK(rows[r][end] == Approx(0.02 * static_cast<double>(r + 1)).margin(1.5e-4));  // a record every 0.02 s, at a step's end
    }
    // Below the critical gradient the bed stays put (its heave under 1%, against the 10% of failure).
    if (rows[r][gradient] < 0.95 * terzaghi) CHECK(rows[r][heave] < 0.01);
  }
  CHECK(rows.back()[failed] == 1.0);
  CHECK(rows.back()[heave] > 0.1);
  // The bed cannot fail before the seepage force carries its weight.
  CHECK(rows.back()[gradient] > 0.995 * terzaghi);
}

TEST_CASE("a ramped-pressure protocol continues from a checkpoint on the same ramp", "[run][restart][protocol]") {
  // The first piece ends at 0.25 s, an output time, which the uninterrupted run lands on exactly too.
  testing::TemporaryDirectory work("quicksand_ramp_restart");
  const fs::path whole = ramp_scene(work.path(), "whole"), pieces = ramp_scene(work.path(), "pieces");
  const testing::ProgramResult uninterrupted = testing::run_quicksand("run \"" + whole.string() + "\" --model tfm --quiet --end 0.3");
  INFO(uninterrupted.out << uninterrupted.err);
  REQUIRE(uninterrupted.exit_code == 0);
  REQUIRE(testing::run_quicksand("run \"" + pieces.string() + "\" --model tfm --quiet --end 0.25").exit_code == 0);
  const testing::ProgramResult resumed = testing::run_quicksand("run \"" + pieces.string() + "\" --model tfm --quiet --restart --end 0.3");
  INFO(resumed.out << resumed.err);
  REQUIRE(resumed.exit_code == 0);
  for (const char* csv : {"protocol.csv", "monitor_discharge.csv", "probe_axis_p_excess.csv"}) {
    INFO(csv);
    CHECK(testing::read_text(work.path() / "whole" / csv) == testing::read_text(work.path() / "pieces" / csv));
  }
}
