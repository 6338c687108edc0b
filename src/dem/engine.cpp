// The DEM engine's loop. The physics of a contact is the closures' (quicksand/closures/contact.hpp);
// this file finds the contacts, hands each its geometry and relative velocity, and integrates.
//
// Velocity Verlet (Allen & Tildesley 2017, section 3.2.1) for translation and rotation: half kick,
// drift, forces at the new positions, half kick. The damping and friction forces see the
// half-step velocities, as in LIGGGHTS (first order in dt for damped contacts, second order
// for elastic ones). A sphere's angular velocity needs no Euler equations: I is isotropic. A
// clump's does, and turns by the splitting of quicksand/dem/clump.hpp between the torque's half
// kicks; its members are kicked and drifted as spheres too (one loop for all), then set from it.
#include "quicksand/dem/engine.hpp"

#include "quicksand/closures/contact_kernels.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#ifdef _OPENMP
#include <omp.h>
#define QUICKSAND_OMP(directive) _Pragma(#directive)
#else
#define QUICKSAND_OMP(directive)
#endif
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace quicksand::dem {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Pair mixing rules (see Material).
double mean(double a, double b) { return 0.5 * (a + b); }
// 2ab/(a + b), written as 2s/(1 + s/l) (s the smaller, l the larger) so that neither the product
// nor the sum leaves the doubles' range for stiffnesses near its ends.
double harmonic_mean(double a, double b) {
  if (!(a > 0.0 && b > 0.0)) return 0.0;
  const double small = std::min(a, b), large = std::max(a, b);
  return 2.0 * small / (1.0 + small / large);
}

inline double stored_energy(const PairContactLaw& law, double delta, double r_eff) {
  return law.linear ? law.linear->stored_energy(delta) : law.hertz->stored_energy(delta, r_eff);
}

template <class Law> const Law& law_of(const PairContactLaw& pair);
template <> const closures::LinearSpringDashpotKernel& law_of(const PairContactLaw& pair) { return *pair.linear_kernel; }
template <> const closures::HertzMindlinKernel& law_of(const PairContactLaw& pair) { return *pair.hertz_kernel; }

std::string seconds_text(double t) {
  std::ostringstream out;
  out.precision(4);
  out << t << " s";
  return out.str();
}

// The smallest sphere (radius and mass) of each material present.
struct Smallest {
  double radius = std::numeric_limits<double>::infinity();
  double mass = std::numeric_limits<double>::infinity();
  bool present = false;
};
std::vector<Smallest> smallest_spheres(const DemSettings& settings, const Particles& particles) {
  std::vector<Smallest> smallest(settings.materials.size());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    Smallest& s = smallest.at(particles.material[i]);
    s.radius = std::min(s.radius, particles.radius[i]);
    s.mass = std::min(s.mass, particles.mass[i]);
    s.present = true;
  }
  return smallest;
}

// What the contact loop needs of a pair's law, copied out of the table: with one contact law it is
// the same for every pair and is held in local variables, which the loop's force writes cannot
// alias (a table entry read through a pointer is reloaded after each write).
template <class Law>
struct PairLaw {
  Law law;
  double friction;          // mu [-]
  double rolling_friction;  // mu_r [-]
};
template <class Law> PairLaw<Law> pair_law(const PairContactLaw& pair) {
  return {law_of<Law>(pair), pair.friction, pair.rolling_friction};
}

using closures::Vec3;

// A budget array's entries put in the spheres' new order (the sphere at order[k] to k), the first
// `count` only (all by default); an array of another length is left (it is not filled yet).
template <class T>
void reorder_parts(std::vector<T>& values, const std::vector<std::size_t>& order, std::size_t count = std::numeric_limits<std::size_t>::max()) {
  if (values.size() != order.size()) return;
  std::vector<T> sorted(std::min(count, order.size()));
  for (std::size_t k = 0; k < sorted.size(); ++k) sorted[k] = values[order[k]];
  values.swap(sorted);
}

// One contact's force on sphere i and the torques on i and j (j may be a wall), from the
// closures' kernels, and its tangential spring updated; for one contact (Real = double) or two
// in lanes (Real = DoublePair). w_i, w_j are the angular velocities (a wall's is zero).
// `spring()` gives the spring before the update: it is read where the friction needs it, after
// the normal law, so that it does not hold registers through it; likewise the results are kept
// in local vectors and put together at the return (GCC kept the members of a response being
// filled in on the stack, and the lanes' evaluation ran 10% slower).
template <class Real>
struct ContactForces {
  Vec3<Real> force;     // on i [N]; j receives -force
  Vec3<Real> torque_i;  // [N m]
  Vec3<Real> torque_j;
  Vec3<Real> spring;    // xi [m]
};
// With the energy budget, the parts of the force and the torques it tells apart; without, the
// response is no larger than the forces (a larger one, its parts unused, slows the lanes' loop).
template <class Real, bool Budget>
struct ContactResponse : ContactForces<Real> {};
template <class Real>
struct ContactResponse<Real, true> : ContactForces<Real> {
  Vec3<Real> damping_force;     // the normal force less its spring's part, -(F_n - F_elastic) n on i [N]
  Vec3<Real> tangential_force;  // on i [N] (its torques are the torques' part without rolling_torque)
  Vec3<Real> rolling_torque;    // on i [N m]; j receives -rolling_torque
};
template <bool Budget, class Law, class Real, class Spring>
QUICKSAND_CONTACT_KERNEL ContactResponse<Real, Budget> contact_response(const PairLaw<Law>& pair, Vec3<Real> normal, Real delta,
                                                                Vec3<Real> v_c, Real lever_i, Real lever_j,
                                                                Vec3<Real> w_i, Vec3<Real> w_j, Real r_eff, Real m_eff,
                                                                const Spring& spring, double spring_dt, bool rolling,
                                                                double w_min) {
  // v_n = v_c . n > 0 while approaching
  const Real v_n = dot(v_c, normal);
  const closures::ContactCoefficientsOf<Real> c = pair.law(delta, v_n, r_eff, m_eff);
  // The normal force pushes i back along -n.
  Vec3<Real> force = -c.normal_force * normal, torque_i{}, torque_j{}, new_spring;
  [[maybe_unused]] Vec3<Real> damping_force{}, tangential_force{}, rolling_torque{};
  if constexpr (Budget) damping_force = (c.elastic_force - c.normal_force) * normal;
  if (pair.friction > 0.0) {
    const closures::TangentialContactOf<Real> t =
        closures::coulomb_tangential_lanes(spring(), normal, v_c, c.k_t, c.c_t, pair.friction, c.normal_force, spring_dt);
    new_spring = t.spring;
    force = force + t.force;
    if constexpr (Budget) tangential_force = t.force;
    // The tangential force acts at the contact point: l_i n from i, -l_j n from j (where -F_t acts).
    const Vec3<Real> arm_torque = cross(normal, t.force);
    torque_i = lever_i * arm_torque;
    torque_j = lever_j * arm_torque;
  } else {
    new_spring = spring();
  }
  if (rolling) {
    const Vec3<Real> m_r = closures::rolling_resistance_torque_lanes(w_i - w_j, pair.rolling_friction, r_eff, c.normal_force, w_min);
    torque_i = torque_i + m_r;
    torque_j = torque_j - m_r;
    if constexpr (Budget) rolling_torque = m_r;
  }
  if constexpr (Budget)
    return {{force, torque_i, torque_j, new_spring}, damping_force, tangential_force, rolling_torque};
  else
    return {{force, torque_i, torque_j, new_spring}};
}
using closures::eigen;
using closures::vec3;

using closures::DoublePair;
using Vec3Pair = closures::Vec3<DoublePair>;

// Sphere a's and sphere b's vector in the two lanes.
inline Vec3Pair lanes(const Vector3& a, const Vector3& b) {
  return {DoublePair{a[0], b[0]}, DoublePair{a[1], b[1]}, DoublePair{a[2], b[2]}};
}
inline Vector3 lane(const Vec3Pair& v, int l) { return {v.x[l], v.y[l], v.z[l]}; }

// The sphere-sphere contacts of one thread's rows when every pair has one contact law and
// nothing is measured (the common case): contact_response's physics, evaluated two contacts at
// a time in the lanes of DoublePairs. The contacts are collected as the rows find them and
// evaluated in batches; their forces are added in the row-by-row loop's order (each contact's
// reaction on j at once, sphere i's own sum over its row when the row is done).
template <class Law, bool Budget>
class ContactPairs {
 public:
  struct Arrays {
    const Vector3 *position, *velocity, *angular_velocity;
    const double* radius;
    const std::array<double, 2>* radius_mass;  // R*, m* of each pair
    Vector3* springs;
    Vector3 *force, *torque;  // this thread's sums
    ForceParts* parts;  // this thread's sums of the budget's parts (Budget only)
  };
  ContactPairs(const Arrays& arrays, const PairLaw<Law>& law, double spring_dt, bool rolling, double w_min)
      : a_(arrays), law_(law), spring_dt_(spring_dt), rolling_(rolling), w_min_(w_min) {}

  // Listed pair k (i, j), in the order of the rows, is `touching` or not; d = x_j - x_i (nearest
  // image) and its squared length as the scan found them. Whether a listed pair touches follows
  // no pattern a branch predictor could learn, so this takes no branch on it: the pair is
  // written down in any case and kept if touching.
  void consider(std::uint32_t k, std::uint32_t i, std::uint32_t j, const Vector3& d, double distance_squared, bool touching) {
    found_[count_] = {d, distance_squared, k, i, j};
    count_ += touching;
    if (count_ == capacity) evaluate();
  }
  // Evaluates what is left and adds the last row's sums.
  void finish() {
    evaluate();
    add_row_sums();
  }

