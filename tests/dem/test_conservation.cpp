// What the integrator must keep: the energy of an elastic frictionless gas, the momentum of a
// periodic box, the angular momentum of a free cluster.
#include <catch2/catch.hpp>

#include <cmath>

#include "quicksand/dem/engine.hpp"
#include "quicksand/dem/size_sampler.hpp"
#include "sand.hpp"

using namespace quicksand::dem;
using namespace dem_test;

namespace {

// `count` spheres of diameters 0.8-1.2 mm on a jittered lattice in a fully periodic cube of side
// `side`, with random velocities of up to `speed` per component (and spins, if asked), the mean
// velocity removed.
Particles gas(int per_side, double side, double speed, double spin, std::uint64_t seed) {
  Random random(seed);
  const SizeSampler sizes(quicksand::scene::SizeDistribution{{0.8e-3, 1.2e-3}, {1.0}});
  Particles p;
  const double spacing = side / per_side;
  for (int i = 0; i < per_side; ++i)
    for (int j = 0; j < per_side; ++j)
      for (int k = 0; k < per_side; ++k) {
        const Vector3 x = (Vector3(i, j, k) + Vector3::Constant(0.5)) * spacing +
                          0.1 * spacing * Vector3(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
        p.add_sphere(x, 0.5 * sizes.draw_diameter(random), density, 0,
                     speed * Vector3(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1)),
                     spin * Vector3(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1)));
      }
  Vector3 momentum = Vector3::Zero();
  double mass = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    momentum += p.mass[i] * p.velocity[i];
    mass += p.mass[i];
  }
  for (Vector3& v : p.velocity) v -= momentum / mass;
  return p;
}

DemSettings periodic_cube(ContactLaw law, const Material& material, double side) {
  DemSettings s;
  s.contact_law = law;
  s.materials = {material};
  s.wall_material = material;
  s.domain.origin = Vector3::Zero();
  s.domain.length = Vector3::Constant(side);
  s.domain.periodic = {true, true, true};
  return s;
}

double total_energy(const DemEngine& e) {
  return e.translational_kinetic_energy() + e.rotational_kinetic_energy() + e.normal_elastic_energy();
}

}  // namespace

TEST_CASE("an elastic frictionless gas keeps its energy over 1e5 steps", "[dem][conservation]") {
  // 27 spheres at solids fraction ~0.1 in a 5 mm periodic cube, 1 m/s (Hertz) or 10 m/s (linear):
  // some 60-90 collisions in the 1e5 steps. Velocity Verlet is symplectic: the energy error does
  // not drift but oscillates with (w dt)^2 inside each contact (w ~ pi/t_c), where the energy is
  // also sampled. Hertz: t_c(1 m/s, the smallest pair) ~ 9e-5 s, so dt = 1e-7 s = t_c/900 gives
  // (pi/900)^2 ~ 1e-5 of a colliding pair's energy, itself ~1/10 of the gas's: ~1e-6 at worst.
  // Linear: t_c = pi sqrt(m*/k_n) ~ 6e-6 s for the smallest pair, dt = 2.5e-9 s = t_c/2400.
  const double side = 5e-3;
  for (const auto& [law, dt] : {std::pair{ContactLaw::hertz_mindlin, 1e-7}, std::pair{ContactLaw::linear_spring_dashpot, 2.5e-9}}) {
    CAPTURE(static_cast<int>(law));
    DemSettings settings = periodic_cube(law, sand(1.0), side);
    settings.time_step = dt;
    // The linear gas moves 40x fewer seconds in its steps: fast enough to collide in them.
    const double speed = law == ContactLaw::hertz_mindlin ? 1.0 : 10.0;
    DemEngine engine(settings, gas(3, side, speed, 0.0, 7));
    const double initial = total_energy(engine);
    double worst = 0.0;
    long touching_steps = 0;
    for (long n = 0; n < 100000; ++n) {
      engine.step();
      if (n % 10 == 0) worst = std::max(worst, std::abs(total_energy(engine) - initial) / initial);
      touching_steps += engine.contact_count() > 0;
    }
    CAPTURE(touching_steps, engine.statistics().list_builds);
    CHECK(touching_steps > 1000);  // the gas collided
    CHECK(worst < 1e-6);
  }
}

TEST_CASE("a periodic box of frictional, damped spheres keeps its momentum", "[dem][conservation]") {
  // Every contact force acts on both spheres, equal and opposite: sum m v stays at its initial
  // value (zero here) to round-off, whatever the friction, rolling resistance and damping.
  const double side = 6e-3;
  DemSettings settings = periodic_cube(ContactLaw::hertz_mindlin, sand(0.5, 0.5, 0.1), side);
  settings.rolling_resistance = true;
  settings.time_step = 2e-6;
  DemEngine engine(settings, gas(4, side, 0.5, 500.0, 11));
  double scale = 0.0;  // sum m |v|, the size of the momenta that cancel
  for (std::size_t i = 0; i < engine.particles().size(); ++i) scale += engine.particles().mass[i] * engine.particles().velocity[i].norm();
  const Vector3 initial = engine.linear_momentum();
  const double energy = total_energy(engine);
  engine.run(20000);
  CHECK((engine.linear_momentum() - initial).norm() / scale < 1e-12);
  CHECK(total_energy(engine) < 0.8 * energy);  // the collisions did dissipate
}

TEST_CASE("a free cluster of frictional spheres keeps its angular momentum", "[dem][conservation]") {
  // L = sum x x m v + I w about the origin. The tangential force acts at the middle of the overlap,
  // l_i + l_j = |x_j - x_i|, so each contact's torques on i and j cancel the moment of its force
  // pair; rolling torques are equal and opposite; velocity Verlet's kicks change L by
  // dt/2 x (sum of moments) = 0 and its drifts by x' x m v = 0. So L is kept to round-off. (Not in
  // a periodic box: a pair meeting across a face acts at images a box length apart.)
  DemSettings settings = open_box(ContactLaw::hertz_mindlin, sand(0.5, 0.5, 0.1));
  settings.rolling_resistance = true;
  settings.time_step = 2e-6;
  // A cluster 4 mm across, flying apart and colliding: a gas of 27 squeezed into a small cube.
  DemEngine engine(settings, gas(3, 3.2e-3, 0.5, 500.0, 3));
  double scale = 0.0;
  for (std::size_t i = 0; i < engine.particles().size(); ++i) {
    const auto& p = engine.particles();
    scale += p.mass[i] * p.position[i].norm() * p.velocity[i].norm() + p.inertia[i] * p.angular_velocity[i].norm();
  }
  const Vector3 initial = engine.angular_momentum();
  long touching = 0;
  for (int n = 0; n < 5000; ++n) {
    engine.step();
    touching += engine.contact_count();
  }
  CHECK(touching > 100);
  CHECK((engine.angular_momentum() - initial).norm() / scale < 1e-12);
}
