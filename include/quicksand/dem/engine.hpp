#pragma once
// The DEM engine: soft spheres (Cundall & Strack 1979) with the contact laws of
// quicksand/closures/contact.hpp, a Verlet neighbour list over linked cells, velocity Verlet for
// translation and rotation, planar walls, periodic axes and gravity. No fluid yet: this is the
// inner loop of the CFD-DEM step (docs/design.md section 4), one DEM step per `step()`.
//
// Conventions (those of the contact closures): for a pair (i, j) the normal n points from i to j,
// the overlap is delta = r_i + r_j - |x_j - x_i|, and the relative velocity at the contact point
//   v_c = v_i - v_j + (l_i w_i + l_j w_j) x n,
// with the lever arms l = r - delta/2 (the contact point halfway through the overlap, as LAMMPS's
// `pair granular` puts it: the tangential torques then balance the pair's tangential forces exactly,
// and the angular momentum of a free cluster is kept to round-off). v_n = v_c . n > 0 approaching.
// A wall is a sphere of infinite radius and mass, at rest or moving along its normal.
//
// Spheres may be joined into rigid clumps (quicksand/dem/clump.hpp): a clump's members touch
// other bodies and walls as spheres do, never each other; their forces and torques are summed
// into the body's, the body is integrated, and the members' positions, velocities and spins are
// set from it. The dashpots of a member's contacts take the clump's mass as the member's in m*
// (LAMMPS's granular pair styles do the same with the bodies of fix rigid, its `mass_rigid`), so
// that a clump striking a wall or a sphere at one member rebounds with the restitution asked for.
// A clump on n contacts at once along one normal (flat on a wall) then has sqrt(n) times one
// contact's damping ratio: a large clump resting on a wall on many members is strongly damped,
// and with a small restitution its dashpots may need a shorter step than its members' contacts.
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "quicksand/closures/contact.hpp"
#include "quicksand/closures/contact_kernels.hpp"
#include "quicksand/dem/clump.hpp"
#include "quicksand/dem/domain.hpp"
#include "quicksand/dem/neighbour_list.hpp"
#include "quicksand/dem/particles.hpp"

