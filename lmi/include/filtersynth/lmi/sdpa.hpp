#pragma once
// SDPA sparse format (.dat-s) reader and writer.
//
// SDPA's problem is   minimise c'x  subject to  sum_i x_i G_i - G_0 >= 0   (block diagonal),
// which is the canonical form of sdp.hpp with F_0 = G_0 and F_i = -G_i. A negative block size
// denotes a diagonal (LP) block. Entries are "matno blkno i j value", 1-based, one triangle.

#include "filtersynth/lmi/input_limits.hpp"
#include "filtersynth/lmi/sdp.hpp"

#include <iosfwd>
#include <string>
#include <string_view>

namespace filtersynth::synthesis {

/// Parses the text of an SDPA sparse file. `source` names the input in error messages. Numbers
/// are decimal (no hex, inf or nan, nothing after them); every variable must have a nonzero entry
/// somewhere; declared sizes are checked against `limits` before anything is allocated.
/// @throws std::invalid_argument with "source:line: what was expected, what was found" for a
///         malformed file (bad counts, indices out of range, off-diagonal entries in a diagonal
///         block, duplicate entries, NaN/Inf, control bytes, trailing garbage) or a limit passed
///         (the message names the limit and the --limit option that raises it).
SdpProblem read_sdpa_text(std::string_view text, const std::string& source,
                          const InputLimits& limits = {});
/// Reads a stream to its end and parses it as read_sdpa_text does.
SdpProblem read_sdpa(std::istream& in, const std::string& source = "<input>",
                     const InputLimits& limits = {});
/// Reads the file at `path` (a regular file: see read_input_file) and parses it.
/// @throws std::invalid_argument if it cannot be read or parsed.
SdpProblem read_sdpa_file(const std::string& path, const InputLimits& limits = {});

/// Writes p in SDPA sparse format with 17 significant digits (exact round trip). The constant c0
/// is not representable and is written as a comment line.
void write_sdpa(const SdpProblem& p, std::ostream& out);
/// Writes to `path` through a temporary file renamed into place (nothing half-written).
/// @throws std::runtime_error if the file cannot be written.
void write_sdpa_file(const SdpProblem& p, const std::string& path);

}  // namespace filtersynth::synthesis
