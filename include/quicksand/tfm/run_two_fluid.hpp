#pragma once
// A two-fluid run from a scene: run/run.hpp's loop over the two-fluid model, its clock the time
// step controller (time_step_controller.hpp) around TwoFluidModel::advance, and the scene's
// outputs, all into scene.output.directory:
//
//   fields.xmf, fields_<step>.h5   fields at t = 0, every output.fields_every and at the end of the
//                                  run (also the last good state of a run that gives up); <step>
//                                  is the number of accepted time steps
//   probe_<probe>_<field>.csv      one line probe and one quantity (LineProbeWriter), at t = 0 and
//                                  every probe's `every`
//   monitor_<monitor>.csv          the flow through one patch (MonitorWriter), at t = 0 and at the
//                                  first step on or after every `every` (every step for 0)
//   protocol.csv                   one row per step of a [protocol]
//   checkpoint.h5                  the run's whole state (io/checkpoint.hpp) every
//                                  output.checkpoint_every and at the end of the run
//
// Restart (options.restart): the run continues from checkpoint.h5 in the output directory, with
// the scene it was written with (time.end may differ), and continues the files above: the field
// outputs after the checkpoint's step are removed, the CSVs keep their rows up to its time. A
// restarted run repeats the uninterrupted one bit for bit on the same number of ranks: the state
// is saved whole, the clock's position (time, summation carry, step size) too, and what cannot
// be saved (the coupled solve's factorisation) is dropped at the checkpoint by both.
//
// Field names. Per solid phase the phase's name is appended: eps_s_sand, p_s_sand, beta_sand,
// u_s_sand_x. Face velocities are written per axis as face fields (u_f_x: raw on the x-faces as
// u_f_x_xface, and averaged to the cells as u_f_x); a probe of u_f samples those cell averages,
// one file per axis. `theta` is the algebraic granular temperature at the written state.
//
// Monitors hold, per patch, the flow into the domain (positive inwards), each face's volume
// fraction taken upwind:
//   fluid_mass_flow   sum rho_f eps_f u_f A   [kg/s; kg/(m s) per metre of depth in 2D]
//   fluid_volume_flow sum eps_f u_f A         [m3/s; m2/s in 2D]
//   solids_mass_flow  sum_m rho_m eps_m u_m A [kg/s; kg/(m s) in 2D]
//
// Parallel runs: the solver is distributed over PETSC_COMM_WORLD; the writers are serial, so the
// fields are gathered on rank 0 in the grid's natural ordering and written there. The files are
// the same for any number of ranks.
#include <optional>
#include <string>

#include "quicksand/fluid/flow_solver.hpp"
#include "quicksand/numerics/time_step_controller.hpp"
#include "quicksand/run_options.hpp"
#include "quicksand/scene/scene.hpp"
#include "quicksand/tfm/two_fluid_model.hpp"

namespace quicksand::tfm {

using quicksand::RunOptions;

// What a run cost; the numbers of the benchmark line.
struct RunSummary {
  long cells = 0;
  int ranks = 1;
  long steps = 0;                          // accepted time steps
  long retries = 0;                        // failed tries followed by another try
  double outer_iterations_per_step = 0;    // failed tries included
  double linear_iterations_per_step = 0;   // momentum + pressure Krylov iterations, failed tries included
  long clipped_fractions = 0;              // solids fractions a correction took below zero, set to zero (failed tries included)
  double mean_dt = 0, min_dt = 0, max_dt = 0;  // accepted steps [s]
  double start_time = 0, end_time = 0;     // simulated span [s]
  double setup_seconds = 0;                // wall time before the time loop (model, t = 0 outputs)
  double wall_seconds = 0;                 // wall time of the time loop, outputs included
  double microseconds_per_cell_step = 0;   // wall_seconds / (cells * steps)
  double wall_per_simulated_second = 0;    // wall_seconds / (end_time - start_time)
  long field_outputs = 0;
  std::string protocol;                    // "", or how a [protocol] ended

  // "32 cells, 4 steps (0 retried), 3.0 outer and 21.5 linear iterations per step, 0 solids fractions
  //  clipped at zero, dt mean 5.0e-3 s, wall 0.04 s (set-up 0.01 s), 310 us per cell per step,
  //  2.0 wall s per simulated s, 1 rank"
  std::string text() const;
};

// Runs the scene with the two-fluid model (run::run_scene, its engine the model with the
// adaptive time step controller) on PETSC_COMM_WORLD (collective); returns the summary line.
// Throws what run_scene throws.
std::string run_two_fluid(const scene::Scene& scene, const RunOptions& options);

}  // namespace quicksand::tfm
