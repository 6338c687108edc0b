#pragma once
// A scene: the sand, the water, the box, the boundaries, the clock and the outputs of one run,
// typed, validated and with every default filled. The same scene runs as a two-fluid model or
// as CFD-DEM; the materials are shared so the two cannot disagree about the sand.
// SI units throughout; angles are degrees in the file and radians here.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "quicksand/errors.hpp"

#include "quicksand/closures/arguments.hpp"

namespace quicksand::scene {

using Vector = std::array<double, 3>;  // x, y, z; z unused in 2D

enum class Model { tfm, cfd_dem };
// How the two-fluid model finds each solid's granular temperature: not at all (no kinetic-theory
// stress), from the local balance of production and collisional dissipation, or by its transport
// equation (convection, conduction, production, dissipation; seed 001 eq. 13).
enum class GranularTemperature { none, algebraic, pde };
enum class BedState { equilibrium, as_filled };
enum class Slip { no_slip, free_slip };
enum class PatchType { wall, pressure_inflow, velocity_inflow, pressure_outflow };
enum class PressureReference { excess, gauge };  // excess over the initial hydrostatic pressure there, or as given
enum class Convection { upwind, superbee, minmod, van_leer };
enum class VoidFraction { centroid, divided, smooth };
// The DEM's grains: spheres, or discs across a slab one cell thick in y (quasi-2D, PFC2D's).
enum class GrainKind { sphere, disc };

struct Fluid {
  double density;    // rho_f [kg/m3]
  double viscosity;  // mu_f [Pa s]; a centrifuge's scaled one (below)
};

// A centrifuge model ([centrifuge]; seed 002's levee at 100 g): the scene is the model at its own
// scale, and gravity acts N times as the scene gives it, so that a model of lengths L / N carries
// the stresses of a prototype of lengths L. With scale_viscosity the pore fluid is also N times
// as viscous, which keeps the Darcy conductivity k rho_f g / mu_f of the prototype and puts the
// seepage on the dynamics' time scale (both N times faster in the model). domain.gravity and
// fluid.viscosity hold the model's values; given_* what the scene wrote.
struct Centrifuge {
  bool enabled = false;
  double g_level = 1.0;  // N
  bool scale_viscosity = false;
  Vector given_gravity{};      // [m/s2]
  double given_viscosity = 0;  // [Pa s]
};

// A sieve curve: class i holds mass_fractions[i] of the phase, diameters uniform between
// sieve_diameters[i] and sieve_diameters[i+1] (DEM only; the TFM uses the phase's diameter).
struct SizeDistribution {
  std::vector<double> sieve_diameters;  // [m], ascending, one more than the classes
  std::vector<double> mass_fractions;   // [-], summing to 1
};

// DEM-only properties of a solid phase's grains.
struct DemMaterial {
  double youngs_modulus = 0;        // E [Pa] (Hertz-Mindlin)
  double poisson_ratio = 0;         // nu [-]
  double normal_stiffness = 0;      // k_n [N/m] (linear spring-dashpot)
  double tangential_stiffness = 0;  // k_t [N/m]
  double friction_coefficient = 0;  // Coulomb mu [-]
  double rolling_friction = 0;      // mu_r [-]
};

struct SolidPhase {
  std::string name;
  double diameter;        // d [m]
  double density;         // rho_s [kg/m3]
  double restitution;     // e [-]
  double friction_angle;  // phi [rad]
  double max_packing;     // eps_s,max of this size packed alone [-] (for the mixture packing models)
  std::optional<SizeDistribution> size_distribution;
  DemMaterial dem;
};

// A closure picked by its registered name, with its parameters resolved (defaults filled).
struct ClosureChoice {
  std::string model;  // registered name, or "none" where the physics may be off
  closures::ParameterValues parameters;
};

struct Closures {
  ClosureChoice drag;                 // fluid-solid
  ClosureChoice solids_drag;          // solid-solid, used with several solid phases
  ClosureChoice radial_distribution;
  ClosureChoice kinetic_theory;
  GranularTemperature granular_temperature;
  ClosureChoice friction;             // "schaeffer" or "none"
  ClosureChoice packing;              // "constant", or a packing model of the size distribution
  double eps_star;                    // fluid fraction at maximum packing [-], resolved from `packing`
  ClosureChoice contact;              // DEM: "linear-spring-dashpot" or "hertz-mindlin"
  ClosureChoice rolling_resistance;   // DEM: "constant-directional-torque" or "none"
};

struct Domain {
  int dimension;   // 2 or 3; gravity acts along -y in 2D, -z in 3D by default
  Vector origin;   // [m]
  Vector length;   // [m]
  Vector gravity;  // [m/s2]
  std::array<bool, 3> periodic;
};

// One axis of a graded mesh: zones laid end to end, each with its cell count and grading
// (last cell width over first, as blockMesh's expansion ratio).
struct MeshZone {
  double length;
  int cells;
  double grading;
};
struct AxisMesh {
  std::vector<MeshZone> zones;
  std::vector<double> nodes;  // cell faces from the origin to the far side [m]
  int cells() const { return static_cast<int>(nodes.size()) - 1; }
};
struct Mesh {
  std::array<AxisMesh, 3> axes;  // the third has one cell in 2D
  long cell_count() const;
  // Where the scene gives the mesh: `mesh.cells`, or the [mesh] table (errors found when the grid
  // is laid out over the MPI ranks point there).
  SourceLocation location;
};

struct Box {
  Vector min, max;  // [m]
};

struct InitialRegion {
  std::string name;
  Box box;
  std::vector<double> eps_s;  // per solid phase [-]
  Vector fluid_velocity;      // [m/s]
  // Per solid phase [m2/s2], the transported granular temperature's start (granular_temperature
  // = "pde" only; empty otherwise, and then the floor).
  std::vector<double> theta;
};

struct Initial {
  BedState bed_state;
  std::vector<InitialRegion> regions;  // later regions override earlier ones; outside all: clear fluid
};

struct Walls {
  Slip fluid;
  Slip solids;
};

// A boundary patch: part of one side of the box. Sides are numbered 2*axis + (0 low, 1 high).
struct Patch {
  std::string name;
  PatchType type;
  int axis;
  bool high_side;
  std::array<double, 2> range_a, range_b;  // extent along the other axes in order (x,y,z minus `axis`)
  double pressure = 0;                     // [Pa] (pressure patches)
  PressureReference pressure_reference = PressureReference::gauge;
  double velocity = 0;                     // inflow speed normal to the side, into the box [m/s]
  std::vector<double> eps_s;               // inflowing solids fractions (velocity inflow)
  bool solids_pass = false;                // pressure inflow: false = a screen that holds the sand back
  // Pressure inflow: true = `pressure` is the total (stagnation) pressure of water at rest
  // upstream, p + rho_f u^2 / 2 at the patch for the inflowing water (Bernoulli, no loss); false =
  // the static pressure at the patch (MFiX's PI).
  bool total_pressure = false;
  Walls slip{Slip::no_slip, Slip::free_slip};
  std::string side_name() const;           // "y-", "x+", ...
};

struct TimeControl {
  double end;
  double dt;
  double dt_min;
  double dt_max;
  bool adaptive;
};

struct UnderRelaxation {
  double pressure, momentum, solids_fraction;
  // Of the lagged solids-stress coefficients between the outer iterations of a step (MFiX's
  // UR_FAC(8) relaxes the granular temperature by 0.5).
  double frictional_viscosity;
  double granular_temperature;
};

enum class OuterCoupling { segregated, anderson, coupled };
// What GMRES on the coupled iteration's system is preconditioned with.
enum class CoupledPreconditioner { lu, ilu, multigrid };

struct Numerics {
  Convection convection;           // momentum
  // The volume fractions in the continuity equations (MFiX's DISCRETIZE(1) and (2)). Upwind by
  // default: a limiter there sharpens a cavity's or a bed surface's edge, but its switching at a
  // sharp fluidized-bed surface can stall the outer iteration.
  Convection fraction_convection = Convection::upwind;
  double tolerance;
  // Relative residual reduction asked of each linear solve inside an outer iteration (MFiX's
  // LEQ_TOL): the outer loop converges the nonlinear system, so the inner solves need not be exact.
  double linear_tolerance;
  int max_outer_iterations;
  UnderRelaxation under_relaxation;
  // Start each step's outer iteration from the velocities extrapolated linearly from the last
  // two steps instead of the last step's: only the first iterate changes, not the answer.
  bool extrapolate_first_iterate = true;
  // How each step's outer iterates follow one another: `segregated`, each the last sweep's
  // result (MFiX's loop); `anderson`, each the combination of the last sweeps' results whose
  // linearised residual is least (Anderson acceleration of the same sweep, `anderson_depth`
  // sweeps kept). Both converge to the same solution of the same discrete equations.
  OuterCoupling coupling = OuterCoupling::anderson;
  int anderson_depth = 5;
  // The coupled coupling's linear solve: `lu`, GMRES on a sparse LU factorisation (MUMPS) kept
  // while it serves; `ilu`, GMRES on a fresh incomplete factorisation ILU(2) in reverse
  // Cuthill-McKee order each iteration (per rank: block Jacobi across ranks), cheaper per
  // iteration for more iterations; `multigrid`, flexible GMRES on algebraic multigrid (PETSc's
  // GAMG) of the whole system, kept while it serves as the LU is (numbers in
  // validation/benchmark_tfm_coupling/README.md).
  CoupledPreconditioner coupled_preconditioner = CoupledPreconditioner::lu;
};

struct Probe {
  std::string name;
  Vector from, to;  // [m]
  int points;
  std::vector<std::string> fields;
  double every;  // [s]
};

struct Monitor {
  std::string name;
  std::string patch;
  double every;  // [s]; 0: every step
};

struct Output {
  std::filesystem::path directory;
  double fields_every;  // [s]
  double checkpoint_every;  // [s]
  std::vector<std::string> fields;
  std::vector<Probe> probes;
  std::vector<Monitor> monitors;
};

// How a CFD-DEM run gets its particles at t = 0: the packing file if it exists, or else the
// initial regions filled by random insertion and settled under buoyant gravity without flow,
// then saved to the file for the next run.
struct DemPacking {
  // As written; a run takes a relative path from the scene file's folder. Empty: packing.txt in
  // output.directory.
  std::filesystem::path file;
  unsigned long seed;          // of the insertion
  // The spheres of a region (its eps_s times its volume) are inserted at this solids fraction
  // into a box as wide as the region, as much taller as that needs, standing on its bottom:
  // random insertion jams near 0.38 (packing.hpp), a settled bed packs near 0.6.
  double insertion_fraction;
  // Coulomb mu while settling (denser the lower; seed 003 sets its porosity so), reset to the
  // materials' for the run; < 0: the materials' own.
  double friction;
  // Settled when the kinetic energy is below this fraction of sum m_i g' d_i (g' buoyant) [-].
  double rest_energy;
  double max_time;             // [s] of settling before giving up
  // Instead of letting the inserted grains fall, seed 004's compaction: the weightless grains
  // pressed by a lid lowered at lid_speed until they fill the regions at their eps_s (the lid at
  // the regions' top), held there until at rest, the lid lifted off, and the bed settled under
  // its weight (quicksand/dem/from_scene.cpp says why weightless).
  bool lid = false;
  double lid_speed = 0;        // [m/s]
};

// A region whose particles' contact stresses are averaged: a box (seed 000's effective stress
// against depth, layer by layer) or a sphere (seed 002's measurement spheres); the particles
// with their centre inside.
struct MeasurementRegion {
  std::string name;
  Box box;               // the region, or the sphere's bounding box
  double radius = 0;     // > 0: a sphere of this radius centred in the box [m]
  bool contains(const Vector& x) const;
  double volume() const;
};

// A rigid structure of spheres resting on the bed ([[dem.structures]]): seed 002's hydraulic
// structure, a body that moves as one (a DEM clump) under its weight and its contacts with the
// sand. The only shape is seed 002's "box-shell": a base of spheres spaced at most base_spacing
// apart along x and y (seed 002: one radius, a rough underside) and four side walls of spheres
// spaced at most wall_spacing (one diameter) along them and up, with no lid; every sphere inside
// `box`, the outermost touching its faces. The spheres' density makes the body's mass `mass` (as
// seed 002's 12,922 kg/m3 makes its 5,764 spheres weigh what the prototype's structure does);
// their contact properties are the solid's. The packing sets it on the settled bed: the grains
// that reach into its box are taken out, and bed and structure settle together.
struct Structure {
  std::string name;
  Box box;                     // [m]
  double sphere_diameter = 0;  // [m]
  double base_spacing = 0;     // [m], at most; the base's rows fill the box's x and y exactly
  double wall_spacing = 0;     // [m], at most
  double mass = 0;             // [kg]
  // Seed 002's water loads ([dem.structures.water_loads], its Fig. 6), for a structure standing on
  // the mesh's top in the DEM's headroom: the pore water's uplift under its base (as the seed's,
  // linear from the upstream water's pressure at the heel to the fluid's at the ground past the
  // toe) and the upstream water's thrust on its
  // face towards `upstream_patch`, a pressure patch on the mesh's top whose pressure there over
  // rho_f g is the water's depth above the ground. Empty: no water loads.
  std::string upstream_patch;
  int upstream_patch_index = -1;
  int upstream_side = 0;  // -1: the patch lies at lower x (the load on the x-min face), +1 at higher x
};

struct Dem {
  double time_step;         // [s]; 0: from the contact time and `time_step_safety`
  double time_step_safety;  // fraction of the Rayleigh / contact time
  double skin;              // neighbour-list skin as a fraction of the largest diameter
  VoidFraction void_fraction;
  GrainKind grains = GrainKind::sphere;  // discs are as thick as the domain along y
  // Grains drawn this large or larger are clusters of seven bonded discs (seed 004's cluster
  // elements; quicksand/dem/clusters.hpp); 0: none. A sieve diameter of the solid's distribution.
  double clusters_from = 0;  // [m]
  int substeps;             // DEM steps per fluid step; 0: dt_fluid / dt_dem
  DemMaterial wall;         // the walls' own material
  DemPacking packing;
  std::vector<MeasurementRegion> measurement_regions;
  std::vector<Structure> structures;
  // How far the DEM's box reaches above the domain's top, the fluid mesh's [m]: room for a
  // structure on the bed's surface (seed 002's mesh holds the deposit only) and for grains that
  // heave out of it. A sphere whose centre is above the mesh is not in the fluid's cells: it
  // feels only the buoyancy of still water over the ground. The DEM's top is a closed wall there.
  double headroom = 0;
  double monitor_every;     // [s] between lines of dem.csv (and of the regions' files)
  // The DEM's energy budget (dem::DemSettings::energy_budget): the work and dissipation columns
  // of dem.csv and protocol.csv.
  bool energy_budget = false;
};

// A pressure protocol ([protocol]): a pressure patch's pressure raised while the bed is watched.
// A heave above failure_heave is the bed's failure: it is recorded and the run ends.
//   stepped-pressure (seed 003): step by step, each step held until the bed has come to rest
//     (the fastest particle, or solids velocity in the two-fluid model, below `settled_speed`)
//     and the discharge is steady (its relative change over the last half of `hold_min` below
//     `steady_discharge`), for at least hold_min and at most hold_max (then the next step
//     follows, the record saying it did not settle). protocol.csv gets one line per step.
//   ramped-pressure (seed 002's rising head): p(t) = start_pressure + rate (t - ramp_after)+ up to end_pressure,
//     where the protocol ends; protocol.csv gets one line every record_every, each a "step" of
//     the ramp (its pressure the one at the line's time).
enum class ProtocolKind { stepped_pressure, ramped_pressure };
struct PressureProtocol {
  bool enabled = false;
  ProtocolKind kind = ProtocolKind::stepped_pressure;
  std::string patch;
  int patch_index = -1;
  double failure_heave = 0;           // [-] of the initial bed height
  // stepped-pressure
  std::vector<double> pressures;  // [Pa], in the patch's terms (gauge or excess), ascending
  double hold_min = 0, hold_max = 0;  // [s]
  double settled_speed = 0;           // [m/s]
  double steady_discharge = 0;        // [-]
  // ramped-pressure
  double start_pressure = 0, end_pressure = 0;  // [Pa], in the patch's terms
  double rate = 0;                              // [Pa/s]
  double record_every = 0;                      // [s]
  // The ramp starts this long after the run's start, the pressure held at start_pressure until
  // then (seed 002 let the flow under its first head come to steady state before the rise) [s].
  double ramp_after = 0;
  // The ramp's length, (end_pressure - start_pressure) / rate [s].
  double ramp_duration() const { return (end_pressure - start_pressure) / rate; }
};

// The two-fluid solver's kernels hold the phases of a face in fixed-size scratch (no allocation in
// the time loop): at most this many solid phases, the fluid besides.
inline constexpr int max_solid_phases = 7;

struct Scene {
  std::filesystem::path file;
  std::string title;
  Model model;
  Domain domain;
  Mesh mesh;
  Fluid fluid;
  Centrifuge centrifuge;
  std::vector<SolidPhase> solids;
  Closures closures;
  Initial initial;
  Walls walls;
  std::vector<Patch> patches;
  TimeControl time;
  Numerics numerics;
  Output output;
  Dem dem;
  PressureProtocol protocol;
};

// The keys a probe or a field output may name.
const std::vector<std::string>& output_field_names();

// Read and validate a scene file; bad input throws InputError naming file:line:col, the key,
// the value and what is allowed. Nothing is written.
// `model` overrides the file's `model` key (the command line's --model) before the checks that
// depend on the engine.
Scene load_scene(const std::filesystem::path& file, std::optional<Model> model = std::nullopt);
Scene parse_scene(std::string_view text, const std::string& file_name, std::optional<Model> model = std::nullopt);
std::optional<Model> model_from_name(std::string_view name);

// The resolved scene as TOML, every default filled (what `quicksand check` prints).
std::string to_toml(const Scene& scene);

// The settings in which two resolved scenes (to_toml's texts) differ, one line each:
// "time.dt = 1e-04 before, 2e-04 now", keys as table.key with array tables counted from 1
// ("initial.regions[2].eps_s"); a setting one text lacks reads "(none)" there. Keys in `ignored`
// (table.key) are left out.
std::vector<std::string> changed_settings(const std::string& before, const std::string& now,
                                          const std::vector<std::string>& ignored = {});

std::string_view to_string(Model);
std::string_view to_string(GranularTemperature);
std::string_view to_string(BedState);
std::string_view to_string(Slip);
std::string_view to_string(PatchType);
std::string_view to_string(PressureReference);
std::string_view to_string(Convection);
std::string_view to_string(OuterCoupling);
std::string_view to_string(CoupledPreconditioner);
std::string_view to_string(VoidFraction);

}  // namespace quicksand::scene
