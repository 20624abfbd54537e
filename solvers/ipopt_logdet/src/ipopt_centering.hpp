#pragma once
// One centering step of the barrier method, solved by Ipopt (internal):
//   minimise f(x) = t c'x + phi(x),  phi = -sum_j log det(-F_j(x)),
// an unconstrained smooth convex problem; Ipopt's Newton iterations use the exact gradient and
// Hessian of LogDetBarrier, and a point outside the domain makes eval_f fail, which Ipopt's line
// search answers by cutting the step back. Ipopt types stay inside ipopt_centering.cpp.

#include "barrier.hpp"

#include <functional>
#include <memory>
#include <string>

namespace filtersynth::synthesis::internal {

struct CenteringResult {
  Eigen::VectorXd x;         ///< Last accepted iterate (always inside the domain).
  int iterations = 0;        ///< Ipopt iterations.
  bool converged = false;    ///< Ipopt met its tolerance (or could not improve further).
  bool stopped = false;      ///< The stop predicate fired.
  bool failed = false;       ///< Ipopt failed (evaluation, step computation, ...).
  std::string ipopt_status;  ///< Ipopt's return code as text.
};

class IpoptCentering {
 public:
  /// @param verbosity 2 or more lets Ipopt print its iteration log.
  IpoptCentering(LogDetBarrier& barrier, int verbosity);
  ~IpoptCentering();
  IpoptCentering(const IpoptCentering&) = delete;
  IpoptCentering& operator=(const IpoptCentering&) = delete;

  /// Minimises t c'x + phi(x) from the strictly feasible x0. `stop` is asked at every accepted
  /// iterate; returning true ends the centering early (CenteringResult::stopped). Ipopt works on
  /// the variables x_scaling .* x (x_scaling > 0, e.g. sqrt(diag(Hessian)) at x0), so that its
  /// Newton systems and its gradient tolerance `tol` see a unit-diagonal Hessian.
  CenteringResult run(const Eigen::VectorXd& c, double t, const Eigen::VectorXd& x0,
                      const Eigen::VectorXd& x_scaling, double tol, int max_iter,
                      double max_seconds, const std::function<bool(const Eigen::VectorXd&)>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace filtersynth::synthesis::internal
