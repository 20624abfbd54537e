// ns per step of the generated INS filter (nav::InsAdftFilter, float and double), the runtime ADFT
// filter and the UKF, on the same simulated measurements (Table 1's gyro fault, 100 Hz), measured
// in one run with Google Benchmark; prints the ratios at the end.
// Peers: filtersynth::filters::AdftFilter built from the same result JSON, with the native C++
// nonlinearities models::ins_g, ins_h (as ins_alignment runs it); filtersynth::filters::Ukf with
// the paper's model (examples::paper_ukf_model), 8 states.
// Goals (issue #5): generated<double> at most 50 ns per step, and at least 20 times faster than
// the UKF step.
#include "nav/InsAdftFilter.hpp"

#include "filtersynth/io/result_json.hpp"
#include "ins_experiment.hpp"

#include "filtersynth/filters/adft_filter.hpp"
#include "filtersynth/filters/ukf.hpp"
#include "filtersynth/models/earth.hpp"
#include "filtersynth/models/ins_error_model.hpp"
#include "filtersynth/models/ins_simulator.hpp"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>

namespace {

using namespace filtersynth;

struct Data {
  std::vector<Eigen::Vector3d> y;
  double dt = 0.0;
  io::FilterData fd;
};

const Data& data() {
  static const Data d = [] {
    Data out;
    models::InsSimConfig c;
    c.seed = 1000;
    const double g = models::normal_gravity(c.latitude_deg * models::kDeg);
    c.faults = examples::paper_scenarios(g).front().faults;  // gyro_z
    const models::InsRecord rec = models::simulate_ins(c);
    out.y = rec.y, out.dt = rec.dt;
    out.fd = io::filter_data_from_result(
        io::read_json_file(std::string(FS_GENERATED_DIR) + "/ins_result.json"));
    return out;
  }();
  return d;
}

template <typename Scalar>
void generated(benchmark::State& state) {
  const Data& d = data();
  std::vector<std::array<Scalar, 3>> ys;
  for (const auto& y : d.y) ys.push_back({Scalar(y[0]), Scalar(y[1]), Scalar(y[2])});
  nav::InsAdftFilter<Scalar> f;
  const Scalar dt = Scalar(d.dt);
  size_t k = 0;
  for (auto _ : state) {
    f.step(ys[k], dt);
    benchmark::DoNotOptimize(f);
    if (++k == ys.size()) k = 0;
  }
}

// The runtime estimators' loop (a template: no virtual call is added to the peers' step).
template <typename Filter>
void run_estimator(benchmark::State& state, Filter& f) {
  const Data& d = data();
  std::vector<Eigen::VectorXd> ys(d.y.begin(), d.y.end());
  size_t k = 0;
  for (auto _ : state) {
    f.step(ys[k], d.dt);
    benchmark::DoNotOptimize(f.state().data());
    if (++k == ys.size()) k = 0;
  }
}

void runtime_adft(benchmark::State& state) {
  const Data& d = data();
  filters::AdftFilter f(
      d.fd.plant, d.fd.Lbar,
      [](const Eigen::VectorXd& x) { return Eigen::VectorXd(models::ins_g(x.head<3>())); },
      [](const Eigen::VectorXd& x) { return Eigen::VectorXd(models::ins_h(x.head<3>())); });
  run_estimator(state, f);
}

void ukf(benchmark::State& state) {
  models::InsModelConfig m;
  filters::Ukf f(examples::paper_ukf_model(m));
  run_estimator(state, f);
}

class Collector : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> ns;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (r.run_type == Run::RT_Iteration) ns[r.benchmark_name()] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::RegisterBenchmark("generated<double>", generated<double>)
      ->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("generated<float>", generated<float>)->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("runtime_adft", runtime_adft)->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("ukf", ukf)->Unit(benchmark::kNanosecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  Collector c;
  benchmark::RunSpecifiedBenchmarks(&c);
  benchmark::Shutdown();
  auto get = [&](const char* n) { return c.ns.count(n) ? c.ns.at(n) : -1.0; };
  const double gd = get("generated<double>"), gf = get("generated<float>"),
               rt = get("runtime_adft"), uk = get("ukf");
  if (gd <= 0 || rt <= 0 || uk <= 0) return 0;  // a filtered run
  std::printf("\nINS filter step (9 states, 3 outputs, 100 Hz), ns per step, same run:\n");
  std::printf(
      "  generated<double> %8.1f   generated<float> %8.1f   runtime ADFT %8.1f   UKF %8.1f\n", gd,
      gf, rt, uk);
  std::printf("  runtime ADFT / generated<double> = %.1f\n", rt / gd);
  std::printf("  UKF / generated<double>          = %.1f  (goal >= 20: %s)\n", uk / gd,
              uk / gd >= 20 ? "met" : "NOT met");
  std::printf("  generated<double> <= 50 ns        : %s\n", gd <= 50 ? "met" : "NOT met");
  return 0;
}