 private:
  struct Contact {
    Vector3 d;
    double distance_squared;
    std::uint32_t k, i, j;
  };
  // Big enough that the lanes are nearly always full, small enough to stay in L1.
  static constexpr std::size_t capacity = 64;

  void evaluate() {
    for (std::size_t c = 0; c < count_; c += 2) {
      // An odd last contact fills both lanes; the second is not added.
      const Contact& p = found_[c];
      const Contact& q = found_[c + 1 < count_ ? c + 1 : c];
      evaluate(p, q, c + 1 < count_ ? 2 : 1);
    }
    count_ = 0;
  }

  QUICKSAND_CONTACT_KERNEL void evaluate(const Contact& p, const Contact& q, int used) {
    const Arrays& a = a_;
    const Vec3Pair d = lanes(p.d, q.d);
    const DoublePair r_i{a.radius[p.i], a.radius[q.i]}, r_j{a.radius[p.j], a.radius[q.j]};
    const DoublePair reach = r_i + r_j;
    const DoublePair distance = closures::square_root(DoublePair{p.distance_squared, q.distance_squared});
    const Vec3Pair normal = (1.0 / distance) * d;
    const DoublePair delta = reach - distance;
    const DoublePair lever_i = r_i - 0.5 * delta, lever_j = r_j - 0.5 * delta;
    const Vec3Pair w_i = lanes(a.angular_velocity[p.i], a.angular_velocity[q.i]);
    const Vec3Pair w_j = lanes(a.angular_velocity[p.j], a.angular_velocity[q.j]);
    // v_c = v_i - v_j + (l_i w_i + l_j w_j) x n
    const Vec3Pair v_c = (lanes(a.velocity[p.i], a.velocity[q.i]) - lanes(a.velocity[p.j], a.velocity[q.j])) +
                         cross(lever_i * w_i + lever_j * w_j, normal);
    const DoublePair r_eff{a.radius_mass[p.k][0], a.radius_mass[q.k][0]};
    const DoublePair m_eff{a.radius_mass[p.k][1], a.radius_mass[q.k][1]};

    const ContactResponse<DoublePair, Budget> c =
        contact_response<Budget>(law_, normal, delta, v_c, lever_i, lever_j, w_i, w_j, r_eff, m_eff,
                                 [&] { return lanes(a.springs[p.k], a.springs[q.k]); }, spring_dt_, rolling_, w_min_);
    add(p, lane(c.force, 0), lane(c.torque_i, 0), lane(c.torque_j, 0), lane(c.spring, 0));
    if constexpr (Budget) add_budget(p, lane(c.damping_force, 0), lane(c.tangential_force, 0), lane(c.rolling_torque, 0));
    if (used == 2) {
      add(q, lane(c.force, 1), lane(c.torque_i, 1), lane(c.torque_j, 1), lane(c.spring, 1));
      if constexpr (Budget) add_budget(q, lane(c.damping_force, 1), lane(c.tangential_force, 1), lane(c.rolling_torque, 1));
    }
  }

  void add(const Contact& contact, const Vector3& force, const Vector3& torque_i, const Vector3& torque_j,
           const Vector3& spring) {
    a_.springs[contact.k] = spring;
    if (contact.i != row_) {
      add_row_sums();
      row_ = contact.i;
    }
    row_force_ += force;
    row_torque_ += torque_i;
    a_.force[contact.j] -= force;
    a_.torque[contact.j] += torque_j;
  }
  // After add(), which has made the contact's row the current one.
  void add_budget(const Contact& contact, const Vector3& damping, const Vector3& tangential, const Vector3& rolling) {
    ForceParts& j = a_.parts[contact.j];
    row_parts_.damping += damping;
    row_parts_.tangential += tangential;
    j.damping -= damping;
    j.tangential -= tangential;
    if (rolling_) {
      row_parts_.rolling += rolling;
      j.rolling -= rolling;
    }
  }
  void add_row_sums() {
    if (row_ == none) return;
    a_.force[row_] += row_force_;
    a_.torque[row_] += row_torque_;
    row_force_.setZero();
    row_torque_.setZero();
    if constexpr (Budget) {
      ForceParts& i = a_.parts[row_];
      i.damping += row_parts_.damping;
      i.tangential += row_parts_.tangential;
      row_parts_.damping.setZero();
      row_parts_.tangential.setZero();
      if (rolling_) {
        i.rolling += row_parts_.rolling;
        row_parts_.rolling.setZero();
      }
    }
  }

  Arrays a_;
  PairLaw<Law> law_;
  double spring_dt_;
  bool rolling_;
  double w_min_;
  Contact found_[capacity];
  std::size_t count_ = 0;
  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t row_ = none;  // the row whose sums these are
  Vector3 row_force_ = Vector3::Zero(), row_torque_ = Vector3::Zero();
  // The row's sums of the budget's parts; nothing without the budget (the object, on the stack,
  // is then what it was before the budget).
  struct NoParts {};
  [[no_unique_address]] std::conditional_t<Budget, ForceParts, NoParts> row_parts_;
};

}  // namespace

PairContactLaw pair_contact_law(ContactLaw law, const Material& a, const Material& b) {
  PairContactLaw pair;
  const double restitution = mean(a.restitution, b.restitution);
  if (law == ContactLaw::linear_spring_dashpot) {
    const double k_n = harmonic_mean(a.normal_stiffness, b.normal_stiffness);
    const double k_t = harmonic_mean(a.tangential_stiffness, b.tangential_stiffness);
    if (!(k_n > 0.0)) throw std::invalid_argument("linear spring-dashpot: every material needs a positive normal stiffness");
    if (!(k_t >= 0.0)) throw std::invalid_argument("linear spring-dashpot: tangential stiffness must not be negative");
    pair.linear.emplace(k_n, k_t, restitution);
    pair.linear_kernel.emplace(*pair.linear);
  } else {
    pair.hertz = closures::HertzMindlin::from_materials(a.youngs_modulus, a.poisson_ratio, b.youngs_modulus,
                                                        b.poisson_ratio, restitution);
    pair.hertz_kernel.emplace(*pair.hertz);
  }
  pair.friction = mean(a.friction, b.friction);
  pair.rolling_friction = mean(a.rolling_friction, b.rolling_friction);
  return pair;
}

double characteristic_contact_time(const DemSettings& settings, const Particles& particles) {
  const std::vector<Smallest> smallest = smallest_spheres(settings, particles);
  const std::size_t materials = settings.materials.size();
  double time = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < materials; ++a) {
    if (!smallest[a].present) continue;
    const Material& ma = settings.materials[a];
    if (settings.contact_law == ContactLaw::hertz_mindlin)
      time = std::min(time, closures::rayleigh_time(smallest[a].radius, ma.density, ma.youngs_modulus, ma.poisson_ratio));
    // Each pair of materials present, and each material against the walls (b = materials), at the
    // smallest spheres' effective mass and radius (the shortest contacts).
    for (std::size_t b = a; b <= materials; ++b) {
      const bool wall = b == materials;
      if (wall ? settings.walls.empty() : !smallest[b].present) continue;
      const Material& mb = wall ? settings.wall_material : settings.materials[b];
      const PairContactLaw law = pair_contact_law(settings.contact_law, ma, mb);
      const double m_eff = wall ? smallest[a].mass : smallest[a].mass * smallest[b].mass / (smallest[a].mass + smallest[b].mass);
      const double r_eff = wall ? smallest[a].radius
                                : smallest[a].radius * smallest[b].radius / (smallest[a].radius + smallest[b].radius);
      time = std::min(time, law.linear ? law.linear->contact_time(m_eff)
                                       : law.hertz->contact_time(settings.impact_velocity, r_eff, m_eff));
    }
  }
  return time;
}