namespace quicksand::dem {

enum class ContactLaw { linear_spring_dashpot, hertz_mindlin };

// One solid's grains (or a wall's surface). A pair of unlike materials takes the mean of the two
// restitutions, frictions and rolling frictions (LIGGGHTS asks for a matrix; this is the matrix a
// pair gets unless told otherwise), the harmonic mean of the linear stiffnesses (equal materials:
// the stiffness itself) and Hertz's E*, G* from both moduli and Poisson ratios.
struct Material {
  double density = 0;               // rho [kg/m3] (grains; a wall's is not used)
  double youngs_modulus = 0;        // E [Pa] (Hertz-Mindlin)
  double poisson_ratio = 0;         // nu [-] (Hertz-Mindlin)
  double normal_stiffness = 0;      // k_n [N/m] (linear spring-dashpot)
  double tangential_stiffness = 0;  // k_t [N/m] (linear spring-dashpot)
  double friction = 0;              // Coulomb mu [-]
  double rolling_friction = 0;      // mu_r [-] (constant directional torque)
  double restitution = 1;           // e [-], in (0, 1]
};

// A rectangle of a wall that spheres pass through (an open boundary patch): a sphere whose
// centre lies over it does not touch the wall. Its extent along the wall's two other axes, in
// order (x, y, z less the wall's axis) [m].
struct WallOpening {
  std::array<double, 2> range_a{}, range_b{};
  bool over(const Vector3& x, int wall_axis) const {
    const int a = wall_axis == 0 ? 1 : 0, b = wall_axis == 2 ? 1 : 2;
    return x[a] >= range_a[0] && x[a] <= range_a[1] && x[b] >= range_b[0] && x[b] <= range_b[1];
  }
};

// An infinite plane normal to one axis. A low wall (high_side = false) keeps the spheres on its
// + side, a high wall on its - side. It moves at `velocity` along +axis (compaction, say).
struct PlaneWall {
  int axis = 2;            // 0 x, 1 y, 2 z
  bool high_side = false;
  double position = 0;     // [m]
  double velocity = 0;     // [m/s], along +axis
  std::vector<WallOpening> openings;
};

struct DemSettings {
  ContactLaw contact_law = ContactLaw::hertz_mindlin;
  std::vector<Material> materials;  // indexed by Particles::material
  Material wall_material;
  // Constant directional torque rolling resistance; when off it is not computed at all.
  bool rolling_resistance = false;
  double rolling_threshold = 0;     // w_min [rad/s]: below it the rolling torque is off (chatter)
  Domain domain;
  std::vector<PlaneWall> walls;     // on non-periodic axes only
  Vector3 gravity = Vector3::Zero();  // [m/s2]
  // Spheres, or discs moving in the x-z plane (their forces' y parts and torques' x and z parts
  // are dropped; no wall on y; gravity in the plane).
  GrainShape grains;
  // [s]; 0: the largest stable step. A larger step than that is refused.
  double time_step = 0;
  double time_step_safety = 0.2;    // fraction of the contact (or Rayleigh) time [-]
  double impact_velocity = 1.0;     // characteristic impact speed for Hertz's contact time [m/s]
  double skin = 0;                  // neighbour-list skin [m]; 0: 0.3 of the largest diameter
  // Sort the spheres by cell at every n-th neighbour-list build (0: never): neighbours then lie
  // near each other in memory.
  int sort_every = 10;
  // Threads for the contact loop and the integration (OpenMP; 1: serial). Two threads sum a
  // sphere's contact forces in another order than one: the motion agrees to round-off.
  int threads = 1;
  // Keep the energy budget (DemEngine::energy_budget): the work of gravity, of the external force
  // and of the walls, and the contacts' dissipation, summed over the steps. It costs the contact
  // loop three more per-sphere sums and the closing half kick the works, about a quarter more
  // time (validation/benchmark_dem/README.md); off, nothing of it is computed or allocated. The
  // motion is the same bit for bit either way. A clump's works are its body's: its members' force
  // parts and their moments about its centre over the clump's half kicks; its free rotation's
  // energy error (second order in w dt, bounded) joins the springs' in the residual.
  bool energy_budget = false;
};

// The energy of a run since its budget began [J], from DemEngine::energy_budget().
//
// Each work is its own sum over the half kicks of velocity Verlet: a half kick v -> v' = v + F h/m
// changes 0.5 m v^2 by exactly F . (v + v')/2 h, so the work of a part F_c of the force over it is
// F_c . (v + v')/2 h (and T_c . (w + w')/2 h for a torque). The parts' works then add up to the
// change of kinetic energy to round-off, and what the balance
//   work() = (mechanical energy now - initial) + dissipated() + removed
// misses is the integrator's error in the springs alone: their force's work against the change of
// their stored energy, second order in dt and bounded (it does not drift; for a linear spring
// along a fixed normal only F_s . a dt^2/8 of the end states is left, nothing for spheres at
// rest). A contact's dissipation is the work of its dissipative part on the relative motion: the
// walls' share of a contact's work (F . v_wall, a wall moving along its normal) is the walls'
// work, not dissipation.
struct EnergyBudget {
  double gravity_work = 0;            // sum m g . v over the half kicks [J]
  double external_work = 0;           // the external force's (the fluid's, in CFD-DEM) [J]
  double wall_work = 0;               // the moving walls' on the spheres; zero for walls at rest [J]
  // The normal dashpots: the work against the normal force less its spring's part (the clamp that
  // keeps F_n >= 0 included), on the relative motion [J].
  double normal_damping = 0;
  // The tangential contacts: minus the tangential force's work, less the change of the tangential
  // springs' stored energy 0.5 k_t |xi|^2 (tangential_elastic_energy): the dashpot, Coulomb sliding
  // (which cuts the spring back), the springs of contacts that end or whose spring is dropped; and
  // with Hertz-Mindlin, whose k_t = 8 G* sqrt(R* delta) changes with the overlap at a fixed xi, the
  // energy that change makes or takes (the incrementally elastic Mindlin spring is no potential).
  double tangential_dissipation = 0;
  double rolling_dissipation = 0;     // minus the rolling torques' work on the relative spin [J]
  double removed = 0;                 // kinetic and stored energy of the spheres taken out [J]
  double initial = 0;                 // mechanical energy when the budget began [J]
  double work() const { return gravity_work + external_work + wall_work; }
  double dissipated() const { return normal_damping + tangential_dissipation + rolling_dissipation; }
  // work() - (mechanical - initial) - dissipated() - removed, `mechanical` the engine's now [J].
  double residual(double mechanical) const { return work() - (mechanical - initial) - dissipated() - removed; }
};

// One sphere's parts of its last force that the energy budget tells apart: the normal dashpots'
// force, the tangential force, the rolling torque (the rest is gravity, the external force and the
// normal springs; the torque less `rolling` is the tangential force's). Kept together, since the
// contact loop adds to all three of each sphere it touches.
struct ForceParts {
  Vector3 damping = Vector3::Zero();     // [N]
  Vector3 tangential = Vector3::Zero();  // [N]
  Vector3 rolling = Vector3::Zero();     // [N m]
};

// The law of one pair of materials (a sphere's and another's, or a wall's), set up once.
struct PairContactLaw {
  std::optional<closures::LinearSpringDashpot> linear;
  std::optional<closures::HertzMindlin> hertz;
  // The same laws as the contact loop evaluates them.
  std::optional<closures::LinearSpringDashpotKernel> linear_kernel;
  std::optional<closures::HertzMindlinKernel> hertz_kernel;
  double friction = 0;          // mu [-]
  double rolling_friction = 0;  // mu_r [-]
  bool operator==(const PairContactLaw&) const = default;
};
PairContactLaw pair_contact_law(ContactLaw law, const Material& a, const Material& b);

// The tangential springs of the contacts that hold one, by sphere id: what a packing file keeps
// beside the spheres, so that a run starting from it carries the friction the settled bed held
// (without it every contact starts unloaded tangentially and the bed slips as it starts).
struct ContactHistory {
  struct PairSpring {
    std::int64_t first, second;  // sphere ids; the spring acts on `first`, v_t of first relative to second
    Vector3 spring;              // xi [m]
  };
  struct WallSpring {
    std::int64_t sphere;
    int wall;                    // index into DemEngine::walls()
    Vector3 spring;
  };
  std::vector<PairSpring> pairs;
  std::vector<WallSpring> walls;
};

// Where the time went (wall seconds) and what the neighbour list did.
struct DemStatistics {
  long steps = 0;
  long list_builds = 0;
  long sorts = 0;
  double neighbour_seconds = 0;    // rebuild checks, wrapping, sorting, building
  double contact_seconds = 0;      // forces and torques
  double integration_seconds = 0;  // velocity Verlet
};

// The largest stable step for these materials and spheres (see engine.cpp for the times used),
// before the safety factor: the contact time (linear), or the smaller of the Rayleigh time and
// Hertz's contact time at the impact velocity (Hertz-Mindlin). A clump's members count as the
// spheres they are: a rigid clump's effective mass at a member's centre along the normal n,
// 1/m_eff = 1/M + (r x n)^T I^-1 (r x n), is not below the member's own mass m (Kelvin's minimum
// energy theorem: of all motions that give the member's centre the normal speed u, the member
// moving alone has the least kinetic energy, 0.5 m u^2; the clump's rigid motion has at least
// that), so a clump's contacts are no shorter than its members' alone would be. A clump given a
// smaller mass or inertia than its members' (Clump::mass_properties) may contact more briefly.
double characteristic_contact_time(const DemSettings& settings, const Particles& particles);

class DemEngine {
 public:
  // Validates the settings (std::invalid_argument) and the time step: a step above
  // safety x characteristic_contact_time is refused with a std::runtime_error naming the
  // largest stable step. Joins the spheres of each clump into one rigid body (their indices are
  // those of `particles`; each sphere in one clump at most; std::invalid_argument otherwise),
  // whose motion is the one their momenta carry (make_clump_state)
  // and from which their positions, velocities and spins are set at once. Builds the neighbour
  // list and evaluates the first forces.
  DemEngine(DemSettings settings, Particles particles, std::vector<Clump> clumps = {});

