// A valid scene is read into typed values with every default filled; the printed, resolved scene
// reads back as the same scene; the physics summary says what the scene switches on.
#include <catch2/catch.hpp>

#include <algorithm>

#include <filesystem>
#include <numbers>

#include "../support/run_program.hpp"
#include "quicksand/physics.hpp"
#include "quicksand/scene/scene.hpp"

using namespace quicksand;
using Catch::Matchers::Contains;

namespace {
const std::filesystem::path examples = std::filesystem::path(QUICKSAND_SOURCE_DIR) / "examples";
const std::filesystem::path data = QUICKSAND_TEST_DATA;
}  // namespace

TEST_CASE("the minimal scene gets the documented defaults", "[scene]") {
  const scene::Scene s = scene::load_scene(data / "minimal.toml");
  CHECK(s.model == scene::Model::tfm);
  CHECK(s.domain.gravity[1] == -9.81);  // -y in 2D
  CHECK(s.solids.at(0).friction_angle == Approx(std::numbers::pi / 6).epsilon(1e-15));
  CHECK(s.solids.at(0).max_packing == 0.63);
  CHECK(s.closures.kinetic_theory.model == "syamlal-1993");
  CHECK(s.closures.radial_distribution.model == "carnahan-starling");
  CHECK(s.closures.granular_temperature == scene::GranularTemperature::algebraic);
  CHECK(s.closures.friction.model == "schaeffer");
  CHECK(s.closures.friction.parameters.at("A") == 1e24);  // Pa: the papers' 1e25 dyn/cm2
  CHECK(s.closures.friction.parameters.at("n") == 10.0);
  CHECK(s.closures.friction.parameters.at("mu_max") == 100.0);
  CHECK(s.closures.drag.parameters.at("c1") == 0.8);
  CHECK(s.closures.drag.parameters.at("d1") == 2.65);
  CHECK(s.closures.solids_drag.model == "none");  // one solid phase
  CHECK(s.initial.bed_state == scene::BedState::equilibrium);
  CHECK(s.walls.fluid == scene::Slip::no_slip);
  CHECK(s.walls.solids == scene::Slip::free_slip);
  CHECK(s.time.dt_min == Approx(1e-7));
  CHECK(s.time.dt_max == Approx(1e-3));
  CHECK(s.time.adaptive);
  CHECK(s.numerics.convection == scene::Convection::superbee);
  CHECK(s.numerics.tolerance == 1e-3);
  CHECK(s.numerics.max_outer_iterations == 50);
  CHECK(s.numerics.linear_tolerance == 1e-3);
  CHECK(s.numerics.under_relaxation.pressure == 0.8);
  CHECK(s.numerics.under_relaxation.momentum == 0.7);
  CHECK(s.numerics.under_relaxation.solids_fraction == 0.8);
  CHECK(s.numerics.under_relaxation.frictional_viscosity == 0.5);
  CHECK(s.numerics.under_relaxation.granular_temperature == 0.5);
  CHECK(s.output.directory == "out/minimal");
  CHECK(s.output.fields_every == Approx(0.05));
  CHECK(s.output.monitors.at(0).every == 0.0);
  CHECK(s.patches.at(1).range_a[0] == 0.0);  // a patch without a range covers its whole side
  CHECK(s.patches.at(1).range_a[1] == 0.1);
}

TEST_CASE("a graded zone has geometric widths with the asked last-over-first ratio", "[scene][mesh]") {
  // grading 4 over 3 cells: widths w, 2w, 4w (ratio 4^(1/2) = 2), so 7w = 0.7 m and w = 0.1 m.
  const scene::Scene s = scene::parse_scene(R"(
[domain]
dimension = 2
length = [0.7, 1.0]
[mesh]
cells = [5, 2]
[mesh.x]
zones = [{ length = 0.7, cells = 3, grading = 4.0 }]
[fluid]
density = 1000.0
viscosity = 1e-3
[time]
end = 1.0
dt = 0.1
)", "graded.toml");
  const auto& x = s.mesh.axes[0].nodes;
  REQUIRE(x.size() == 4);
  CHECK(x[1] == Approx(0.1).epsilon(1e-14));
  CHECK(x[2] == Approx(0.3).epsilon(1e-14));
  CHECK(x[3] == 0.7);
  CHECK(s.mesh.axes[1].cells() == 2);
  CHECK(s.mesh.axes[2].cells() == 1);  // 2D: one cell across z
  CHECK(s.mesh.cell_count() == 6);
  CHECK(s.solids.empty());
  CHECK(resolve_physics(s).fluid_only);
}

