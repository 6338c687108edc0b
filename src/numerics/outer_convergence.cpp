#include "quicksand/numerics/outer_convergence.hpp"

#include <cmath>
#include <cstdio>

namespace quicksand::numerics {

OuterConvergenceWatch::OuterConvergenceWatch(int max_outer_iterations, int window, int first_check)
    : max_outer_(max_outer_iterations), window_(window), first_check_(first_check) {}

void OuterConvergenceWatch::record(double worst_over_tolerance) {
  history_.push_back(worst_over_tolerance);
  hopeless_ = false;
  const int k = static_cast<int>(history_.size());
  if (k < first_check_ || k <= window_ || (k - first_check_) % window_ != 0) return;
  const double now = history_[static_cast<std::size_t>(k - 1)], before = history_[static_cast<std::size_t>(k - 1 - window_)];
  if (!(now >= 1.0)) return;  // converged (or not a number: another failure's business)
  if (now >= before) {
    projected_more_ = INFINITY;
    hopeless_ = true;
    return;
  }
  projected_more_ = window_ * std::log(now) / std::log(before / now);
  hopeless_ = k + projected_more_ > max_outer_;
}

std::string OuterConvergenceWatch::explanation() const {
  const int k = static_cast<int>(history_.size());
  if (k <= window_) return {};
  char text[256];
  const double now = history_[static_cast<std::size_t>(k - 1)], before = history_[static_cast<std::size_t>(k - 1 - window_)];
  if (std::isinf(projected_more_))
    std::snprintf(text, sizeof text, "the outer iteration stalled: its worst residual went from %.3g to %.3g x tolerance over the last %d iterations",
                  before, now, window_);
  else
    std::snprintf(text, sizeof text,
                  "the outer iteration converges too slowly: its worst residual fell from %.3g to %.3g x tolerance over the last %d "
                  "iterations, and at that rate would need about %.0f more (at most %d in all)",
                  before, now, window_, std::ceil(projected_more_), max_outer_);
  return text;
}

}  // namespace quicksand::numerics
