// ins_alignment: the INS fine-alignment experiment of Section 4, end to end.
// Usage: ins_alignment --out DIR [--seeds N] [--duration S] [--rate HZ]
// Writes DIR/tables.md, DIR/tables.json, DIR/curves_<scenario>.csv and DIR/<scenario>.png.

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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"INS fine alignment: ADFT filter vs UKF on the scenarios of Table 1"};
  std::string out;
  int seeds = 20;
  double duration = 300.0, rate = 100.0;
  std::string problem = FILTERSYNTH_INS_PROBLEM;
  app.add_option("--out", out, "output directory")->required();
  app.add_option("--seeds", seeds, "Monte Carlo runs per scenario")->check(CLI::Range(1, 10000));
  app.add_option("--duration", duration, "simulated seconds")->check(CLI::Range(31.0, 1e5));
  app.add_option("--rate", rate, "IMU rate, Hz")->check(CLI::Range(1.0, 1e4));
  app.add_option("--problem", problem,
                 "problem file of the shipped ADFT design (default examples/ins_alignment/"
                 "paper.yaml: H2 channel, docs/regions_h2.md)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    std::filesystem::create_directories(out);
    models::InsModelConfig mcfg;
    mcfg.fault_channels = {int(models::SensorChannel::kGyroD)};
    const synthesis::Plant plant = models::ins_plant(mcfg);
    // The gain: Theorem 1 first (paper's alpha, lambda; H-infinity preset; min gamma, physical
    // units); if it does not solve, the Kalman stand-in, labelled as such. The printed gain is
    // recorded with its closed-loop poles (it is unstable in this model: see tables.md).
    const synthesis::AugmentedSystem sys = synthesis::augment(plant);
    json design;
    auto poles_json = [&](const Eigen::MatrixXd& L) {
      const Eigen::VectorXcd ev =
          Eigen::EigenSolver<Eigen::MatrixXd>(sys.Abar - L * sys.Cbar, false).eigenvalues();
      json a = json::array();
      for (auto e : ev) a.push_back({e.real(), e.imag()});
      return a;
    };
    design["paper_gain"] = {{"Lbar", io::to_json(examples::paper_gain())},
                            {"poles", poles_json(examples::paper_gain())}};
    const synthesis::DesignOptions dopt = examples::paper_design_options();
    synthesis::IpoptLogDetSolver::Options sopt;
    sopt.time_limit = 100;
    const synthesis::Design thm1 =
        synthesis::synthesize(sys, dopt, synthesis::IpoptLogDetSolver(sopt));
    design["theorem1"] = {
        {"status", synthesis::to_string(thm1.status)},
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
    // The shipped design (issue 12): the problem file's H2 channel and regions. The paper-literal
    // design above stays beside it as adft_paper_literal.
    const synthesis::ProblemFile pf = synthesis::read_problem_file(problem);
    const synthesis::AugmentedSystem psys = synthesis::augment(pf.plant);
    const synthesis::Design tuned =
        synthesis::synthesize(psys, pf.options, synthesis::IpoptLogDetSolver(sopt));
    design["problem_file"] = {{"path", problem},
                              {"status", synthesis::to_string(tuned.status)},
                              {"usable", tuned.is_usable()},
                              {"h2_squared", tuned.certificates.h2.squared},
                              {"h2_bound_trace_Z", tuned.h2_bound},
                              {"gamma", tuned.gamma},
                              {"slowest_pole", tuned.certificates.slowest_pole},
                              {"observability_notes", tuned.observability.notes}};
    Eigen::MatrixXd gain;
    std::string gain_source;
    int standin_iterations = 0;
    const Eigen::MatrixXd standin = examples::kalman_standin_gain(
        plant, 1.0 / rate, examples::kStandinAngleDensity,
        std::pow(1.0 * models::kDegPerHour, 2) / 30.0, &standin_iterations);
    design["kalman_standin"] = {{"iterations", standin_iterations},
                                {"Lbar", io::to_json(standin)},
                                {"poles", poles_json(standin)}};
    synthesis::Plant adft_plant = plant;
    if (thm1.is_usable()) {
      // The runtime filter is built from the result JSON, as a deployment would be.
      const nlohmann::json result =
          io::design_to_json(thm1, sys, dopt, "examples::paper_design_options()", "");
      cli::write_file_atomically(out + "/design.json", result.dump(2) + "\n");
      const io::FilterData fd = io::filter_data_from_result(nlohmann::json::parse(result.dump()));
      adft_plant = fd.plant, gain = fd.Lbar, gain_source = "theorem1";
    } else {
      gain = standin, gain_source = "kalman-standin";
    }
    // The paper-literal gain (or its stand-in) is kept; the shipped one replaces it when usable.
    const Eigen::MatrixXd literal_gain = gain;
    const synthesis::Plant literal_plant = adft_plant;
    const std::string literal_source = gain_source;
    if (tuned.is_usable()) {
      const nlohmann::json result = io::design_to_json(tuned, psys, pf.options, pf.path, pf.sha256);
      cli::write_file_atomically(out + "/design_shipped.json", result.dump(2) + "\n");
      const io::FilterData fd = io::filter_data_from_result(nlohmann::json::parse(result.dump()));
      adft_plant = fd.plant, gain = fd.Lbar, gain_source = "theorem1+h2 (" + problem + ")";
    }
    design["used"] = {{"source", gain_source},
                      {"Lbar", io::to_json(gain)},
                      {"poles", poles_json(gain)},
                      {"fault_channel", "eps_D (gyro down)"}};
    if (sys.X0)
      design["used"]["settling_time_5pct"] =
          synthesis::settling_time(sys.Abar - gain * sys.Cbar, *sys.X0, {0, 1, 2}, 0.05, 1800.0);
    const auto ukf_model = examples::paper_ukf_model(mcfg);
    const auto gfun = [](const Eigen::VectorXd& x) {
      return Eigen::VectorXd(models::ins_g(x.head<3>()));
    };
    const auto hfun = [](const Eigen::VectorXd& x) {
      return Eigen::VectorXd(models::ins_h(x.head<3>()));
    };

    models::InsSimConfig scfg;
    scfg.duration = duration, scfg.rate = rate;
    const double g = models::normal_gravity(scfg.latitude_deg * models::kDeg);
    json tables;
    tables["design"] = design;
    std::ostringstream md;
    md << "# INS fine alignment: ADFT filter vs UKF\n\n";
    md << "ADFT gain used: **" << gain_source
       << "**. Theorem 1 (alpha 20, lambda 0.013211, hinf preset, objective min X(0)'P1 X(0), "
       << "units rad / 0.05 deg/h / 50 ug / 1 deg/h): status " << synthesis::to_string(thm1.status)
       << (thm1.feasible ? ", strictly feasible point of LMI (29) (independently re-checked)" : "")
       << (thm1.certificates.passed ? ", all certificates passed" : "")
       << ". gamma = " << thm1.gamma << ", J2 = " << thm1.certificates.j2
       << " <= X(0)'P1X(0) = " << thm1.certificates.cost_bound << ".\n";
    {
      double mx = -1e300;
      for (const auto& e : design["paper_gain"]["poles"]) mx = std::max(mx, e[0].get<double>());
      md << "The gain printed in Section 4 gives a closed-loop error pole at Re = " << mx
         << " 1/s in this model (unstable), so it cannot stand in.\n";
      md << "Settling of the angle part of the linear error system to 5 % from X(0): "
         << design["used"]["settling_time_5pct"].dump() << " s (-1: not within 1800 s).\n\n";
    }
    md << "STD / mean / RMS of the estimation error after the 30th second, in 1e-5 rad, Monte "
          "Carlo mean over "
       << seeds << " seeds (+- the spread over seeds). Paper: Tables 2-5.\n\n";
    for (const auto& sc : examples::paper_scenarios(g)) {
      Accum acc_adft, acc_ukf, acc_std, acc_lit;
      double fault_sum = 0.0, az_ms = 0.0, static_ms = 0.0;
      examples::Curve c_adft, c_ukf;
      json per_seed_adft = json::array(), per_seed_ukf = json::array(),
           per_seed_std = json::array();
      for (int s = 0; s < seeds; ++s) {
        scfg.faults = sc.faults;
        scfg.seed = std::uint64_t(1000 + s);
        const models::InsRecord rec = models::simulate_ins(scfg);
        filters::AdftFilter adft(adft_plant, gain, gfun, hfun),
            adft_std(plant, standin, gfun, hfun);
        filters::Ukf ukf(ukf_model);
        const int every = std::max(1, int(rate / 10));
        const auto ea = examples::run_filter(adft, rec, 30.0, every, s == 0 ? &c_adft : nullptr);
        const auto eu = examples::run_filter(ukf, rec, 30.0, every, s == 0 ? &c_ukf : nullptr);
        const auto es = examples::run_filter(adft_std, rec, 30.0, every, nullptr);
        filters::AdftFilter adft_lit(literal_plant, literal_gain, gfun, hfun);
        acc_lit.runs.push_back(examples::run_filter(adft_lit, rec, 30.0, every, nullptr));
        // Fault estimate (state wf) after it settles, and the fault-free final azimuth against
        // the static limit eps_E / (Omega cos L) of this seed.
        const WindowStats ws =
            window_stats(adft, rec, 8, sc.name == "gyro_z" ? 250.0 : duration - 60.0,
                         sc.name == "gyro_z" ? 300.0 : duration);
        const double om = 7.292115e-5 * std::cos(scfg.latitude_deg * models::kDeg);
        fault_sum += ws.state_mean / double(seeds), az_ms += ws.azimuth_ms / double(seeds);
        static_ms += std::pow(ws.eps_east / om, 2) / double(seeds);
        acc_adft.runs.push_back(ea), acc_ukf.runs.push_back(eu), acc_std.runs.push_back(es);
        per_seed_std.push_back({{"seed", scfg.seed},
                                {"std", arr(es.std)},
                                {"mean", arr(es.mean)},
                                {"rms", arr(es.rms)}});
        per_seed_adft.push_back({{"seed", scfg.seed},
                                 {"std", arr(ea.std)},
                                 {"mean", arr(ea.mean)},
                                 {"rms", arr(ea.rms)}});
        per_seed_ukf.push_back({{"seed", scfg.seed},
                                {"std", arr(eu.std)},
                                {"mean", arr(eu.mean)},
                                {"rms", arr(eu.rms)},
                                {"healthy", ukf.healthy()},
                                {"cholesky_repairs", ukf.cholesky_repairs()}});
      }
      using ES = examples::ErrorStats;
      auto obj = [&](const Accum& a, const json& ps) {
        return json{{"std", arr(a.mean_of(&ES::std))},
                    {"mean", arr(a.mean_of(&ES::mean))},
                    {"rms", arr(a.mean_of(&ES::rms))},
                    {"std_spread", arr(a.spread_of(&ES::std))},
                    {"mean_spread", arr(a.spread_of(&ES::mean))},
                    {"rms_spread", arr(a.spread_of(&ES::rms))},
                    {"per_seed", ps}};
      };
      tables[sc.name] = {{"adft", obj(acc_adft, per_seed_adft)},
                         {"ukf", obj(acc_ukf, per_seed_ukf)},
                         {"adft_kalman_standin", obj(acc_std, per_seed_std)},
                         {"adft_paper_literal", obj(acc_lit, json::array())}};
      tables[sc.name]["adft"]["gain"] = gain_source;
      tables[sc.name]["adft_paper_literal"]["gain"] = literal_source;
      if (sc.name == "gyro_z") {
        // Table 1's fault, +1 deg/h on the down gyro, is eps_D = -1 deg/h in the model's sign.
        const double injected = -1.0 * models::kDegPerHour;
        tables[sc.name]["adft"]["fault_estimate"] = {{"window_s", {250, 300}},
                                                     {"estimate", fault_sum},
                                                     {"injected", injected},
                                                     {"ratio", fault_sum / injected}};
        md << "Fault estimate (ADFT state wf, mean over 250-300 s and seeds): "
           << fault_sum / models::kDegPerHour << " deg/h against " << injected / models::kDegPerHour
           << " deg/h injected (ratio " << fault_sum / injected << ").\n\n";
      }
      if (sc.name == "fault_free") {
        tables[sc.name]["adft"]["final_azimuth_rms"] = std::sqrt(az_ms);
        tables[sc.name]["adft"]["static_limit_rms"] = std::sqrt(static_ms);
        md << "Final azimuth RMS (last 60 s, over seeds): " << std::sqrt(az_ms) * 1e5
           << "e-5 rad; static limit eps_E / (Omega cos L) RMS: " << std::sqrt(static_ms) * 1e5
           << "e-5 rad (ratio " << std::sqrt(az_ms / static_ms) << ").\n\n";
      }
      md << "## " << sc.name
         << "\n\n| filter | metric | level x | level y | azimuth |\n|---|---|---|---|---|\n";
      char buf[256];
      for (auto [fname, acc] : {std::pair{"ADFT", &acc_adft}, std::pair{"UKF", &acc_ukf},
                                std::pair{"ADFT (Kalman stand-in gain)", &acc_std},
                                std::pair{"ADFT (paper-literal design)", &acc_lit}}) {
        for (auto [mname, f] : {std::pair{"std", &ES::std}, std::pair{"mean", &ES::mean},
                                std::pair{"rms", &ES::rms}}) {
          const auto m = acc->mean_of(f), sp = acc->spread_of(f);
          std::snprintf(buf, sizeof buf,
                        "| %s | %s | %.3f +- %.3f | %.3f +- %.3f | %.3f +- %.3f |\n", fname, mname,
                        m[0] * 1e5, sp[0] * 1e5, m[1] * 1e5, sp[1] * 1e5, m[2] * 1e5, sp[2] * 1e5);
          md << buf;
        }
      }
      if (kPaper.count(sc.name)) {
        const auto& p = kPaper.at(sc.name);
        std::snprintf(buf, sizeof buf,
                      "| ADFT (paper) | std | %.5g | %.5g | %.5g |\n| UKF (paper) | std | %.5g | "
                      "%.5g | %.5g |\n",
                      p[0], p[1], p[2], p[3], p[4], p[5]);
        md << buf;
      }
      md << "\n";
      std::ostringstream csv;
      csv << "t,adft_x,adft_y,adft_az,ukf_x,ukf_y,ukf_az\n";
      for (size_t k = 0; k < c_adft.t.size(); ++k)
        csv << c_adft.t[k] << ',' << c_adft.error[k][0] << ',' << c_adft.error[k][1] << ','
            << c_adft.error[k][2] << ',' << c_ukf.error[k][0] << ',' << c_ukf.error[k][1] << ','
            << c_ukf.error[k][2] << '\n';
      const std::string csv_path = out + "/curves_" + sc.name + ".csv";
      cli::write_file_atomically(csv_path, csv.str());
      plot_scenario(csv_path, out + "/" + sc.name + ".png", sc.name);
      std::cerr << "ins_alignment: " << sc.name << " done\n";
    }
    cli::write_file_atomically(out + "/tables.json", tables.dump(2) + "\n");
    cli::write_file_atomically(out + "/tables.md", md.str());
    std::cout << md.str();
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ins_alignment: error: " << e.what() << "\n";
    return 2;
  }
}
