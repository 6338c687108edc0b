// Anderson acceleration against what it is known to do on linear fixed-point maps (Walker & Ni
// 2011, SIAM J. Numer. Anal. 49:1715): with at least as many differences kept as the map has
// dimensions it is GMRES on (I - G), and solves G(x) = A x + b in at most n + 1 steps, where the
// plain iteration's error shrinks only by the spectral radius of A each step.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "quicksand/numerics/anderson_acceleration.hpp"

using namespace quicksand;

namespace {

constexpr int n = 6;

// A contraction with spectral radius 0.95, not symmetric: A = Q diag(0.95 ... 0.2) Q^-1 with a
// well-conditioned Q, and b; its fixed point x* = (I - A)^-1 b.
struct LinearMap {
  Eigen::MatrixXd A;
  Eigen::VectorXd b, fixed_point;
  LinearMap() {
    Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (i != j) Q(i, j) = 0.1 * std::sin(1.0 + i + 2.0 * j);
    Eigen::VectorXd eigenvalues(n);
    eigenvalues << 0.95, 0.9, 0.7, 0.5, 0.3, 0.2;
    A = Q * eigenvalues.asDiagonal() * Q.inverse();
    b = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
    fixed_point = (Eigen::MatrixXd::Identity(n, n) - A).partialPivLu().solve(b);
  }
  void apply(Vec x, Vec g) const {
    const PetscScalar* in = nullptr;
    PetscScalar* out = nullptr;
    VecGetArrayRead(x, &in);
    VecGetArray(g, &out);
    const Eigen::VectorXd result = A * Eigen::Map<const Eigen::VectorXd>(in, n) + b;
    for (int i = 0; i < n; ++i) out[i] = result(i);
    VecRestoreArray(g, &out);
    VecRestoreArrayRead(x, &in);
  }
  double error(Vec x) const {
    const PetscScalar* in = nullptr;
    VecGetArrayRead(x, &in);
    const double e = (Eigen::Map<const Eigen::VectorXd>(in, n) - fixed_point).norm() / fixed_point.norm();
    VecRestoreArrayRead(x, &in);
    return e;
  }
};

// Iterate from x = 0, plain (depth 0) or accelerated; the relative error after each step.
std::vector<double> iterate(const LinearMap& map, int depth, int steps) {
  OwnedVec x, g;
  VecCreateSeq(PETSC_COMM_SELF, n, x.out());
  VecDuplicate(x, g.out());
  VecSet(x, 0.0);
  std::vector<double> errors;
  if (depth == 0) {
    for (int k = 0; k < steps; ++k) {
      map.apply(x, g);
      VecCopy(g, x);
      errors.push_back(map.error(x));
    }
    return errors;
  }
  numerics::AndersonAcceleration anderson(x, depth);
  for (int k = 0; k < steps; ++k) {
    map.apply(x, g);
    anderson.next(x, g);
    VecCopy(g, x);
    errors.push_back(map.error(x));
  }
  return errors;
}

}  // namespace

TEST_CASE("Anderson acceleration solves a linear contraction in n + 1 steps, as GMRES would", "[numerics][anderson]") {
  const LinearMap map;
  // Plain iteration: the error falls by the spectral radius 0.95 a step, so after n + 1 = 7 steps
  // it is still of order 0.95^7 = 0.7 of the start.
  const std::vector<double> plain = iterate(map, 0, n + 1);
  CHECK(plain.back() > 0.3);
  // Depth n: exact (to round-off) after at most n + 1 steps (Walker & Ni, Theorem 2.2 with
  // GMRES's finite termination in n steps; the first step is the plain one).
  const std::vector<double> accelerated = iterate(map, n, n + 1);
  CHECK(accelerated.back() < 1e-10);
  // A shallower history has no finite termination (it is like restarted GMRES), but still beats
  // the plain iteration: a regression guard, not a theorem (found here: 2.8e-3 against 0.19).
  const std::vector<double> shallow = iterate(map, 2, 30);
  const std::vector<double> plain_long = iterate(map, 0, 30);
  INFO("depth 2 after 30 steps: " << shallow.back() << ", plain: " << plain_long.back());
  CHECK(shallow.back() < 0.1 * plain_long.back());
  CHECK(plain_long.back() > 0.1);  // 0.95^30 = 0.21 of the slowest mode's start
}

TEST_CASE("Anderson's combination keeps every affine constraint its inputs satisfy", "[numerics][anderson]") {
  // G maps onto the plane sum(x) = 1 (fractions that add up to one): x -> P(A x + b) with P the
  // projection onto it. Every iterate after the first G value must lie on it to round-off,
  // since the combination's weights add up to one.
  const LinearMap map;
  OwnedVec x, g;
  VecCreateSeq(PETSC_COMM_SELF, n, x.out());
  VecDuplicate(x, g.out());
  VecSet(x, 0.3);
  numerics::AndersonAcceleration anderson(x, 3);
  for (int k = 0; k < 8; ++k) {
    map.apply(x, g);
    PetscScalar sum = 0;
    VecSum(g, &sum);
    VecShift(g, (1.0 - sum) / n);  // onto the plane
    anderson.next(x, g);
    VecCopy(g, x);
    VecSum(x, &sum);
    CHECK(sum == Approx(1.0).margin(1e-12));
  }
  CHECK(anderson.used() == 3);
}

TEST_CASE("Anderson acceleration refuses a history it cannot hold", "[numerics][anderson]") {
  OwnedVec x;
  VecCreateSeq(PETSC_COMM_SELF, n, x.out());
  CHECK_THROWS_WITH(numerics::AndersonAcceleration(x, 0), Catch::Contains("1 to 10 differences"));
  CHECK_THROWS_WITH(numerics::AndersonAcceleration(x, 11), Catch::Contains("1 to 10 differences"));
}
