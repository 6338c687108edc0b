// Rigid clumps: a free body's rotation, a body at rest on a floor, an impact at one end against
// the rigid-body impulse solution, no contacts inside a clump, momentum across a collision,
// threads, sorting, periodic wrapping, a checkpoint and restart, and what is refused.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "quicksand/closures/contact.hpp"
#include "quicksand/dem/clump.hpp"
#include "quicksand/dem/engine.hpp"
#include "quicksand/dem/size_sampler.hpp"
#include "sand.hpp"

using namespace quicksand::dem;
using namespace dem_test;

namespace {

// Centimetre spheres of a soft linear material: k_n = 1e5 N/m gives two quartz spheres of 1 cm
// radius (11 g each) a contact time of 0.74 ms, so that steps of 1e-4 s are allowed.
constexpr double stone_density = 2650.0;
Material stone(double restitution, double friction, double stiffness = 1e5) {
  Material m;
  m.density = stone_density;
  m.normal_stiffness = stiffness;
  m.tangential_stiffness = stiffness;
  m.friction = friction;
  m.restitution = restitution;
  return m;
}

DemSettings open_space(const Material& material, double time_step) {
  DemSettings s;
  s.contact_law = ContactLaw::linear_spring_dashpot;
  s.materials = {material};
  s.wall_material = material;
  s.domain.origin = Vector3::Constant(-0.1);
  s.domain.length = Vector3::Constant(0.2);
  s.time_step = time_step;
  return s;
}

// Gives the listed spheres of `p` the rigid motion v = w x (x - x_c), spin w, about the members'
// centre of mass.
void spin_members(Particles& p, const std::vector<std::size_t>& members, const Vector3& w) {
  const Vector3 centre = sphere_sum_mass(p, members).centre;
  for (std::size_t i : members) {
    p.velocity[i] = w.cross(p.position[i] - centre);
    p.angular_velocity[i] = w;
  }
}

// The angular momentum of a clump's members about its centre, summed over the spheres as they
// move (an independent measure of the engine's L): sum m_i r_i x (v_i - v_c) + I_i w_i.
Vector3 member_angular_momentum(const DemEngine& engine, const ClumpState& clump) {
  const Particles& p = engine.particles();
  Vector3 l = Vector3::Zero();
  for (std::size_t i : clump.members)
    l += p.mass[i] * (p.position[i] - clump.position).cross(p.velocity[i] - clump.velocity) + p.inertia[i] * p.angular_velocity[i];
  return l;
}
double member_rotational_energy(const DemEngine& engine, const ClumpState& clump) {
  const Particles& p = engine.particles();
  double e = 0.0;
  for (std::size_t i : clump.members)
    e += 0.5 * p.mass[i] * (p.velocity[i] - clump.velocity).squaredNorm() + 0.5 * p.inertia[i] * p.angular_velocity[i].squaredNorm();
  return e;
}

}  // namespace

TEST_CASE("a clump's mass properties are its spheres' sum, principal axes right-handed", "[dem][clumps]") {
  // Three equal spheres touching in a triangle (side 2r, circumradius a = 2r/sqrt(3)): about the
  // normal I_3 = 3 m a^2 + 3 (2/5) m r^2 = 5.2 m r^2; in the plane I_1 = I_2 = 1.5 m a^2 + 1.2 m r^2
  // = 3.2 m r^2 (the perpendicular-axis theorem halves the points' 4 m r^2).
  const double r = 0.01, a = 2.0 * r / std::sqrt(3.0);
  Particles p;
  for (int k = 0; k < 3; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / 3.0;
    p.add_sphere(Vector3(0.02 + a * std::cos(angle), -0.01 + a * std::sin(angle), 0.03), r, stone_density, 0);
  }
  const ClumpState s = make_clump_state(p, Clump{{0, 1, 2}, {}});
  const double m = p.mass[0];
  CHECK(s.mass == Approx(3.0 * m).epsilon(1e-15));
  CHECK((s.position - Vector3(0.02, -0.01, 0.03)).norm() < 1e-17);
  CHECK(s.principal_moments[0] == Approx(3.2 * m * r * r).epsilon(1e-12));
  CHECK(s.principal_moments[1] == Approx(3.2 * m * r * r).epsilon(1e-12));
  CHECK(s.principal_moments[2] == Approx(5.2 * m * r * r).epsilon(1e-12));
  // The third axis is the triangle's normal, and the frame is a rotation.
  CHECK(std::abs((s.orientation * Vector3::UnitZ()).dot(Vector3::UnitZ())) == Approx(1.0).epsilon(1e-12));
  CHECK(s.orientation.norm() == Approx(1.0).epsilon(1e-15));
  CHECK(s.orientation.toRotationMatrix().determinant() == Approx(1.0).epsilon(1e-14));
  for (std::size_t k = 0; k < 3; ++k) CHECK((s.orientation * s.body_offsets[k] + s.position - p.position[k]).norm() < 1e-17);

  // Given properties override the sum.
  RigidBodyMass given{2.0 * m, Vector3(0.02, -0.01, 0.031), Eigen::Vector3d(1e-6, 2e-6, 3e-6).asDiagonal()};
  const ClumpState o = make_clump_state(p, Clump{{0, 1, 2}, given});
  CHECK(o.mass == 2.0 * m);
  CHECK(o.principal_moments.isApprox(Vector3(1e-6, 2e-6, 3e-6), 1e-14));
  CHECK(o.member_mass == Approx(3.0 * m).epsilon(1e-15));
  CHECK_THROWS_WITH(make_clump_state(p, Clump{{0, 1, 2}, RigidBodyMass{m, Vector3::Zero(), Eigen::Matrix3d::Zero()}}),
                    Catch::Contains("positive definite"));
  CHECK_THROWS_WITH(make_clump_state(p, Clump{{0, 7}, {}}), Catch::Contains("member 7 is not a sphere"));
  CHECK_THROWS_WITH(make_clump_state(p, Clump{{}, {}}), Catch::Contains("at least one member"));
}

