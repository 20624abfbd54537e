// ins_alignment: the INS fine-alignment experiment of Section 4, end to end.
// Usage: ins_alignment --out DIR [--seeds N] [--duration S] [--rate HZ]
// Writes DIR/tables.md, DIR/tables.json, DIR/curves_<scenario>.csv and DIR/<scenario>.png.

#include "fault_limit.hpp"
#include "ins_experiment.hpp"

#include "filtersynth/io/problem_file.hpp"

#include "atomic_file.hpp"
#include "filtersynth/models/earth.hpp"
#include "filtersynth/solvers/ipopt_logdet_solver.hpp"
#include "filtersynth/theorem1/design.hpp"
#include "gnuplot.hpp"

#include "filtersynth/io/result_json.hpp"

#include <CLI/CLI.hpp>
#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

using namespace filtersynth;
using nlohmann::json;

namespace {

// Tables 2-5 of the paper (1e-5 rad): ADFT x, y, azimuth, UKF x, y, azimuth.
const std::map<std::string, std::array<double, 6>> kPaper = {
    {"gyro_z", {2.04567, 2.11038, 5.77020, 2.87675, 2.62836, 29.2468}},
    {"accel_x", {6.28524, 2.29582, 13.8386, 16.3337, 3.40254, 28.3640}},
    {"accel_y", {3.51955, 14.7711, 8.80387, 8.21254, 53.8093, 29.6776}},
    {"accel_z", {2.04612, 2.11129, 5.77145, 6.06999, 2.64613, 28.7699}},
};

json arr(const std::array<double, 3>& a) {
  return json::array({a[0], a[1], a[2]});
}

struct Accum {
  std::vector<examples::ErrorStats> runs;
  // Monte Carlo mean and spread (sample std over seeds) of each entry.
  std::array<double, 3> mean_of(std::array<double, 3> examples::ErrorStats::*f) const {
    std::array<double, 3> m{};
    for (const auto& r : runs)
      for (int i = 0; i < 3; ++i) m[size_t(i)] += (r.*f)[size_t(i)] / double(runs.size());
    return m;
  }
  std::array<double, 3> spread_of(std::array<double, 3> examples::ErrorStats::*f) const {
    const auto m = mean_of(f);
    std::array<double, 3> s{};
    if (runs.size() < 2) return s;
    for (const auto& r : runs)
      for (int i = 0; i < 3; ++i)
        s[size_t(i)] += std::pow((r.*f)[size_t(i)] - m[size_t(i)], 2) / double(runs.size() - 1);
    for (auto& v : s) v = std::sqrt(v);
    return s;
  }
};

// Figures 2-5 style: the three angle errors of both filters (seed 0), via gnuplot into a
// temporary file renamed into place.
void plot_scenario(const std::string& csv, const std::string& png, const std::string& title) {
  const std::string tmp = png + ".tmp";
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,900 noenhanced\nset output '" << tmp
     << "'\nset datafile separator ','\n"
     << "set multiplot layout 3,1 title 'estimation error, " << title
     << " (1e-5 rad; fault 150-300 s)'\nset grid\n"
     << "set key top right\nset xlabel 't (s)'\n";
  const char* names[] = {"level x (phi_N)", "level y (phi_E)", "azimuth (phi_D)"};
  for (int i = 0; i < 3; ++i) {
    gp << "set ylabel '" << names[i] << "'\n";
    if (i == 2) gp << "set yrange [-3000:3000]\n";
    gp << "plot '" << csv << "' every ::1 using 1:($" << (i + 2)
       << "*1e5) with lines lw 2 title 'ADFT', '' every ::1 using 1:($" << (i + 5)
       << "*1e5) with lines dt 4 lw 2 title 'UKF'\n";
  }
  gp << "unset multiplot\n";
  cli::plot_with_gnuplot(gp.str(), tmp, png);
}

// Over [t0, t1] of one run: the mean of filter state `idx`, the mean squared azimuth error and
// the mean east gyro drift in the model's sign (eps = -dw^n, docs/ins.md; body axes = NED).
struct WindowStats {
  double state_mean = 0.0, azimuth_ms = 0.0, eps_east = 0.0;
};
WindowStats window_stats(filters::Estimator& f, const models::InsRecord& rec, int idx, double t0,
                         double t1) {
  f.reset(Eigen::VectorXd::Zero(f.num_states()));
  WindowStats w;
  long n = 0;
  for (size_t k = 0; k < rec.t.size(); ++k) {
    f.step(rec.y[k], rec.dt);
    if (rec.t[k] < t0 || rec.t[k] > t1) continue;
    const double e = rec.phi[k][2] - f.state()[2];
    w.state_mean += f.state()[idx], w.azimuth_ms += e * e, w.eps_east -= rec.gyro_error[k][1], ++n;
  }
  if (n) w.state_mean /= double(n), w.azimuth_ms /= double(n), w.eps_east /= double(n);
  return w;
}

// The command line: --out DIR, Monte Carlo seeds, simulated duration, IMU rate, problem file.
struct Options {
  std::string out;
  int seeds = 20;
  double duration = 300.0, rate = 100.0;
  std::string problem = FILTERSYNTH_INS_PROBLEM;
};

// The closed-loop error poles eig(Abar - L Cbar) of a gain, as [re, im] pairs.
json poles_json(const synthesis::AugmentedSystem& sys, const Eigen::MatrixXd& L) {
  const Eigen::VectorXcd ev =
      Eigen::EigenSolver<Eigen::MatrixXd>(sys.Abar - L * sys.Cbar, false).eigenvalues();
  json a = json::array();
  for (auto e : ev) a.push_back({e.real(), e.imag()});
  return a;
}

// Which sensor errors the gain estimates (issue 12 item 4, "not left open-loop"): the states
// whose gain row is non-zero (above 1e-12 of the largest row; the solver leaves exact zeros of
// order 1e-26 on rows it does not use), and the modes: every open-loop Gauss-Markov rate (the
// diagonal of W) is matched to its nearest unmatched closed-loop pole; a rate with a pole within
// 1 % of it is left open-loop. A drift that only enters through an observable sum with the fault
// state (eps_D) has a gain row but keeps its pole: the unobservable difference stays at -1/3600.
json sensor_modes_json(const synthesis::AugmentedSystem& sys, const Eigen::MatrixXd& L) {
  static const char* kNames[] = {"eps_N", "eps_E", "eps_D", "nabla_N", "nabla_E"};
  json states = json::array();
  const double big = L.rowwise().norm().maxCoeff();
  for (int i = 0; i < sys.nw; ++i)
    if (L.row(sys.nx + i).norm() > 1e-12 * big)
      states.push_back(i < 5 ? std::string(kNames[i]) : std::to_string(i));
  const Eigen::VectorXcd ev =
      Eigen::EigenSolver<Eigen::MatrixXd>(sys.Abar - L * sys.Cbar, false).eigenvalues();
  std::vector<bool> used(size_t(ev.size()), false);
  json open_loop = json::array();
  int left = 0;
  for (int i = sys.nx; i < sys.nx + sys.nw; ++i) {
    const double w = sys.Abar(i, i);
    Eigen::Index best = -1;
    for (Eigen::Index k = 0; k < ev.size(); ++k)
      if (!used[size_t(k)] && (best < 0 || std::abs(ev[k] - w) < std::abs(ev[best] - w))) best = k;
    const bool stays = best >= 0 && std::abs(ev[best] - w) <= 0.01 * std::abs(w);
    if (stays) used[size_t(best)] = true, ++left;
    open_loop.push_back({{"rate", w}, {"left_open_loop", stays}});
  }
  return {{"modes", sys.nw},
          {"left_open_loop", left},
          {"estimated", sys.nw - left},
          {"per_mode", open_loop},
          {"states_with_gain", states}};
}

json theorem1_json(const synthesis::Design& thm1) {
  return {{"status", synthesis::to_string(thm1.status)},
          {"message", thm1.message},
          {"seconds", thm1.seconds},
          {"feasible_point", thm1.feasible},
          {"certificates_passed", thm1.certificates.passed},
          {"gamma", thm1.gamma},
          {"cost_bound", thm1.certificates.cost_bound},
          {"j2", thm1.certificates.j2},
          {"hinf_squared", thm1.certificates.hinf_squared},
          {"slowest_pole", thm1.certificates.slowest_pole},
          {"settling_time_5pct", thm1.certificates.settling_time},
          {"lmi_max_eigenvalue_jacobi_scaled", thm1.certificates.lmi_max_eigenvalue}};
}

json shipped_json(const std::string& problem, const synthesis::Design& tuned) {
  return {{"path", problem},
          {"status", synthesis::to_string(tuned.status)},
          {"usable", tuned.is_usable()},
          {"h2_squared", tuned.certificates.h2.squared},
          {"h2_bound_trace_Z", tuned.h2_bound},
          {"gamma", tuned.gamma},
          {"slowest_pole", tuned.certificates.slowest_pole},
          {"observability_notes", tuned.observability.notes}};
}

// Writes a usable design's result JSON to `path` and reads the runtime filter back from it, as a
// deployment would.
io::FilterData filter_from_result(const nlohmann::json& result, const std::string& path) {
  cli::write_file_atomically(path, result.dump(2) + "\n");
  return io::filter_data_from_result(nlohmann::json::parse(result.dump()));
}

// The gains of the experiment and the "design" member of tables.json that records them.
struct Gains {
  synthesis::Plant plant;              // the INS model with the gyro-down fault channel
  synthesis::Design thm1;              // Theorem 1 on the paper's problem (paper_design_options)
  Eigen::MatrixXd standin;             // the Kalman stand-in gain, on `plant`
  Eigen::MatrixXd gain, literal_gain;  // the gain used, and the paper-literal one
  synthesis::Plant adft_plant, literal_plant;  // the plants their filters run on
  std::string gain_source, literal_source;
  json design;
};

// The gain: Theorem 1 first (paper's alpha, lambda; H-infinity preset; min gamma, physical
// units); if it does not solve, the Kalman stand-in, labelled as such. The shipped design (issue
// 12: the problem file's H2 channel and regions) replaces it when usable; the paper-literal one
// stays beside it as adft_paper_literal. The printed gain is recorded with its closed-loop poles
// (it is unstable in this model: see tables.md).
Gains design_gains(const Options& opt, const models::InsModelConfig& mcfg) {
  Gains g;
  g.plant = models::ins_plant(mcfg);
  const synthesis::AugmentedSystem sys = synthesis::augment(g.plant);
  g.design["paper_gain"] = {{"Lbar", io::to_json(examples::paper_gain())},
                            {"poles", poles_json(sys, examples::paper_gain())}};
  const synthesis::DesignOptions dopt = examples::paper_design_options();
  synthesis::IpoptLogDetSolver::Options sopt;
  sopt.time_limit = 100;
  g.thm1 = synthesis::synthesize(sys, dopt, synthesis::IpoptLogDetSolver(sopt));
  g.design["theorem1"] = theorem1_json(g.thm1);
  const synthesis::ProblemFile pf = synthesis::read_problem_file(opt.problem);
  const synthesis::AugmentedSystem psys = synthesis::augment(pf.plant);
  const synthesis::Design tuned =
      synthesis::synthesize(psys, pf.options, synthesis::IpoptLogDetSolver(sopt));
  g.design["problem_file"] = shipped_json(opt.problem, tuned);
  int standin_iterations = 0;
  g.standin = examples::kalman_standin_gain(g.plant, 1.0 / opt.rate, examples::kStandinAngleDensity,
                                            std::pow(1.0 * models::kDegPerHour, 2) / 30.0,
                                            &standin_iterations);
  g.design["kalman_standin"] = {{"iterations", standin_iterations},
                                {"Lbar", io::to_json(g.standin)},
                                {"poles", poles_json(sys, g.standin)}};
  g.adft_plant = g.plant, g.gain = g.standin, g.gain_source = "kalman-standin";
  if (g.thm1.is_usable()) {
    const io::FilterData fd = filter_from_result(
        io::design_to_json(g.thm1, sys, dopt, "examples::paper_design_options()", ""),
        opt.out + "/design.json");
    g.adft_plant = fd.plant, g.gain = fd.Lbar, g.gain_source = "theorem1";
  }
  g.literal_gain = g.gain, g.literal_plant = g.adft_plant, g.literal_source = g.gain_source;
  if (tuned.is_usable()) {
    const io::FilterData fd =
        filter_from_result(io::design_to_json(tuned, psys, pf.options, pf.path, pf.sha256),
                           opt.out + "/design_shipped.json");
    g.adft_plant = fd.plant, g.gain = fd.Lbar, g.gain_source = "theorem1+h2 (" + opt.problem + ")";
  }
  g.design["used"] = {{"source", g.gain_source},
                      {"Lbar", io::to_json(g.gain)},
                      {"poles", poles_json(sys, g.gain)},
                      {"fault_channel", "eps_D (gyro down)"},
                      {"sensor_error_modes", sensor_modes_json(sys, g.gain)}};
  if (sys.X0)
    g.design["used"]["settling_time_5pct"] =
        synthesis::settling_time(sys.Abar - g.gain * sys.Cbar, *sys.X0, {0, 1, 2}, 0.05, 1800.0);
  return g;
}

// The head of tables.md: which gain is used, Theorem 1's outcome, the printed gain's pole.
void write_md_header(const Gains& g, int seeds, std::ostringstream& md) {
  const synthesis::Design& thm1 = g.thm1;
  md << "# INS fine alignment: ADFT filter vs UKF\n\n";
  md << "ADFT gain used: **" << g.gain_source
     << "**. Theorem 1 (alpha 20, lambda 0.013211, hinf preset, objective min X(0)'P1 X(0), "
     << "units rad / 0.05 deg/h / 50 ug / 1 deg/h): status " << synthesis::to_string(thm1.status)
     << (thm1.feasible ? ", strictly feasible point of LMI (29) (independently re-checked)" : "")
     << (thm1.certificates.passed ? ", all certificates passed" : "") << ". gamma = " << thm1.gamma
     << ", J2 = " << thm1.certificates.j2 << " <= X(0)'P1X(0) = " << thm1.certificates.cost_bound
     << ".\n";
  double mx = -1e300;
  for (const auto& e : g.design["paper_gain"]["poles"]) mx = std::max(mx, e[0].get<double>());
  md << "The gain printed in Section 4 gives a closed-loop error pole at Re = " << mx
     << " 1/s in this model (unstable), so it cannot stand in.\n";
  // "null" when the model has no X(0) (no settling time is recorded then).
  const json& used = g.design["used"];
  md << "Settling of the angle part of the linear error system to 5 % from X(0): "
     << (used.contains("settling_time_5pct") ? used["settling_time_5pct"].dump() : "null")
     << " s (-1: not within 1800 s).\n\n";
  md << "Filters: ADFT = the shipped design (" << g.gain_source
     << "); UKF (paper tuning) = Section 4's UKF; UKF (tuned to the simulator) = the same model "
        "with the simulator's P0 and process noise on the Markov states "
        "(examples::tuned_ukf_model); ADFT (Kalman stand-in gain) = the steady-state Kalman gain "
        "of the linear model; ADFT (paper-literal design) = Theorem 1 as the paper poses it.\n\n";
  md << "STD / mean / RMS of the estimation error after the 30th second, in 1e-5 rad, Monte "
        "Carlo mean over "
     << seeds << " seeds (+- the spread over seeds). Paper: Tables 2-5.\n\n";
}

// The filters of the experiment, built afresh for every run.
struct FilterModels {
  filters::UkfModel ukf, ukf_tuned;  // the paper's tuning, and tuned to the simulator (item 5)
  filters::StateFunction g, h;       // the INS nonlinearities of the angle states
};

// What the Monte Carlo runs of one scenario gather: error statistics of the five filters (the
// ADFT with the used gain, the two UKFs, the ADFT with the stand-in and with the paper-literal
// gain), the fault estimate and azimuth figures (means over seeds), seed 0's curves, per-seed
// entries.
struct ScenarioRuns {
  Accum adft, ukf, ukf_tuned, standin, literal;
  double fault_sum = 0.0, az_ms = 0.0, static_ms = 0.0;
  std::vector<double> fault_per_seed;  // the fault estimate of each seed (gyro_z), rad/s
  examples::Curve c_adft, c_ukf;
  json per_seed_adft = json::array(), per_seed_ukf = json::array(), per_seed_std = json::array(),
       per_seed_ukf_tuned = json::array();
};

json seed_json(std::uint64_t seed, const examples::ErrorStats& e) {
  return {{"seed", seed}, {"std", arr(e.std)}, {"mean", arr(e.mean)}, {"rms", arr(e.rms)}};
}

// A UKF's per-seed entry: its statistics and its health (Cholesky repairs).
json ukf_seed_json(std::uint64_t seed, const examples::ErrorStats& e, const filters::Ukf& ukf) {
  json u = seed_json(seed, e);
  u["healthy"] = ukf.healthy(), u["cholesky_repairs"] = ukf.cholesky_repairs();
  return u;
}

// One seed of one scenario: the five filters on the same simulated record.
void run_seed(const examples::Scenario& sc, const Options& opt, const Gains& gains,
              const FilterModels& fm, int s, models::InsSimConfig scfg, ScenarioRuns* r) {
  scfg.faults = sc.faults;
  scfg.seed = std::uint64_t(1000 + s);
  const models::InsRecord rec = models::simulate_ins(scfg);
  filters::AdftFilter adft(gains.adft_plant, gains.gain, fm.g, fm.h),
      adft_std(gains.plant, gains.standin, fm.g, fm.h);
  filters::Ukf ukf(fm.ukf);
  const int every = std::max(1, int(opt.rate / 10));
  const auto ea = examples::run_filter(adft, rec, 30.0, every, s == 0 ? &r->c_adft : nullptr);
  const auto eu = examples::run_filter(ukf, rec, 30.0, every, s == 0 ? &r->c_ukf : nullptr);
  const auto es = examples::run_filter(adft_std, rec, 30.0, every, nullptr);
  filters::AdftFilter adft_lit(gains.literal_plant, gains.literal_gain, fm.g, fm.h);
  r->literal.runs.push_back(examples::run_filter(adft_lit, rec, 30.0, every, nullptr));
  // Fault estimate (state wf) after it settles, and the fault-free final azimuth against
  // the static limit eps_E / (Omega cos L) of this seed.
  const bool gyro = sc.name == "gyro_z";
  const WindowStats ws =
      window_stats(adft, rec, 8, gyro ? 250.0 : opt.duration - 60.0, gyro ? 300.0 : opt.duration);
  const double om = 7.292115e-5 * std::cos(scfg.latitude_deg * models::kDeg);
  r->fault_sum += ws.state_mean / double(opt.seeds), r->az_ms += ws.azimuth_ms / double(opt.seeds);
  if (gyro) r->fault_per_seed.push_back(ws.state_mean);
  r->static_ms += std::pow(ws.eps_east / om, 2) / double(opt.seeds);
  r->adft.runs.push_back(ea), r->ukf.runs.push_back(eu), r->standin.runs.push_back(es);
  r->per_seed_std.push_back(seed_json(scfg.seed, es));
  r->per_seed_adft.push_back(seed_json(scfg.seed, ea));
  r->per_seed_ukf.push_back(ukf_seed_json(scfg.seed, eu, ukf));
  filters::Ukf ukf_tuned(fm.ukf_tuned);
  r->ukf_tuned.runs.push_back(examples::run_filter(ukf_tuned, rec, 30.0, every, nullptr));
  r->per_seed_ukf_tuned.push_back(ukf_seed_json(scfg.seed, r->ukf_tuned.runs.back(), ukf_tuned));
}

// One filter's entry of a scenario in tables.json: Monte Carlo means, spreads, per-seed entries.
json accum_json(const Accum& a, const json& per_seed) {
  using ES = examples::ErrorStats;
  return json{{"std", arr(a.mean_of(&ES::std))},
              {"mean", arr(a.mean_of(&ES::mean))},
              {"rms", arr(a.mean_of(&ES::rms))},
              {"std_spread", arr(a.spread_of(&ES::std))},
              {"mean_spread", arr(a.spread_of(&ES::mean))},
              {"rms_spread", arr(a.spread_of(&ES::rms))},
              {"per_seed", per_seed}};
}

json scenario_json(const ScenarioRuns& r, const Gains& gains) {
  json t = {{"adft", accum_json(r.adft, r.per_seed_adft)},
            {"ukf", accum_json(r.ukf, r.per_seed_ukf)},
            {"ukf_tuned", accum_json(r.ukf_tuned, r.per_seed_ukf_tuned)},
            {"adft_kalman_standin", accum_json(r.standin, r.per_seed_std)},
            {"adft_paper_literal", accum_json(r.literal, json::array())}};
  t["adft"]["gain"] = gains.gain_source;
  t["adft_paper_literal"]["gain"] = gains.literal_source;
  return t;
}

// One bound of fault_limit.hpp as tables.json carries it (rad/s), for `seeds` seeds.
json fault_limit_json(const examples::FaultEstimateLimit& lim, int seeds, double tolerance) {
  const double of_mean = lim.std_window_mean / std::sqrt(double(seeds));
  return {{"std_at_250", lim.std_from},
          {"std_at_300", lim.std_to},
          {"std_per_seed", lim.std_window_mean},
          {"std_mean_of_seeds", of_mean},
          {"seeds", seeds},
          {"within_reach", of_mean <= tolerance}};
}

// The optimal estimator's bound on the gyro_z fault estimate over 250-300 s (fault_limit.hpp):
// tables.json `fault_estimate_limit` (rad/s) beside the ADFT's figure, on the first-order model
// (filter (21) with any gain) and with the simulator's second-order y3 term (`second_order`),
// and a line of tables.md saying whether the 10 % criterion is within reach for `seeds` seeds.
void add_fault_limit(const examples::Scenario& sc, models::InsSimConfig scfg, int seeds,
                     double injected, json* t, std::ostringstream& md) {
  scfg.faults = sc.faults;
  const models::SensorFault& f = sc.faults.at(0);
  const auto lin = examples::fault_estimate_limit(scfg, f, 250.0, 300.0, false);
  const auto sec = examples::fault_estimate_limit(scfg, f, 250.0, 300.0, true);
  const double tolerance = 0.1 * std::abs(injected), dph = models::kDegPerHour;
  json j = fault_limit_json(lin, seeds, tolerance);
  j["window_s"] = {250, 300}, j["tolerance"] = tolerance;
  j["second_order"] = fault_limit_json(sec, seeds, tolerance);
  (*t)["fault_estimate_limit"] = j;
  const double m1 = j["std_mean_of_seeds"], m2 = j["second_order"]["std_mean_of_seeds"];
  md << (m1 <= tolerance ? "Within reach" : "Out of reach of filter (21) with any gain")
     << ": the fault estimate within 10 % (" << tolerance / dph
     << " deg/h). The optimal estimator on the first-order model (time-varying Kalman filter, "
        "the onset known; test InsFilters.FaultEstimateLimitIsTheEastDriftWander) has an error "
        "STD of "
     << lin.std_from / dph << " deg/h at 250 s and " << lin.std_to / dph
     << " deg/h at 300 s; its 250-300 s mean " << lin.std_window_mean / dph << " deg/h per seed, "
     << m1 / dph << " deg/h for the mean of " << seeds
     << " seeds (the east gyro drift's Gauss-Markov wander looks like the fault in y3). With the "
        "simulator's second-order term phi_N eps_D in y3 modelled: "
     << sec.std_window_mean / dph << " deg/h per seed, " << m2 / dph << " deg/h for the mean.\n\n";
}

// The scenario's own figures: the fault estimate (gyro_z) and the final azimuth against the
// static limit (fault_free), into its tables.json entry and tables.md.
void add_scenario_figures(const examples::Scenario& sc, const models::InsSimConfig& scfg,
                          const Options& opt, const ScenarioRuns& r, json* t,
                          std::ostringstream& md) {
  const double gravity = models::normal_gravity(scfg.latitude_deg * models::kDeg);
  const std::string& name = sc.name;
  const examples::LevelFaultLimit lim =
      examples::level_fault_limit(sc, gravity, 30.0, opt.duration);
  if (lim.axis >= 0) {
    const char* axis = lim.axis == 0 ? "level x (phi_N)" : "level y (phi_E)";
    (*t)["static_limit"] = {{"axis", lim.axis}, {"std", lim.std}, {"rms", lim.rms}};
    md << "Physically unreachable: " << axis << " in " << name
       << " (the accelerometer fault b cannot be told from a tilt b/g at a stationary base; "
          "test InsFilters.FaultsMoveTheEstimatesInThePhysicalDirection). Static limit of that "
          "channel: STD "
       << lim.std * 1e5 << "e-5 rad, RMS " << lim.rms * 1e5 << "e-5 rad; ADFT STD "
       << r.adft.mean_of(&examples::ErrorStats::std)[size_t(lim.axis)] * 1e5 << "e-5 rad.\n\n";
  }
  if (name == "gyro_z") {
    // Table 1's fault, +1 deg/h on the down gyro, is eps_D = -1 deg/h in the model's sign.
    const double injected = -1.0 * models::kDegPerHour;
    double var = 0.0;  // spread over seeds (sample variance)
    for (double v : r.fault_per_seed) var += std::pow(v - r.fault_sum, 2);
    const double spread =
        r.fault_per_seed.size() > 1 ? std::sqrt(var / double(r.fault_per_seed.size() - 1)) : 0.0;
    (*t)["adft"]["fault_estimate"] = {{"window_s", {250, 300}}, {"estimate", r.fault_sum},
                                      {"spread", spread},       {"per_seed", r.fault_per_seed},
                                      {"injected", injected},   {"ratio", r.fault_sum / injected}};
    md << "Fault estimate (ADFT state wf, mean over 250-300 s and seeds): "
       << r.fault_sum / models::kDegPerHour << " deg/h against " << injected / models::kDegPerHour
       << " deg/h injected (ratio " << r.fault_sum / injected << "; spread over seeds "
       << spread / models::kDegPerHour << " deg/h).\n\n";
    add_fault_limit(sc, scfg, opt.seeds, injected, t, md);
  }
  if (name == "fault_free") {
    (*t)["adft"]["final_azimuth_rms"] = std::sqrt(r.az_ms);
    (*t)["adft"]["static_limit_rms"] = std::sqrt(r.static_ms);
    md << "Final azimuth RMS (last 60 s, over seeds): " << std::sqrt(r.az_ms) * 1e5
       << "e-5 rad; static limit eps_E / (Omega cos L) RMS: " << std::sqrt(r.static_ms) * 1e5
       << "e-5 rad (ratio " << std::sqrt(r.az_ms / r.static_ms) << ").\n\n";
  }
}

// The scenario's table in tables.md (1e-5 rad), with the paper's rows where it has them.
void write_md_table(const std::string& name, const ScenarioRuns& r, std::ostringstream& md) {
  using ES = examples::ErrorStats;
  md << "## " << name
     << "\n\n| filter | metric | level x | level y | azimuth |\n|---|---|---|---|---|\n";
  char buf[256];
  for (auto [fname, acc] : {std::pair{"ADFT", &r.adft}, std::pair{"UKF (paper tuning)", &r.ukf},
                            std::pair{"UKF (tuned to the simulator)", &r.ukf_tuned},
                            std::pair{"ADFT (Kalman stand-in gain)", &r.standin},
                            std::pair{"ADFT (paper-literal design)", &r.literal}}) {
    for (auto [mname, f] :
         {std::pair{"std", &ES::std}, std::pair{"mean", &ES::mean}, std::pair{"rms", &ES::rms}}) {
      const auto m = acc->mean_of(f), sp = acc->spread_of(f);
      std::snprintf(buf, sizeof buf, "| %s | %s | %.3f +- %.3f | %.3f +- %.3f | %.3f +- %.3f |\n",
                    fname, mname, m[0] * 1e5, sp[0] * 1e5, m[1] * 1e5, sp[1] * 1e5, m[2] * 1e5,
                    sp[2] * 1e5);
      md << buf;
    }
  }
  if (kPaper.count(name)) {
    const auto& p = kPaper.at(name);
    std::snprintf(buf, sizeof buf,
                  "| ADFT (paper) | std | %.5g | %.5g | %.5g |\n| UKF (paper) | std | %.5g | "
                  "%.5g | %.5g |\n",
                  p[0], p[1], p[2], p[3], p[4], p[5]);
    md << buf;
  }
  md << "\n";
}

// Seed 0's error curves of the ADFT filter and the UKF: DIR/curves_NAME.csv and DIR/NAME.png.
void write_curves(const std::string& out, const std::string& name, const ScenarioRuns& r) {
  std::ostringstream csv;
  csv << "t,adft_x,adft_y,adft_az,ukf_x,ukf_y,ukf_az\n";
  const examples::Curve &a = r.c_adft, &u = r.c_ukf;
  for (size_t k = 0; k < a.t.size(); ++k)
    csv << a.t[k] << ',' << a.error[k][0] << ',' << a.error[k][1] << ',' << a.error[k][2] << ','
        << u.error[k][0] << ',' << u.error[k][1] << ',' << u.error[k][2] << '\n';
  const std::string csv_path = out + "/curves_" + name + ".csv";
  cli::write_file_atomically(csv_path, csv.str());
  plot_scenario(csv_path, out + "/" + name + ".png", name);
}

int run(const Options& opt) {
  std::filesystem::create_directories(opt.out);
  models::InsModelConfig mcfg;
  mcfg.fault_channels = {int(models::SensorChannel::kGyroD)};
  const Gains gains = design_gains(opt, mcfg);
  models::InsSimConfig scfg;
  scfg.duration = opt.duration, scfg.rate = opt.rate;
  const FilterModels fm{
      examples::paper_ukf_model(mcfg), examples::tuned_ukf_model(mcfg, scfg),
      [](const Eigen::VectorXd& x) { return Eigen::VectorXd(models::ins_g(x.head<3>())); },
      [](const Eigen::VectorXd& x) { return Eigen::VectorXd(models::ins_h(x.head<3>())); }};
  const double g = models::normal_gravity(scfg.latitude_deg * models::kDeg);
  json tables;
  tables["design"] = gains.design;
  std::ostringstream md;
  write_md_header(gains, opt.seeds, md);
  for (const auto& sc : examples::paper_scenarios(g)) {
    ScenarioRuns r;
    for (int s = 0; s < opt.seeds; ++s) run_seed(sc, opt, gains, fm, s, scfg, &r);
    tables[sc.name] = scenario_json(r, gains);
    add_scenario_figures(sc, scfg, opt, r, &tables[sc.name], md);
    write_md_table(sc.name, r, md);
    write_curves(opt.out, sc.name, r);
    std::cerr << "ins_alignment: " << sc.name << " done\n";
  }
  cli::write_file_atomically(opt.out + "/tables.json", tables.dump(2) + "\n");
  cli::write_file_atomically(opt.out + "/tables.md", md.str());
  std::cout << md.str();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"INS fine alignment: ADFT filter vs UKF on the scenarios of Table 1"};
  Options opt;
  app.add_option("--out", opt.out, "output directory")->required();
  app.add_option("--seeds", opt.seeds, "Monte Carlo runs per scenario")
      ->check(CLI::Range(1, 10000));
  app.add_option("--duration", opt.duration, "simulated seconds")->check(CLI::Range(31.0, 1e5));
  app.add_option("--rate", opt.rate, "IMU rate, Hz")->check(CLI::Range(1.0, 1e4));
  app.add_option("--problem", opt.problem,
                 "problem file of the shipped ADFT design (default examples/ins_alignment/"
                 "tuned.yaml: H2 channel tuned to the simulator, docs/ins.md)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return run(opt);
  } catch (const std::exception& e) {
    std::cerr << "ins_alignment: error: " << e.what() << "\n";
    return 2;
  }
}
