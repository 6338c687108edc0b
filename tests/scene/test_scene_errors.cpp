// Every input rule has a broken scene in tests/data/bad_*.toml; each must be refused before any
// step with the file, line and column, the key, the value and what is allowed, exit code 2, and
// nothing written.
#include <catch2/catch.hpp>

#include <filesystem>

#include "../support/run_program.hpp"
#include "quicksand/errors.hpp"
#include "quicksand/scene/scene.hpp"

namespace {

struct BrokenScene {
  const char* file;
  const char* message;  // exactly what the user reads
};

// Line:column point at the offending value (or the key, or the table a required key is missing from).
const BrokenScene broken_scenes[] = {
    {"bad_unknown_key.toml",
     "bad_unknown_key.toml:10:1 [fluid.densty]: unknown key. Allowed: the required key density: a number > 0 (kg/m3). Did you mean \"density\"?"},
    {"bad_negative_density.toml",
     "bad_negative_density.toml:16:11 [solids[0].density] -2650: out of range. Allowed: a number > 0 (kg/m3)."},
    {"bad_solids_fraction.toml",
     "bad_solids_fraction.toml:27:10 [initial.regions[0].eps_s[0]] 1.2: out of range. Allowed: a number in [0, 1]."},
    {"bad_restitution.toml",
     "bad_restitution.toml:17:15 [solids[0].restitution] 1.5: out of range. Allowed: a number in [0, 1]."},
    {"bad_missing_viscosity.toml",
     "bad_missing_viscosity.toml:9:1 [fluid.viscosity]: missing required key. Allowed: a number > 0 (Pa s)."},
    {"bad_patch_outside.toml",
     "bad_patch_outside.toml:33:11 [boundaries[0].x_range] [0.08, 0.12]: the patch reaches outside the domain. Allowed: a range inside [0, 0.1] m."},
    {"bad_overlapping_inflow.toml",
     "bad_overlapping_inflow.toml:40:8 [boundaries[1].side] \"y-\": patch \"second slot\" overlaps patch \"slot\". Allowed: patches that do not share any part of a side."},
    {"bad_drag_name.toml",
     "bad_drag_name.toml:21:8 [closures.drag] \"syamlal-obrian\": unknown choice. Allowed: one of \"syamlal-obrien\", \"ergun\", "
     "\"wen-yu\", \"gidaspow\", \"gidaspow-blend\", \"di-felice\". Did you mean \"syamlal-obrien\"?"},
    {"bad_drag_parameter.toml",
     "bad_drag_parameter.toml:21:36 [closures.drag.c2]: unknown key. Allowed: c1, d1, model. Did you mean \"c1\"?"},
    {"bad_eps_star.toml", "bad_eps_star.toml:22:12 [closures.eps_star] 1.3: out of range. Allowed: a number in (0, 1)."},
    {"bad_missing_eps_star.toml",
     "bad_missing_eps_star.toml:20:1 [closures.eps_star]: missing required key. Allowed: a number in (0, 1)."},
    {"bad_toml_syntax.toml",
     "bad_toml_syntax.toml:11:20: not valid TOML: Error while parsing key-value pair: expected a comment or whitespace, saw 'P'."},
    {"bad_mesh_zones.toml",
     "bad_mesh_zones.toml:10:9 [mesh.y.zones] lengths summing to 0.15: the zones do not span the domain. Allowed: zone lengths "
     "summing to domain.length[1] = 0.2."},
    {"bad_monitor_patch.toml",
     "bad_monitor_patch.toml:50:9 [output.monitors[0].patch] \"slto\": no boundary patch of that name. Allowed: \"slot\", \"top\". "
     "Did you mean \"slot\"?"},
    {"bad_convection.toml",
     "bad_convection.toml:45:14 [numerics.convection] \"superbe\": unknown choice. Allowed: one of \"upwind\", \"superbee\", "
     "\"minmod\", \"van-leer\". Did you mean \"superbee\"?"},
    {"bad_time_step.toml", "bad_time_step.toml:47:10 [time.dt_min] 0.001: above dt. Allowed: dt_min <= dt = 0.0001."},
    {"bad_not_a_number.toml", "bad_not_a_number.toml:10:11 [fluid.density] 'heavy': not a number. Allowed: a number > 0 (kg/m3)."},
    {"bad_dem_material.toml",
     "bad_dem_material.toml:15:1 [solids[0].dem.youngs_modulus]: missing: the contact law \"hertz-mindlin\" needs it. Allowed: a positive number."},
    {"bad_patch_side.toml",
     "bad_patch_side.toml:40:8 [boundaries[1].side] \"w+\": unknown choice. Allowed: one of \"x-\", \"x+\", \"y-\", \"y+\". Did you mean \"x+\"?"},
    {"bad_protocol_pressures.toml",
     "bad_protocol_pressures.toml:56:13 [protocol.pressures] [100, 300, 200]: the pressures do not ascend. Allowed: each step's pressure above the last."},
    {"bad_protocol_ramp_end.toml",
     "bad_protocol_ramp_end.toml:58:16 [protocol.end_pressure] 5000: not above start_pressure = 9810. Allowed: the pressure the ramp rises "
     "to [Pa], above its start."},
    {"bad_protocol_ramp_steps.toml",
     "bad_protocol_ramp_steps.toml:58:1 [protocol.pressures]: unknown key. Allowed: end_pressure, failure_heave, kind, patch, ramp_after, rate, "
     "record_every, start_pressure."},
    {"bad_protocol_patch.toml",
     "bad_protocol_patch.toml:55:9 [protocol.patch] \"top\": the protocol's gradient is the excess pressure across the bed, and this patch's "
     "pressure is a gauge pressure. Allowed: a patch with pressure_reference = \"excess\"."},
    {"bad_initial_theta_without_pde.toml",
     "bad_initial_theta_without_pde.toml:30:9 [initial.regions[0].theta]: a start for the transported granular temperature, and this "
     "scene's is \"algebraic\". Allowed: no theta, or closures.granular_temperature = \"pde\"."},
    {"bad_anderson_depth.toml",
     "bad_anderson_depth.toml:47:18 [numerics.anderson_depth] 8: a setting of the anderson coupling, and this scene's coupling is "
     "\"segregated\". Allowed: no anderson_depth with coupling = \"segregated\", or coupling = \"anderson\"."},
    {"bad_centrifuge_g_level.toml", "bad_centrifuge_g_level.toml:54:11 [centrifuge.g_level] 0.5: out of range. Allowed: a number in [1, 1000]."},
    {"bad_centrifuge_viscosity.toml",
     "bad_centrifuge_viscosity.toml:53:1 [centrifuge.scale_viscosity]: missing required key. Allowed: true or false."},
    {"bad_coupled_preconditioner.toml",
     "bad_coupled_preconditioner.toml:47:26 [numerics.coupled_preconditioner] \"ilu\": a setting of the coupled coupling's linear solve, and "
     "this scene's coupling is \"anderson\". Allowed: no coupled_preconditioner with coupling = \"anderson\", or coupling = \"coupled\"."},
    {"bad_coupled_relaxation.toml",
     "bad_coupled_relaxation.toml:47:33 [numerics.under_relaxation.momentum] 0.7: a factor of the segregated sweep's solves, and the "
     "coupled iteration solves them together, unrelaxed. Allowed: frictional_viscosity and granular_temperature only with coupling = "
     "\"coupled\", or coupling = \"anderson\" or \"segregated\"."},
    {"bad_overpacked_fill.toml",
     "bad_overpacked_fill.toml:30:9 [initial.regions[0].eps_s] [0.9]: a fill of 0.9 is denser than the packing limit 1 - eps_star = "
     "0.63 by so much that its Schaeffer pressure, 2.06e+18 Pa, is beyond what sand grains bear (they crush under tens of MPa). "
     "Allowed: a total of at most 0.6551 (a Schaeffer pressure of 100 MPa), or initial.bed_state = \"equilibrium\"."},
    {"bad_max_packing_constant.toml",
     "bad_max_packing_constant.toml:19:15 [solids[0].max_packing] 0.6: read only by the mixture packing models, and this scene's "
     "packing is \"constant\" (closures.eps_star sets it). Allowed: no max_packing with packing = \"constant\", or a packing "
     "model (yu-standish, fedors-landel)."},
    {"bad_fields_every.toml",
     "bad_fields_every.toml:52:16 [output.fields_every] 1e-300: shorter than the shortest time step time.dt_min: the run cannot "
     "write more often than it steps. Allowed: at least dt_min = 1e-07 s."},
    {"bad_light_solids.toml",
     "bad_light_solids.toml:16:11 [solids[0].density] 900: not heavier than the fluid (1000 kg/m3): it floats, and there is no bed at rest to start from. Allowed: a density above fluid.density, or initial.bed_state = \"as-filled\"."},
    {"bad_elastic_restitution.toml",
     "bad_elastic_restitution.toml:17:15 [solids[0].restitution] 1: elastic collisions dissipate nothing, and the algebraic granular temperature has no finite balance without dissipation. Allowed: a number in [0, 1) with granular_temperature = \"algebraic\"."},
    {"bad_huge_density.toml",
     "bad_huge_density.toml:16:11 [solids[0].density] 1e+300: denser than any solid or liquid (osmium: 22,590 kg/m3). Allowed: a density of at most 100000 kg/m3."},
    {"bad_huge_gravity.toml",
     "bad_huge_gravity.toml:5:11 [domain.gravity] [0, -1e+300]: stronger than any centrifuge's (a component above 10,000 g). Allowed: components of at most 100000 m/s2."},
    {"bad_too_many_cells.toml",
     "bad_too_many_cells.toml:7:9 [mesh.cells] [100000, 100000]: too many grid points for PETSc's 32-bit indices (2.000080001e+10 unknowns per field: points with their boundary cells, times the phases). Allowed: fewer than 2^31 = 2147483648."},
    {"bad_patch_between_faces.toml",
     "bad_patch_between_faces.toml:33:11 [boundaries[0].x_range] [0.045, 0.055]: the end 0.045 m falls between the mesh faces at 0.04 and 0.05 m, and the patch would open the faces whose centres it covers, not what it says. Allowed: ends on mesh faces; or mesh zones that put a face at each end."},
    {"bad_two_axis_gravity.toml",
     "bad_two_axis_gravity.toml:6:11 [domain.gravity] [1, -9.81]: has components on two axes, and the hydrostatic start state and the bed's columns lie along one axis of the mesh. Allowed: gravity along one axis of the mesh."},
    {"bad_periodic_equilibrium.toml",
     "bad_periodic_equilibrium.toml:22:13 [initial.bed_state] \"equilibrium\": gravity acts along the periodic axis y, so a bed has no top to load it from. Allowed: bed_state = \"as-filled\", or a domain that is not periodic along gravity."},
    {"bad_dem_periodic_short.toml",
     "bad_dem_periodic_short.toml:6:10 [domain.length] [0.0015, 0.2]: the periodic axis x is 0.0015 m long, shorter than the DEM's three "
     "neighbour cutoffs, 3 x (the largest diameter 0.0009 m) x (1 + dem.skin 0.3) = 0.00351 m. Allowed: a periodic axis of at least "
     "0.00351 m in a CFD-DEM scene, or the axis not periodic."},
    {"bad_structure_spacing.toml",
     "bad_structure_spacing.toml:65:16 [dem.structures[0].wall_spacing] 0.003: out of range. Allowed: a number in (0, 0.002] (m, at most "
     "sphere_diameter)."},
    {"bad_disc_cells.toml",
     "bad_disc_cells.toml:55:15 [dem.grain_shape] \"disc\": discs (dem.grain_shape = \"disc\") fill a slab as thick as the domain along "
     "y and move in the x-z plane, and the mesh has 2 cells along y. Allowed: one mesh cell along y."},
    {"bad_clusters_sieve.toml",
     "bad_clusters_sieve.toml:56:17 [dem.clusters_from] 0.0008: falls inside a sieve class of the solid's size distribution (a class "
     "is all clusters or none). Allowed: one of the sieve diameters [0.0005, 0.00075, 0.001] m."},
    {"bad_clusters_spheres.toml",
     "bad_clusters_spheres.toml:56:17 [dem.clusters_from] 0.00075: clusters are of discs (seed 004's PFC2D cluster elements); clusters "
     "of spheres are not implemented. Allowed: dem.grain_shape = \"disc\", or no clusters_from."},
    {"bad_lid_speed.toml",
     "bad_lid_speed.toml:63:13 [dem.packing.lid_speed] 0.05: sets the compaction lid's speed, and compaction is \"none\". Allowed: "
     "compaction = \"lid\", or no lid_speed."},
    {"bad_lid_periodic.toml",
     "bad_lid_periodic.toml:63:14 [dem.packing.compaction] \"lid\": the lid is the box's top, and this domain is periodic along z. "
     "Allowed: walls on z, or compaction = \"none\"."},
    {"bad_disc_void_fraction.toml",
     "bad_disc_void_fraction.toml:54:1 [dem.void_fraction] \"divided\" (the default): \"divided\" splits a sphere's volume between "
     "cells by points inside it; for discs it is not implemented. Allowed: \"smooth\" (a disc's area between each cell's faces) or "
     "\"centroid\"."},
    {"bad_structure_tfm.toml",
     "bad_structure_tfm.toml:60:8 [dem.structures[0].name] \"block\": the two-fluid model does not move rigid structures (the CFD-DEM "
     "does). Allowed: model = \"cfd-dem\" (or --model cfd-dem), or no [[dem.structures]]."},
    {"bad_structure_thin.toml",
     "bad_structure_thin.toml:63:19 [dem.structures[0].sphere_diameter] 0.002: larger than the structure's box along its thinnest axis "
     "(0.0005 m). Allowed: a diameter no larger than every side of the box (min, max)."},
    {"bad_structure_water_loads.toml",
     "bad_structure_water_loads.toml:66:18 [dem.structures[0].water_loads.upstream_patch] \"upstream\": water loads act on a structure "
     "standing on the mesh's top, out of the fluid, and this one's box starts at z = 0.007 m with no dem.headroom above the mesh. "
     "Allowed: a structure whose min z is the domain's top (0.03 m), with dem.headroom above it."},
    {"bad_dem_time_step.toml",
     "bad_dem_time_step.toml:59:13 [dem.time_step] 1e-300: so short that one fluid step of time.dt = 0.0001 s would hold more than 100,000 DEM steps. Allowed: a DEM step of at least time.dt / 100000 = 1e-09 s, or 0 to choose."},
    {"bad_energy_budget.toml", "bad_energy_budget.toml:59:17 [dem.energy_budget] 'yes': not a boolean. Allowed: true or false."},
    {"bad_periodic_patch.toml",
     "bad_periodic_patch.toml:17:8 [boundaries[0].side] \"x-\": every side of this domain is periodic, and a patch needs a side of the box. Allowed: no [[boundaries]] in a domain periodic along every axis, or an axis that is not periodic."},
    {"bad_eight_solids.toml",
     "bad_eight_solids.toml:56:8 [solids[7].name] \"s8\": an 8th solid phase: the solvers hold at most 7. Allowed: at most 7 [[solids]] entries."},
    {"bad_grading.toml",
     "bad_grading.toml:9:48 [mesh.y.zones[0].grading] 1e-300: so extreme that the zone's narrowest cell is below a billionth of its length. Allowed: a grading whose cells are at least 1e-9 of the zone's length (about 1e-9 to 1e9 with few cells)."},
    {"bad_region_empty.toml",
     "bad_region_empty.toml:26:7 [initial.regions[0].max]: the box is empty along y. Allowed: max > min on every axis."},
};

}  // namespace