TEST_CASE("the leaking-pipe scene has the paper's mesh and slot", "[scene][mesh]") {
  const scene::Scene s = scene::load_scene(examples / "leaking_pipe_2d.toml");
  CHECK(s.mesh.cell_count() == 19440);  // seed 001: 19,440 cells
  // Four 0.155 mm columns span the 0.62 mm slot: their centres lie inside its range, and no other.
  const auto& x = s.mesh.axes[0].nodes;
  const auto& slot = s.patches.at(0);
  double open_width = 0;
  int faces = 0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    const double centre = 0.5 * (x[i] + x[i - 1]);
    if (centre > slot.range_a[0] && centre < slot.range_a[1]) {
      ++faces;
      open_width += x[i] - x[i - 1];
    }
  }
  CHECK(faces == 4);
  CHECK(open_width == Approx(0.62e-3).epsilon(1e-9));
  CHECK(slot.pressure == 27e3);
  CHECK(slot.pressure_reference == scene::PressureReference::excess);
  CHECK_FALSE(slot.solids_pass);
}

TEST_CASE("the resolved scene printed by check reads back as the same scene", "[scene]") {
  for (const auto& entry : std::filesystem::directory_iterator(examples)) {
    if (entry.path().extension() != ".toml") continue;
    INFO(entry.path().filename().string());
    const scene::Scene first = scene::load_scene(entry.path());
    const std::string printed = scene::to_toml(first);
    const scene::Scene second = scene::parse_scene(printed, "resolved.toml");
    CHECK(scene::to_toml(second) == printed);
    CHECK(second.mesh.axes[0].nodes == first.mesh.axes[0].nodes);
    CHECK(second.solids.size() == first.solids.size());
    CHECK(second.closures.eps_star == first.closures.eps_star);
  }
}

TEST_CASE("the physics summary lists what each example scene switches on", "[scene][physics]") {
  const Physics pipe = resolve_physics(scene::load_scene(examples / "leaking_pipe_2d.toml"));
  CHECK(pipe.solid_phases == 1);
  CHECK(pipe.drag == "syamlal-obrien");
  CHECK(pipe.friction);
  CHECK(pipe.kinetic_theory);
  CHECK(pipe.granular_temperature == scene::GranularTemperature::algebraic);
  CHECK_FALSE(pipe.solids_drag);
  CHECK(pipe.pressure_inflow);
  CHECK(pipe.pressure_outflow);
  CHECK(pipe.contact == "none");

  const Physics mixture = resolve_physics(scene::load_scene(examples / "polydisperse_psd1_2d.toml"));
  CHECK(mixture.solid_phases == 4);
  CHECK(mixture.solids_drag);
  CHECK(mixture.radial_distribution == "lebowitz");
  CHECK(mixture.velocity_inflow);

  const auto column_scene = scene::load_scene(examples / "upward_seepage_column.toml");
  const Physics column = resolve_physics(column_scene);
  CHECK(column.model == scene::Model::cfd_dem);
  CHECK(column.contact == "hertz-mindlin");
  CHECK(column.rolling_resistance);
  CHECK(column.drag == "di-felice");
  CHECK_FALSE(column.kinetic_theory);  // no continuum solids stress in CFD-DEM
  CHECK(column_scene.domain.periodic == std::array<bool, 3>{true, true, false});
  // The same file as a two-fluid model.
  const Physics column_tfm = resolve_physics(scene::load_scene(examples / "upward_seepage_column.toml", scene::Model::tfm));
  CHECK(column_tfm.model == scene::Model::tfm);
  CHECK(column_tfm.kinetic_theory);
  CHECK(column_tfm.contact == "none");
}