DemEngine::DemEngine(DemSettings settings, Particles particles, std::vector<Clump> clumps)
    : settings_(std::move(settings)),
      particles_(std::move(particles)),
      walls_(settings_.walls),
      list_(settings_.domain,
            particles_.size() ? *std::max_element(particles_.radius.begin(), particles_.radius.end()) : 0.0,
            settings_.skin > 0.0 ? settings_.skin
                                 : 0.6 * (particles_.size() ? *std::max_element(particles_.radius.begin(), particles_.radius.end()) : 1.0)) {
  const std::size_t materials = settings_.materials.size();
  if (materials == 0) throw std::invalid_argument("DEM: no materials");
  for (int m : particles_.material)
    if (m < 0 || static_cast<std::size_t>(m) >= materials) throw std::invalid_argument("DEM: a sphere names a material that does not exist");
  for (const PlaneWall& wall : walls_) {
    if (wall.axis < 0 || wall.axis > 2) throw std::invalid_argument("DEM: a wall's axis must be 0, 1 or 2");
    if (settings_.domain.periodic[wall.axis]) throw std::invalid_argument("DEM: a wall on a periodic axis");
  }
  if (settings_.threads < 1) throw std::invalid_argument("DEM: at least one thread");
  if (settings_.grains.is_disc()) {
    if (settings_.domain.periodic[1]) throw std::invalid_argument("DEM: discs fill their slab across y, which cannot be periodic");
    for (const PlaneWall& wall : walls_)
      if (wall.axis == 1) throw std::invalid_argument("DEM: discs fill their slab across y: no wall on y");
    if (settings_.gravity[1] != 0.0) throw std::invalid_argument("DEM: discs move in the x-z plane; gravity must lie in it");
    for (std::size_t i = 0; i < particles_.size(); ++i)
      if (particles_.velocity[i][1] != 0.0 || particles_.angular_velocity[i][0] != 0.0 || particles_.angular_velocity[i][2] != 0.0 ||
          particles_.position[i][1] != particles_.position[0][1])
        throw std::invalid_argument("DEM: discs move in the x-z plane and turn about y; disc " + std::to_string(particles_.id[i]) +
                                    " is off the first one's plane or moves out of it");
  }
#ifndef _OPENMP
  if (settings_.threads > 1) throw std::invalid_argument("DEM: built without OpenMP, one thread only");
#endif
  if (!(settings_.time_step_safety > 0.0 && settings_.time_step_safety <= 1.0))
    throw std::invalid_argument("DEM: the time-step safety factor must lie in (0, 1]");

  // The pair table, walls last.
  pair_laws_.reserve((materials + 1) * (materials + 1));
  for (std::size_t a = 0; a <= materials; ++a)
    for (std::size_t b = 0; b <= materials; ++b) {
      const Material& ma = a == materials ? settings_.wall_material : settings_.materials[a];
      const Material& mb = b == materials ? settings_.wall_material : settings_.materials[b];
      pair_laws_.push_back(a == materials && b == materials ? PairContactLaw{} : pair_contact_law(settings_.contact_law, ma, mb));
    }
  one_contact_law_ = true;
  for (std::size_t a = 0; a < materials; ++a)
    for (std::size_t b = 0; b <= materials; ++b)
      one_contact_law_ = one_contact_law_ && pair_laws_[a * (materials + 1) + b] == pair_laws_[b == materials ? materials : 0];

  const double contact_time = characteristic_contact_time(settings_, particles_);
  largest_stable_time_step_ = settings_.time_step_safety * contact_time;
  time_step_ = settings_.time_step > 0.0 ? settings_.time_step : largest_stable_time_step_;
  if (!std::isfinite(time_step_))
    throw std::runtime_error("DEM: no contact time to take a time step from (no spheres?); give the time step");
  if (time_step_ > largest_stable_time_step_ * (1.0 + 1e-12))
    throw std::runtime_error("DEM time step " + seconds_text(time_step_) + " is above the largest stable step " +
                             seconds_text(largest_stable_time_step_) + " (" + std::to_string(settings_.time_step_safety) +
                             " x the " + (settings_.contact_law == ContactLaw::hertz_mindlin ? "Rayleigh/Hertz" : "spring's") +
                             " contact time " + seconds_text(contact_time) + ")");

  if (!clumps.empty()) {
    std::vector<int> owner(particles_.size(), -1);
    clumps_.reserve(clumps.size());
    for (std::size_t c = 0; c < clumps.size(); ++c) {
      for (std::size_t i : clumps[c].members)
        if (i < owner.size()) {
          if (owner[i] >= 0)
            throw std::invalid_argument("DEM: sphere " + std::to_string(i) + " is a member of clump " + std::to_string(owner[i]) +
                                        " and of clump " + std::to_string(c) + "; a sphere belongs to one clump at most");
          owner[i] = static_cast<int>(c);
        }
      clumps_.push_back(make_clump_state(particles_, clumps[c]));
    }
    index_clump_members();
    for (ClumpState& clump : clumps_) place_members(clump, true);
  }

  wall_springs_.assign(particles_.size() * walls_.size(), Vector3::Zero());
  rebuild_neighbour_list(settings_.sort_every > 0);
  // The first forces: the springs are turned into the current tangent plane but not advanced;
  // measured, for the state at t = 0.
  const auto start = Clock::now();
  measure_next_ = true;
  evaluate_forces(0.0);
  statistics_.contact_seconds += seconds_since(start);
  if (settings_.energy_budget) begin_budget();
}

void DemEngine::prepare_checkpoint() { rebuild_neighbour_list(settings_.sort_every > 0); }

void DemEngine::resume(const Resume& saved) {
  if (!clumps_.empty())
    throw std::logic_error("DEM: resuming an engine made with clumps of its own; make it from the saved spheres alone, and give "
                           "the saved clumps in Resume::clumps");
  if (saved.wall_positions.size() != walls_.size() || saved.force.size() != particles_.size() || saved.torque.size() != particles_.size())
    throw std::invalid_argument("DEM: a checkpoint of " + std::to_string(saved.force.size()) + " spheres and " +
                                std::to_string(saved.wall_positions.size()) + " walls, for an engine of " + std::to_string(particles_.size()) +
                                " spheres and " + std::to_string(walls_.size()) + " walls");
  time_ = saved.time;
  for (std::size_t w = 0; w < walls_.size(); ++w) walls_[w].position = saved.wall_positions[w];
  if (!saved.clumps.empty()) resume_clumps(saved.clumps);
  statistics_ = saved.statistics;
  list_.restore_build_count(saved.list_builds);
  particles_.force = saved.force;
  particles_.torque = saved.torque;
  for (std::size_t c = 0; c < clumps_.size(); ++c) {
    clumps_[c].force = saved.clumps[c].force;
    clumps_[c].torque = saved.clumps[c].torque;
  }
  set_springs(saved.springs);
  if (settings_.energy_budget) {
    if (!saved.budget) throw std::invalid_argument("DEM: a checkpoint without the energy budget, for an engine that keeps one");
    budget_ = *saved.budget;
  }
}

void DemEngine::resume_clumps(const std::vector<ClumpState>& saved) {
  const std::size_t n = particles_.size();
  std::vector<int> owner(n, -1);
  for (std::size_t c = 0; c < saved.size(); ++c) {
    const ClumpState& clump = saved[c];
    const std::string which = "DEM: saved clump " + std::to_string(c);
    const std::size_t members = clump.members.size();
    if (members == 0) throw std::invalid_argument(which + " has no members");
    if (clump.body_offsets.size() != members || clump.offsets.size() != members || clump.images.size() != members)
      throw std::invalid_argument(which + " has " + std::to_string(members) + " members but " + std::to_string(clump.body_offsets.size()) +
                                  " body offsets, " + std::to_string(clump.offsets.size()) + " offsets and " +
                                  std::to_string(clump.images.size()) + " images");
    for (std::size_t i : clump.members) {
      if (i >= n) throw std::invalid_argument(which + " names sphere " + std::to_string(i) + " of " + std::to_string(n));
      if (owner[i] >= 0)
        throw std::invalid_argument(which + " names sphere " + std::to_string(i) + ", a member of saved clump " + std::to_string(owner[i]));
      if (!std::isfinite(particles_.inertia[i]))
        throw std::invalid_argument(which + " names sphere " + std::to_string(i) + ", which is held from turning");
      owner[i] = static_cast<int>(c);
    }
    if (!(clump.mass > 0.0) || !(clump.principal_moments.minCoeff() > 0.0) || !(clump.member_mass > 0.0))
      throw std::invalid_argument(which + ": its mass, its members' mass and its principal moments must be positive");
  }
  clumps_ = saved;
  index_clump_members();
  // The list again, without the pairs inside a clump, from unloaded springs as at construction:
  // resume() sets the saved ones after.
  for (Vector3& spring : list_.springs()) spring.setZero();
  build_list({});
  // The evaluation at construction took the members for free spheres. Without the external
  // force, as there: resume() sets the saved forces after, and the external force's caller (the
  // fluid) may not be restored yet.
  ExternalForce external = std::move(external_force_);
  external_force_ = nullptr;
  measure_next_ = true;
  evaluate_forces(0.0);
  external_force_ = std::move(external);
}

bool DemEngine::sort_due() const {
  return settings_.sort_every > 0 && list_.builds() % settings_.sort_every == 0;
}

void DemEngine::rebuild_neighbour_list(bool sort) {
  const auto start = Clock::now();
  // A clump's centre is wrapped, and its members placed about it afresh; each member is then
  // wrapped as a sphere is, and the image it went to kept until the next build (its position is
  // set from the centre each step, and must stay where the list saw it).
  for (ClumpState& clump : clumps_) {
    clump.position = settings_.domain.wrap(clump.position);
    for (std::size_t k = 0; k < clump.members.size(); ++k) particles_.position[clump.members[k]] = clump.position + clump.offsets[k];
  }
  for (Vector3& x : particles_.position) x = settings_.domain.wrap(x);
  for (ClumpState& clump : clumps_)
    for (std::size_t k = 0; k < clump.members.size(); ++k)
      clump.images[k] = particles_.position[clump.members[k]] - (clump.position + clump.offsets[k]);
  std::vector<std::size_t> new_index_of_old;
  if (sort && particles_.size() > 0) {
    const std::vector<std::size_t> order = list_.cell_order(particles_.position, particles_.radius);
    particles_.permute(order);
    // The last forces' parts follow their spheres: a removal before the next step reads them.
    reorder_parts(force_parts_, order);
    reorder_parts(external_force_sum_, order);
    new_index_of_old.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) new_index_of_old[order[k]] = k;
    if (!walls_.empty()) {
      std::vector<Vector3> springs(wall_springs_.size());
      const std::size_t w = walls_.size();
      for (std::size_t k = 0; k < order.size(); ++k)
        for (std::size_t m = 0; m < w; ++m) springs[k * w + m] = wall_springs_[order[k] * w + m];
      wall_springs_.swap(springs);
    }
    if (!clumps_.empty()) {
      for (ClumpState& clump : clumps_)
        for (std::size_t& i : clump.members) i = new_index_of_old[i];
      index_clump_members();
    }
    ++statistics_.sorts;
  }
  build_list(new_index_of_old);
  statistics_.neighbour_seconds += seconds_since(start);
}

