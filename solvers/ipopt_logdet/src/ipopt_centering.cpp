#include "ipopt_centering.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <algorithm>

// OpenBLAS, when it is the system BLAS under MUMPS, runs its own thread pool whose idle threads
// spin in sched_yield: on random_sdp_200_60 (2 cores) they took 28 % of the solve. The fronts MUMPS
// factorises here are one dense Hessian, too small to share; the pool is set to one thread for
// the life of a centering object and restored after. Weak: absent with other BLAS libraries.
extern "C" {
void openblas_set_num_threads(int) __attribute__((weak));
int openblas_get_num_threads() __attribute__((weak));
}

namespace filtersynth::synthesis::internal {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class CenteringNlp final : public Ipopt::TNLP {
 public:
  CenteringNlp(LogDetBarrier& barrier, const Eigen::VectorXd& c, double t,
               const Eigen::VectorXd& x0, const Eigen::VectorXd& x_scaling,
               const std::function<bool(const Eigen::VectorXd&)>& stop)
      : barrier_(barrier), c_(c), t_(t), x_(x0), best_(x0), scaling_(x_scaling), stop_(stop) {}

  bool get_scaling_parameters(Number& obj_scaling, bool& use_x_scaling, Index n, Number* x_scaling,
                              bool& use_g_scaling, Index, Number*) override {
    obj_scaling = 1.0;
    use_x_scaling = scaling_.size() == n;
    if (use_x_scaling) std::copy(scaling_.data(), scaling_.data() + n, x_scaling);
    use_g_scaling = false;
    return true;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& style) override {
    n = Index(c_.size());
    m = 0;
    nnz_jac_g = 0;
    nnz_h_lag = n * (n + 1) / 2;
    style = TNLP::C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number*, Number*) override {
    std::fill(x_l, x_l + n, -1e20);
    std::fill(x_u, x_u + n, 1e20);
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    std::copy(x_.data(), x_.data() + n, x);
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    Eigen::Map<const Eigen::VectorXd> xv(x, n);
    double phi = 0.0;
    if (!barrier_.value(xv, &phi)) return false;
    f = t_ * c_.dot(xv) + phi;
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    const Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(x, n);
    Eigen::VectorXd grad;
    if (!barrier_.derivatives(xv, &grad, nullptr)) return false;
    Eigen::Map<Eigen::VectorXd>(g, n) = t_ * c_ + grad;
    // Ipopt asks for the gradient at accepted iterates: remember them, and ask the predicate.
    best_ = xv;
    if (stop_ && stop_(xv)) stop_requested_ = true;
    return true;
  }
  bool eval_g(Index, const Number*, bool, Index, Number*) override { return true; }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index*, Index*, Number*) override {
    return true;
  }
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* iRow, Index* jCol, Number* values) override {
    if (!values) {
      Index k = 0;
      for (Index i = 0; i < n; ++i)
        for (Index j = 0; j <= i; ++j, ++k) {
          iRow[k] = i;
          jCol[k] = j;
        }
      return true;
    }
    const Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(x, n);
    Eigen::VectorXd grad;
    if (!barrier_.derivatives(xv, &grad, &H_)) return false;
    Index k = 0;
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j <= i; ++j) values[k++] = obj_factor * H_(i, j);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    // Ipopt's final x is an accepted iterate except after a failure; only a point where the
    // barrier is defined may be returned.
    const Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(x, n);
    double phi = 0.0;
    x_ = barrier_.value(xv, &phi) ? xv : best_;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    return !stop_requested_;
  }

  const Eigen::VectorXd& x() const { return x_; }
  int iterations() const { return iterations_; }
  bool stop_requested() const { return stop_requested_; }

 private:
  LogDetBarrier& barrier_;
  const Eigen::VectorXd& c_;
  double t_;
  Eigen::VectorXd x_, best_;
  const Eigen::VectorXd& scaling_;
  const std::function<bool(const Eigen::VectorXd&)>& stop_;
  Eigen::MatrixXd H_;
  int iterations_ = 0;
  bool stop_requested_ = false;
};

std::string status_text(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    default:
      return "Ipopt status " + std::to_string(int(s));
  }
}

}  // namespace

struct IpoptCentering::Impl {
  LogDetBarrier& barrier;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  int blas_threads = 0;  // OpenBLAS's thread count before, 0 if not OpenBLAS
};

IpoptCentering::IpoptCentering(LogDetBarrier& barrier, int verbosity)
    : impl_(new Impl{barrier, IpoptApplicationFactory()}) {
  if (openblas_set_num_threads && openblas_get_num_threads) {
    impl_->blas_threads = openblas_get_num_threads();
    openblas_set_num_threads(1);
  }
  auto& o = *impl_->app->Options();
  o.SetIntegerValue("print_level", verbosity >= 2 ? 5 : 0);
  o.SetStringValue("sb", "yes");
  o.SetStringValue("nlp_scaling_method", "user-scaling");  // x_scaling from the caller, see run()
  o.SetStringValue("hessian_approximation", "exact");
  o.SetStringValue("linear_solver", "mumps");
  // The Newton matrix is the dense barrier Hessian, already unit-diagonal in the variables Ipopt
  // sees (user-scaling, see run()): MUMPS's own scalings only cost time (its symmetric scaling was
  // 16 % of thm1_n16 in sdp_benchmark).
  o.SetIntegerValue("mumps_scaling", 0);
  o.SetIntegerValue("mumps_permuting_scaling", 0);
  o.SetNumericValue("acceptable_tol", 1e300);     // never stop on the "acceptable" test...
  o.SetIntegerValue("acceptable_iter", 1000000);  // ...only on tol or the iteration limit
  impl_->app->Initialize();
}

IpoptCentering::~IpoptCentering() {
  if (impl_->blas_threads > 0) openblas_set_num_threads(impl_->blas_threads);
}

CenteringResult IpoptCentering::run(const Eigen::VectorXd& c, double t, const Eigen::VectorXd& x0,
                                    const Eigen::VectorXd& x_scaling, double tol, int max_iter,
                                    double max_seconds,
                                    const std::function<bool(const Eigen::VectorXd&)>& stop) {
  auto& o = *impl_->app->Options();
  o.SetNumericValue("tol", tol);
  o.SetNumericValue("dual_inf_tol", 1e300);
  o.SetIntegerValue("max_iter", max_iter);
  o.SetNumericValue("max_cpu_time", std::max(max_seconds, 1e-3));
  Ipopt::SmartPtr<CenteringNlp> nlp = new CenteringNlp(impl_->barrier, c, t, x0, x_scaling, stop);
  const Ipopt::ApplicationReturnStatus s = impl_->app->OptimizeTNLP(Ipopt::GetRawPtr(nlp));
  CenteringResult r;
  r.x = nlp->x();
  r.iterations = nlp->iterations();
  r.ipopt_status = status_text(s);
  r.stopped = nlp->stop_requested();
  r.converged = s == Ipopt::Solve_Succeeded || s == Ipopt::Solved_To_Acceptable_Level ||
                s == Ipopt::Search_Direction_Becomes_Too_Small;
  r.failed = !r.converged && !r.stopped && s != Ipopt::Maximum_Iterations_Exceeded &&
             s != Ipopt::Maximum_CpuTime_Exceeded;
  return r;
}

}  // namespace filtersynth::synthesis::internal
