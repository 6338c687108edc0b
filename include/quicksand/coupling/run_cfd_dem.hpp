#pragma once
// A CFD-DEM run from a scene: the initial packing (dem::scene_packing), then run/run.hpp's loop
// over fluid steps of a fixed dt, each filled by DEM steps with the fluid held (CfdDem), and the
// scene's outputs, all
// into scene.output.directory. The fluid's files are the two-fluid model's, under the same names
// (see include/quicksand/tfm/run_two_fluid.hpp), so the two engines compare column by column:
//
//   fields.xmf, fields_<step>.h5   fluid fields; eps_s_<phase> is the particles' deposit, u_s and
//                                  beta their drag-weighted velocity and drag coefficient;
//                                  p_s and theta have no meaning here and are left out
//   probe_<probe>_<field>.csv, monitor_<monitor>.csv   as the two-fluid model's
//   particles.xmf, particles_<step>.h5   the spheres with the fields: radius, velocity,
//                                  angular_velocity, id, material (at every field output)
//   packing.txt                    the packing the run started from, unless dem.packing.file
//                                  names another place (dem/packing.hpp's format)
//   dem.csv                        every dem.monitor_every: spheres (in the box), spheres_out (taken
//                                  out through openings so far), coordination_number, the translational
//                                  and rotational kinetic energies, fastest_speed, bed_height and
//                                  heave (protocol/pressure_protocol.hpp: from the solids'
//                                  centroid), porosity of that bed, capped_cells (fluid cells
//                                  whose deposit was held at ParticleFluid::least_fluid_fraction),
//                                  and each wall's normal force (wall_<side>_force: the spheres'
//                                  force on it along its axis)
//   region_<name>.csv              per measurement region, every dem.monitor_every: the spheres
//                                  with their centre inside, and their mean effective stress from
//                                  the contact forces, sigma = -sum_i W_i / V (compression
//                                  positive): mean_effective_stress = tr(sigma)/3 and the normal
//                                  components effective_stress_xx, _yy, _zz
//   protocol.csv                   with a [protocol]: one line per pressure step
//   checkpoint.h5                  the run's whole state (io/checkpoint.hpp, CfdDem::save) every
//                                  output.checkpoint_every and at the end
//
// Restart (options.restart) continues from checkpoint.h5 as the two-fluid run does
// (tfm/run_two_fluid.hpp), the spheres, their springs and the fluid as saved, and repeats the
// uninterrupted run bit for bit: at each checkpoint the running run rebuilds its neighbour list
// and sorts its spheres, as the restarted engine does when it is made from them.
//
// One MPI rank (the particles and the fluid cells live together).
#include <string>

#include "quicksand/fluid/flow_solver.hpp"
#include "quicksand/run_options.hpp"
#include "quicksand/scene/scene.hpp"

namespace quicksand::coupling {

struct CfdDemSummary {
  long particles = 0;                    // at the end
  long removed = 0;                      // taken out through openings
  long cells = 0;
  long fluid_steps = 0;
  long dem_steps = 0;
  long substeps = 0;                     // DEM steps per fluid step
  double fluid_dt = 0, dem_dt = 0;       // [s]
  double outer_iterations_per_step = 0;  // of the fluid
  long most_capped_cells = 0;            // the largest count of capped cells in one deposit
  double start_time = 0, end_time = 0;   // simulated span [s]
  double setup_seconds = 0;              // wall time before the time loop (packing, outputs at t = 0)
  double wall_seconds = 0;               // the time loop's, outputs included
  double dem_seconds = 0;                // of which the DEM's (contacts, neighbours, integration)
  double particle_steps_per_second = 0;  // sum of the spheres stepped over the DEM steps / wall_seconds
  double wall_per_simulated_second = 0;
  bool packing_loaded = false;
  long field_outputs = 0;
  std::string protocol;                  // "", or how the protocol ended

  std::string text() const;
};

// Runs the scene with CFD-DEM (run::run_scene over a fixed fluid step of whole DEM steps) and
// returns the summary line. Throws InputError before anything is written for what the scene or
// the command line cannot do (more than one rank, a box that is not 3D; then, with the output
// directory prepared, a DEM step above the stable one, a packing that cannot be made), and what
// run_scene throws; run::RunGaveUp when a fluid step does not converge.
std::string run_cfd_dem(const scene::Scene& scene, const RunOptions& options);

}  // namespace quicksand::coupling
