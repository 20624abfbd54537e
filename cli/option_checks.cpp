#include "option_checks.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace filtersynth::cli {
namespace {

std::string found_text(const std::string& s) {
  return synthesis::quoted_token(s);
}

// Strict decimal syntax: sign, digits with at most one '.', optional exponent; nothing else.
bool decimal_syntax(const std::string& s, bool integer) {
  size_t k = 0, digits = 0;
  auto digit = [&](size_t i) {
    return i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]));
  };
  if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
  while (digit(k)) ++k, ++digits;
  if (!integer && k < s.size() && s[k] == '.') {
    ++k;
    while (digit(k)) ++k, ++digits;
  }
  if (digits == 0) return false;
  if (!integer && k < s.size() && (s[k] == 'e' || s[k] == 'E')) {
    ++k;
    if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
    if (!digit(k)) return false;
    while (digit(k)) ++k;
  }
  return k == s.size();
}

std::string range_text(double lo, double hi, bool open_low) {
  char buf[96];
  if (std::isinf(hi))
    std::snprintf(buf, sizeof buf, "a finite number %s %g", open_low ? ">" : ">=", lo);
  else
    std::snprintf(buf, sizeof buf, "a number in %s%g, %g]", open_low ? "(" : "[", lo, hi);
  return buf;
}

}  // namespace

CLI::Validator number_in(double lo, double hi, bool open_low) {
  const std::string want = range_text(lo, hi, open_low);
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        double v = 0.0;
        if (decimal_syntax(s, false)) v = std::strtod(s.c_str(), nullptr);
        const bool ok = decimal_syntax(s, false) && std::isfinite(v) &&
                        (open_low ? v > lo : v >= lo) && v <= hi;
        return ok ? std::string() : want + " expected, " + found_text(s) + " found";
      },
      want);
}

CLI::Validator positive() {
  return number_in(0.0, HUGE_VAL, true);
}

CLI::Validator integer_in(long lo, long hi) {
  const std::string want = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        if (decimal_syntax(s, true) && s.size() <= 18) {
          const long v = std::strtol(s.c_str(), nullptr, 10);
          if (v >= lo && v <= hi) return std::string();
        }
        return want + " expected, " + found_text(s) + " found";
      },
      want);
}

CLI::Validator settings_list() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const std::string want =
            "a comma list of hinf, passive, dissipative[:THETA] (THETA in [0, 1]) expected, ";
        size_t b = 0;
        do {
          const size_t e = std::min(s.find(',', b), s.size());
          const std::string item = s.substr(b, e - b);
          const size_t colon = item.find(':');
          const std::string name = item.substr(0, colon);
          bool ok = name == "hinf" || name == "passive" || name == "dissipative";
          if (ok && colon != std::string::npos) {
            const std::string t = item.substr(colon + 1);
            ok = name == "dissipative" && decimal_syntax(t, false);
            const double v = ok ? std::strtod(t.c_str(), nullptr) : 0.0;
            ok = ok && v >= 0.0 && v <= 1.0;
          }
          if (!ok) return want + "the entry " + found_text(item) + " found";
          b = e + 1;
        } while (b <= s.size());
        return std::string();
      },
      "SETTINGS");
}

CLI::Validator one_of(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return CLI::Validator(
      [names, list](std::string& s) -> std::string {
        for (const auto& n : names)
          if (s == n) return std::string();
        return "one of " + list + " expected, " + found_text(s) + " found";
      },
      list);
}

CLI::Validator input_file() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        struct stat st {};
        if (::stat(s.c_str(), &st) != 0)
          return found_text(s) + ": cannot open (" + std::strerror(errno) + ")";
        if (S_ISDIR(st.st_mode)) return found_text(s) + ": a file expected, a directory found";
        if (!S_ISREG(st.st_mode))
          return found_text(s) + ": a regular file expected, a FIFO, socket or device found";
        return std::string();
      },
      "FILE");
}

void add_limit_option(CLI::App* cmd, synthesis::InputLimits* limits) {
  cmd->add_option_function<std::vector<std::string>>(
         "--limit",
         [limits](const std::vector<std::string>& v) {
           for (const auto& a : v) limits->set(a);
         },
         "Raise a resource limit of the input readers, NAME=VALUE (repeatable); names: " +
             [] {
               std::string s;
               for (const auto& n : synthesis::InputLimits::names())
                 s += (s.empty() ? "" : ", ") + n;
               return s;
             }())
      ->type_name("NAME=VALUE");
}

namespace {
std::string& current_input() {
  static std::string input;
  return input;
}
}  // namespace

void name_input(const std::string& path) {
  current_input() = path;
}

std::string error_line(const std::string& what) {
  std::string m = what;
  const std::string& in = current_input();
  if (!in.empty() && m.find(in) == std::string::npos) m = in + ": " + m;
  for (char& c : m)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  if (m.size() > 600) m = m.substr(0, 600) + "...";
  return "filtersynth: error: " + m;
}

}  // namespace filtersynth::cli
