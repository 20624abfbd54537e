#pragma once
// The measurement CSV of the deployment example: a header line, then rows
// "t, y_1, ..., y_P[, anything else]" with t in s, strictly increasing, and every cell a finite
// decimal number. Standard library only (the example includes nothing of filtersynth); the fuzz
// target tests/fuzz/deploy_csv_fuzzer.cpp calls the same function.
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace deploy {

/// One row: the time stamp (s) and the P measurements.
template <std::size_t P>
struct Measurement {
  double t;
  std::array<double, P> y;
};

/// A cell or token for an error message: quoted, control bytes as \xNN, cut to 80 characters.
inline std::string quoted(std::string_view s) {
  static const char* hex = "0123456789abcdef";
  std::string out = "'";
  for (std::size_t i = 0; i < s.size() && i < 80; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c >= 0x7f) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += char(c);
    }
  }
  out += s.size() > 80 ? "...' (" + std::to_string(s.size()) + " characters)" : "'";
  return out;
}

/// Parses a cell that must be a finite decimal number: optional blanks, sign, digits with at most
/// one '.', an optional exponent, optional blanks; no hex, inf or nan (strtod would take them).
inline bool parse_decimal(std::string_view cell, double* value) {
  std::size_t b = 0, e = cell.size();
  while (b < e && (cell[b] == ' ' || cell[b] == '\t')) ++b;
  while (e > b && (cell[e - 1] == ' ' || cell[e - 1] == '\t')) --e;
  const std::string_view s = cell.substr(b, e - b);
  std::size_t k = 0, digits = 0;
  auto digit = [&](std::size_t i) {
    return i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]));
  };
  if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
  while (digit(k)) ++k, ++digits;
  if (k < s.size() && s[k] == '.') {
    ++k;
    while (digit(k)) ++k, ++digits;
  }
  if (digits == 0) return false;
  if (k < s.size() && (s[k] == 'e' || s[k] == 'E')) {
    ++k;
    if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
    if (!digit(k)) return false;
    while (digit(k)) ++k;
  }
  if (k != s.size()) return false;
  const std::string copy(s);
  *value = std::strtod(copy.c_str(), nullptr);
  return std::isfinite(*value);
}

/// Reads the measurement rows from the text of a CSV file; `source` names it in messages. Lines
/// may end in LF or CR LF; blank lines are skipped.
/// @throws std::invalid_argument "SOURCE[:LINE]: what was expected, what was found".
template <std::size_t P>
std::vector<Measurement<P>> parse_measurements(std::string_view text, const std::string& source) {
  const std::string columns =
      std::to_string(1 + P) + " columns (t, y_1..y_" + std::to_string(P) + ")";
  if (text.empty())
    throw std::invalid_argument(source + ": a header line and rows of " + columns +
                                " expected, an empty file found");
  std::vector<Measurement<P>> rows;
  std::size_t pos = 0;
  long number = 0;
  bool header = true;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string at = source + ":" + std::to_string(number) + ": ";
    for (char c : line)
      if (c == '\0' || c == '\r')
        throw std::invalid_argument(at + "a text line expected, a " +
                                    (c ? "carriage return" : "NUL byte") + " found in " +
                                    quoted(line));
    if (header) {
      header = false;
      continue;
    }
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
    Measurement<P> r{};
    std::size_t cells = 0, b = 0;
    while (cells < 1 + P && b <= line.size()) {
      std::size_t e = line.find(',', b);
      if (e == std::string_view::npos) e = line.size();
      const std::string_view cell = line.substr(b, e - b);
      double v = 0.0;
      if (!parse_decimal(cell, &v))
        throw std::invalid_argument(at + "column " + std::to_string(cells + 1) +
                                    ": a finite decimal number expected, " + quoted(cell) +
                                    " found");
      (cells == 0 ? r.t : r.y[cells - 1]) = v;
      ++cells;
      b = e + 1;
    }
    if (cells < 1 + P)
      throw std::invalid_argument(at + columns + " expected, " + std::to_string(cells) + " found");
    if (!rows.empty() && !(r.t > rows.back().t))
      throw std::invalid_argument(at + "a time after " + std::to_string(rows.back().t) +
                                  " s expected, " + std::to_string(r.t) + " found");
    rows.push_back(r);
  }
  if (rows.empty()) {
    const bool blank = text.find_first_not_of(" \t\r\n") == std::string_view::npos;
    throw std::invalid_argument(source + ": rows of " + columns + " expected, " +
                                (blank ? "only blanks and line breaks" : "only the header line") +
                                " found");
  }
  return rows;
}

}  // namespace deploy
