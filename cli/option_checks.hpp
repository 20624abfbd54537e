#pragma once
// Checks shared by every command: CLI11 validators for numeric options (finite decimals in a
// range; NaN, Inf, hex and trailing junk refused), input files that must be regular files, and
// the `--limit NAME=VALUE` option that raises the readers' resource limits.

#include "filtersynth/lmi/input_limits.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace filtersynth::cli {

/// A finite decimal number in [lo, hi] (or (lo, hi] when `open_low`); the message names the
/// range and the value found.
CLI::Validator number_in(double lo, double hi, bool open_low = false);
/// A finite decimal number > 0.
CLI::Validator positive();
/// A decimal integer in [lo, hi] (no sign other than '-', no exponent, no fraction).
CLI::Validator integer_in(long lo, long hi);
/// A sweep's settings list: comma-separated hinf, passive, dissipative or dissipative:THETA with
/// THETA a decimal in [0, 1]; no empty entry, nothing after a number.
CLI::Validator settings_list();
/// One of `names` (the message lists them).
CLI::Validator one_of(const std::vector<std::string>& names);
/// An input file: it exists and is a regular file (or a symlink to one); directories, FIFOs and
/// devices are refused (reading a FIFO would block).
CLI::Validator input_file();
/// Adds `--limit NAME=VALUE` (repeatable) to `cmd`, applied to *limits as it is parsed.
void add_limit_option(CLI::App* cmd, synthesis::InputLimits* limits);

/// Names the input a command is reading, so that an error without a file name (out of memory,
/// a library's exception) still names it: error_line() puts it in front.
void name_input(const std::string& path);
/// The one stderr line for an error: "filtersynth: error: [INPUT: ]WHAT" with control characters
/// replaced by spaces and at most about 600 characters. INPUT is the last name_input() unless
/// `what` names it already.
std::string error_line(const std::string& what);

}  // namespace filtersynth::cli