  // A force from outside the DEM (the fluid's, in CFD-DEM), added to every sphere's at each force
  // evaluation: it sees the spheres at the new positions with the half-step velocities, and adds
  // into `force`. None by default. On a clump's members it acts as on spheres: their sum, and its
  // moment about the clump's centre, move the clump.
  using ExternalForce = std::function<void(const Particles& particles, std::vector<Vector3>& force)>;
  void set_external_force(ExternalForce force) { external_force_ = std::move(force); }

  // One velocity Verlet step: half kick, drift, (rebuild), forces, half kick.
  void step();
  void run(long steps);

  double time() const { return time_; }
  double time_step() const { return time_step_; }
  double largest_stable_time_step() const { return largest_stable_time_step_; }
  const Particles& particles() const { return particles_; }
  const DemSettings& settings() const { return settings_; }
  const std::vector<PlaneWall>& walls() const { return walls_; }
  // Wall w from now at `position`, moving at `velocity` along +axis (a lid lowered onto a bed,
  // held, lifted). Placed into spheres, it pushes them out by the whole overlap at once: place it
  // where it touches none, and let its velocity bring it in.
  void set_wall_motion(std::size_t wall, double position, double velocity);
  const NeighbourList& neighbour_list() const { return list_; }
  // The rigid clumps, in the order given; their members' indices follow the spheres' sorting.
  const std::vector<ClumpState>& clumps() const { return clumps_; }
  const DemStatistics& statistics() const { return statistics_; }