TEST_CASE("a free asymmetric clump keeps its angular momentum exactly and its energy to O((w dt)^2)", "[dem][clumps]") {
  // Four spheres of different radii, not in a plane: three distinct principal moments.
  Particles p;
  p.add_sphere(Vector3(0.000, 0.000, 0.000), 0.010, stone_density, 0);
  p.add_sphere(Vector3(0.013, 0.002, 0.000), 0.007, stone_density, 0);
  p.add_sphere(Vector3(-0.002, 0.011, 0.003), 0.005, stone_density, 0);
  p.add_sphere(Vector3(0.003, -0.002, 0.010), 0.004, stone_density, 0);
  const std::vector<std::size_t> members{0, 1, 2, 3};
  // Spun about an axis off every principal axis.
  const Vector3 w0(3.0, -5.0, 8.0);
  spin_members(p, members, w0);
  const double dt = 1e-4;
  // Softer still (k_n = 1e3 N/m) so that the smallest member's contact time allows the step; it
  // touches nothing.
  DemEngine engine(open_space(stone(0.5, 0.5, 1e3), dt), p, {Clump{members, {}}});
  const ClumpState& c0 = engine.clumps()[0];
  const Vector3 moments = c0.principal_moments;
  CAPTURE(moments.transpose());
  REQUIRE(moments[1] - moments[0] > 0.05 * moments[0]);
  REQUIRE(moments[2] - moments[1] > 0.05 * moments[1]);
  CHECK(c0.angular_velocity().isApprox(w0, 1e-13));

  const Vector3 l0 = member_angular_momentum(engine, c0);
  const double e0 = member_rotational_energy(engine, c0);
  CHECK(engine.rotational_kinetic_energy() == Approx(e0).epsilon(1e-13));
  // The largest rate any body axis turns at: |L|/I_1.
  const double w_max = l0.norm() / moments[0];
  double worst_momentum = 0.0, worst_energy = 0.0;
  for (int block = 0; block < 100; ++block) {
    engine.run(1000);
    const ClumpState& c = engine.clumps()[0];
    worst_momentum = std::max(worst_momentum, (member_angular_momentum(engine, c) - l0).norm() / l0.norm());
    worst_energy = std::max(worst_energy, std::abs(member_rotational_energy(engine, c) - e0) / e0);
  }
  REQUIRE(engine.statistics().steps == 100000);
  CAPTURE(worst_momentum, worst_energy, w_max * dt);
  // L in space is never changed by a free rotation (no torque, no kick), so what is left is the
  // members' round-off in re-deriving it from the orientation, ~1e-16 per operation, not growing.
  CHECK(worst_momentum < 1e-12);
  CHECK((engine.clumps()[0].angular_momentum - c0.angular_momentum).norm() == 0.0);
  // The energy: the splitting is the exact flow of a modified Hamiltonian H + dt^2 H_2 + O(dt^4),
  // H_2 a sum of double Lie-Poisson brackets {T_i, {T_j, T_k}} of the parts T_k = pi_k^2/(2 I_k),
  // with the coefficients 1/12 and 1/24 of a symmetric composition (Hairer, Lubich & Wanner 2006,
  // Geometric Numerical Integration, section III.5). Each bracket is at most |pi|^2 w_max^2 / I ~
  // 2 E w_max^2, so H oscillates about the conserved modified energy by no more than (w_max dt)^2 E.
  CHECK(worst_energy < (w_max * dt) * (w_max * dt));
  // and the energy does not drift: it is bounded, not growing (the error at the end no more than
  // the worst seen, which is what a drift would make the end).
  CHECK(engine.rotational_kinetic_energy() == Approx(e0).epsilon((w_max * dt) * (w_max * dt)));
}

TEST_CASE("a free axisymmetric clump's angular velocity precesses in the body at (I3 - I1)/I1 w3", "[dem][clumps]") {
  // The triangle of three equal spheres: I_1 = I_2 = 3.2 m r^2 in its plane, I_3 = 5.2 m r^2 about
  // its normal (see the first case). Euler's equations for a torque-free symmetric top give
  // w_3 constant and (w_1, w_2) turning at Omega = (I_3 - I_1)/I_1 w_3 = 0.625 w_3 in the body frame
  // (Landau & Lifshitz, Mechanics, section 33).
  const double r = 0.01, a = 2.0 * r / std::sqrt(3.0);
  Particles p;
  for (int k = 0; k < 3; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / 3.0 + 0.3;
    p.add_sphere(Vector3(a * std::cos(angle), a * std::sin(angle), 0.0), r, stone_density, 0);
  }
  const double w3 = 10.0;
  spin_members(p, {0, 1, 2}, Vector3(4.0, 1.0, w3));
  const double dt = 1e-4;
  DemEngine engine(open_space(stone(0.5, 0.5, 1e3), dt), p, {Clump{{0, 1, 2}, {}}});
  const ClumpState& clump = engine.clumps()[0];
  // The body's axis 3 may point along -z: the top then spins at -w3 in its own frame.
  const auto body_rate = [&] { return clump.orientation.conjugate() * clump.angular_velocity(); };
  const Vector3 w_body0 = body_rate();
  REQUIRE(std::abs(w_body0[2]) == Approx(w3).epsilon(1e-12));
  const double omega = (5.2 - 3.2) / 3.2 * w_body0[2];
  double angle = std::atan2(w_body0[1], w_body0[0]), turned = 0.0;
  const long steps = 20000, every = 10;  // Omega dt every = 0.006 rad between looks: no wrap missed
  double worst_w3 = 0.0;
  for (long s = 0; s < steps; s += every) {
    engine.run(every);
    const Vector3 w_body = body_rate();
    const double now = std::atan2(w_body[1], w_body[0]);
    turned += std::remainder(now - angle, 2.0 * std::numbers::pi);
    angle = now;
    worst_w3 = std::max(worst_w3, std::abs(w_body[2] - w_body0[2]) / w3);
  }
  const double t = steps * dt;
  const double w = clump.angular_velocity().norm();
  CAPTURE(turned, omega * t, worst_w3, w * dt);
  // The splitting's frequency errs by O((w dt)^2) relative (the modified Hamiltonian's), so the
  // phase after t by at most w t (w dt)^2: 2.3e-5 rad here, against Omega t = 12.5 rad.
  CHECK(std::abs(turned - omega * t) < w * t * (w * dt) * (w * dt));
  // w_3 is kept to the same order.
  CHECK(worst_w3 < (w * dt) * (w * dt));
}