std::size_t DemEngine::remove_spheres(const std::vector<bool>& asked) {
  const std::size_t n = particles_.size();
  if (asked.size() != n) throw std::invalid_argument("DEM: remove_spheres needs one flag per sphere");
  // A clump goes as a body: with any of its members, all of them.
  std::vector<bool> remove = asked;
  std::vector<bool> clump_goes(clumps_.size(), false);
  for (std::size_t c = 0; c < clumps_.size(); ++c)
    for (std::size_t i : clumps_[c].members)
      if (asked[i]) {
        if (settings_.energy_budget)
          throw std::invalid_argument("DEM: remove_spheres: sphere " + std::to_string(i) + " (id " + std::to_string(particles_.id[i]) +
                                      ") is a member of clump " + std::to_string(c) +
                                      "; taking out clumps is not implemented with the energy budget on");
        clump_goes[c] = true;
      }
  for (std::size_t c = 0; c < clumps_.size(); ++c)
    if (clump_goes[c])
      for (std::size_t i : clumps_[c].members) remove[i] = true;
  // The kept spheres first, in their order, then the others, which are cut off.
  std::vector<std::size_t> order;
  order.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (!remove[i]) order.push_back(i);
  const std::size_t kept = order.size();
  if (kept == n) return 0;
  for (std::size_t i = 0; i < n; ++i)
    if (remove[i]) order.push_back(i);
  // The budget: what the spheres taken out hold goes with them, and the next step's opening half
  // kick, already counted in budget_.pending, will not move them. (Their part of the walls' power
  // stays in it: a sphere is taken out beyond an opening, where no wall touches it.)
  double energy_before = 0.0, tangential_before = 0.0;
  if (settings_.energy_budget) {
    tangential_before = tangential_elastic_energy();
    energy_before = translational_kinetic_energy() + rotational_kinetic_energy() + normal_elastic_energy() + tangential_before;
    const BudgetState::Works leaving = half_kick_works(0.5 * time_step_, &remove);
    BudgetState::Works& pending = budget_.pending;
    pending.gravity -= leaving.gravity;
    pending.external -= leaving.external;
    pending.normal_damping -= leaving.normal_damping;
    pending.tangential -= leaving.tangential;
    pending.rolling -= leaving.rolling;
    reorder_parts(force_parts_, order, kept);
    reorder_parts(external_force_sum_, order, kept);
  }
  particles_.permute(order);
  particles_.truncate(kept);
  if (stress_moments_.size() == n) {  // a measurement's moments follow their spheres
    std::vector<Eigen::Matrix3d> moments(kept);
    for (std::size_t k = 0; k < kept; ++k) moments[k] = stress_moments_[order[k]];
    stress_moments_.swap(moments);
  }
  std::vector<std::size_t> new_index_of_old(n);
  for (std::size_t k = 0; k < n; ++k) new_index_of_old[order[k]] = k;  // >= kept: taken out
  const std::size_t w = walls_.size();
  std::vector<Vector3> springs(kept * w);
  for (std::size_t k = 0; k < kept; ++k)
    for (std::size_t m = 0; m < w; ++m) springs[k * w + m] = wall_springs_[order[k] * w + m];
  wall_springs_.swap(springs);
  if (!clumps_.empty()) {
    std::vector<ClumpState> staying;
    for (std::size_t c = 0; c < clumps_.size(); ++c)
      if (!clump_goes[c]) staying.push_back(std::move(clumps_[c]));
    clumps_ = std::move(staying);
    for (ClumpState& clump : clumps_)
      for (std::size_t& i : clump.members) i = new_index_of_old[i];
    index_clump_members();
  }
  const auto start = Clock::now();
  build_list(new_index_of_old);
  ++statistics_.sorts;  // the spheres' indices changed, as a sort changes them
  statistics_.neighbour_seconds += seconds_since(start);
  if (settings_.energy_budget) {
    const double tangential_after = tangential_elastic_energy();
    budget_.removed += energy_before - mechanical_energy();
    // The springs that went with the spheres are not the contacts' dissipation.
    budget_.tangential_reference -= tangential_before - tangential_after;
  }
  return n - kept;
}

void DemEngine::build_list(const std::vector<std::size_t>& new_index_of_old) {
  list_.build(particles_.position, particles_.radius, new_index_of_old, body_of_);
  pair_radius_mass_.resize(list_.pair_count());
  // A clump's member takes the clump's mass (contact_mass_).
  const std::vector<double>& mass = clumps_.empty() ? particles_.mass : contact_mass_;
  for (std::size_t k = 0; k < list_.pair_count(); ++k) {
    const std::uint32_t i = list_.first()[k], j = list_.second()[k];
    const Particles& p = particles_;
    // R* = r_i r_j/(r_i + r_j), m* = m_i m_j/(m_i + m_j)
    pair_radius_mass_[k] = {p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]), mass[i] * mass[j] / (mass[i] + mass[j])};
  }
  ++statistics_.list_builds;
}

void DemEngine::kick(double half_step, double drift_step) { half_kicks<1>(half_step, drift_step); }

void DemEngine::kick_twice(double half_step, double drift_step) { half_kicks<2>(half_step, drift_step); }

template <int Kicks>
void DemEngine::half_kicks(double half_step, double drift_step) {
  Particles& p = particles_;
  Vector3* position = p.position.data();
  Vector3* velocity = p.velocity.data();
  Vector3* angular_velocity = p.angular_velocity.data();
  const Vector3* force = p.force.data();
  const Vector3* torque = p.torque.data();
  const double* mass = p.mass.data();
  const double* inertia = p.inertia.data();
  const std::size_t n = p.size();
  const bool drift = drift_step != 0.0;
  // Two half kicks are added one after the other, as two passes would add them: the same sums.
  QUICKSAND_OMP(omp parallel for num_threads(settings_.threads) if (settings_.threads > 1) schedule(static))
  for (std::size_t i = 0; i < n; ++i) {
    const double by_mass = half_step / mass[i], by_inertia = half_step / inertia[i];
    for (int k = 0; k < Kicks; ++k) {
      velocity[i] += by_mass * force[i];
      angular_velocity[i] += by_inertia * torque[i];
    }
    if (drift) position[i] += drift_step * velocity[i];
  }
}

void DemEngine::step() {
  const double dt = time_step_;
  auto start = Clock::now();
  // v(t + dt/2) = v(t) + F(t) dt/(2m);  x(t + dt) = x(t) + v(t + dt/2) dt, in one pass (a fork
  // and a join of the threads less a step than a kick and then a drift).
  kick(0.5 * dt, dt);
  if (settings_.energy_budget) {
    // This half kick's works were counted with the forces, at the last step's closing half kick.
    BudgetState::Works& done = budget_.done;
    const BudgetState::Works& pending = budget_.pending;
    done.gravity += pending.gravity;
    done.external += pending.external;
    done.normal_damping += pending.normal_damping;
    done.tangential += pending.tangential;
    done.rolling += pending.rolling;
    done.wall += pending.wall;
    done.wall_damping += pending.wall_damping;
  }
  for (PlaneWall& wall : walls_) wall.position += dt * wall.velocity;
  if (!clumps_.empty()) advance_clumps(0.5 * dt, dt);
  statistics_.integration_seconds += seconds_since(start);

  rebuild_list_and_evaluate_forces(dt);

  start = Clock::now();
  // v(t + dt) = v(t + dt/2) + F(t + dt) dt/(2m)
  if (settings_.energy_budget)
    kick_with_budget(0.5 * dt);
  else
    kick(0.5 * dt);
  if (!clumps_.empty()) {
    // The clumps' half kick, its works counted as kick_with_budget counts the spheres': this one's
    // from the velocities before it, the next step's opening one's from those after (the same
    // forces and orientation: the body turns only after that kick).
    if (settings_.energy_budget) budget_.done += clump_half_kick_works(0.5 * dt);
    advance_clumps(0.5 * dt, 0.0);
    if (settings_.energy_budget) budget_.pending += clump_half_kick_works(0.5 * dt);
  }
  time_ += dt;
  ++statistics_.steps;
  statistics_.integration_seconds += seconds_since(start);
}

