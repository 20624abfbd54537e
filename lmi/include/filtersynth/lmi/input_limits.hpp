#pragma once
// Resource limits for everything read from a file (SDPA, problem YAML, result JSON): each reader
// compares a declared or accumulated size against these before it allocates, so a hostile or
// mistaken input fails with a message naming the limit instead of exhausting memory or time. The
// defaults are far above any problem this project solves (its largest LMI has a few hundred rows)
// and keep every input below about 1 GB; `--limit NAME=VALUE` on the command line raises them.

#include <string>
#include <string_view>
#include <vector>

namespace filtersynth::synthesis {

/// Resource limits of the input readers. Every field is a count (bytes, entries, levels).
struct InputLimits {
  long max_input_bytes = 256L << 20;  ///< Size of one input file, bytes.
  long max_variables = 5000;          ///< SDPA: number of variables m (the Hessian is m x m).
  long max_blocks = 10000;            ///< SDPA: number of blocks.
  long max_block_size = 4096;         ///< SDPA: order of one block.
  long max_dense_entries = 1L << 24;  ///< SDPA: sum over blocks of n (n + 1) / 2.
  long max_incidence = 1L << 24;      ///< SDPA: blocks x (variables + 1), the sparse column starts.
  long max_entries = 1L << 22;        ///< SDPA: nonzero entries; YAML/JSON: numbers in one matrix.
  long max_matrix_size = 4096;        ///< YAML/JSON: rows or columns of one matrix.
  long max_nesting_depth = 64;        ///< YAML/JSON: nesting of lists and mappings.
  long max_nodes = 1L << 22;          ///< YAML: nodes after alias expansion; JSON: values.

  /// Sets one limit from "NAME=VALUE" (VALUE a decimal integer >= 1).
  /// @throws std::invalid_argument naming the assignment and the known names.
  void set(const std::string& assignment);
  /// The names of the limits, in declaration order.
  static std::vector<std::string> names();
  /// The value of the limit NAME. @throws std::invalid_argument for an unknown name.
  long get(const std::string& name) const;
  /// The message of a limit that triggered: "WHAT FOUND is above the limit NAME = LIMIT (raise it
  /// with --limit NAME=N)".
  static std::string exceeded(const char* name, long limit, const std::string& what, long found);
};

/// Text from an input for an error message, unquoted: control and non-ASCII bytes as \xNN, cut so
/// that at most `max_chars` characters are printed, "..." after the cut (a YAML key may hold a
/// newline, and a key of control bytes must not grow fourfold past the message's length).
std::string printable_text(std::string_view text, std::size_t max_chars);

/// A token found in an input, for an error message: in single quotes, control and non-ASCII bytes
/// as \xNN, cut to `max_chars` printed characters with the full length added ("'1111...' (5000000
/// characters)"), so that a message stays on one short line whatever the input holds.
std::string quoted_token(std::string_view text, std::size_t max_chars = 80);

/// The bytes of the input file `path`, which must be a regular file (or a symlink to one) of at
/// most limits.max_input_bytes bytes. A directory, FIFO or device is refused before it is opened
/// (reading a FIFO would block). @throws std::invalid_argument "PATH: what was expected, what was
/// found".
std::string read_input_file(const std::string& path, const InputLimits& limits);

}  // namespace filtersynth::synthesis