  // The springs of the contacts now (those not zero).
  ContactHistory contact_history() const;
  // Gives each listed pair and wall contact named in `history` its spring, then evaluates the
  // forces again (as at construction). Entries for pairs not listed now are ignored.
  void restore_contact_history(const ContactHistory& history);

  // Takes out the spheres with remove[i] set (spheres that left the box through an opening),
  // with their contacts; the others keep their order and springs, the list is built again.
  // Counts as a sort (statistics().sorts): indices change. Returns how many were taken out.
  // A clump leaves whole: a member set takes all its members and the clump out (std::invalid_argument
  // with the energy budget on, whose clump kicks are not taken apart). Returns spheres, not bodies.
  std::size_t remove_spheres(const std::vector<bool>& remove);

  // Checkpoint and restart. prepare_checkpoint() rebuilds the neighbour list now, sorting the
  // spheres if the settings sort at all, as an engine made from the saved spheres does at its
  // construction: the two then list the same pairs in the same order, and the sort being stable,
  // the same spheres in the same order (so a clump's member indices hold in both). The rebuild
  // wraps the clumps' centres and members and sets the members' images afresh, which the saved
  // clumps keep. resume() gives such an engine (made from the saved spheres alone, without a
  // contact history or clumps) the saved time, wall positions and counters, the saved springs as
  // they were (a force evaluation would turn them into the tangent plane once more, which moves
  // them by round-off), and the saved last forces and torques, which its own evaluation at
  // construction made without the external force. The run then goes on as the saved one, bit for
  // bit.
  void prepare_checkpoint();
  // The energy budget's running sums as a checkpoint keeps them: the works of the force's parts in
  // the spheres' frame up to now (done) and those of the first half kick of the next step (pending,
  // from the last forces, which are not kept in this form), and the budget's references [J].
  struct BudgetState {
    struct Works {
      double gravity = 0, external = 0, normal_damping = 0, tangential = 0, rolling = 0;
      double wall = 0, wall_damping = 0;  // sum F . v_wall over the wall contacts: all of F, its dashpot's part
      Works& operator+=(const Works& other) {
        gravity += other.gravity, external += other.external, normal_damping += other.normal_damping;
        tangential += other.tangential, rolling += other.rolling, wall += other.wall, wall_damping += other.wall_damping;
        return *this;
      }
    };
    Works done, pending;
    double removed = 0, initial = 0;
    double tangential_reference = 0;  // the tangential springs' energy the dissipation is counted from
    static constexpr std::size_t values = 17;
    std::vector<double> to_values() const;
    static BudgetState from_values(const std::vector<double>& values);  // std::invalid_argument on a wrong count
  };
  struct Resume {
    double time = 0;
    ContactHistory springs;
    std::vector<double> wall_positions;  // [m], one per wall
    DemStatistics statistics;
    long list_builds = 0;                // the neighbour list's own count
    std::vector<Vector3> force, torque;  // per sphere, in the saved order
    std::optional<BudgetState> budget;   // with the energy budget on (required then)
    // The clumps as clumps() held them after prepare_checkpoint(), every member of ClumpState as it
    // was: a clump made again from its members (make_clump_state) would find its principal frame,
    // and the members' positions set from it, to round-off only. Their member indices are into the
    // saved spheres.
    std::vector<ClumpState> clumps;
  };
  // With saved clumps the engine takes them as they are, lists its pairs again without the pairs
  // inside a clump, and evaluates the forces once more as at construction (the contact count and
  // the measurement then are the clumps', not those of their members as free spheres). An engine
  // made with clumps of its own is refused (std::logic_error): its members were placed from a new
  // principal frame, not where the saved run had them. A saved clump that does not fit the
  // spheres (a member out of range or in two clumps, its arrays not one entry per member, a mass
  // or principal moment not positive) is std::invalid_argument.
  void resume(const Resume& saved);
  const BudgetState& budget_state() const { return budget_; }

