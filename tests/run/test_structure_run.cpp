// A CFD-DEM run with a rigid structure from its scene ([[dem.structures]]): the packing sets it on
// the bed, the run moves it as one body and writes its motion, and a run continued from a
// checkpoint moves it as the uninterrupted run did, bit for bit.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "../support/csv.hpp"
#include "../support/run_program.hpp"
#include "../support/temporary_directory.hpp"

using namespace quicksand;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// tests/data/structure_on_bed.toml with its output in work/name/.
fs::path structure_scene(const fs::path& work, const std::string& name) {
  std::string text =
      testing::with_output_directory(testing::read_text(fs::path(QUICKSAND_SOURCE_DIR) / "tests/data/structure_on_bed.toml"), work / name);
  const fs::path file = work / (name + ".toml");
  std::ofstream(file) << text;
  return file;
}

}  // namespace

TEST_CASE("a CFD-DEM run moves a scene's structure as one body, and continued from a checkpoint repeats it bit for bit",
          "[run][cfd-dem][structures][restart]") {
  testing::TemporaryDirectory work("quicksand_structure_run");
  const fs::path whole_scene = structure_scene(work.path(), "whole"), pieces_scene = structure_scene(work.path(), "pieces");
  const testing::ProgramResult whole = testing::run_quicksand("run \"" + whole_scene.string() + "\" --quiet");
  INFO(whole.out << whole.err);
  REQUIRE(whole.exit_code == 0);
  const fs::path motion = work.path() / "whole" / "structure_block.csv";
  REQUIRE(fs::exists(motion));
  // A row every dem.monitor_every (5e-4 s) from 0 to time.end (0.002 s); the body's centre of mass
  // inside the structure's box (x and y from 6 to 14 mm) and its orientation a unit quaternion.
  const auto rows = testing::csv_rows(motion);
  REQUIRE(rows.size() == 5);
  const std::size_t x = testing::csv_column_index(motion, "x"), y = testing::csv_column_index(motion, "y");
  for (const auto& row : rows) {
    CHECK(row[x] > 0.006);
    CHECK(row[x] < 0.014);
    CHECK(row[y] > 0.006);
    CHECK(row[y] < 0.014);
    double norm = 0.0;
    for (const char* q : {"orientation_w", "orientation_x", "orientation_y", "orientation_z"})
      norm += std::pow(row[testing::csv_column_index(motion, q)], 2);
    CHECK(norm == Approx(1.0).epsilon(1e-12));
  }
  // It moves: the body is not held (its speed after the first row is not zero).
  const std::size_t vz = testing::csv_column_index(motion, "velocity_z");
  CHECK(std::abs(rows.back()[vz]) > 0.0);

  // The same packing, then the run in two pieces: the structure's file as the whole run's.
  fs::create_directories(work.path() / "pieces");
  fs::copy_file(work.path() / "whole" / "packing.txt", work.path() / "pieces" / "packing.txt");
  REQUIRE(testing::run_quicksand("run \"" + pieces_scene.string() + "\" --quiet --end 0.001").exit_code == 0);
  const testing::ProgramResult second = testing::run_quicksand("run \"" + pieces_scene.string() + "\" --restart");
  INFO(second.out << second.err);
  REQUIRE(second.exit_code == 0);
  CHECK_THAT(second.out, Contains("restarted from"));
  CHECK(testing::read_text(work.path() / "pieces" / "structure_block.csv") == testing::read_text(motion));
}
