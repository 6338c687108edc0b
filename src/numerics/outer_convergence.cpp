#include "quicksand/numerics/outer_convergence.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace quicksand::numerics {

OuterConvergenceWatch::OuterConvergenceWatch(int max_outer_iterations, int window, int first_check)
    : max_outer_(max_outer_iterations), window_(window), first_check_(first_check) {}

void OuterConvergenceWatch::record(double worst_over_tolerance) {
  const int k = ++recorded_;
  now_ = worst_over_tolerance;
  hopeless_ = false;
  // The checks fall on first_check, first_check + window, ...; each window starts at the one before.
  const bool check = k >= first_check_ && (k - first_check_) % window_ == 0;
  if (!check) {
    if (k == first_check_ - window_) window_start_ = now_;
    return;
  }
  before_ = window_start_;
  window_start_ = now_;
  if (k <= window_ || !(now_ >= 1.0)) return;  // no window yet; converged (or not a number: another failure's business)
  if (now_ >= before_) {
    projected_more_ = INFINITY;
    hopeless_ = true;
    return;
  }
  projected_more_ = window_ * std::log(now_) / std::log(before_ / now_);
  hopeless_ = k + projected_more_ > max_outer_;
}

std::string OuterConvergenceWatch::explanation() const {
  if (!hopeless_) return {};
  char text[320];
  if (std::isinf(projected_more_))
    std::snprintf(text, sizeof text, "the outer iteration stalled: its worst residual went from %.3g to %.3g x tolerance over the last %d iterations",
                  before_, now_, window_);
  else
    std::snprintf(text, sizeof text,
                  "the outer iteration converges too slowly: its worst residual fell from %.3g to %.3g x tolerance over the last %d "
                  "iterations, and at that rate would need about %.0f more (at most %d in all)",
                  before_, now_, window_, std::ceil(projected_more_), max_outer_);
  return text;
}

OuterIteration::OuterIteration(int max_outer_iterations, double tolerance)
    : max_outer_(max_outer_iterations), tolerance_(tolerance), watch_(max_outer_iterations) {}

OuterIteration::Verdict OuterIteration::judge(int iteration, std::initializer_list<double> residuals, bool settled) {
  worst_ = 0;
  bool passed = settled;
  for (const double r : residuals) {
    if (!std::isfinite(r)) {
      failure_ = "a residual is not finite";
      failure_kind_ = StepFailure::residual_grew;
      return Verdict::failed;
    }
    worst_ = std::max(worst_, r);
    passed = passed && r < tolerance_;
  }
  if (passed) return Verdict::converged;
  watch_.record(worst_ / tolerance_);
  if (watch_.hopeless()) {
    failure_ = watch_.explanation();
    failure_kind_ = StepFailure::outer_not_converged;
    return Verdict::failed;
  }
  if (iteration >= max_outer_) {
    failure_ = "the outer iteration did not converge in " + std::to_string(max_outer_) + " iterations";
    failure_kind_ = StepFailure::outer_not_converged;
    return Verdict::failed;
  }
  return Verdict::iterate;
}

}  // namespace quicksand::numerics