TEST_CASE("a clump at rest on a floor carries its weight and does not turn", "[dem][clumps]") {
  // Three equal spheres in a triangle on the floor and a smaller fourth on top of their centre,
  // released at zero overlap: the body bounces on three wall contacts in parallel and settles.
  const double r = 0.01, a = 2.0 * r / std::sqrt(3.0), restitution = 0.5;
  Particles p;
  for (int k = 0; k < 3; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / 3.0;
    p.add_sphere(Vector3(a * std::cos(angle), a * std::sin(angle), r), r, stone_density, 0);
  }
  p.add_sphere(Vector3(0.0, 0.0, r + 0.011), 0.008, stone_density, 0);
  const double dt = 2e-5;
  DemSettings settings = open_space(stone(restitution, 0.5), dt);
  settings.walls = {PlaneWall{2, false, 0.0, 0.0, {}}};
  const Vector3 gravity(0, 0, -9.81);
  settings.gravity = gravity;
  DemEngine engine(settings, p, {Clump{{0, 1, 2, 3}, {}}});
  const ClumpState& clump = engine.clumps()[0];
  const Eigen::Quaterniond start = clump.orientation;
  const double weight = clump.mass * 9.81;

  // The settling: one vertical mode, three springs k in parallel on the body's mass M, and three
  // dashpots c = 2 zeta sqrt(M k) (a member's contacts take the clump's mass in m*): its damping
  // ratio is zeta_v = 3 c / (2 sqrt(3 k M)) = sqrt(3) zeta. Dropped from zero overlap, the
  // overlap's departure from the static one decays as exp(-zeta_v w t)/sqrt(1 - zeta_v^2), and with
  // it M |a| / (M g), the contact force's departure from the weight. Velocity Verlet with the
  // half-step dashpot damps at w dt = 0.06 within a few percent of that; half the rate is
  // allowed. By symmetry no rocking mode is excited but by round-off.
  const double zeta = quicksand::closures::damping_ratio_from_restitution(restitution);
  const double zeta_v = std::sqrt(3.0) * zeta;
  const double w_n = std::sqrt(3.0 * 1e5 / clump.mass);
  const long steps = 5000;
  engine.run(steps);
  engine.measure_next_forces();
  engine.step();
  const double t = engine.time();
  const double settling = std::exp(-0.5 * zeta_v * w_n * t) / std::sqrt(1.0 - zeta_v * zeta_v);
  // and round-off: the positions carry an ulp of their height (2e-18 m at 1 cm), which three
  // springs of 1e5 N/m make 3 k eps r of force; ten times that, 1.7e-11 of the weight.
  const double round_off = 10.0 * 3.0 * 1e5 * std::numeric_limits<double>::epsilon() * r / weight;
  const double tolerance = std::max(settling, round_off);
  const Vector3 on_floor = engine.wall_forces()[0];
  CAPTURE(on_floor.transpose(), weight, settling, zeta_v, w_n * dt);
  CHECK(std::abs(on_floor[2] + weight) < tolerance * weight);
  CHECK(std::hypot(on_floor[0], on_floor[1]) < tolerance * weight);
  // The stress moment: the members' sum is the body's, sum over contacts c of (x_c - X) (x) f_c
  // about the centre X. Each base contact carries f = (0, 0, M g/3) at the middle of its overlap,
  // z = -delta/2 (the member's centre at r - delta), straight below its member: by symmetry
  // W_zz = -(X_z + delta/2) M g and the other entries vanish. (The members' moments about their
  // own centres would sum to -(r - delta/2) M g.)
  Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
  for (const Eigen::Matrix3d& w : engine.stress_moments()) moment += w;
  const double delta = r - engine.particles().position[clump.members[0]][2];
  CAPTURE(moment, delta);
  CHECK(std::abs(moment(2, 2) + (clump.position[2] + 0.5 * delta) * weight) < tolerance * weight * clump.position[2]);
  moment(2, 2) = 0.0;
  CHECK(moment.norm() < tolerance * weight * clump.position[2]);
  // At rest, not turning: its spin at round-off, its orientation as it started.
  CHECK(clump.angular_velocity().norm() < 1e-12);
  CHECK(clump.velocity.norm() < tolerance * 9.81 / w_n);
  CHECK(clump.orientation.angularDistance(start) < 1e-12);
}

TEST_CASE("a clump given its mass properties weighs its given mass on a floor", "[dem][clumps]") {
  // The resting clump of the last case, its mass and inertia given as 0.8 of its spheres' sum (say
  // their overlaps taken out), its centre theirs: the floor carries 0.8 of the spheres' weight.
  // The members' own weights are replaced by the body's (engine.hpp, sum_clump_forces).
  const double r = 0.01, a = 2.0 * r / std::sqrt(3.0);
  Particles p;
  for (int k = 0; k < 3; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / 3.0;
    p.add_sphere(Vector3(a * std::cos(angle), a * std::sin(angle), r), r, stone_density, 0);
  }
  p.add_sphere(Vector3(0.0, 0.0, r + 0.011), 0.008, stone_density, 0);
  const std::vector<std::size_t> members{0, 1, 2, 3};
  RigidBodyMass given = sphere_sum_mass(p, members);
  const double sum = given.mass;
  given.mass *= 0.8;
  given.inertia *= 0.8;
  DemSettings settings = open_space(stone(0.5, 0.5), 2e-5);
  settings.walls = {PlaneWall{2, false, 0.0, 0.0, {}}};
  settings.gravity = Vector3(0, 0, -9.81);
  DemEngine engine(settings, p, {Clump{members, given}});
  const ClumpState& clump = engine.clumps()[0];
  REQUIRE(clump.mass == 0.8 * sum);
  REQUIRE(clump.member_mass == sum);
  // As in the last case, the settling at sqrt(3) zeta and sqrt(3 k/M) leaves nothing after 0.1 s
  // but round-off.
  engine.run(5000);
  engine.measure_next_forces();
  engine.step();
  const double weight = clump.mass * 9.81;
  const double round_off = 10.0 * 3.0 * 1e5 * std::numeric_limits<double>::epsilon() * r / weight;
  CAPTURE(engine.wall_forces()[0].transpose(), weight);
  CHECK(std::abs(engine.wall_forces()[0][2] + weight) < round_off * weight);
  CHECK(clump.angular_velocity().norm() < 1e-12);
}