void DemEngine::run(long steps) {
  // Between two steps of a run nothing looks at the spheres, so one step's closing half kick and
  // the next one's opening half kick and drift share a pass over them (the integration is bound by
  // memory traffic: a pass saved is a third of its time). The clumps' bodies take their two half
  // kicks in turn, as step() gives them; their members' kicks are overwritten by the bodies'
  // motion either way. Not with the energy budget, whose works are summed at each half kick. The
  // arithmetic is the same, so the motion is the same bit for bit.
  if (settings_.energy_budget || steps < 2) {
    for (long s = 0; s < steps; ++s) step();
    return;
  }
  const double dt = time_step_;
  const bool clumps = !clumps_.empty();
  for (long s = 0; s < steps; ++s) {
    auto start = Clock::now();
    if (s == 0) {
      kick(0.5 * dt, dt);
    } else {
      kick_twice(0.5 * dt, dt);
      if (clumps) advance_clumps(0.5 * dt, 0.0);  // the last step's closing half kick
    }
    for (PlaneWall& wall : walls_) wall.position += dt * wall.velocity;
    if (clumps) advance_clumps(0.5 * dt, dt);
    statistics_.integration_seconds += seconds_since(start);
    rebuild_list_and_evaluate_forces(dt);
    if (s + 1 == steps) {
      start = Clock::now();
      kick(0.5 * dt);
      if (clumps) advance_clumps(0.5 * dt, 0.0);
      statistics_.integration_seconds += seconds_since(start);
    }
    time_ += dt;
    ++statistics_.steps;
  }
}

void DemEngine::rebuild_list_and_evaluate_forces(double dt) {
  auto start = Clock::now();
  const bool rebuild = list_.needs_rebuild(particles_.position);
  statistics_.neighbour_seconds += seconds_since(start);
  if (rebuild) rebuild_neighbour_list(sort_due());
  start = Clock::now();
  evaluate_forces(dt);
  statistics_.contact_seconds += seconds_since(start);
}

void DemEngine::evaluate_forces(double spring_dt) {
  compute_forces(spring_dt);
  if (settings_.grains.is_disc()) hold_in_plane();
  if (!clumps_.empty()) sum_clump_forces();
}

void DemEngine::set_wall_motion(std::size_t wall, double position, double velocity) {
  if (wall >= walls_.size()) throw std::invalid_argument("DEM: no wall " + std::to_string(wall) + " (there are " + std::to_string(walls_.size()) + ")");
  if (!std::isfinite(position) || !std::isfinite(velocity)) throw std::invalid_argument("DEM: a wall's position and velocity must be finite");
  walls_[wall].position = position;
  walls_[wall].velocity = velocity;
}

void DemEngine::hold_in_plane() {
  // Discs in one plane touch along it, so their contacts push in it and turn them about y: what
  // is dropped here is round-off, and the external force's y part (the fluid's, which a slab one
  // cell thick does not have either).
  Particles& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.force[i][1] = 0.0;
    p.torque[i][0] = 0.0;
    p.torque[i][2] = 0.0;
  }
}

void DemEngine::index_clump_members() {
  body_of_.assign(particles_.size(), -1);
  contact_mass_ = particles_.mass;
  for (std::size_t c = 0; c < clumps_.size(); ++c)
    for (std::size_t i : clumps_[c].members) {
      body_of_[i] = static_cast<int>(c);
      contact_mass_[i] = clumps_[c].mass;
    }
}

void DemEngine::sum_clump_forces() {
  const Particles& p = particles_;
  const Vector3 gravity = settings_.gravity;
  for (ClumpState& clump : clumps_) {
    Vector3 force = Vector3::Zero(), torque = Vector3::Zero();
    for (std::size_t k = 0; k < clump.members.size(); ++k) {
      const std::size_t i = clump.members[k];
      // T = sum (x_i - x_c) x F_i + T_i
      force += p.force[i];
      torque += clump.offsets[k].cross(p.force[i]) + p.torque[i];
    }
    // The members' weights sum to member_mass g with the moment (sum m_i r_i) x g about x_c; the
    // body's weight is M g at x_c. (Both corrections are zero for the members' own mass properties.)
    force += (clump.mass - clump.member_mass) * gravity;
    torque -= (clump.orientation * clump.member_mass_moment).cross(gravity);
    clump.force = force;
    clump.torque = torque;
  }
}

void DemEngine::advance_clumps(double half_step, double drift_step) {
  for (ClumpState& clump : clumps_) {
    // The torque's half kick acts on the space-frame angular momentum with the orientation held:
    // the kick flow of the splitting (Dullweber, Leimkuhler & McLachlan 1997).
    clump.velocity += (half_step / clump.mass) * clump.force;
    clump.angular_momentum += half_step * clump.torque;
    const bool drift = drift_step != 0.0;
    if (drift) {
      clump.position += drift_step * clump.velocity;
      clump.orientation = free_rotation(clump.orientation, clump.angular_momentum, clump.principal_moments, drift_step);
    }
    place_members(clump, drift);
  }
}

void DemEngine::place_members(ClumpState& clump, bool positions) {
  Particles& p = particles_;
  if (positions) {
    const Eigen::Matrix3d rotation = clump.orientation.toRotationMatrix();
    const bool discs = settings_.grains.is_disc();
    for (std::size_t k = 0; k < clump.members.size(); ++k) {
      clump.offsets[k] = rotation * clump.body_offsets[k];
      // A cluster of discs turns about y alone: what the rotation's round-off tilts out of the
      // plane, as the principal axes are found to round-off, is taken back.
      if (discs) clump.offsets[k][1] = 0.0;
      p.position[clump.members[k]] = clump.position + clump.offsets[k] + clump.images[k];
    }
  }
  // v_i = v_c + w x r_i, w_i = w (about y alone for discs, as above)
  const Vector3 spin = clump.angular_velocity();
  const Vector3 w = settings_.grains.is_disc() ? Vector3(0.0, spin.y(), 0.0) : spin;
  for (std::size_t k = 0; k < clump.members.size(); ++k) {
    const std::size_t i = clump.members[k];
    p.velocity[i] = clump.velocity + w.cross(clump.offsets[k]);
    p.angular_velocity[i] = w;
  }
}

// The energy budget's half kicks. A half kick v -> v' = v + F h/m changes 0.5 m v^2 by
// 0.5 m (v' - v) . (v' + v) = F . (v + F h/(2m)) h exactly, and that is the sum over the force's
// parts F_c of F_c . (v + F h/(2m)) h: each part's work. Likewise for the spin, T . (w + T h/(2I)) h.
// A sphere held from turning (I infinite) keeps its spin, and its torques do no work that
// rotational_kinetic_energy sees: they are left out, as that leaves it out.

void DemEngine::kick_with_budget(double half_step) {
  Particles& p = particles_;
  Vector3* velocity = p.velocity.data();
  Vector3* angular_velocity = p.angular_velocity.data();
  const Vector3* force = p.force.data();
  const Vector3* torque = p.torque.data();
  const double* mass = p.mass.data();
  const double* inertia = p.inertia.data();
  const ForceParts* parts = force_parts_.data();
  // The external force's part, where the last evaluation had one (not the first, at construction).
  const Vector3* external = external_force_sum_.size() == p.size() ? external_force_sum_.data() : nullptr;
  const Vector3 gravity = settings_.gravity;
  const std::size_t n = p.size();
  // A clump's members are kicked as spheres (and set from the clump after), but their works are
  // the clump's (clump_half_kick_works).
  const int* body = body_of_.empty() ? nullptr : body_of_.data();
  // This half kick's works (0) and the next one's (1), per part, less the factor h.
  double gravity0 = 0, external0 = 0, damping0 = 0, tangential0 = 0, rolling0 = 0;
  double gravity1 = 0, external1 = 0, damping1 = 0, tangential1 = 0, rolling1 = 0;
  QUICKSAND_OMP(omp parallel for num_threads(settings_.threads) if (settings_.threads > 1) schedule(static)
                    reduction(+ : gravity0, external0, damping0, tangential0, rolling0, gravity1, external1, damping1, tangential1, rolling1))
  for (std::size_t i = 0; i < n; ++i) {
    // As kick() does it, bit for bit.
    const Vector3 dv = (half_step / mass[i]) * force[i];
    const Vector3 dw = (half_step / inertia[i]) * torque[i];
    // The middles of this half kick and of the next (from the new velocity, with the same force).
    const Vector3 v_this = velocity[i] + 0.5 * dv;
    velocity[i] += dv;
    const Vector3 v_next = velocity[i] + 0.5 * dv;
    const Vector3 w_this = angular_velocity[i] + 0.5 * dw;
    angular_velocity[i] += dw;
    const Vector3 w_next = angular_velocity[i] + 0.5 * dw;
    if (body && body[i] >= 0) continue;
    const Vector3 weight = mass[i] * gravity;
    gravity0 += weight.dot(v_this);
    gravity1 += weight.dot(v_next);
    if (external) {
      external0 += external[i].dot(v_this);
      external1 += external[i].dot(v_next);
    }
    const ForceParts& part = parts[i];
    damping0 += part.damping.dot(v_this);
    damping1 += part.damping.dot(v_next);
    tangential0 += part.tangential.dot(v_this);
    tangential1 += part.tangential.dot(v_next);
    if (std::isfinite(inertia[i])) {
      // The torque is the tangential force's and the rolling resistance's: the external force has none.
      const Vector3 tangential_torque = torque[i] - part.rolling;
      tangential0 += tangential_torque.dot(w_this);
      tangential1 += tangential_torque.dot(w_next);
      rolling0 += part.rolling.dot(w_this);
      rolling1 += part.rolling.dot(w_next);
    }
  }
  BudgetState::Works& done = budget_.done;
  done.gravity += half_step * gravity0;
  done.external += half_step * external0;
  done.normal_damping += half_step * damping0;
  done.tangential += half_step * tangential0;
  done.rolling += half_step * rolling0;
  // F . v_wall is the same over both half kicks of one force.
  done.wall += half_step * wall_power_;
  done.wall_damping += half_step * wall_damping_power_;
  budget_.pending = {half_step * gravity1, half_step * external1,   half_step * damping1,          half_step * tangential1,
                     half_step * rolling1, half_step * wall_power_, half_step * wall_damping_power_};
}

