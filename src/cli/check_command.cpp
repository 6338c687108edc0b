// `quicksand check SCENE [--model tfm|cfd-dem]`: read and validate a scene, print it resolved
// (every default filled) and the physics it switches on. Writes nothing.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "quicksand/coupling/particle_cells.hpp"
#include "quicksand/dem/from_scene.hpp"
#include "quicksand/dem/size_sampler.hpp"
#include "quicksand/dem/structure.hpp"
#include "quicksand/errors.hpp"
#include "quicksand/format.hpp"
#include "quicksand/physics.hpp"
#include "quicksand/scene/scene.hpp"

namespace quicksand::cli {
namespace {

// A count to three significant figures: 1.23e+06, 4,365 below ten thousand as it is.
std::string formatted_count(double count) {
  char text[32];
  std::snprintf(text, sizeof text, count < 1e4 ? "%.0f" : "%.3g", count);
  return text;
}

// The DEM step a run will take: the smallest sphere of each phase's sizes sets the contact time.
// Returns the DEM steps per fluid step (0 where the settings are refused).
long print_dem_step(const scene::Scene& s) {
  dem::DemSettings settings;
  try {
    settings = dem::dem_settings(s);
  } catch (const std::invalid_argument& error) {
    std::cout << "DEM: " << error.what() << "\n";
    return 0;
  }
  const double contact_time = dem::scene_contact_time(s, settings);
  const double stable = settings.time_step_safety * contact_time;
  const double step = s.dem.time_step > 0.0 ? s.dem.time_step : stable;
  const long substeps = s.dem.substeps > 0 ? s.dem.substeps : std::max(1L, static_cast<long>(std::ceil(s.time.dt / step * (1.0 - 1e-12))));
  std::cout << "DEM: contact time " << contact_time << " s of the smallest particle, stable step " << stable << " s ("
            << settings.time_step_safety << " of it); " << substeps << " DEM steps of " << s.time.dt / static_cast<double>(substeps)
            << " s per fluid step of " << s.time.dt << " s\n";
  return substeps;
}

}  // namespace
namespace {

// Each structure's spheres, as the packing will lay them, and what the fluid sees of it.
void print_structures(const scene::Scene& s) {
  for (const scene::Structure& structure : s.dem.structures) {
    const dem::StructureSpheres shell = dem::box_shell(structure);
    std::cout << "structure \"" << structure.name << "\": " << shell.centres.size() << " spheres of " << structure.sphere_diameter
              << " m at " << shell.density << " kg/m3 (" << structure.mass << " kg); base spacing " << shell.base_spacing_x << " x "
              << shell.base_spacing_y << " m, walls " << shell.wall_spacing_x << " x " << shell.wall_spacing_y << " x "
              << shell.wall_spacing_z << " m; ";
    const double mesh_top = s.domain.origin[2] + s.domain.length[2];
    if (s.dem.headroom > 0.0 && structure.box.min[2] >= mesh_top - 1e-9 * s.domain.length[2])
      std::cout << "on the mesh's top, out of the fluid, "
                << (structure.upstream_patch.empty() ? std::string("with no water loads")
                                                     : "with the pore water's uplift and the upstream water's thrust from patch \"" +
                                                           structure.upstream_patch + "\"")
                << "\n";
    else
      std::cout << "the fluid sees its spheres as it sees grains\n";
  }
}

// What the run pays for, in counts (the benchmarks give the cost of each: validation/benchmark_*):
// cells and unknowns, the steps to time.end at the largest step, and for CFD-DEM the spheres the
// initial regions hold and the DEM steps they take.
void print_cost(const scene::Scene& s, long dem_substeps) {
  const long cells = s.mesh.cell_count();
  const auto phases = static_cast<long>(s.solids.size()) + 1;
  const double steps = std::ceil(s.time.end / (s.time.adaptive ? s.time.dt_max : s.time.dt) * (1.0 - 1e-12));
  std::cout << "cost: " << cells << " cells x " << phases << " phases";
  if (s.model == scene::Model::tfm) {
    const long unknowns = phases * s.domain.dimension + phases;  // velocities, pressure, solids fractions
    std::cout << " (" << unknowns << " unknowns a cell in the coupled iteration's system), at least " << steps
              << " steps to time.end at " << (s.time.adaptive ? "dt_max" : "the fixed dt") << ": " << formatted_count(steps * static_cast<double>(cells))
              << " cell-steps\n";
    return;
  }
  // The grains: each region's solids volume over the mean grain's, per phase.
  const dem::GrainShape shape = dem::grain_shape(s);
  double grains = 0.0, clusters = 0.0;
  for (const scene::InitialRegion& region : s.initial.regions) {
    double volume = 1.0;
    for (int a = 0; a < s.domain.dimension; ++a) {
      const double low = std::max(region.box.min[a], s.domain.origin[static_cast<std::size_t>(a)]);
      const double high = std::min(region.box.max[a], s.domain.origin[static_cast<std::size_t>(a)] + s.domain.length[static_cast<std::size_t>(a)]);
      volume *= std::max(0.0, high - low);
    }
    for (std::size_t m = 0; m < s.solids.size(); ++m) {
      const dem::SizeSampler sizes = dem::size_sampler(s, m);
      const double count = region.eps_s.at(m) * volume / sizes.mean_volume();
      grains += count;
      clusters += count * sizes.cluster_number_fraction();
    }
  }
  // A cluster is one grain of seven discs: six more particles than grains.
  const double particles = grains + (dem::cluster_members - 1) * clusters;
  std::cout << ", about " << formatted_count(particles) << " " << shape.name() << "s (the regions' solids volume over the mean "
            << (clusters > 0.0 ? "grain's, " + formatted_count(clusters) + " of the grains clusters of 7)" : std::string(shape.name()) + "'s)")
            << ", " << steps
            << " fluid steps to time.end of " << dem_substeps << " DEM steps each: " << formatted_count(particles * steps * static_cast<double>(dem_substeps))
            << " particle-steps\n";
}

void print_mesh(const scene::Scene& s) {
  const char* axis_names[3] = {"x", "y", "z"};
  std::cout << "mesh: " << s.mesh.cell_count() << " cells";
  for (int a = 0; a < s.domain.dimension; ++a) {
    const auto& nodes = s.mesh.axes[a].nodes;
    double smallest = 1e300, largest = 0;
    for (std::size_t i = 1; i < nodes.size(); ++i) {
      smallest = std::min(smallest, nodes[i] - nodes[i - 1]);
      largest = std::max(largest, nodes[i] - nodes[i - 1]);
    }
    std::cout << (a ? " x " : " (") << s.mesh.axes[a].cells() << " along " << axis_names[a] << ", widths " << smallest << ".." << largest << " m";
  }
  std::cout << ")\n";
}

// A centrifuge model's prototype (scene.hpp's Centrifuge): lengths N times the model's, the same
// stresses and pressures, a head difference h of the model N h of the prototype; time N times
// the model's for the grains' dynamics, and for seepage with the viscosity scaled (N^2 without).
void print_centrifuge(const scene::Scene& s) {
  if (!s.centrifuge.enabled) return;
  const scene::Centrifuge& c = s.centrifuge;
  const double n = c.g_level;
  const double g = std::abs(s.domain.gravity[static_cast<std::size_t>(s.domain.dimension - 1)]);
  std::cout << "centrifuge: " << n << " g (gravity " << g << " m/s2), fluid viscosity " << s.fluid.viscosity << " Pa s"
            << (c.scale_viscosity ? " (" + formatted("%g", n) + " x the scene's " + formatted("%g", c.given_viscosity) + ")" : " (not scaled)")
            << "\n  prototype: a box of";
  for (int a = 0; a < s.domain.dimension; ++a) std::cout << (a ? " x " : " ") << n * s.domain.length[static_cast<std::size_t>(a)];
  std::cout << " m; the same stresses and pressures; a head difference of h in the model is " << n
            << " h; 1 s of the model is " << n << " s of the prototype's grain motion and "
            << (c.scale_viscosity ? formatted("%g", n) : formatted("%g", n * n)) << " s of its seepage";
  const double end = s.time.end;
  std::cout << " (this run's " << end << " s: " << n * end << " s)\n";
}

// Which faces of the mesh a patch covers: a patch is made of whole faces, those whose centres lie
// inside its range, so a user sees when a slot narrower than the cells disappears.
void print_patches(const scene::Scene& s) {
  for (const auto& p : s.patches) {
    std::cout << "patch \"" << p.name << "\": " << scene::to_string(p.type) << " on " << p.side_name();
    if (p.type == scene::PatchType::pressure_inflow || p.type == scene::PatchType::pressure_outflow)
      std::cout << ", p = " << p.pressure << " Pa ("
                << (p.pressure_reference == scene::PressureReference::excess ? "excess over the initial hydrostatic pressure there"
                                                                               : "gauge, as given")
                << ")";
    if (p.type == scene::PatchType::pressure_inflow)
      std::cout << (p.total_pressure ? ", total pressure (the patch's static pressure p - rho_f u^2 / 2)" : ", static pressure");
    if (p.type == scene::PatchType::velocity_inflow) std::cout << ", inflow " << p.velocity << " m/s";
    long faces = 1;
    double covered = 1;
    int slot = 0;
    for (int a = 0; a < s.domain.dimension; ++a) {
      if (a == p.axis) continue;
      const auto& range = slot++ == 0 ? p.range_a : p.range_b;
      const auto& nodes = s.mesh.axes[a].nodes;
      long count = 0;
      double width = 0;
      for (std::size_t i = 1; i < nodes.size(); ++i) {
        const double centre = 0.5 * (nodes[i] + nodes[i - 1]);
        if (centre > range[0] && centre < range[1]) {
          ++count;
          width += nodes[i] - nodes[i - 1];
        }
      }
      faces *= count;
      covered *= width;
    }
    std::cout << "; " << faces << " mesh faces, " << covered << (s.domain.dimension == 2 ? " m" : " m2") << " open";
    if (faces == 0) std::cout << "  WARNING: narrower than the mesh, the patch covers no face";
    std::cout << "\n";
  }
}

}  // namespace

int check_command(const std::vector<std::string>& arguments) {
  std::string file;
  std::optional<scene::Model> model;
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    if (arguments[i] == "--model") {
      if (i + 1 == arguments.size() || !(model = scene::model_from_name(arguments[i + 1]))) {
        std::cerr << "quicksand check: --model takes \"tfm\" or \"cfd-dem\"\n";
        return input_error_exit_code;
      }
      ++i;
    } else if (file.empty()) {
      file = arguments[i];
    } else {
      std::cerr << "quicksand check: one scene file at a time (got \"" << file << "\" and \"" << arguments[i] << "\")\n";
      return input_error_exit_code;
    }
  }
  if (file.empty()) {
    std::cerr << "usage: quicksand check SCENE.toml [--model tfm|cfd-dem]\n";
    return input_error_exit_code;
  }
  try {
    const scene::Scene s = scene::load_scene(file, model);
    const Physics physics = resolve_physics(s);
    std::cout << "# " << s.title << "\n# scene " << file << ", resolved with every default filled\n\n" << scene::to_toml(s) << "\n\n";
    std::cout << "# physics this scene switches on\n";
    for (const auto& line : physics.describe()) std::cout << line << "\n";
    print_mesh(s);
    print_centrifuge(s);
    print_patches(s);
    long dem_substeps = 0;
    if (s.model == scene::Model::cfd_dem) {
      const coupling::CellSizeCheck cells = coupling::check_cell_size(s);
      std::cout << "fluid cells: the smallest " << cells.smallest_cell << " m, " << cells.ratio() << " of the largest particle diameter ("
                << cells.largest_diameter << " m)\n";
      const std::string warning = cells.warning(file);
      if (!warning.empty()) std::cerr << warning << "\n";
      dem_substeps = print_dem_step(s);
      print_structures(s);
    }
    print_cost(s, dem_substeps);
    std::cout << "scene OK\n";
    return 0;
  } catch (const InputError& error) {
    std::cerr << error.what() << "\n";
    return input_error_exit_code;
  }
}

}  // namespace quicksand::cli