TEST_CASE("a dumbbell landing on one end: energy through the impact and the rigid-body impulse for e = 1", "[dem][clumps]") {
  // Two touching spheres (radius r, mass m, centres a = r from the centre of mass) with the axis
  // at theta = 30 degrees to a frictionless, undamped floor, falling at v0 without spin, no
  // gravity: the lower sphere strikes. Its wall force is vertical through its centre, at the
  // horizontal lever d = a cos(theta) from the centre of mass.
  //   Rigid-body impact (e.g. Stronge, Impact Mechanics, 2000, ch. 5): the contact point's normal
  //   speed u = v_z + w_y d changes by J/m_eff, 1/m_eff = 1/M + d^2/I, with M = 2m and
  //   I = 2 (m a^2 + 2/5 m r^2) about the horizontal axis normal to the dumbbell. For e = 1 it
  //   goes from -v0 to +v0: J = 2 v0 m_eff, then v_z' = -v0 + J/M, w_y' = d J/I, v_x' = 0, and
  //   0.5 M v_z'^2 + 0.5 I w_y'^2 = 0.5 M v0^2.
  const double r = 0.01, a = r, theta = std::numbers::pi / 6.0, v0 = 0.5, gap = 1e-6;
  const Vector3 axis(std::cos(theta), 0.0, std::sin(theta));
  const Vector3 centre(0.0, 0.0, r + gap + a * std::sin(theta));
  Particles p;
  p.add_sphere(centre - a * axis, r, stone_density, 0, Vector3(0, 0, -v0));
  p.add_sphere(centre + a * axis, r, stone_density, 0, Vector3(0, 0, -v0));
  const double stiffness = 1e9;  // stiff: the body turns little during the contact
  const double dt = 5e-8;
  DemSettings settings = open_space(stone(1.0, 0.0, stiffness), dt);
  settings.walls = {PlaneWall{2, false, 0.0, 0.0, {}}};
  DemEngine engine(settings, p, {Clump{{0, 1}, {}}});
  const ClumpState& clump = engine.clumps()[0];

  const double m = p.mass[0], M = 2.0 * m, I = 2.0 * (m * a * a + 0.4 * m * r * r), d = a * std::cos(theta);
  const double m_eff = 1.0 / (1.0 / M + d * d / I);
  const double J = 2.0 * v0 * m_eff;
  const double v_z = -v0 + J / M, w_y = d * J / I;
  REQUIRE(0.5 * M * v_z * v_z + 0.5 * I * w_y * w_y == Approx(0.5 * M * v0 * v0).epsilon(1e-14));

  const auto energy = [&] { return engine.translational_kinetic_energy() + engine.rotational_kinetic_energy() + engine.normal_elastic_energy(); };
  const double e0 = energy();
  REQUIRE(e0 == Approx(0.5 * M * v0 * v0).epsilon(1e-13));
  const auto lower = [&] {
    const std::size_t i = clump.members[0];
    return engine.particles().position[i][2] - engine.particles().radius[i];
  };
  bool touched = false;
  double worst_energy = 0.0;
  long steps = 0;
  while (steps < 20000) {
    engine.step();
    ++steps;
    worst_energy = std::max(worst_energy, std::abs(energy() - e0) / e0);
    if (lower() < 0.0) touched = true;
    if (touched && lower() > 0.0) break;
  }
  REQUIRE(touched);
  REQUIRE(lower() > 0.0);
  // The upper sphere is still well above the floor.
  REQUIRE(engine.particles().position[clump.members[1]][2] > 1.5 * r);

  // Energy: velocity Verlet on the contact's spring (w_c = sqrt(k/m_eff)) keeps a modified energy,
  // and the energy itself to (w_c dt)^2/4 relative (the harmonic oscillator's shadow energy); the
  // rotation, about a principal axis of a symmetric body, adds (w dt)^2 at most, here 4e-12.
  const double w_c = std::sqrt(stiffness / m_eff);
  const double contact_time = std::numbers::pi / w_c;
  CAPTURE(worst_energy, w_c * dt, contact_time, steps);
  CHECK(worst_energy < 0.25 * (w_c * dt) * (w_c * dt) + (w_y * dt) * (w_y * dt));

  // The impulse solution holds for an instantaneous impact. During the contact (t_c = pi/w_c) the
  // body turns by at most w_y' t_c, which moves the lever d by at most a sin(theta) w_y' t_c,
  // |dd/d| <= tan(theta) w_y' t_c (1.4e-4 here); m_eff moves by no more than that relative and
  // w_y' = 2 v0 d m_eff / I by twice, v_z' = -v0 + J/M by J/M times that. The stepping adds
  // (w_c dt)^2 relative.
  const double lever = std::tan(theta) * w_y * contact_time;
  const double stepping = (w_c * dt) * (w_c * dt);
  const Vector3 w = clump.angular_velocity();
  CAPTURE(clump.velocity.transpose(), v_z, w.transpose(), w_y, lever, stepping);
  CHECK(std::abs(clump.velocity[2] - v_z) < (J / M) * (lever + stepping));
  CHECK(std::abs(w[1] - w_y) < w_y * (2.0 * lever + stepping));
  // Frictionless: no horizontal impulse, no spin about the other axes, but round-off.
  CHECK(std::abs(clump.velocity[0]) < 1e-12 * v0);
  CHECK(std::abs(clump.velocity[1]) < 1e-12 * v0);
  CHECK(std::abs(w[0]) < 1e-12 * w_y);
  CHECK(std::abs(w[2]) < 1e-12 * w_y);
}

