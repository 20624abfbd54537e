#include "filtersynth/lmi/input_limits.hpp"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace filtersynth::synthesis {
namespace {

using Field = long InputLimits::*;

const std::vector<std::pair<const char*, Field>>& fields() {
  static const std::vector<std::pair<const char*, Field>> f = {
      {"max_input_bytes", &InputLimits::max_input_bytes},
      {"max_variables", &InputLimits::max_variables},
      {"max_blocks", &InputLimits::max_blocks},
      {"max_block_size", &InputLimits::max_block_size},
      {"max_dense_entries", &InputLimits::max_dense_entries},
      {"max_incidence", &InputLimits::max_incidence},
      {"max_entries", &InputLimits::max_entries},
      {"max_matrix_size", &InputLimits::max_matrix_size},
      {"max_nesting_depth", &InputLimits::max_nesting_depth},
      {"max_nodes", &InputLimits::max_nodes}};
  return f;
}

std::string known_names() {
  std::string s;
  for (const auto& [name, field] : fields()) s += (s.empty() ? "" : ", ") + std::string(name);
  return s;
}

Field find(const std::string& name) {
  for (const auto& [n, field] : fields())
    if (name == n) return field;
  throw std::invalid_argument("--limit: unknown limit " + quoted_token(name) +
                              " (known: " + known_names() + ")");
}

}  // namespace

std::vector<std::string> InputLimits::names() {
  std::vector<std::string> out;
  for (const auto& [name, field] : fields()) out.emplace_back(name);
  return out;
}

long InputLimits::get(const std::string& name) const {
  return this->*find(name);
}

void InputLimits::set(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos)
    throw std::invalid_argument("--limit: NAME=VALUE expected, " + quoted_token(assignment) +
                                " found (names: " + known_names() + ")");
  const Field field = find(assignment.substr(0, eq));
  const std::string value = assignment.substr(eq + 1);
  bool digits = !value.empty() && value.size() <= 18;
  for (char c : value) digits = digits && std::isdigit(static_cast<unsigned char>(c));
  if (!digits || std::stol(value) < 1)
    throw std::invalid_argument("--limit " + printable_text(assignment.substr(0, eq), 80) +
                                ": an integer from 1 to 10^18 expected, " + quoted_token(value) +
                                " found");
  this->*field = std::stol(value);
}

std::string InputLimits::exceeded(const char* name, long limit, const std::string& what,
                                  long found) {
  return what + " " + std::to_string(found) + " is above the limit " + name + " = " +
         std::to_string(limit) + " (raise it with --limit " + name + "=N)";
}

namespace {
// The escaped form of text, at most max_chars characters of output (an escaped byte is four), and
// whether the input was cut.
std::pair<std::string, bool> escaped(std::string_view text, std::size_t max_chars) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  std::size_t i = 0;
  for (; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    const bool control = c < 0x20 || c >= 0x7f;
    if (out.size() + (control ? 4 : 1) > max_chars) break;
    if (control) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += char(c);
    }
  }
  return {out, i < text.size()};
}
}  // namespace

std::string printable_text(std::string_view text, std::size_t max_chars) {
  auto [out, cut] = escaped(text, max_chars);
  return cut ? out + "..." : out;
}

std::string quoted_token(std::string_view text, std::size_t max_chars) {
  const auto [out, cut] = escaped(text, max_chars);
  if (cut) return "'" + out + "...' (" + std::to_string(text.size()) + " characters)";
  return "'" + out + "'";
}

std::string read_input_file(const std::string& path, const InputLimits& limits) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw std::invalid_argument(path + ": cannot open (" + std::strerror(errno) + ")");
  if (S_ISDIR(st.st_mode))
    throw std::invalid_argument(path + ": a file expected, a directory found");
  if (!S_ISREG(st.st_mode))
    throw std::invalid_argument(path + ": a regular file expected, a FIFO, socket or device found");
  if (st.st_size > limits.max_input_bytes)
    throw std::invalid_argument(path + ": " +
                                InputLimits::exceeded("max_input_bytes", limits.max_input_bytes,
                                                      "file size", long(st.st_size)));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open for reading");
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw std::invalid_argument(path + ": read error");
  return buf.str();
}

}  // namespace filtersynth::synthesis