DemEngine::BudgetState::Works DemEngine::half_kick_works(double half_step, const std::vector<bool>* only) const {
  const Particles& p = particles_;
  BudgetState::Works works;
  const bool external = external_force_sum_.size() == p.size();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (only && !(*only)[i]) continue;
    if (is_member(i)) continue;  // the clump's works, below
    const Vector3 v = p.velocity[i] + 0.5 * ((half_step / p.mass[i]) * p.force[i]);
    works.gravity += (p.mass[i] * settings_.gravity).dot(v);
    if (external) works.external += external_force_sum_[i].dot(v);
    const ForceParts& part = force_parts_[i];
    works.normal_damping += part.damping.dot(v);
    works.tangential += part.tangential.dot(v);
    if (std::isfinite(p.inertia[i])) {
      const Vector3 w = p.angular_velocity[i] + 0.5 * ((half_step / p.inertia[i]) * p.torque[i]);
      works.tangential += (p.torque[i] - part.rolling).dot(w);
      works.rolling += part.rolling.dot(w);
    }
  }
  for (double* work : {&works.gravity, &works.external, &works.normal_damping, &works.tangential, &works.rolling}) *work *= half_step;
  if (!only) {
    works.wall = half_step * wall_power_;
    works.wall_damping = half_step * wall_damping_power_;
    // A clump's member is never taken out (remove_spheres refuses it).
    if (!clumps_.empty()) works += clump_half_kick_works(half_step);
  }
  return works;
}

// A clump's half kick v_c -> v_c + F h/M, L -> L + T h at a fixed orientation changes
// 0.5 M v_c^2 by F . v_mid h and 0.5 L^T I^-1 L by T . I^-1 (L + T h/2) h = T . w_mid h exactly
// (I^-1 symmetric), v_mid and w_mid the middle of the kick. A part P_i of a member's force thus
// works P_i . v_mid h + (r_i x P_i) . w_mid h, a part tau_i of its torque tau_i . w_mid h, and the
// body's weight M g . v_mid h (it has no moment about x_c). The parts' works add up to the change.
DemEngine::BudgetState::Works DemEngine::clump_half_kick_works(double half_step) const {
  const Particles& p = particles_;
  BudgetState::Works works;
  const bool external = external_force_sum_.size() == p.size();
  for (const ClumpState& clump : clumps_) {
    const Vector3 v = clump.velocity + (0.5 * half_step / clump.mass) * clump.force;
    // w_mid = R I_body^-1 R^T (L + T h/2), as ClumpState::angular_velocity() makes w from L.
    const Vector3 l = clump.angular_momentum + (0.5 * half_step) * clump.torque;
    const Vector3 w = clump.orientation * (clump.orientation.conjugate() * l).cwiseQuotient(clump.principal_moments);
    works.gravity += (clump.mass * settings_.gravity).dot(v);
    for (std::size_t k = 0; k < clump.members.size(); ++k) {
      const std::size_t i = clump.members[k];
      const Vector3& r = clump.offsets[k];
      const ForceParts& part = force_parts_[i];
      works.normal_damping += part.damping.dot(v) + r.cross(part.damping).dot(w);
      // The member's torque is the tangential force's and the rolling resistance's.
      works.tangential += part.tangential.dot(v) + (r.cross(part.tangential) + p.torque[i] - part.rolling).dot(w);
      works.rolling += part.rolling.dot(w);
      if (external) works.external += external_force_sum_[i].dot(v) + r.cross(external_force_sum_[i]).dot(w);
    }
  }
  for (double* work : {&works.gravity, &works.external, &works.normal_damping, &works.tangential, &works.rolling}) *work *= half_step;
  return works;
}

void DemEngine::begin_budget() {
  budget_ = BudgetState{};
  budget_.initial = mechanical_energy();
  budget_.tangential_reference = tangential_elastic_energy();
  // The forces just evaluated open the first step.
  budget_.pending = half_kick_works(0.5 * time_step_);
}

EnergyBudget DemEngine::energy_budget() const {
  if (!settings_.energy_budget) throw std::logic_error("DEM: the energy budget is off (DemSettings::energy_budget)");
  const BudgetState::Works& done = budget_.done;
  EnergyBudget b;
  b.gravity_work = done.gravity;
  b.external_work = done.external;
  b.wall_work = done.wall;
  // The dashpots' work on the spheres is the dissipation on their relative motion plus, at a
  // moving wall, F_d . v_wall (the wall's share).
  b.normal_damping = -(done.normal_damping - done.wall_damping);
  b.tangential_dissipation = -done.tangential - (tangential_elastic_energy() - budget_.tangential_reference);
  b.rolling_dissipation = -done.rolling;
  b.removed = budget_.removed;
  b.initial = budget_.initial;
  return b;
}

std::vector<double> DemEngine::BudgetState::to_values() const {
  std::vector<double> out;
  for (const Works* w : {&done, &pending})
    out.insert(out.end(), {w->gravity, w->external, w->normal_damping, w->tangential, w->rolling, w->wall, w->wall_damping});
  out.insert(out.end(), {removed, initial, tangential_reference});
  return out;
}

DemEngine::BudgetState DemEngine::BudgetState::from_values(const std::vector<double>& v) {
  if (v.size() != values)
    throw std::invalid_argument("DEM: an energy budget of " + std::to_string(v.size()) + " values, not " + std::to_string(values));
  BudgetState s;
  std::size_t k = 0;
  for (Works* w : {&s.done, &s.pending})
    for (double* x : {&w->gravity, &w->external, &w->normal_damping, &w->tangential, &w->rolling, &w->wall, &w->wall_damping}) *x = v[k++];
  s.removed = v[k++];
  s.initial = v[k++];
  s.tangential_reference = v[k++];
  return s;
}

void DemEngine::compute_forces(double spring_dt) {
  const bool linear = settings_.contact_law == ContactLaw::linear_spring_dashpot;
  const bool budget = settings_.energy_budget;
  if (budget) force_parts_.resize(particles_.size());
  if (measure_next_) {
    // The measuring pass: the same forces, plus the walls' and the stress moments.
    wall_forces_.assign(walls_.size(), Vector3::Zero());
    stress_moments_.assign(particles_.size(), Eigen::Matrix3d::Zero());
    if (linear)
      budget ? compute_forces_for<closures::LinearSpringDashpotKernel, true, true>(spring_dt)
             : compute_forces_for<closures::LinearSpringDashpotKernel, true, false>(spring_dt);
    else
      budget ? compute_forces_for<closures::HertzMindlinKernel, true, true>(spring_dt)
             : compute_forces_for<closures::HertzMindlinKernel, true, false>(spring_dt);
    measure_next_ = false;
    // The forces of the step being taken: at time_ + dt (the step's time is advanced after them).
    measured_time_ = time_ + spring_dt;
  } else if (linear) {
    budget ? compute_forces_for<closures::LinearSpringDashpotKernel, false, true>(spring_dt)
           : compute_forces_for<closures::LinearSpringDashpotKernel, false, false>(spring_dt);
  } else {
    budget ? compute_forces_for<closures::HertzMindlinKernel, false, true>(spring_dt)
           : compute_forces_for<closures::HertzMindlinKernel, false, false>(spring_dt);
  }
}

template <class Law, bool Measure, bool Budget>
void DemEngine::compute_forces_for(double spring_dt) {
  if (one_contact_law_)
    compute_forces_with<Law, Measure, true, Budget>(spring_dt);
  else
    compute_forces_with<Law, Measure, false, Budget>(spring_dt);
}