TEST_CASE("the external force on a member moves the clump with its moment about the centre", "[dem][clumps]") {
  // A dumbbell at rest, no gravity, with a constant force F on one member only (as the CFD-DEM
  // coupling adds the fluid's per sphere). The construction's forces do not see it, so the first
  // step's closing half kick is its first: v_c = F dt/(2M), L = r_0 x F dt/2 exactly, r_0 the
  // member's offset (the body has not turned yet: its L was zero over the drift).
  const double r = 0.01, dt = 5e-5;
  Particles p;
  p.add_sphere(Vector3(0.0, 0.0, 0.0), r, stone_density, 0);
  p.add_sphere(Vector3(0.0, 0.0, 0.018), 0.7 * r, stone_density, 0);
  DemEngine engine(open_space(stone(0.5, 0.5), dt), p, {Clump{{0, 1}, {}}});
  const ClumpState& clump = engine.clumps()[0];
  const std::size_t pushed = clump.members[1];
  const Vector3 offset = p.position[1] - clump.position;
  const Vector3 force(0.3, -0.2, 0.1);
  engine.set_external_force([&](const Particles&, std::vector<Vector3>& f) { f[pushed] += force; });
  engine.step();
  CHECK((clump.velocity - force * (0.5 * dt / clump.mass)).norm() < 1e-15 * force.norm() * dt / clump.mass);
  CHECK((clump.angular_momentum - offset.cross(force) * (0.5 * dt)).norm() < 1e-15 * offset.norm() * force.norm() * dt);
  CHECK((clump.torque - offset.cross(force)).norm() < 1e-15 * offset.norm() * force.norm());
  // The members move as one: the pushed one's velocity is v_c + w x r.
  const Vector3 w = clump.angular_velocity();
  for (std::size_t k = 0; k < 2; ++k)
    CHECK((engine.particles().velocity[clump.members[k]] - (clump.velocity + w.cross(clump.offsets[k]))).norm() == 0.0);
}

TEST_CASE("a clump's members feel no contact among themselves", "[dem][clumps]") {
  // Two spheres overlapping by 40% of a radius, held in one clump, at rest, no gravity.
  const double r = 0.01;
  Particles p;
  p.add_sphere(Vector3(0.0, 0.0, 0.0), r, stone_density, 0);
  p.add_sphere(Vector3(1.6 * r, 0.0, 0.0), r, stone_density, 0);
  p.add_sphere(Vector3(0.06, 0.0, 0.0), r, stone_density, 0);  // a free sphere, far off
  DemEngine engine(open_space(stone(0.5, 0.5), 1e-4), p, {Clump{{0, 1}, {}}});
  CHECK(engine.neighbour_list().pair_count() == 0);
  engine.run(100);
  CHECK(engine.contact_count() == 0);
  CHECK(engine.coordination_number() == 0.0);
  CHECK(engine.normal_elastic_energy() == 0.0);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(engine.particles().velocity[i].norm() == 0.0);
    CHECK((engine.particles().position[i] - p.position[engine.particles().id[i]]).norm() < 1e-17);
  }
}

TEST_CASE("a clump striking a free sphere keeps the total linear and angular momentum", "[dem][clumps]") {
  // A three-sphere clump, overlapping members, moving at 0.5 m/s and spinning, strikes a sphere at
  // rest off-centre, with friction and damping; no gravity, no walls.
  const double r = 0.01;
  Particles p;
  p.add_sphere(Vector3(0.0, 0.0, 0.0), r, stone_density, 0);
  p.add_sphere(Vector3(0.015, 0.0, 0.0), 0.8 * r, stone_density, 0);
  p.add_sphere(Vector3(0.005, 0.012, 0.002), 0.6 * r, stone_density, 0);
  const std::vector<std::size_t> members{0, 1, 2};
  spin_members(p, members, Vector3(0.0, 2.0, 5.0));
  for (std::size_t i : members) p.velocity[i] += Vector3(0.5, 0.0, 0.0);
  p.add_sphere(Vector3(0.045, 0.006, 0.0), r, stone_density, 0);
  DemEngine engine(open_space(stone(0.6, 0.5), 2e-5), p, {Clump{members, {}}});
  const ClumpState& clump = engine.clumps()[0];
  const Vector3 p0 = engine.linear_momentum(), l0 = engine.angular_momentum();
  REQUIRE(p0.isApprox(clump.mass * Vector3(0.5, 0.0, 0.0), 1e-14));
  // The scale of the angular momentum's terms: |x| |p| over the scene, and the clump's own L.
  const double l_scale = 0.05 * p0.norm() + clump.angular_momentum.norm();
  bool touched = false;
  long most_contacts = 0;
  for (int s = 0; s < 3000; ++s) {
    engine.step();
    if (engine.contact_count() > 0) {
      touched = true;
      most_contacts = std::max(most_contacts, engine.contact_count());
      // One member touching the free sphere: one contact, two bodies, one contact each.
      if (engine.contact_count() == 1) CHECK(engine.coordination_number() == 1.0);
    }
  }
  REQUIRE(touched);
  REQUIRE(engine.contact_count() == 0);  // and apart again
  const std::size_t free = 3;
  std::size_t free_index = 0;
  for (std::size_t i = 0; i < engine.particles().size(); ++i)
    if (engine.particles().id[i] == static_cast<std::int64_t>(free)) free_index = i;
  const Vector3 struck = engine.particles().velocity[free_index];
  CAPTURE(struck.transpose(), most_contacts);
  REQUIRE(struck.norm() > 0.1);  // it was struck
  // Equal and opposite contact forces, summed into the clump and kicked by the same half steps:
  // the momentum is kept to round-off of a few thousand additions.
  const double m_free = engine.particles().mass[free_index];
  const Vector3 by_hand = clump.mass * clump.velocity + m_free * struck;
  CHECK((engine.linear_momentum() - p0).norm() < 1e-13 * p0.norm());
  CHECK((by_hand - p0).norm() < 1e-13 * p0.norm());
  // The tangential force acts at the contact point on both bodies (l = r - delta/2 from each
  // centre), so its torques balance: angular momentum about the origin is kept to round-off too.
  CHECK((engine.angular_momentum() - l0).norm() < 1e-12 * l_scale);
  // and the clump's L is what its members carry.
  CHECK((member_angular_momentum(engine, clump) - clump.angular_momentum).norm() < 1e-12 * clump.angular_momentum.norm());
}

