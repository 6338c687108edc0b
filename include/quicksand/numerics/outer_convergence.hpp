#pragma once
// Is the outer iteration of a time step still going to converge? A step whose residuals have
// stalled, or fall too slowly to reach the tolerance within max_outer iterations, is better cut
// now than after all max_outer iterations: the retry at half the step starts sooner (MFiX's
// DETECT_STALL checks every 5 iterations whether the residual sum fell; this also projects the
// observed rate forward).
//
// The measure is the worst residual relative to the tolerance, R = max_i r_i / tol (converged at
// R < 1). Every `window` iterations from `first_check` on, with R_k now and R_k-w a window ago:
//   ratio = R_k / R_k-w;   stalled when ratio >= 1;
//   otherwise the iterations still needed at that rate are  w ln(R_k) / ln(1 / ratio),
//   and the step is hopeless when k + that exceeds max_outer.
#include <initializer_list>
#include <string>

#include "quicksand/numerics/time_step_controller.hpp"

namespace quicksand::numerics {

class OuterConvergenceWatch {
 public:
  OuterConvergenceWatch(int max_outer_iterations, int window = 5, int first_check = 10);

  // Record iteration k = 1, 2, ... (in order) with its worst residual over the tolerance.
  void record(double worst_over_tolerance);
  // After the latest record: true when the step should be given up now.
  bool hopeless() const { return hopeless_; }
  // Why, for the failure message (empty unless hopeless): "... its worst residual fell from 3.1
  // to 2.9 x tolerance over the last 5 iterations, and at that rate would need about 180 more
  // (at most 50 in all)".
  std::string explanation() const;

 private:
  int max_outer_, window_, first_check_;
  int recorded_ = 0;           // iterations recorded so far
  double window_start_ = 0;    // R at the start of the current window (a window before the next check)
  double now_ = 0;             // R of the latest record
  double before_ = 0;          // R a window before the latest check
  bool hopeless_ = false;
  double projected_more_ = 0;  // iterations still needed at the latest window's rate
};

// The outer loop of a time step as both engines run it (the two-fluid model's step, CFD-DEM's
// fluid step): after each iteration its normalised residuals go in, and out comes whether the
// step has converged (every residual below the tolerance, and whatever else the caller waits
// for settled), should iterate on, or has failed, with why:
//
//   OuterIteration outer(max_outer, tolerance);
//   for (int k = 1;; ++k) {
//     iterate();
//     const auto verdict = outer.judge(k, {momentum, continuity});
//     if (verdict == OuterIteration::Verdict::converged) return success;
//     if (verdict == OuterIteration::Verdict::failed) return failure(outer.failure(), outer.failure_kind());
//   }
//
// It fails on a residual that is not a number or infinite, on a watch that finds the step
// hopeless (OuterConvergenceWatch), and at max_outer iterations without converging.
class OuterIteration {
 public:
  enum class Verdict { converged, iterate, failed };
  OuterIteration(int max_outer_iterations, double tolerance);
  Verdict judge(int iteration, std::initializer_list<double> residuals, bool settled = true);
  // The last judged iteration's worst residual (not over the tolerance).
  double worst() const { return worst_; }
  const std::string& failure() const { return failure_; }
  StepFailure failure_kind() const { return failure_kind_; }

 private:
  int max_outer_;
  double tolerance_;
  OuterConvergenceWatch watch_;
  double worst_ = 0;
  std::string failure_;
  StepFailure failure_kind_ = StepFailure::outer_not_converged;
};

}  // namespace quicksand::numerics
