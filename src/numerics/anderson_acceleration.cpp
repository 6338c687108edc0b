#include "quicksand/numerics/anderson_acceleration.hpp"

#include <Eigen/Dense>
#include <stdexcept>
#include <string>

namespace quicksand::numerics {
namespace {

constexpr int max_depth = 10;
// Fixed-size storage: the small least-squares problem allocates nothing.
using Gram = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, max_depth, max_depth>;
using Coefficients = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, max_depth, 1>;
// Directions of the differences whose share of the Gram matrix's largest eigenvalue is below
// this are dropped (a pseudo-inverse): near convergence successive differences become nearly
// parallel, and their round-off must not be amplified into the combination.
constexpr double relative_eigenvalue_floor = 1e-13;

}  // namespace

AndersonAcceleration::AndersonAcceleration(Vec layout, int depth) : depth_(depth) {
  if (depth < 1 || depth > max_depth)
    throw std::invalid_argument("Anderson acceleration keeps 1 to " + std::to_string(max_depth) + " differences, not " +
                                std::to_string(depth));
  delta_f_.resize(static_cast<std::size_t>(depth));
  delta_g_.resize(static_cast<std::size_t>(depth));
  for (int i = 0; i < depth; ++i) {
    QS_CHECK(VecDuplicate(layout, delta_f_[static_cast<std::size_t>(i)].out()));
    QS_CHECK(VecDuplicate(layout, delta_g_[static_cast<std::size_t>(i)].out()));
  }
  QS_CHECK(VecDuplicate(layout, residual_.out()));
  QS_CHECK(VecDuplicate(layout, previous_residual_.out()));
  QS_CHECK(VecDuplicate(layout, previous_g_.out()));
  gram_.assign(static_cast<std::size_t>(depth * depth), 0.0);
  coefficients_.assign(static_cast<std::size_t>(depth), 0.0);
  handles_.assign(static_cast<std::size_t>(depth), nullptr);
}

void AndersonAcceleration::restart() {
  stored_ = 0;
  newest_ = -1;
  have_previous_ = false;
  used_ = 0;
}

void AndersonAcceleration::next(Vec x, Vec g) {
  // f_k = G(x_k) - x_k
  QS_CHECK(VecWAXPY(residual_, -1.0, x, g));
  used_ = 0;
  if (have_previous_) {
    // The newest differences replace the oldest: dF = f_k - f_(k-1), dG = G_k - G_(k-1).
    newest_ = (newest_ + 1) % depth_;
    if (stored_ < depth_) ++stored_;
    const auto slot = static_cast<std::size_t>(newest_);
    QS_CHECK(VecWAXPY(delta_f_[slot], -1.0, previous_residual_, residual_));
    QS_CHECK(VecWAXPY(delta_g_[slot], -1.0, previous_g_, g));
    // The Gram matrix's row and column of the new difference, in one reduction.
    for (int i = 0; i < stored_; ++i) handles_[static_cast<std::size_t>(i)] = delta_f_[static_cast<std::size_t>(i)];
    QS_CHECK(VecMDot(delta_f_[slot], stored_, handles_.data(), coefficients_.data()));
    for (int i = 0; i < stored_; ++i) {
      gram_[static_cast<std::size_t>(newest_ * depth_ + i)] = coefficients_[static_cast<std::size_t>(i)];
      gram_[static_cast<std::size_t>(i * depth_ + newest_)] = coefficients_[static_cast<std::size_t>(i)];
    }
    // gamma = argmin || f_k - dF gamma ||: the normal equations dF^T dF gamma = dF^T f_k.
    QS_CHECK(VecMDot(residual_, stored_, handles_.data(), coefficients_.data()));
    Gram gram(stored_, stored_);
    Coefficients right(stored_);
    for (int i = 0; i < stored_; ++i) {
      right(i) = coefficients_[static_cast<std::size_t>(i)];
      for (int j = 0; j < stored_; ++j) gram(i, j) = gram_[static_cast<std::size_t>(i * depth_ + j)];
    }
    const Eigen::SelfAdjointEigenSolver<Gram> eigen(gram);
    const double largest = eigen.eigenvalues().maxCoeff();
    if (largest > 0.0) {
      Coefficients projected = eigen.eigenvectors().transpose() * right;
      for (int i = 0; i < stored_; ++i) {
        const double lambda = eigen.eigenvalues()(i);
        projected(i) = lambda > relative_eigenvalue_floor * largest ? projected(i) / lambda : 0.0;
      }
      const Coefficients gamma = eigen.eigenvectors() * projected;
      for (int i = 0; i < stored_; ++i) {
        coefficients_[static_cast<std::size_t>(i)] = -gamma(i);
        handles_[static_cast<std::size_t>(i)] = delta_g_[static_cast<std::size_t>(i)];
      }
      // x_(k+1) = G_k - dG gamma
      QS_CHECK(VecMAXPY(g, stored_, coefficients_.data(), handles_.data()));
      used_ = stored_;
    }
  }
  // What the next call differences against: f_k, and G_k as it came in (g is overwritten above,
  // so G_k is rebuilt as x_k + f_k).
  QS_CHECK(VecCopy(residual_, previous_residual_));
  QS_CHECK(VecWAXPY(previous_g_, 1.0, x, residual_));
  have_previous_ = true;
}

}  // namespace quicksand::numerics
