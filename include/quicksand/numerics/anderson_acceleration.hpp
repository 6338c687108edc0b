#pragma once
// Anderson acceleration of a fixed-point iteration x <- G(x) (Anderson 1965, J. ACM 12:547;
// Walker & Ni 2011, SIAM J. Numer. Anal. 49:1715, "Anderson acceleration for fixed-point
// iterations", their Algorithm AA with mixing 1). With the residual f(x) = G(x) - x and the
// differences of the last m iterates, dF_i = f_(i+1) - f_i and dG_i = G(x_(i+1)) - G(x_i):
//
//     gamma   = argmin || f_k - sum_i gamma_i dF_i ||_2
//     x_(k+1) = G(x_k) - sum_i gamma_i dG_i
//
// the combination of recent G values whose linearised residual is least. On a linear contraction
// it is GMRES on (I - G) (Walker & Ni, section 4), so a segregated sweep whose error shrinks
// slowly along a few smooth modes (a packed bed's stiff, viscous solids) converges in a few
// iterations. The combination's weights sum to one, so every affine constraint that each G value
// satisfies (fixed boundary values, eps_f = 1 - sum eps_s) the combination satisfies too.
//
// The vectors are of one layout (made once, reused: nothing is allocated per iteration), and the
// caller scales their blocks so that the least-squares norm weighs them alike.
#include <vector>

#include "quicksand/petsc.hpp"

namespace quicksand::numerics {

class AndersonAcceleration {
 public:
  // `layout`: a vector of the iterate's layout; `depth`: the differences kept (m >= 1).
  AndersonAcceleration(Vec layout, int depth);

  // Forget the history (a new time step, or an iterate that was not accepted).
  void restart();
  // `x` the iterate G was applied to, `g` = G(x) on entry; on return `g` holds the next iterate.
  // The first call after a restart leaves g as it is (plain fixed-point step).
  void next(Vec x, Vec g);
  // The differences used by the last `next` (0: it was a plain step).
  int used() const { return used_; }

 private:
  int depth_;
  std::vector<OwnedVec> delta_f_, delta_g_;  // a ring of the last `depth_` differences
  std::vector<double> gram_;                 // depth_ x depth_: <dF_i, dF_j>, row-major
  std::vector<double> coefficients_;         // gamma, and scratch for the dot products
  std::vector<Vec> handles_;                 // the ring's vectors, as VecMDot and VecMAXPY take them
  OwnedVec residual_, previous_residual_, previous_g_;
  int stored_ = 0;   // differences in the ring
  int newest_ = -1;  // slot of the latest difference
  bool have_previous_ = false;
  int used_ = 0;
};

}  // namespace quicksand::numerics