namespace {

// A box periodic in x and y on a floor, with sand-sized dumbbells (two 0.8 mm spheres, centres
// 0.6 mm apart) and free spheres on a lattice, falling at up to 0.3 m/s in random directions
// with random spins: a scene of many clump-clump, clump-sphere and clump-wall contacts.
struct ClumpScene {
  DemSettings settings;
  Particles spheres;
  std::vector<Clump> clumps;
};
ClumpScene falling_clumps() {
  ClumpScene scene;
  DemSettings& s = scene.settings;
  s.contact_law = ContactLaw::hertz_mindlin;
  s.materials = {sand(0.6, 0.5, 0.1)};
  s.wall_material = s.materials[0];
  // Rolling resistance with a threshold: without one, the constant torque of a body at rest turns
  // with the direction of its spin, which round-off sets (the chatter of docs/dem-numerics.md), and
  // two runs that differ by round-off would part by more.
  s.rolling_resistance = true;
  s.rolling_threshold = 1.0;
  s.domain.origin = Vector3::Zero();
  s.domain.length = Vector3(6e-3, 6e-3, 20e-3);
  s.domain.periodic = {true, true, false};
  s.walls = {PlaneWall{2, false, 0.0, 0.0, {}}};
  s.gravity = Vector3(0, 0, -9.81);
  s.time_step = 5e-6;
  Random random(17);
  const auto jitter = [&](double size) -> Vector3 { return size * Vector3(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1)); };
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) {
        const Vector3 site = Vector3(0.75e-3 + 1.5e-3 * i, 0.75e-3 + 1.5e-3 * j, 1.0e-3 + 1.6e-3 * k) + jitter(0.05e-3);
        const Vector3 v = jitter(0.3), w = jitter(50.0);
        if ((i + j + k) % 2 == 0) {
          const Vector3 axis = jitter(1.0).normalized();
          const std::size_t a = scene.spheres.add_sphere(site - 0.3e-3 * axis, 0.4e-3, density, 0);
          const std::size_t b = scene.spheres.add_sphere(site + 0.3e-3 * axis, 0.4e-3, density, 0);
          spin_members(scene.spheres, {a, b}, w);
          for (std::size_t m : {a, b}) scene.spheres.velocity[m] += v;
          scene.clumps.push_back(Clump{{a, b}, {}});
        } else {
          scene.spheres.add_sphere(site, 0.45e-3, density, 0, v, w);
        }
      }
  return scene;
}

}  // namespace

TEST_CASE("clumps on two threads move as on one, to round-off", "[dem][clumps][threads]") {
  const ClumpScene scene = falling_clumps();
  // 100 ms of falling: the layers are piling up on the floor.
  DemEngine falling(scene.settings, scene.spheres, scene.clumps);
  falling.run(20000);
  REQUIRE(falling.contact_count() > 30);
  // The same clumps, from the members' indices now (they follow the sort) and their motion.
  std::vector<Clump> now;
  for (const ClumpState& c : falling.clumps()) now.push_back(Clump{c.members, {}});
  const auto run = [&](int threads) {
    DemSettings s = scene.settings;
    s.threads = threads;
    DemEngine engine(s, falling.particles(), now);
    engine.run(300);
    return engine.particles();
  };
  const Particles one = run(1), two = run(2);
  const Difference d = difference(one, two);
  CAPTURE(d.position, d.velocity, d.speed);
  // As for free spheres (test_threads.cpp): round-off grown over 300 steps of contacts.
  CHECK(d.position < 1e-12);
  CHECK(d.velocity < 1e-9 * std::max(d.speed, 1e-3));
}

TEST_CASE("sorting the spheres moves clumps as without sorting, to round-off", "[dem][clumps]") {
  ClumpScene scene = falling_clumps();
  const auto run = [&](int sort_every) {
    DemSettings s = scene.settings;
    s.sort_every = sort_every;
    s.skin = 0.1e-3;  // rebuilds (and sorts) every few steps
    DemEngine engine(s, scene.spheres, scene.clumps);
    engine.run(400);
    return std::make_pair(engine.particles(), engine.statistics().sorts);
  };
  const auto [sorted, sorts] = run(1);
  const auto [unsorted, none] = run(0);
  REQUIRE(sorts > 5);
  REQUIRE(none == 0);
  const Difference d = difference(sorted, unsorted);
  CAPTURE(d.position, d.velocity, d.speed);
  CHECK(d.position < 1e-12);
  CHECK(d.velocity < 1e-9 * std::max(d.speed, 1e-3));
}

TEST_CASE("the energy budget of clumps and spheres settling closes to second order in dt", "[dem][clumps][energy]") {
  // As for spheres (test_energy_budget.cpp): each part's work is summed kick by kick as the kick
  // changes the kinetic energy, a clump's over its body's kicks, so what the balance misses is the
  // springs' work against their stored energy (velocity Verlet's energy error, second order in
  // dt) and the free rotation's energy error (second order in w dt; w dt < 1e-3 here, 1e-6 of the
  // energy at most). Expected order 2. Its level, as for spheres, of order (pi dt/t_c)^2/8 of
  // the energy passing through the springs, which the energy put in bounds (the bodies' initial
  // kinetic energy, here the most of it, and gravity's work): t_c = 0.12 ms is Hertz's contact
  // time of two 0.8 mm spheres at 0.3 m/s.
  const ClumpScene scene = falling_clumps();
  const Particles& p = scene.spheres;
  const PairContactLaw law = pair_contact_law(ContactLaw::hertz_mindlin, scene.settings.materials[0], scene.settings.materials[0]);
  const double t_c = law.hertz->contact_time(0.3, 0.5 * 0.4e-3, 0.5 * p.mass[0]);
  double residual[2];
  for (int k = 0; k < 2; ++k) {
    DemSettings settings = scene.settings;
    settings.energy_budget = true;
    settings.time_step = k == 0 ? 5e-6 : 2.5e-6;
    DemEngine engine(settings, p, scene.clumps);
    engine.run(std::lround(0.05 / settings.time_step));
    const EnergyBudget b = engine.energy_budget();
    CAPTURE(k, b.initial, b.gravity_work, b.normal_damping, b.tangential_dissipation, b.rolling_dissipation, t_c);
    CHECK(b.normal_damping > 0.05 * b.gravity_work);
    CHECK(b.tangential_dissipation > 0.01 * b.gravity_work);
    CHECK(b.rolling_dissipation > 0.0);
    CHECK(b.external_work == 0.0);
    residual[k] = b.residual(engine.mechanical_energy()) / (b.initial + b.gravity_work);
    const double level = std::pow(std::numbers::pi * settings.time_step / t_c, 2) / 8.0;
    CAPTURE(residual[k], level);
    CHECK(std::abs(residual[k]) < level);
  }
  const double order = std::log2(std::abs(residual[0] / residual[1]));
  CAPTURE(residual[0], residual[1]);
  CHECK(order == Approx(2.0).margin(0.3));
}

