#include "filtersynth/search/search.hpp"

#include "filtersynth/theorem1/conditioning.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace filtersynth::synthesis {
namespace {

nlopt::algorithm algorithm_of(const std::string& name) {
  if (name == "neldermead") return nlopt::LN_NELDERMEAD;
  if (name == "sbplx") return nlopt::LN_SBPLX;
  if (name == "bobyqa") return nlopt::LN_BOBYQA;
  if (name == "cobyla") return nlopt::LN_COBYLA;
  if (name == "direct") return nlopt::GN_DIRECT_L;
  if (name == "crs") return nlopt::GN_CRS2_LM;
  throw std::invalid_argument(
      "search: algorithm must be neldermead, sbplx, bobyqa, cobyla, direct or crs, found '" + name +
      "'");
}

std::string result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval reached";
    case nlopt::FTOL_REACHED:
      return "ftol reached";
    case nlopt::XTOL_REACHED:
      return "xtol reached";
    case nlopt::MAXEVAL_REACHED:
      return "maximum evaluations reached";
    case nlopt::MAXTIME_REACHED:
      return "maximum time reached";
    default:
      return "nlopt code " + std::to_string(int(r));
  }
}

}  // namespace

void SearchOptions::validate() const {
  (void)algorithm_of(algorithm);
  if (!(alpha_min > 0 && alpha_max >= alpha_min && std::isfinite(alpha_max)))
    throw std::invalid_argument("search: 0 < alpha_min <= alpha_max (finite) expected");
  if (!(lambda_min > 0 && lambda_max >= lambda_min && std::isfinite(lambda_max)))
    throw std::invalid_argument("search: 0 < lambda_min <= lambda_max (finite) expected");
  if (max_evaluations < 1) throw std::invalid_argument("search: max_evaluations >= 1 expected");
  if (!search_alpha && !search_lambdas)
    throw std::invalid_argument("search: nothing to search (alpha and lambdas both fixed)");
}

SearchResult search_design(const AugmentedSystem& sys, const DesignOptions& base,
                           const SearchOptions& so, const SdpSolver& solver) {
  so.validate();
  base.validate();
  SearchResult res;
  res.algorithm = so.algorithm;
  // Coordinates: log10 alpha, log10 lambda1 [, log10 lambda2].
  std::vector<double> lo, hi, x;
  auto clamp_log = [](double v, double a, double b) { return std::log10(std::clamp(v, a, b)); };
  if (so.search_alpha) {
    lo.push_back(std::log10(so.alpha_min)), hi.push_back(std::log10(so.alpha_max));
    x.push_back(clamp_log(base.alpha, so.alpha_min, so.alpha_max));
  }
  const int nl = so.search_lambdas ? (so.equal_lambdas ? 1 : 2) : 0;
  for (int i = 0; i < nl; ++i) {
    lo.push_back(std::log10(so.lambda_min)), hi.push_back(std::log10(so.lambda_max));
    x.push_back(clamp_log(i == 0 ? base.lambda1 : base.lambda2, so.lambda_min, so.lambda_max));
  }
  double worst_usable = -std::numeric_limits<double>::infinity(),
         best = std::numeric_limits<double>::infinity();
  Vector last_usable;
  auto decode = [&](const std::vector<double>& u, DesignOptions* o) {
    size_t k = 0;
    if (so.search_alpha) o->alpha = std::pow(10.0, u[k++]);
    if (nl >= 1) o->lambda1 = o->lambda2 = std::pow(10.0, u[k++]);
    if (nl == 2) o->lambda2 = std::pow(10.0, u[k++]);
  };
  auto f = [&](const std::vector<double>& u) {
    DesignOptions o = base;
    o.condition_p1 = false;  // only the best design is reconditioned, once, at the end
    decode(u, &o);
    const bool warm = so.warm_start && last_usable.size() > 0;
    const Design d = synthesize(sys, o, solver, warm ? last_usable : Vector());
    SearchEvaluation e{o.alpha,       o.lambda1,   o.lambda2, to_string(d.status),
                       d.is_usable(), d.objective, d.seconds, d.iterations,
                       warm};
    res.log.push_back(e);
    if (e.usable) last_usable = d.interior_point;
    if (!e.usable || !(d.objective > 0)) {
      // Penalty above every usable value (in log10 units), growing with the distance from the
      // box centre so that a simplex made only of infeasible points still has a direction.
      double dist = 0.0;
      for (size_t i = 0; i < u.size(); ++i) dist += std::abs(u[i] - 0.5 * (lo[i] + hi[i]));
      return (std::isfinite(worst_usable) ? worst_usable : 0.0) + 10.0 + dist;
    }
    const double v = std::log10(d.objective);
    worst_usable = std::max(worst_usable, v);
    if (v < best) {
      best = v, res.found = true, res.best = d;
      res.alpha = o.alpha, res.lambda1 = o.lambda1, res.lambda2 = o.lambda2;
    }
    return v;
  };
  nlopt::opt opt(algorithm_of(so.algorithm), unsigned(x.size()));
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_maxeval(so.max_evaluations);
  opt.set_xtol_abs(so.xtol_log10);
  struct Thunk {
    decltype(f)* fn;
  } thunk{&f};
  opt.set_min_objective(
      [](const std::vector<double>& u, std::vector<double>& grad, void* data) -> double {
        (void)grad;  // derivative-free algorithms only
        return (*static_cast<Thunk*>(data)->fn)(u);
      },
      &thunk);
  if (so.algorithm == "neldermead" || so.algorithm == "sbplx") {
    std::vector<double> step(x.size());
    for (size_t i = 0; i < x.size(); ++i) step[i] = 0.25 * (hi[i] - lo[i]);
    opt.set_initial_step(step);
  }
  double fx = 0.0;
  try {
    res.stop_reason = result_name(opt.optimize(x, fx));
  } catch (const nlopt::roundoff_limited&) {
    res.stop_reason = "roundoff limited";
  } catch (const std::runtime_error& e) {
    res.stop_reason = std::string("nlopt failure: ") + e.what();
  }
  if (res.found && base.condition_p1) {
    DesignOptions o = base;
    o.alpha = res.alpha, o.lambda1 = res.lambda1, o.lambda2 = res.lambda2;
    res.best = condition_p1(sys, o, solver, res.best);
  }
  return res;
}

}  // namespace filtersynth::synthesis