TEST_CASE("a broken scene is refused with its file, line, key, value and what is allowed", "[scene][errors]") {
  const std::filesystem::path data = QUICKSAND_TEST_DATA;
  for (const auto& broken : broken_scenes) {
    SECTION(broken.file) {
      // Relative to the data folder, so that the message starts with the file name as the user typed it.
      const auto cwd = std::filesystem::current_path();
      std::filesystem::current_path(data);
      std::string message;
      try {
        quicksand::scene::load_scene(broken.file);
      } catch (const quicksand::InputError& error) {
        message = error.what();
      }
      std::filesystem::current_path(cwd);
      CHECK(message == broken.message);
    }
  }
}

TEST_CASE("quicksand check exits 2 on a broken scene, prints the message and writes nothing", "[scene][errors][cli]") {
  const std::filesystem::path data = QUICKSAND_TEST_DATA;
  const auto scratch = std::filesystem::temp_directory_path() / "quicksand_scene_errors";
  std::filesystem::remove_all(scratch);
  std::filesystem::create_directories(scratch);
  for (const auto& broken : broken_scenes) {
    std::filesystem::copy_file(data / broken.file, scratch / broken.file, std::filesystem::copy_options::overwrite_existing);
    const auto result = quicksand::testing::run_quicksand(std::string("check ") + broken.file, scratch);
    INFO(broken.file);
    CHECK(result.exit_code == quicksand::input_error_exit_code);
    CHECK(result.err == std::string(broken.message) + "\n");
    CHECK(result.out.empty());
  }
  // Nothing but the scenes themselves: no output folder, no partial file.
  long entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(scratch)) ++entries;
  CHECK(entries == static_cast<long>(std::size(broken_scenes)));
  std::filesystem::remove_all(scratch);
}

