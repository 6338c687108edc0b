// A centrifuge model ([centrifuge]): gravity N times the scene's, and with scale_viscosity the
// pore fluid N times as viscous. Checked against the scaling law it exists for: a model 1/N the
// size of its prototype, spun at N g with the viscosity scaled, carries the prototype's stresses
// (rho g z is the same at the matching depth), so its bed rests at the prototype's porosity,
// and seeps at the prototype's discharge velocity under the same hydraulic gradient (Darcy's
// conductivity k rho_f g / mu_f is unchanged), on a time scale N times shorter.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/csv.hpp"
#include "../support/run_program.hpp"
#include "../support/temporary_directory.hpp"
#include "quicksand/scene/scene.hpp"

using namespace quicksand;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// A packed column of 0.2 mm sand, 20 mm deep under 10 mm of water at model scale (times
// `length` for the prototype), the excess pressure at the screen i rho_f g H with i = 0.2 (below
// Terzaghi's i_c of about 0.6 at this porosity) and g the centrifuge's, run over 0.5 s of model
// time (times `length` for the prototype, its steps likewise): the discharge is steady to 1e-6
// from 0.4 s on. The grains are the same size in both, as in a centrifuge.
std::string column(const fs::path& output, double length, double g_level) {
  const double g = 9.81 * g_level, i = 0.2, bed = 0.02 * length;
  std::ostringstream text;
  text.precision(17);
  text << R"(title = "seepage through a packed column"
[domain]
dimension = 2
length = [)" << 0.01 * length << ", " << 0.03 * length << R"(]
[mesh]
cells = [2, 12]
[fluid]
density = 1000.0
viscosity = 1.0e-3
)";
  if (g_level > 1.0) text << "[centrifuge]\ng_level = " << g_level << "\nscale_viscosity = true\n";
  text << R"([[solids]]
name = "sand"
diameter = 0.2e-3
density = 2650.0
restitution = 0.6
friction_angle = 30.0
[closures]
drag = "ergun"
eps_star = 0.4
[initial]
bed_state = "equilibrium"
[[initial.regions]]
min = [0.0, 0.0]
max = [)" << 0.01 * length << ", " << bed << R"(]
eps_s = [0.6]
[walls]
fluid = "free-slip"
solids = "free-slip"
[[boundaries]]
name = "screen"
type = "pressure-inflow"
side = "y-"
pressure = )" << i * 1000.0 * g * bed << R"(
pressure_reference = "excess"
[[boundaries]]
name = "top"
type = "pressure-outflow"
side = "y+"
pressure = 0.0
pressure_reference = "gauge"
[time]
end = )" << 0.5 * length << R"(
dt = )" << 1.0e-3 * length << R"(
[numerics]
tolerance = 1.0e-6
[output]
directory = ")" << output.generic_string() << R"("
[[output.monitors]]
name = "screen"
patch = "screen"
)";
  return text.str();
}

// The last row's fluid volume flow into the domain through the screen [m2/s].
double last_inflow(const fs::path& csv) {
  const auto rows = testing::csv_rows(csv);
  REQUIRE(!rows.empty());
  REQUIRE(rows.back().size() >= 3);
  return rows.back()[2];
}

}  // namespace

TEST_CASE("a centrifuge model with its viscosity scaled seeps as its prototype does", "[run][centrifuge]") {
  testing::TemporaryDirectory work("quicksand_centrifuge");
  // The prototype at 1 g, 100 times the model's size and time; the model at 100 g.
  const double lengths[2] = {100.0, 1.0}, levels[2] = {1.0, 100.0};
  double velocity[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const fs::path output = work.path() / ("run" + std::to_string(k));
    const fs::path scene = work.path() / ("run" + std::to_string(k) + ".toml");
    std::ofstream(scene) << column(output, lengths[k], levels[k]);
    const testing::ProgramResult run = testing::run_quicksand("run \"" + scene.string() + "\" --quiet");
    INFO(run.out << run.err);
    REQUIRE(run.exit_code == 0);
    velocity[k] = last_inflow(output / "monitor_screen.csv") / (0.01 * lengths[k]);  // over the screen's width
  }
  CAPTURE(velocity[0], velocity[1]);
  CHECK(velocity[0] > 0.0);
  // What does not scale: Ergun's inertial term (the particle Reynolds number is about 0.02, the
  // term 1.75 / 150 Re / (1 - n) = 3e-4 of the drag at 1 g, 100 times less in the model) and
  // the capped Schaeffer viscosity's stress, mu_max grad^2 u_s, which is 100 times weaker against
  // the rest in the prototype (3.3e-4 apart when written).
  CHECK(velocity[1] == Approx(velocity[0]).epsilon(1e-3));
}

TEST_CASE("a centrifuge scene multiplies gravity and viscosity, prints its prototype, and reads back as given", "[run][centrifuge]") {
  testing::TemporaryDirectory work("quicksand_centrifuge_check");
  const fs::path scene = work.path() / "model.toml";
  std::ofstream(scene) << column(work.path() / "out", 1.0, 100.0);
  const scene::Scene s = scene::load_scene(scene);
  CHECK(s.domain.gravity[1] == Approx(-981.0).epsilon(1e-15));
  CHECK(s.fluid.viscosity == Approx(0.1).epsilon(1e-15));
  const std::string printed = scene::to_toml(s);
  CHECK_THAT(printed, Contains("gravity = [0.0, -9.81]") && Contains("viscosity = 0.001") && Contains("g_level = 100"));
  const scene::Scene again = scene::parse_scene(printed, "resolved.toml");
  CHECK(again.domain.gravity[1] == s.domain.gravity[1]);
  CHECK(again.fluid.viscosity == s.fluid.viscosity);
  CHECK(scene::to_toml(again) == printed);

  const testing::ProgramResult check = testing::run_quicksand("check \"" + scene.string() + "\"");
  CHECK(check.exit_code == 0);
  CHECK_THAT(check.out, Contains("centrifuge: 100 g (gravity 981 m/s2), fluid viscosity 0.1 Pa s (100 x the scene's 0.001)") &&
                            Contains("prototype: a box of 1 x 3 m") && Contains("1 s of the model is 100 s of the prototype's grain motion and 100 s of its seepage"));
}