  // Rebuild the neighbour list now (a test's handle on the history's carry-over).
  void rebuild_neighbour_list(bool sort);

  // Diagnostics at the current (full) step. A clump counts as one body: 0.5 M v_c^2, 0.5 w . L,
  // M v_c and x_c x M v_c + L, its members' own motions left out.
  double translational_kinetic_energy() const;  // sum 0.5 m v^2 [J]
  double rotational_kinetic_energy() const;     // sum 0.5 I w^2 [J] (held rotations excluded)
  // The normal springs' stored energy [J]: 0.5 k_n delta^2 (linear) or (8/15) E* sqrt(R*) delta^(5/2)
  // (Hertz), over sphere and wall contacts.
  double normal_elastic_energy() const;
  // The tangential springs' stored energy 0.5 k_t |xi|^2 [J], over sphere and wall contacts, k_t at
  // the contact's overlap (Hertz-Mindlin) or the law's (linear).
  double tangential_elastic_energy() const;
  // Kinetic (translational, rotational) and stored (normal, tangential) energy [J].
  double mechanical_energy() const;
  // The budget since the engine was made (or its contact history restored, or as resumed); with
  // DemSettings::energy_budget only (std::logic_error otherwise).
  EnergyBudget energy_budget() const;
  Vector3 linear_momentum() const;   // sum m v
  Vector3 angular_momentum() const;  // sum x x m v + I w, about the origin (open boxes only)
  // Contacts per body: 2 x (sphere-sphere contacts) / (free spheres + clumps), at the last force
  // evaluation; a clump's members do not touch each other, and a clump touching another body at
  // two members has two contacts. Without clumps, contacts per sphere.
  double coordination_number() const;
  long contact_count() const { return contacts_; }

  // Contact measurements, taken at one force evaluation when asked for (they cost a pass the
  // contact loop does not otherwise make, and run on one thread): after measure_next_forces(),
  // the next step's forces also sum
  //   wall_forces()[w]     the spheres' force on wall w [N] (minus the walls' contact forces on them)
  //   stress_moments()[i]  W_i = sum over sphere i's contacts c of (x_c - x_i) (x) f_c [N m], f_c the
  //                        contact's force on i, x_c its contact point (sphere and wall contacts)
  // The mean stress of the spheres in a volume V is sum_i W_i / V (Christoffersen, Mehrabadi &
  // Nemat-Nasser 1981, J. Appl. Mech. 48, 339), tension positive: a packed bed's has a negative trace.
  // A clump's member's moment is taken about the clump's centre X, with the lever x_c - X, so that
  // the members of a clump sum to the rigid body's moment.
  // The evaluations at construction and after restore_contact_history measure too, so that a
  // run's state at t = 0 has its walls' forces and stresses (the external force is not set yet
  // there, and the contacts alone make both).
  void measure_next_forces() { measure_next_ = true; }
  bool measured() const { return measured_time_ >= 0.0; }
  double measured_time() const { return measured_time_; }  // [s]; < 0 before any measurement
  const std::vector<Vector3>& wall_forces() const { return wall_forces_; }
  const std::vector<Eigen::Matrix3d>& stress_moments() const { return stress_moments_; }