TEST_CASE("the energy budget leaves clumps' motion as it is, bit for bit", "[dem][clumps][energy]") {
  const ClumpScene scene = falling_clumps();
  const auto run = [&](bool budget) {
    DemSettings settings = scene.settings;
    settings.energy_budget = budget;
    DemEngine engine(settings, scene.spheres, scene.clumps);
    engine.run(2000);
    return engine.particles();
  };
  const Particles with = run(true), without = run(false);
  CHECK(with.position == without.position);
  CHECK(with.velocity == without.velocity);
  CHECK(with.angular_velocity == without.angular_velocity);
}

TEST_CASE("a clump crossing a periodic face keeps its shape and its motion", "[dem][clumps]") {
  // A dumbbell sliding along x through a periodic box, spinning about its own axis (a principal
  // axis: the rotation is exact), no gravity: it crosses the face at x = 6 mm twice.
  DemSettings s = open_box(ContactLaw::hertz_mindlin, sand(0.6, 0.5));
  s.domain.origin = Vector3::Zero();
  s.domain.length = Vector3(6e-3, 6e-3, 6e-3);
  s.domain.periodic = {true, true, true};
  s.time_step = 5e-6;
  Particles p;
  p.add_sphere(Vector3(4.0e-3, 3.0e-3, 3.0e-3), 0.4e-3, density, 0);
  p.add_sphere(Vector3(4.6e-3, 3.0e-3, 3.0e-3), 0.4e-3, density, 0);
  spin_members(p, {0, 1}, Vector3(30.0, 0.0, 0.0));
  for (std::size_t i : {0, 1}) p.velocity[i] += Vector3(1.0, 0.0, 0.0);
  DemEngine engine(s, p, {Clump{{0, 1}, {}}});
  const long steps = 2400;  // 12 mm
  engine.run(steps);
  const ClumpState& c = engine.clumps()[0];
  const Particles& q = engine.particles();
  const Vector3 between = s.domain.minimum_image(q.position[c.members[0]], q.position[c.members[1]]);
  CHECK(std::abs(between.norm() - 0.6e-3) < 1e-15);
  CHECK((c.velocity - Vector3(1.0, 0.0, 0.0)).norm() < 1e-15);
  // 4.3 mm + 12 mm, wrapped twice: 4.3 mm.
  CHECK(std::abs(s.domain.minimum_image(Vector3(4.3e-3, 3e-3, 3e-3), c.position).norm()) < 1e-12);
  // The list is rebuilt when the members have moved half the skin (0.6 r = 0.24 mm, half 0.12 mm):
  // 100 builds over 12 mm, not one at every step as members set back across the face would cause.
  CHECK(engine.statistics().list_builds <= 102);
}

TEST_CASE("what clumps do not support is refused, and a clump leaves whole", "[dem][clumps]") {
  const double r = 0.01;
  Particles p;
  p.add_sphere(Vector3(0.0, 0.0, 0.0), r, stone_density, 0);
  p.add_sphere(Vector3(0.015, 0.0, 0.0), r, stone_density, 0);
  p.add_sphere(Vector3(0.05, 0.0, 0.0), r, stone_density, 0);
  const DemSettings settings = open_space(stone(0.5, 0.5), 1e-4);
  CHECK_THROWS_WITH(DemEngine(settings, p, {Clump{{0, 1}, {}}, Clump{{1, 2}, {}}}),
                    Catch::Contains("sphere 1 is a member of clump 0 and of clump 1"));
  {
    Particles held = p;
    held.inertia[1] = std::numeric_limits<double>::infinity();
    CHECK_THROWS_WITH(DemEngine(settings, held, {Clump{{0, 1}, {}}}), Catch::Contains("held from turning"));
  }
  {
    // With the energy budget on, a clump's member cannot be taken out (its kicks are not taken apart).
    DemSettings budgeted = settings;
    budgeted.energy_budget = true;
    DemEngine engine(budgeted, p, {Clump{{0, 1}, {}}});
    std::vector<bool> member(3, false);
    member[engine.clumps()[0].members[1]] = true;
    CHECK_THROWS_WITH(engine.remove_spheres(member), Catch::Contains("is a member of clump 0"));
  }
  DemEngine engine(settings, p, {Clump{{0, 1}, {}}});
  // A free sphere may go; the clump's members are re-indexed.
  std::vector<bool> free(3, false);
  for (std::size_t i = 0; i < 3; ++i) free[i] = engine.particles().id[i] == 2;
  CHECK(engine.remove_spheres(free) == 1);
  for (std::size_t i : engine.clumps()[0].members) CHECK(engine.particles().id[i] < 2);
  engine.run(10);
  // A member going takes its clump: both spheres and the body.
  std::vector<bool> member(2, false);
  member[engine.clumps()[0].members[1]] = true;
  CHECK(engine.remove_spheres(member) == 2);
  CHECK(engine.clumps().empty());
  CHECK(engine.particles().size() == 0);
}