TEST_CASE("every example scene passes quicksand check", "[scene][examples][cli]") {
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(examples)) {
    if (entry.path().extension() != ".toml") continue;
    ++scenes;
    INFO(entry.path().filename().string());
    const auto result = testing::run_quicksand("check \"" + entry.path().string() + "\"");
    CHECK(result.exit_code == 0);
    // Seed 002's own fluid cells (12.1 mm) are 1.4 of its largest grain (8.5 mm): its example keeps
    // them, matched to the paper, and check's cell-size warning is the one line it may print.
    if (entry.path().filename() == "levee_piping_100g.toml") {
      CHECK_THAT(result.err, Contains("the smallest fluid cell (0.0121 m) is 1.43 of the largest particle diameter"));
      CHECK(std::count(result.err.begin(), result.err.end(), '\n') == 1);
    } else
      CHECK(result.err.empty());
    CHECK_THAT(result.out, Contains("scene OK") && Contains("# physics this scene switches on"));
  }
  CHECK(scenes >= 4);  // the leaking pipe and at least three other scenes from the papers
  const auto pipe = testing::run_quicksand("check \"" + (examples / "leaking_pipe_2d.toml").string() + "\"");
  CHECK_THAT(pipe.out, Contains("fluid-solid drag: syamlal-obrien") && Contains("granular temperature: algebraic") &&
                           Contains("frictional stress (Schaeffer, below eps_star): on") && Contains("solid phases: 1") &&
                           Contains("4 mesh faces, 0.00062 m open"));
  const auto override_model =
      testing::run_quicksand("check \"" + (examples / "upward_seepage_column.toml").string() + "\" --model tfm");
  CHECK(override_model.exit_code == 0);
  CHECK_THAT(override_model.out, Contains("engine: two-fluid model (tfm), 3D"));
  // As CFD-DEM: the cell size over the largest grain (4 mm / 1.8 mm), and the DEM step: 0.2 of
  // the Rayleigh time of the smallest grain, pi r sqrt(rho/G) / (0.1631 nu + 0.8766) with
  // r = 0.285 mm, G = E / (2 (1 + nu)) = 3.077 MPa: 2.839e-5 s; 1e-4 s in 18 steps.
  const auto column = testing::run_quicksand("check \"" + (examples / "upward_seepage_column.toml").string() + "\"");
  CHECK_THAT(column.out, Contains("2.22222 of the largest particle diameter") && Contains("contact time 2.839") &&
                             Contains("18 DEM steps of 5.55556e-06 s per fluid step"));
  // The cost: 8 x 8 x 16 mm of sand at eps_s = 0.62 over the mean sphere of the sieve curve
  // (number-weighted mean of d^3 over the classes, uniform in d: 1,536; the settled packing has
  // 1,527), 3 s in steps of 1e-4 s of 18 DEM steps each.
  CHECK_THAT(column.out, Contains("cost: 24 cells x 2 phases, about 1536 spheres") && Contains("30000 fluid steps to time.end of 18 DEM steps each"));
  // The coarse pipe: 97 x 45 cells, 2 phases: 2 x 2 velocities + 1 pressure + 1 fraction = 6 unknowns a cell;
  // 0.25 s at dt_max = 1e-3 s.
  const auto coarse = testing::run_quicksand("check \"" + (examples / "leaking_pipe_2d_coarse.toml").string() + "\"");
  CHECK_THAT(coarse.out, Contains("cost: 4365 cells x 2 phases (6 unknowns a cell in the coupled iteration's system), at least 250 steps"));
}