 private:
  // The force evaluation for one contact law; OneMaterial: every sphere is of materials[0];
  // Budget: the energy budget's parts of the forces summed too.
  template <class Law, bool Measure, bool Budget> void compute_forces_for(double spring_dt);
  template <class Law, bool Measure, bool OneLaw, bool Budget> void compute_forces_with(double spring_dt);
  void compute_forces(double spring_dt);
  // compute_forces, and the clumps' forces and torques summed from their members'.
  void evaluate_forces(double spring_dt);
  // Each clump's force and torque about its centre from its members': F = sum F_i, T = sum r_i x
  // F_i + T_i, the members' weights replaced by the body's (they differ with given mass properties).
  void sum_clump_forces();
  void hold_in_plane();  // discs: the forces' y parts and the torques' x and z parts dropped
  // The clumps' half kick v_c += F h/M, L += T h; then, unless drift_step is 0, the drift
  // x_c += v_c dt and the free rotation over dt (free_rotation); then the members set from them.
  void advance_clumps(double half_step, double drift_step);
  // A clump's members' velocities and spins from its motion, and with `positions` their positions
  // and offsets from its orientation.
  void place_members(ClumpState& clump, bool positions);
  // body_of_ and contact_mass_ from the clumps' members (after their indices changed).
  void index_clump_members();
  bool is_member(std::size_t i) const { return !body_of_.empty() && body_of_[i] >= 0; }
  // resume()'s clumps: checked against the spheres, taken as saved, the list built without their
  // inner pairs and the forces evaluated (without the external force, as at construction).
  void resume_clumps(const std::vector<ClumpState>& saved);
  // The springs of `history` given to the listed pairs and wall contacts they name, as saved
  // (a force evaluation turns them into the tangent plane, which a spring at rest is already in).
  void set_springs(const ContactHistory& history);
  // The neighbour list and its pairs' R* and m*, the springs carried by new_index_of_old.
  void build_list(const std::vector<std::size_t>& new_index_of_old);
  // v += F half_step / m and w += T half_step / I; then, unless drift_step is 0, x += v drift_step.
  void kick(double half_step, double drift_step = 0.0);
  // A step's closing half kick and the next one's opening half kick and drift, in one pass (run()).
  void kick_twice(double half_step, double drift_step);
  template <int Kicks> void half_kicks(double half_step, double drift_step);
  // The neighbour list rebuilt where the spheres have moved far enough, and the forces evaluated.
  void rebuild_list_and_evaluate_forces(double dt);
  // The closing half kick with the budget: kick(half_step), the works of the force's parts over it
  // added to budget_.done, and theirs over the next step's opening half kick (the same forces, from
  // the new velocities) kept in budget_.pending.
  void kick_with_budget(double half_step);
  // The works of the last forces' parts over a half kick from the velocities now (translation and
  // rotation together), of every sphere or of those `only` flags.
  BudgetState::Works half_kick_works(double half_step, const std::vector<bool>* only = nullptr) const;
  // The clumps' works over a half kick from their motion now (see engine.cpp).
  BudgetState::Works clump_half_kick_works(double half_step) const;
  // The budget begins now: nothing done, the mechanical energy now its reference.
  void begin_budget();
  bool sort_due() const;

  DemSettings settings_;
  Particles particles_;
  std::vector<PlaneWall> walls_;
  NeighbourList list_;
  std::vector<PairContactLaw> pair_laws_;    // (materials + 1)^2, the last index the wall
  // Every sphere pair has one law and every wall contact one law: the materials differ at most in
  // density (which the laws take through m*), as a structure's spheres and the sand they stand on.
  bool one_contact_law_ = false;
  // R* and m* of each listed pair, set at each list build (the contact loop then divides less).
  std::vector<std::array<double, 2>> pair_radius_mass_;
  std::vector<Vector3> wall_springs_;  // sphere i, wall w at i * walls + w
  // The forces and torques threads 1, 2, ... add up before they are summed into the spheres'.
  std::vector<std::vector<Vector3>> thread_forces_, thread_torques_;
  std::vector<std::size_t> thread_first_row_;  // each thread's first row of the pair list (compute_forces_with)
  double time_ = 0;
  double time_step_ = 0;
  double largest_stable_time_step_ = 0;
  long contacts_ = 0;
  DemStatistics statistics_;
  ExternalForce external_force_;
  bool measure_next_ = false;
  double measured_time_ = -1.0;
  std::vector<Vector3> wall_forces_;
  std::vector<Eigen::Matrix3d> stress_moments_;  // by sphere index at the measurement
  // The energy budget: the parts of the last forces it tells apart, per sphere, and the threads'
  // own sums of them; the external force per sphere; the walls' power sum F . v_wall and its
  // dashpots' part.
  std::vector<ForceParts> force_parts_;
  std::vector<std::vector<ForceParts>> thread_force_parts_;
  std::vector<Vector3> external_force_sum_;
  std::vector<double> thread_wall_power_;  // per thread: sum F . v_wall, and its dashpots' part
  double wall_power_ = 0, wall_damping_power_ = 0;
  BudgetState budget_;
  // The clumps; per sphere, its clump (-1: free) and the mass its contacts' dashpots take as its
  // own in m* (the clump's for a member). Both empty without clumps.
  std::vector<ClumpState> clumps_;
  std::vector<int> body_of_;
  std::vector<double> contact_mass_;
};

}  // namespace quicksand::dem