namespace {

// What a checkpoint keeps of an engine after prepare_checkpoint(), as CfdDem::save keeps it.
DemEngine::Resume checkpoint_of(const DemEngine& engine) {
  DemEngine::Resume saved;
  saved.time = engine.time();
  saved.springs = engine.contact_history();
  for (const PlaneWall& wall : engine.walls()) saved.wall_positions.push_back(wall.position);
  saved.statistics = engine.statistics();
  saved.list_builds = engine.neighbour_list().builds();
  saved.force = engine.particles().force;
  saved.torque = engine.particles().torque;
  if (engine.settings().energy_budget) saved.budget = engine.budget_state();
  saved.clumps = engine.clumps();
  return saved;
}

}  // namespace

TEST_CASE("clumps continued from a checkpoint repeat the uninterrupted run bit for bit", "[dem][clumps][restart]") {
  // Clumps and spheres falling onto a floor in a box periodic across, with the list rebuilt every
  // few steps: at the checkpoint the bodies touch each other and the floor, some clumps straddle
  // a periodic face (members on both sides, held at their images), and the spheres have been
  // sorted. The uninterrupted run checkpoints too (prepare_checkpoint rebuilds its list, as a
  // running CFD-DEM run does at each checkpoint); the restarted engine is made from the saved
  // spheres alone and given the rest by resume().
  const ClumpScene scene = falling_clumps();
  const long steps = 10000;  // 50 ms each side of the checkpoint: the bodies land on the floor and on each other
  for (const int sort_every : {1, 0})
    for (const bool budget : {false, true}) {
      CAPTURE(sort_every, budget);
      DemSettings settings = scene.settings;
      settings.sort_every = sort_every;
      settings.skin = 0.1e-3;
      settings.energy_budget = budget;
      DemEngine uninterrupted(settings, scene.spheres, scene.clumps);
      uninterrupted.run(steps);
      uninterrupted.prepare_checkpoint();
      REQUIRE(uninterrupted.contact_count() > 5);
      REQUIRE((uninterrupted.statistics().sorts > 5) == (sort_every > 0));
      std::size_t straddling = 0;
      for (const ClumpState& clump : uninterrupted.clumps())
        straddling += std::any_of(clump.images.begin(), clump.images.end(), [](const Vector3& image) { return !image.isZero(0.0); });
      REQUIRE(straddling > 0);
      const Particles saved_spheres = uninterrupted.particles();
      const DemEngine::Resume saved = checkpoint_of(uninterrupted);

      DemEngine restarted(settings, saved_spheres);
      restarted.resume(saved);
      CHECK(restarted.contact_count() == uninterrupted.contact_count());
      uninterrupted.run(steps);
      restarted.run(steps);

      const Particles& a = uninterrupted.particles();
      const Particles& b = restarted.particles();
      CHECK(restarted.time() == uninterrupted.time());
      CHECK(b.id == a.id);
      CHECK(b.position == a.position);
      CHECK(b.velocity == a.velocity);
      CHECK(b.angular_velocity == a.angular_velocity);
      CHECK(b.force == a.force);
      CHECK(b.torque == a.torque);
      REQUIRE(restarted.clumps().size() == uninterrupted.clumps().size());
      for (std::size_t c = 0; c < restarted.clumps().size(); ++c) {
        const ClumpState& one = uninterrupted.clumps()[c];
        const ClumpState& two = restarted.clumps()[c];
        CAPTURE(c);
        CHECK(two.members == one.members);
        CHECK(two.position == one.position);
        CHECK(two.velocity == one.velocity);
        CHECK(two.orientation.coeffs() == one.orientation.coeffs());
        CHECK(two.angular_momentum == one.angular_momentum);
        CHECK(two.images == one.images);
      }
      CHECK(restarted.statistics().list_builds == uninterrupted.statistics().list_builds);
      CHECK(restarted.statistics().sorts == uninterrupted.statistics().sorts);
      CHECK(restarted.neighbour_list().builds() == uninterrupted.neighbour_list().builds());
      if (budget) {
        CHECK(restarted.budget_state().to_values() == uninterrupted.budget_state().to_values());
        const EnergyBudget one = uninterrupted.energy_budget(), two = restarted.energy_budget();
        CHECK(two.gravity_work == one.gravity_work);
        CHECK(two.normal_damping == one.normal_damping);
        CHECK(two.tangential_dissipation == one.tangential_dissipation);
        CHECK(two.rolling_dissipation == one.rolling_dissipation);
        CHECK(two.residual(restarted.mechanical_energy()) == one.residual(uninterrupted.mechanical_energy()));
      }
    }
}

TEST_CASE("a restart's clumps that do not fit the spheres or the engine are refused", "[dem][clumps][restart]") {
  const ClumpScene scene = falling_clumps();
  DemEngine engine(scene.settings, scene.spheres, scene.clumps);
  engine.run(10);
  engine.prepare_checkpoint();
  const DemEngine::Resume saved = checkpoint_of(engine);
  const Particles spheres = engine.particles();
  // An engine made with clumps of its own placed its members from a principal frame found anew.
  {
    DemEngine with_clumps(scene.settings, spheres, scene.clumps);
    CHECK_THROWS_AS(with_clumps.resume(saved), std::logic_error);
  }
  const auto refused = [&](const DemEngine::Resume& broken, const std::string& message) {
    DemEngine fresh(scene.settings, spheres);
    CHECK_THROWS_WITH(fresh.resume(broken), Catch::Contains(message));
  };
  DemEngine::Resume broken = saved;
  broken.clumps[3].members[1] = spheres.size();
  refused(broken, "saved clump 3 names sphere " + std::to_string(spheres.size()) + " of " + std::to_string(spheres.size()));
  broken = saved;
  broken.clumps[4].members[0] = broken.clumps[2].members[1];
  refused(broken, "a member of saved clump 2");
  broken = saved;
  broken.clumps[1].images.pop_back();
  refused(broken, "saved clump 1 has 2 members but 2 body offsets, 2 offsets and 1 images");
  broken = saved;
  broken.clumps[0].principal_moments[0] = 0.0;
  refused(broken, "saved clump 0: its mass, its members' mass and its principal moments must be positive");
}
