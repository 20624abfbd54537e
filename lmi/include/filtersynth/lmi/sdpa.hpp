#pragma once
// SDPA sparse format (.dat-s) reader and writer.
//
// SDPA's problem is   minimise c'x  subject to  sum_i x_i G_i - G_0 >= 0   (block diagonal),
// which is the canonical form of sdp.hpp with F_0 = G_0 and F_i = -G_i. A negative block size
// denotes a diagonal (LP) block. Entries are "matno blkno i j value", 1-based, one triangle.

#include "filtersynth/lmi/sdp.hpp"

#include <iosfwd>
#include <string>

namespace filtersynth::synthesis {

/// Parses an SDPA sparse file. `source` names the input in error messages.
/// @throws std::invalid_argument with "source:line: what was expected, what was found" for a
///         malformed file (bad counts, indices out of range, off-diagonal entries in a diagonal
///         block, duplicate entries, NaN/Inf, trailing garbage).
SdpProblem read_sdpa(std::istream& in, const std::string& source = "<input>");
/// Reads the file at `path`. @throws std::invalid_argument if it cannot be opened or parsed.
SdpProblem read_sdpa_file(const std::string& path);

/// Writes p in SDPA sparse format with 17 significant digits (exact round trip). The constant c0
/// is not representable and is written as a comment line.
void write_sdpa(const SdpProblem& p, std::ostream& out);
/// Writes to `path` through a temporary file renamed into place (nothing half-written).
/// @throws std::runtime_error if the file cannot be written.
void write_sdpa_file(const SdpProblem& p, const std::string& path);

}  // namespace filtersynth::synthesis