TEST_CASE("the DEM wall's material is the first solid's, with the keys [dem.wall] gives replaced", "[scene][dem]") {
  auto scene_with = [](const std::string& wall) {
    return scene::parse_scene(R"(
model = "cfd-dem"
[domain]
dimension = 2
length = [0.01, 0.02]
[mesh]
cells = [2, 4]
[fluid]
density = 1000.0
viscosity = 1.0e-3
[[solids]]
diameter = 1.0e-3
density = 2650.0
restitution = 0.6
friction_angle = 30.0
[solids.dem]
youngs_modulus = 8.0e6
poisson_ratio = 0.3
friction_coefficient = 0.5
[closures]
contact = "hertz-mindlin"
eps_star = 0.4
[[initial.regions]]
min = [0.0, 0.0]
max = [0.01, 0.01]
eps_s = [0.6]
[time]
end = 0.01
dt = 1.0e-4
)" + wall,
                              "wall.toml");
  };
  // An empty table is no table: every property the particles' (it used to leave the wall with a
  // Young's modulus of zero, and the run failed with an internal error).
  const scene::DemMaterial empty = scene_with("[dem.wall]\n").dem.wall;
  CHECK(empty.youngs_modulus == 8.0e6);
  CHECK(empty.poisson_ratio == 0.3);
  CHECK(empty.friction_coefficient == 0.5);
  const scene::DemMaterial steel = scene_with("[dem.wall]\nyoungs_modulus = 2.0e11\nfriction_coefficient = 0.2\n").dem.wall;
  CHECK(steel.youngs_modulus == 2.0e11);
  CHECK(steel.poisson_ratio == 0.3);
  CHECK(steel.friction_coefficient == 0.2);
}

TEST_CASE("a coupled scene's printed resolved scene reads back, without the factors it refuses", "[scene]") {
  // The coupled iteration refuses the segregated sweep's three relaxation factors; the printed
  // scene must leave them out to read back.
  const scene::Scene first = scene::load_scene(data / "minimal.toml");
  scene::Scene coupled = first;
  coupled.numerics.coupling = scene::OuterCoupling::coupled;
  coupled.numerics.under_relaxation.frictional_viscosity = 0.25;
  for (const auto preconditioner : {scene::CoupledPreconditioner::ilu, scene::CoupledPreconditioner::multigrid}) {
    coupled.numerics.coupled_preconditioner = preconditioner;
    const std::string printed = scene::to_toml(coupled);
    CHECK_THAT(printed, Contains("coupling = \"coupled\""));
    CHECK_THAT(printed, Contains("coupled_preconditioner = \"" + std::string(scene::to_string(preconditioner)) + "\""));
    CHECK_THAT(printed, !Contains("momentum = "));
    const scene::Scene second = scene::parse_scene(printed, "resolved.toml");
    CHECK(second.numerics.coupling == scene::OuterCoupling::coupled);
    CHECK(second.numerics.under_relaxation.frictional_viscosity == 0.25);
    CHECK(second.numerics.coupled_preconditioner == preconditioner);
    CHECK(scene::to_toml(second) == printed);
  }
}

TEST_CASE("a ramped-pressure protocol reads with its defaults and its printed scene reads back", "[scene]") {
  // The seepage column's [protocol] as a ramp at 100 Pa/s to 400 Pa: it starts from the inlet's
  // own pressure (0) and records every hundredth of its 4 s, unless told otherwise.
  std::string text = testing::read_text(examples / "upward_seepage_column.toml");
  const std::size_t protocol = text.find("\n[protocol]");
  REQUIRE(protocol != std::string::npos);
  std::size_t end = text.find("\n[", protocol + 1);
  if (end == std::string::npos) end = text.size();
  text.replace(protocol, end - protocol, "\n[protocol]\nkind = \"ramped-pressure\"\npatch = \"inlet\"\nrate = 100.0\nend_pressure = 400.0\n");
  const scene::Scene ramp = scene::parse_scene(text, "ramp.toml");
  CHECK(ramp.protocol.kind == scene::ProtocolKind::ramped_pressure);
  CHECK(ramp.protocol.start_pressure == 0.0);
  CHECK(ramp.protocol.rate == 100.0);
  CHECK(ramp.protocol.ramp_duration() == Approx(4.0));
  CHECK(ramp.protocol.record_every == Approx(0.04));
  CHECK(ramp.protocol.failure_heave == 0.1);
  const std::string printed = scene::to_toml(ramp);
  CHECK_THAT(printed, Contains("kind = \"ramped-pressure\"") && !Contains("hold_min"));
  CHECK(scene::to_toml(scene::parse_scene(printed, "resolved.toml")) == printed);
}