template <class Law, bool Measure, bool OneLaw, bool Budget>
void DemEngine::compute_forces_with(double spring_dt) {
  Particles& p = particles_;
  const std::size_t n = p.size();
  const Vector3 gravity = settings_.gravity;
  const std::size_t stride = settings_.materials.size() + 1;
  const bool rolling = settings_.rolling_resistance;
  const double w_min = settings_.rolling_threshold;
  // A measurement sums into per-sphere and per-wall totals on one thread.
  const int threads = Measure ? 1 : settings_.threads;
  if (threads > 1 && (thread_forces_.size() != static_cast<std::size_t>(threads - 1) || thread_forces_.front().size() != n)) {
    thread_forces_.assign(threads - 1, std::vector<Vector3>(n));
    thread_torques_.assign(threads - 1, std::vector<Vector3>(n));
  }
  if (Budget && threads > 1 &&
      (thread_force_parts_.size() != static_cast<std::size_t>(threads - 1) || thread_force_parts_.front().size() != n))
    thread_force_parts_.assign(threads - 1, std::vector<ForceParts>(n));
  // Each thread's sums of the walls' power F . v_wall and its dashpots' part.
  if constexpr (Budget) thread_wall_power_.assign(2 * static_cast<std::size_t>(threads), 0.0);

  const auto& row_start = list_.row_start();
  const std::uint32_t* second = list_.second().data();
  const std::uint8_t* image = list_.image().data();
  Vector3* springs = list_.springs().data();
  const std::array<double, 2>* radius_mass = pair_radius_mass_.data();
  // Raw pointers: the compiler cannot see that a force written does not move a vector's storage,
  // and would reload every array's address after each write.
  const Vector3* position = p.position.data();
  const Vector3* velocity = p.velocity.data();
  const Vector3* angular_velocity = p.angular_velocity.data();
  const double* radius = p.radius.data();
  const double* mass = p.mass.data();
  // The mass a sphere's wall contacts take in m*: a clump member's is its clump's.
  const double* contact_mass = clumps_.empty() ? mass : contact_mass_.data();
  const int* material = p.material.data();
  Vector3* force = p.force.data();
  Vector3* torque = p.torque.data();
  long contacts = 0;
  // With one contact law every sphere pair has the law of pair_laws_[0] and every wall contact
  // that of pair_laws_[materials].
  const PairLaw<Law> one_law = pair_law<Law>(pair_laws_[0]);
  const PairLaw<Law> one_wall_law = pair_law<Law>(pair_laws_[stride - 1]);

  // Each thread's first row. With one contact law the rows split where the pairs split evenly (in
  // a settled bed a row near the floor lists more pairs than one at the ragged top); and as every
  // listed pair has i < j, a thread's rows from r on touch no sphere below r, so its own force
  // arrays need clearing and summing only from there. Otherwise OpenMP's static schedule deals
  // the rows, and a thread's arrays are cleared and summed whole.
  std::size_t* first_row = thread_first_row_.data();
  if (threads > 1) {
    if (thread_first_row_.size() != static_cast<std::size_t>(threads)) {
      thread_first_row_.assign(static_cast<std::size_t>(threads), 0);
      first_row = thread_first_row_.data();
    }
    for (int t = 0; t < threads; ++t) {
      const std::uint64_t target = static_cast<std::uint64_t>(row_start[n]) * static_cast<std::uint64_t>(t) / static_cast<std::uint64_t>(threads);
      first_row[t] = OneLaw && !Measure ? static_cast<std::size_t>(std::lower_bound(row_start.begin(),
                                                                                         row_start.begin() + static_cast<std::ptrdiff_t>(n), target) -
                                                                        row_start.begin())
                                             : 0;
    }
  }
  QUICKSAND_OMP(omp parallel num_threads(threads) if (threads > 1) reduction(+ : contacts))
  {
#ifdef _OPENMP
    const int thread = omp_get_thread_num();
#else
    const int thread = 0;
#endif
    // Thread 0 adds into the spheres' own arrays, the others into theirs, summed in below.
    Vector3* force_out = thread == 0 ? force : thread_forces_[thread - 1].data();
    Vector3* torque_out = thread == 0 ? torque : thread_torques_[thread - 1].data();
    // The budget's parts of the forces, summed as the forces are (nullptr without the budget, and
    // taken here from the members: the region without the budget then shares what it did before
    // the budget was written, and the contact loop keeps its registers).
    ForceParts* parts = Budget ? force_parts_.data() : nullptr;
    double* wall_power = Budget ? thread_wall_power_.data() + 2 * thread : nullptr;
    ForceParts* parts_out = !Budget || thread == 0 ? parts : thread_force_parts_[thread - 1].data();
    if (thread > 0)
      for (std::size_t i = first_row[thread]; i < n; ++i) {
        force_out[i].setZero(), torque_out[i].setZero();
        if constexpr (Budget) parts_out[i] = ForceParts{};
      }
    QUICKSAND_OMP(omp for schedule(static))
    for (std::size_t i = 0; i < n; ++i) {
      force[i] = mass[i] * gravity;
      torque[i].setZero();
      if constexpr (Budget) parts[i] = ForceParts{};
    }

    // A thread takes a block of rows; the pair's spring belongs to its row, so only that thread
    // touches it.
    if constexpr (OneLaw && !Measure) {
      ContactPairs<Law, Budget> pairs({position, velocity, angular_velocity, radius, radius_mass, springs, force_out, torque_out, parts_out},
                                      one_law, spring_dt, rolling, w_min);
      // The thread's rows as one run of pairs: a loop per row would end at a different count each
      // time (a mispredicted branch per row).
#ifdef _OPENMP
      const std::size_t team = static_cast<std::size_t>(omp_get_num_threads());
#else
      const std::size_t team = 1;
#endif
      const std::size_t me = static_cast<std::size_t>(thread);
      const std::size_t rows_begin = team > 1 ? first_row[me] : 0, rows_end = me + 1 < team ? first_row[me + 1] : n;
      const std::uint32_t* first = list_.first().data();
      for (std::uint32_t k = row_start[rows_begin], pairs_end = row_start[rows_end]; k < pairs_end; ++k) {
        const std::uint32_t i = first[k], j = second[k];
        const Vector3 d = position[j] + list_.image_shift(image[k]) - position[i];
        const double reach = radius[i] + radius[j];
        const double distance_squared = d.squaredNorm();
        const bool touching = !(distance_squared >= reach * reach);
        // Apart: the contact and its history end (the spring's bits cleared, without a branch).
        const std::uint64_t keep = -static_cast<std::uint64_t>(touching);
        double* spring = springs[k].data();
        for (int c = 0; c < 3; ++c) spring[c] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(spring[c]) & keep);
        contacts += touching;
        pairs.consider(k, i, j, d, distance_squared, touching);
      }
      pairs.finish();
      QUICKSAND_OMP(omp barrier)
    } else {
      // Row by row of the half list: sphere i's state stays in registers and its force and torque
      // are summed locally, written once per row.
      QUICKSAND_OMP(omp for schedule(static))
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t row_end = row_start[i + 1];
        if (row_start[i] == row_end) continue;
        const Vector3 x_i = position[i], v_i = velocity[i], w_i = angular_velocity[i];
        const double r_i = radius[i];
        const PairContactLaw* laws_i = &pair_laws_[material[i] * stride];
        Vector3 force_i = Vector3::Zero(), torque_i = Vector3::Zero();
        ForceParts parts_i;
        for (std::uint32_t k = row_start[i]; k < row_end; ++k) {
          const std::uint32_t j = second[k];
          const Vector3 d = position[j] + list_.image_shift(image[k]) - x_i;
          const double r_j = radius[j];
          const double reach = r_i + r_j;
          const double distance_squared = d.squaredNorm();
          if (distance_squared >= reach * reach) {
            // Apart: the contact and its history end.
            springs[k].setZero();
            continue;
          }
          ++contacts;
          const double distance = std::sqrt(distance_squared);
          const Vector3 normal = (1.0 / distance) * d;
          const double delta = reach - distance;
          const double lever_i = r_i - 0.5 * delta, lever_j = r_j - 0.5 * delta;
          const Vector3 w_j = angular_velocity[j];
          // v_c = v_i - v_j + (l_i w_i + l_j w_j) x n
          const Vector3 v_c = v_i - velocity[j] + (lever_i * w_i + lever_j * w_j).cross(normal);
          const auto [r_eff, m_eff] = radius_mass[k];
          const PairLaw<Law> law = OneLaw ? one_law : pair_law<Law>(laws_i[material[j]]);
          const ContactResponse<double, Budget> c = contact_response<Budget>(law, vec3(normal), delta, vec3(v_c), lever_i, lever_j,
                                                                     vec3(w_i), vec3(w_j), r_eff, m_eff, [&] { return vec3(springs[k]); },
                                                                     spring_dt, rolling, w_min);
          const Vector3 force_c = eigen(c.force);
          springs[k] = eigen(c.spring);
          force_i += force_c;
          torque_i += eigen(c.torque_i);
          force_out[j] -= force_c;
          torque_out[j] += eigen(c.torque_j);
          if constexpr (Budget) {
            parts_i.damping += eigen(c.damping_force);
            parts_i.tangential += eigen(c.tangential_force);
            parts_out[j].damping -= eigen(c.damping_force);
            parts_out[j].tangential -= eigen(c.tangential_force);
            if (rolling) {
              parts_i.rolling += eigen(c.rolling_torque);
              parts_out[j].rolling -= eigen(c.rolling_torque);
            }
          }
          if constexpr (Measure) {
            // The contact point lies l_i n from i and -l_j n from j, where -force acts.
            const Eigen::Matrix3d moment = normal * force_c.transpose();
            stress_moments_[i] += lever_i * moment;
            stress_moments_[j] += lever_j * moment;
          }
        }
        force_out[i] += force_i;
        torque_out[i] += torque_i;
        if constexpr (Budget) {
          parts_out[i].damping += parts_i.damping;
          parts_out[i].tangential += parts_i.tangential;
          parts_out[i].rolling += parts_i.rolling;
        }
      }
    }

    if (threads > 1) {
      QUICKSAND_OMP(omp for schedule(static))
      for (std::size_t i = 0; i < n; ++i)
        for (int t = 0; t < threads - 1; ++t) {
          if (i < first_row[t + 1]) continue;  // below the rows of thread t + 1: untouched
          force[i] += thread_forces_[t][i];
          torque[i] += thread_torques_[t][i];
          if constexpr (Budget) {
            const ForceParts& sum = thread_force_parts_[t][i];
            parts[i].damping += sum.damping;
            parts[i].tangential += sum.tangential;
            parts[i].rolling += sum.rolling;
          }
        }
    }

    // Walls: spheres of infinite radius and mass, R* = r_i, m* = m_i.
    const std::size_t wall_count = walls_.size();
    const std::size_t wall_material = stride - 1;
    Vector3* wall_springs = wall_springs_.data();
    for (std::size_t w = 0; w < wall_count; ++w) {
      const PlaneWall& wall = walls_[w];
      const bool has_openings = !wall.openings.empty();
      const int a = wall.axis;
      // The side the spheres are on: +1 above a low wall, -1 below a high wall.
      const double side = wall.high_side ? -1.0 : 1.0;
      Vector3 normal = Vector3::Zero();  // from the sphere to the wall
      normal[a] = -side;
      Vector3 wall_velocity = Vector3::Zero();
      wall_velocity[a] = wall.velocity;
      const double wall_position = wall.position;
      QUICKSAND_OMP(omp for schedule(static))
      for (std::size_t i = 0; i < n; ++i) {
        const double gap = side * (position[i][a] - wall_position);
        const double r_i = radius[i];
        if (gap >= r_i) {
          Vector3& spring = wall_springs[i * wall_count + w];
          if (spring[0] != 0.0 || spring[1] != 0.0 || spring[2] != 0.0) spring.setZero();
          continue;
        }
        if (has_openings && std::any_of(wall.openings.begin(), wall.openings.end(),
                                        [&](const WallOpening& opening) { return opening.over(position[i], a); })) {
          // Over an opening the sphere passes; one straddling its edge does not feel the edge.
          wall_springs[i * wall_count + w].setZero();
          continue;
        }
        const double delta = r_i - gap;
        const double lever = r_i - 0.5 * delta;
        const Vector3 w_i = angular_velocity[i];
        const Vector3 v_c = velocity[i] - wall_velocity + lever * w_i.cross(normal);
        const PairLaw<Law> law = OneLaw ? one_wall_law : pair_law<Law>(pair_laws_[material[i] * stride + wall_material]);
        Vector3& spring = wall_springs[i * wall_count + w];
        const ContactResponse<double, Budget> c = contact_response<Budget>(law, vec3(normal), delta, vec3(v_c), lever, 0.0, vec3(w_i),
                                                                   Vec3<double>{}, r_i, contact_mass[i], [&] { return vec3(spring); },
                                                                   spring_dt, rolling, w_min);
        const Vector3 force_c = eigen(c.force);
        spring = eigen(c.spring);
        force[i] += force_c;
        torque[i] += eigen(c.torque_i);
        if constexpr (Budget) {
          const Vector3 damping_c = eigen(c.damping_force);
          parts[i].damping += damping_c;
          parts[i].tangential += eigen(c.tangential_force);
          if (rolling) parts[i].rolling += eigen(c.rolling_torque);
          // F . v_wall: the wall moves along its normal, which the tangential force has no part of.
          wall_power[0] += force_c[a] * wall.velocity;
          wall_power[1] += damping_c[a] * wall.velocity;
        }
        if constexpr (Measure) {
          wall_forces_[w] -= force_c;
          stress_moments_[i] += lever * normal * force_c.transpose();
        }
      }
    }
  }
  contacts_ = contacts;
  if constexpr (Measure) {
    // A clump's member's moment is taken about the clump's centre X: x_c - X = (x_c - x_i) + r_i,
    // so W_i += r_i (x) F_i over its contact forces (the force less its weight; the external force
    // comes after). The members' moments then sum to the rigid body's, whose internal forces hold
    // no moment of the body's own (they are not computed, as a rigid body has none to measure).
    for (const ClumpState& clump : clumps_)
      for (std::size_t k = 0; k < clump.members.size(); ++k) {
        const std::size_t i = clump.members[k];
        stress_moments_[i] += clump.offsets[k] * (force[i] - mass[i] * gravity).transpose();
      }
  }
  if constexpr (Budget) {
    wall_power_ = wall_damping_power_ = 0.0;
    for (int t = 0; t < threads; ++t) {
      wall_power_ += thread_wall_power_[2 * static_cast<std::size_t>(t)];
      wall_damping_power_ += thread_wall_power_[2 * static_cast<std::size_t>(t) + 1];
    }
    if (external_force_) {
      // The external force apart, then added as the force would have it added.
      external_force_sum_.assign(n, Vector3::Zero());
      external_force_(p, external_force_sum_);
      for (std::size_t i = 0; i < n; ++i) p.force[i] += external_force_sum_[i];
    } else {
      external_force_sum_.clear();
    }
  } else if (external_force_) {
    external_force_(p, p.force);
  }
}