TEST_CASE("the minimal scene the broken ones derive from is valid", "[scene]") {
  // Otherwise a broken scene could fail for a reason other than the one it was made for.
  CHECK_NOTHROW(quicksand::scene::load_scene(std::filesystem::path(QUICKSAND_TEST_DATA) / "minimal.toml"));
}

TEST_CASE("a key or a nesting too deep for the TOML reader's stack is refused before it is read", "[scene][errors]") {
  // 50,000 dotted parts, or 50,000 nested arrays, overflowed the stack of the recursive reader
  // (exit 139); they are refused with the place where the bound is passed.
  std::string dotted = "a";
  for (int i = 0; i < 50000; ++i) dotted += ".a";
  CHECK_THROWS_WITH(quicksand::scene::parse_scene(dotted + " = 1\n", "deep.toml"),
                    "deep.toml:1:128: a key or table name of more than 64 dotted parts. Allowed: at most 64 parts.");
  CHECK_THROWS_WITH(quicksand::scene::parse_scene("[" + dotted + "]\n", "deep.toml"),
                    "deep.toml:1:129: a key or table name of more than 64 dotted parts. Allowed: at most 64 parts.");
  CHECK_THROWS_WITH(quicksand::scene::parse_scene("x = " + std::string(50000, '[') + std::string(50000, ']') + "\n", "deep.toml"),
                    "deep.toml:1:37: arrays, inline tables or table headers nested deeper than 32. Allowed: at most 32 levels.");
  // Dots in strings and comments are not key parts: past the bound check, this text is refused
  // only for what the scene lacks.
  CHECK_THROWS_WITH(quicksand::scene::parse_scene("title = \"" + dotted + "\" # " + dotted + "\n[domain]\ndimension = 2\n", "fine.toml"),
                    Catch::Contains("[domain.length]: missing required key"));
}

TEST_CASE("a directory given as the scene, and a value holding a newline, are refused in one clear line", "[scene][errors]") {
  CHECK_THROWS_WITH(quicksand::scene::load_scene(QUICKSAND_TEST_DATA), Catch::EndsWith(": is a directory, not a scene file. Allowed: a TOML scene file."));
  // The newline inside the string is written as \n: the message stays on one line.
  const std::string text = "[domain]\ndimension = 2\nlength = [0.1, 0.1]\n[mesh]\ncells = [4, 4]\n[fluid]\ndensity = 1000.0\n"
                           "viscosity = 1e-3\n[closures]\ndrag = \"\"\"syamlal\nobrien\"\"\"\n[time]\nend = 1.0\ndt = 0.1\n";
  try {
    quicksand::scene::parse_scene(text, "newline.toml");
    FAIL("the scene was accepted");
  } catch (const quicksand::InputError& error) {
    const std::string message = error.what();
    CHECK(message.find('\n') == std::string::npos);
    CHECK_THAT(message, Catch::StartsWith("newline.toml:10:8 [closures.drag] \"syamlal\\nobrien\": unknown choice."));
  }
}
