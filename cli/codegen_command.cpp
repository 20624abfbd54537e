#include "codegen_command.hpp"

#include "atomic_file.hpp"
#include "filtersynth/io/result_json.hpp"
#include "option_checks.hpp"
#include "synth_command.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>

#ifndef FILTERSYNTH_VERSION
#define FILTERSYNTH_VERSION "unknown"
#endif

namespace filtersynth::cli {
namespace {

using nlohmann::json;

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

double number_or_nan(const json& j, const std::vector<const char*>& path) {
  const json* p = &j;
  for (const char* k : path) {
    if (!p->is_object() || !p->contains(k)) return std::nan("");
    p = &p->at(k);
  }
  return p->is_number() ? p->get<double>() : std::nan("");
}

std::vector<std::string> provenance(const json& j, const std::string& source) {
  std::vector<std::string> out;
  const json problem = j.value("problem", json::object());
  out.push_back("Result: " + source);
  out.push_back("Problem file: " + problem.value("path", std::string("?")) + " (sha256 " +
                problem.value("sha256", std::string("?")) + ")");
  const json setting = j.value("setting", json::object());
  std::string s = "Setting: " + setting.value("name", std::string("?"));
  if (setting.contains("theta") && setting.at("theta").is_number())
    s += fmt(" (theta %.6g)", setting.at("theta").get<double>());
  s += ", objective " + j.value("objective_type", std::string("?"));
  out.push_back(s);
  out.push_back("alpha " + fmt("%.17g", number_or_nan(j, {"alpha"})) + ", lambda1 " +
                fmt("%.17g", number_or_nan(j, {"lambda1"})) + ", lambda2 " +
                fmt("%.17g", number_or_nan(j, {"lambda2"})) + ", gamma " +
                fmt("%.9e", number_or_nan(j, {"gamma"})));
  out.push_back("Solver status: " + j.value("status", std::string("?")) +
                (j.value("feasible_point", false) ? " (strictly feasible point of LMI (29))" : ""));
  const json c = j.value("certificates", json::object());
  out.push_back(std::string("Certificates: ") + (c.value("passed", false) ? "passed" : "FAILED") +
                "; slowest closed-loop pole " +
                fmt("%.6e", number_or_nan(c, {"closed_loop", "slowest_pole"})) +
                " 1/s; H-infinity norm^2 " + fmt("%.6e", number_or_nan(c, {"hinf", "squared"})) +
                ";");
  out.push_back("  guaranteed cost J2 " + fmt("%.6e", number_or_nan(c, {"guaranteed_cost", "j2"})) +
                " <= X(0)'P1 X(0) " + fmt("%.6e", number_or_nan(c, {"guaranteed_cost", "bound"})) +
                "; LMI (29) Jacobi-scaled lambda_max " +
                fmt("%.3e", number_or_nan(c, {"lmi29", "max_eigenvalue_jacobi_scaled"})) + ";");
  if (c.contains("lipschitz"))
    out.push_back("  Lipschitz bound (20) sampled: g ratio " +
                  fmt("%.3g", number_or_nan(c, {"lipschitz", "g_ratio"})) + ", h ratio " +
                  fmt("%.3g", number_or_nan(c, {"lipschitz", "h_ratio"})) +
                  (c.at("lipschitz").value("passed", false) ? " (passed)" : " (FAILED)"));
  out.push_back(std::string("Generator: filtersynth ") + FILTERSYNTH_VERSION);
  return out;
}

}  // namespace

filters::CodegenInput codegen_input_from_result(const json& j, const std::string& source) {
  if (!j.is_object()) throw std::invalid_argument(source + ": a result object expected");
  const std::string status = j.value("status", std::string("missing"));
  if (!j.value("usable", false))
    throw std::invalid_argument(
        source + ": the synthesis result is not usable (status '" + status +
        "'): codegen needs a solved result with a certified gain (\"usable\": true)");
  io::FilterData fd;
  try {
    // The whole result must be consistent (every matrix of its dimensions' size), not only the
    // parts the generator uses: an inconsistent file is a corrupted one.
    (void)io::certify_input_from_result(j);
    fd = io::filter_data_from_result(j);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  } catch (const json::exception& e) {
    throw std::invalid_argument(source + ": malformed result: " + e.what());
  }
  if ((fd.plant.G.cols() > 0 || fd.plant.H.cols() > 0) && !j.contains("nonlinearity"))
    throw std::invalid_argument(
        source +
        ": G or H has columns but the result has no 'nonlinearity' expressions (write them in the "
        "problem file's nonlinearity block and synthesise again)");
  filters::CodegenInput in;
  in.plant = fd.plant;
  in.Lbar = fd.Lbar;
  in.g = fd.g_text, in.h = fd.h_text, in.constants = fd.constants;
  in.labels = fd.labels;
  if (j.contains("units")) {
    try {
      const auto st = j.at("units").value("state", std::vector<double>{});
      in.state_scale = Eigen::Map<const Eigen::VectorXd>(st.data(), Eigen::Index(st.size()));
    } catch (const json::exception& e) {
      throw std::invalid_argument(source + ": 'units' is malformed: " + e.what());
    }
  }
  in.provenance = provenance(j, source);
  return in;
}

void add_codegen_command(CLI::App& app, int* exit_code) {
  struct Args {
    std::string result, class_name, name_space, out;
    double dt = 0.01;
    synthesis::InputLimits limits;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cg = app.add_subcommand(
      "codegen", "Emit a synthesised filter as a self-contained C++17 header DIR/NAME.hpp");
  cg->add_option("result", a->result, "Result JSON written by synth or search")
      ->required()
      ->check(input_file());
  cg->add_option("--class", a->class_name, "Class name (a C++ identifier)")->required();
  cg->add_option("--namespace", a->name_space, "Namespace, e.g. nav or nav::ins (default: global)");
  cg->add_option("--out", a->out, "Output directory (created if missing)")->required();
  cg->add_option("--dt", a->dt,
                 "Nominal step, s, whose Phi and Gamma become constants (default 0.01: 100 Hz)")
      ->check(positive());
  add_limit_option(cg, &a->limits);
  cg->callback([a, exit_code] {
    name_input(a->result);
    const filters::CodegenInput in =
        codegen_input_from_result(io::read_json_file(a->result, a->limits), a->result);
    filters::CodegenOptions o;
    o.class_name = a->class_name, o.name_space = a->name_space, o.nominal_dt = a->dt,
    o.generator_version = FILTERSYNTH_VERSION;
    const std::string text =
        filters::generate_filter_header(in, o);  // validates before anything is written
    namespace fs = std::filesystem;
    const std::string path = (fs::path(a->out) / (a->class_name + ".hpp")).string();
    std::error_code ec;
    if (fs::exists(fs::symlink_status(a->out, ec))) {  // refuse before creating anything
      if (!fs::is_directory(a->out, ec))
        throw std::invalid_argument(a->out + ": an output directory expected, a file found");
      check_output_path(path, {a->result});
    }
    fs::create_directories(a->out, ec);
    if (ec)
      throw std::invalid_argument(a->out + ": cannot create the output directory: " + ec.message());
    write_file_atomically(path, text, {a->result});
    std::printf("wrote %s (%zu states, %zu outputs)\n", path.c_str(), size_t(in.Lbar.rows()),
                size_t(in.Lbar.cols()));
    *exit_code = 0;
  });
}

}  // namespace filtersynth::cli