double DemEngine::translational_kinetic_energy() const {
  double energy = 0.0;
  for (std::size_t i = 0; i < particles_.size(); ++i)
    if (!is_member(i)) energy += 0.5 * particles_.mass[i] * particles_.velocity[i].squaredNorm();
  for (const ClumpState& clump : clumps_) energy += 0.5 * clump.mass * clump.velocity.squaredNorm();
  return energy;
}

double DemEngine::rotational_kinetic_energy() const {
  double energy = 0.0;
  for (std::size_t i = 0; i < particles_.size(); ++i)
    if (!is_member(i) && std::isfinite(particles_.inertia[i]))
      energy += 0.5 * particles_.inertia[i] * particles_.angular_velocity[i].squaredNorm();
  for (const ClumpState& clump : clumps_) energy += clump.rotational_kinetic_energy();
  return energy;
}

double DemEngine::normal_elastic_energy() const {
  const Particles& p = particles_;
  const std::size_t stride = settings_.materials.size() + 1;
  double energy = 0.0;
  for (std::size_t k = 0; k < list_.pair_count(); ++k) {
    const std::uint32_t i = list_.first()[k], j = list_.second()[k];
    const double distance = (p.position[j] + list_.image_shift(list_.image()[k]) - p.position[i]).norm();
    const double delta = p.radius[i] + p.radius[j] - distance;
    if (delta > 0.0)
      energy += stored_energy(pair_laws_[p.material[i] * stride + p.material[j]], delta,
                              p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]));
  }
  for (const PlaneWall& wall : walls_)
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double delta = p.radius[i] - (wall.high_side ? -1.0 : 1.0) * (p.position[i][wall.axis] - wall.position);
      // Over an opening the wall pushes nothing, and stores nothing.
      if (delta > 0.0 && std::none_of(wall.openings.begin(), wall.openings.end(),
                                      [&](const WallOpening& opening) { return opening.over(p.position[i], wall.axis); }))
        energy += stored_energy(pair_laws_[p.material[i] * stride + stride - 1], delta, p.radius[i]);
    }
  return energy;
}

double DemEngine::tangential_elastic_energy() const {
  const Particles& p = particles_;
  const std::size_t stride = settings_.materials.size() + 1;
  const bool linear = settings_.contact_law == ContactLaw::linear_spring_dashpot;
  // 0.5 k_t |xi|^2, k_t the linear law's, or Hertz-Mindlin's S_t = 8 G* sqrt(R* delta) at the overlap.
  const auto energy = [&](const PairContactLaw& law, double delta, double r_eff, const Vector3& spring) {
    if (!(delta > 0.0)) return 0.0;
    const double k_t = linear ? law.linear->k_t : law.hertz->tangential_stiffness(delta, r_eff);
    return 0.5 * k_t * spring.squaredNorm();
  };
  double total = 0.0;
  const auto& springs = list_.springs();
  for (std::size_t k = 0; k < list_.pair_count(); ++k) {
    if (springs[k].isZero(0.0)) continue;
    const std::uint32_t i = list_.first()[k], j = list_.second()[k];
    const double distance = (p.position[j] + list_.image_shift(list_.image()[k]) - p.position[i]).norm();
    total += energy(pair_laws_[p.material[i] * stride + p.material[j]], p.radius[i] + p.radius[j] - distance,
                    p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]), springs[k]);
  }
  const std::size_t wall_count = walls_.size();
  for (std::size_t w = 0; w < wall_count; ++w) {
    const PlaneWall& wall = walls_[w];
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vector3& spring = wall_springs_[i * wall_count + w];
      if (spring.isZero(0.0)) continue;
      const double delta = p.radius[i] - (wall.high_side ? -1.0 : 1.0) * (p.position[i][wall.axis] - wall.position);
      total += energy(pair_laws_[p.material[i] * stride + stride - 1], delta, p.radius[i], spring);
    }
  }
  return total;
}

double DemEngine::mechanical_energy() const {
  return translational_kinetic_energy() + rotational_kinetic_energy() + normal_elastic_energy() + tangential_elastic_energy();
}

Vector3 DemEngine::linear_momentum() const {
  Vector3 momentum = Vector3::Zero();
  for (std::size_t i = 0; i < particles_.size(); ++i)
    if (!is_member(i)) momentum += particles_.mass[i] * particles_.velocity[i];
  for (const ClumpState& clump : clumps_) momentum += clump.mass * clump.velocity;
  return momentum;
}

Vector3 DemEngine::angular_momentum() const {
  Vector3 momentum = Vector3::Zero();
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (is_member(i)) continue;
    momentum += particles_.mass[i] * particles_.position[i].cross(particles_.velocity[i]);
    if (std::isfinite(particles_.inertia[i])) momentum += particles_.inertia[i] * particles_.angular_velocity[i];
  }
  for (const ClumpState& clump : clumps_)
    momentum += clump.mass * clump.position.cross(clump.velocity) + clump.angular_momentum;
  return momentum;
}

double DemEngine::coordination_number() const {
  std::size_t bodies = particles_.size();
  for (const ClumpState& clump : clumps_) bodies -= clump.members.size() - 1;
  return bodies ? 2.0 * static_cast<double>(contacts_) / static_cast<double>(bodies) : 0.0;
}

}  // namespace quicksand::dem
