// Giving up a time step's outer iteration early: a stall, or a rate too slow to reach the
// tolerance within max_outer, is caught at the checks (iterations 10, 15, 20, ...) and only there.
#include <catch2/catch.hpp>

#include <cmath>

#include "quicksand/numerics/outer_convergence.hpp"

using quicksand::numerics::OuterConvergenceWatch;
using Catch::Matchers::Contains;

TEST_CASE("a geometric fall fast enough to converge in time is left alone", "[numerics][outer]") {
  // R_k = 100 q^k with q = 0.7: below 1 at k = ln(100)/ln(1/0.7) = 12.9, well inside 50.
  OuterConvergenceWatch watch(50);
  for (int k = 1; k <= 12; ++k) {
    watch.record(100.0 * std::pow(0.7, k));
    CHECK_FALSE(watch.hopeless());
  }
}

TEST_CASE("a fall too slow for max_outer is given up at the first check", "[numerics][outer]") {
  // q = 0.97 from R_0 = 100: k = 151 needed. At k = 10, R = 100 * 0.97^10 = 73.7; the window's
  // ratio 0.97^5 projects 5 ln(73.7) / ln(1/0.97^5) = ln(73.7)/ln(1/0.97) = 141 more: 151 > 50.
  OuterConvergenceWatch watch(50);
  for (int k = 1; k <= 9; ++k) {
    watch.record(100.0 * std::pow(0.97, k));
    CHECK_FALSE(watch.hopeless());
  }
  watch.record(100.0 * std::pow(0.97, 10));
  CHECK(watch.hopeless());
  CHECK_THAT(watch.explanation(), Contains("would need about 142 more (at most 50 in all)"));
}

TEST_CASE("the same slow fall is allowed when max_outer leaves room for it", "[numerics][outer]") {
  OuterConvergenceWatch watch(200);
  for (int k = 1; k <= 140; ++k) {
    watch.record(100.0 * std::pow(0.97, k));
    CHECK_FALSE(watch.hopeless());
  }
}

TEST_CASE("a residual that stops falling is a stall, caught at the next check", "[numerics][outer]") {
  OuterConvergenceWatch watch(50);
  // Falls to 2 x tolerance by iteration 8, then sits there: at iteration 10 the window 5..10
  // has still fallen (R_5 = 4); at 15 it has not (2 -> 2).
  const double history[] = {64, 32, 16, 8, 4, 3, 2.5, 2, 2, 2, 2, 2, 2, 2, 2};
  for (int k = 1; k <= 15; ++k) {
    watch.record(history[k - 1]);
    if (k < 15) CHECK_FALSE(watch.hopeless());
  }
  CHECK(watch.hopeless());
  CHECK_THAT(watch.explanation(), Contains("stalled"));
}

TEST_CASE("a converged iterate is never hopeless", "[numerics][outer]") {
  OuterConvergenceWatch watch(50);
  for (int k = 1; k <= 10; ++k) watch.record(0.5);  // below the tolerance, however flat
  CHECK_FALSE(watch.hopeless());
}

TEST_CASE("the outer iteration's verdict: converged, on, or failed with why", "[numerics][outer]") {
  using quicksand::numerics::OuterIteration;
  using Verdict = OuterIteration::Verdict;
  using quicksand::numerics::StepFailure;
  {
    // Every residual below the tolerance, and the caller's condition met: converged; either one
    // short of it: on.
    OuterIteration outer(50, 1e-3);
    CHECK(outer.judge(1, {2e-3, 5e-4}) == Verdict::iterate);
    CHECK(outer.worst() == 2e-3);
    CHECK(outer.judge(2, {9e-4, 5e-4}, false) == Verdict::iterate);
    CHECK(outer.judge(3, {9e-4, 5e-4}) == Verdict::converged);
  }
  {
    OuterIteration outer(50, 1e-3);
    CHECK(outer.judge(1, {1e-2, std::nan("")}) == Verdict::failed);
    CHECK(outer.failure() == "a residual is not finite");
    CHECK(outer.failure_kind() == StepFailure::residual_grew);
  }
  {
    // Falling, but not there by the last iteration allowed (5: before the watch's first check).
    OuterIteration outer(5, 1e-3);
    for (int k = 1; k < 5; ++k) CHECK(outer.judge(k, {1e-3 * (10.0 - k)}) == Verdict::iterate);
    CHECK(outer.judge(5, {2e-3}) == Verdict::failed);
    CHECK(outer.failure() == "the outer iteration did not converge in 5 iterations");
    CHECK(outer.failure_kind() == StepFailure::outer_not_converged);
  }
  {
    // Stuck at 2 x tolerance from the start: the watch gives it up at its first check, iteration
    // 10 (no fall over the window 5..10).
    OuterIteration outer(50, 1e-3);
    int k = 1;
    for (; k < 10; ++k) REQUIRE(outer.judge(k, {2e-3}) == Verdict::iterate);
    CHECK(outer.judge(k, {2e-3}) == Verdict::failed);
    CHECK_THAT(outer.failure(), Contains("stalled"));
  }
}
