#include "filtersynth/lmi/sdpa.hpp"

#include "filtersynth/lmi/input_limits.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <unordered_set>
#include <vector>

namespace filtersynth::synthesis {
namespace {

// A number token: optional sign, digits with at most one '.', an optional exponent. No hex, no
// inf/nan, nothing after it (strtod alone accepts all of these).
bool is_decimal_number(std::string_view s) {
  size_t k = 0;
  if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
  size_t digits = 0;
  while (k < s.size() && std::isdigit(static_cast<unsigned char>(s[k]))) ++k, ++digits;
  if (k < s.size() && s[k] == '.') {
    ++k;
    while (k < s.size() && std::isdigit(static_cast<unsigned char>(s[k]))) ++k, ++digits;
  }
  if (digits == 0) return false;
  if (k < s.size() && (s[k] == 'e' || s[k] == 'E')) {
    ++k;
    if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
    size_t e = 0;
    while (k < s.size() && std::isdigit(static_cast<unsigned char>(s[k]))) ++k, ++e;
    if (e == 0) return false;
  }
  return k == s.size();
}

// Tokens of an SDPA file, read lazily: separators are blanks, commas and braces; a '"' or '*'
// line before the data is a comment, and '=' (as in "2 =mDIM"), '"' or '*' ends a data line.
class Cursor {
 public:
  Cursor(std::string_view text, std::string source) : s_(text), src_(std::move(source)) {
    advance();
  }
  bool done() const { return tok_.data() == nullptr; }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument(src_ + ":" + std::to_string(where_) + ": " + what);
  }
  // A count or index: a decimal integer (an integral real such as "2.0" is accepted too).
  long integer(const std::string& what, long lo, long hi) {
    const std::string_view t = take(what);
    double v = 0.0;
    if (!is_decimal_number(t) || !parse(t, &v) || v != std::floor(v))
      fail(what + ": an integer expected, " + found(t) + " found");
    if (v < double(lo) || v > double(hi))
      fail(what + ": an integer in " + std::to_string(lo) + ".." + std::to_string(hi) +
           " expected, " + found(t) + " found");
    return long(v);
  }
  double real(const std::string& what) {
    const std::string_view t = take(what);
    double v = 0.0;
    if (!is_decimal_number(t)) fail(what + ": a decimal number expected, " + found(t) + " found");
    if (!parse(t, &v)) fail(what + ": a finite number expected, " + found(t) + " found");
    return v;
  }

 private:
  static bool parse(std::string_view t, double* v) {
    const std::string copy(t);
    char* end = nullptr;
    *v = std::strtod(copy.c_str(), &end);
    return end == copy.c_str() + copy.size() && std::isfinite(*v);
  }
  std::string_view take(const std::string& what) {
    if (done()) fail(what + " expected, the end of the file found");
    const std::string_view t = tok_;
    where_ = tok_line_;
    advance();
    return t;
  }
  static std::string found(std::string_view t) { return quoted_token(t); }
  static bool separator(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == ',' || c == '{' || c == '}' || c == '(' ||
           c == ')';
  }
  // Moves tok_ to the next token (nullptr data at the end), counting lines.
  void advance() {
    for (;;) {
      while (i_ < s_.size() && separator(s_[i_])) ++i_;
      if (i_ == s_.size()) {
        tok_ = {};
        return;
      }
      const char c = s_[i_];
      if (c == '\n') {
        ++i_, ++line_;
        where_ = line_;
        continue;
      }
      if (c == '=' || c == '"' || c == '*') {  // a remark: skip to the end of the line
        while (i_ < s_.size() && s_[i_] != '\n') ++i_;
        continue;
      }
      const size_t b = i_;
      while (i_ < s_.size() && !separator(s_[i_]) && s_[i_] != '\n') ++i_;
      tok_ = s_.substr(b, i_ - b);
      tok_line_ = line_;
      for (char ch : tok_)
        if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
          where_ = line_;
          fail("a number expected, a control character in " + found(tok_) + " found");
        }
      return;
    }
  }
  std::string_view s_;
  std::string src_;
  size_t i_ = 0;
  int line_ = 1, tok_line_ = 1, where_ = 1;
  std::string_view tok_;
};

}  // namespace

SdpProblem read_sdpa_text(std::string_view text, const std::string& source,
                          const InputLimits& limits) {
  Cursor cur(text, source);
  if (cur.done()) {
    const bool blank = text.find_first_not_of(" \t\r\n") == std::string_view::npos;
    cur.fail(text.empty() ? std::string("SDPA data expected, an empty file found")
             : blank      ? "SDPA data expected, only blanks and line breaks found"
                          : "SDPA data expected, only comment lines found");
  }
  const long m = cur.integer("number of variables (mDIM)", 0, std::numeric_limits<int>::max());
  if (m > limits.max_variables)
    cur.fail(
        InputLimits::exceeded("max_variables", limits.max_variables, "number of variables", m));
  if (m == 0) cur.fail("number of variables (mDIM): at least 1 expected, 0 found");
  const long nb = cur.integer("number of blocks (nBLOCK)", 1, std::numeric_limits<int>::max());
  if (nb > limits.max_blocks)
    cur.fail(InputLimits::exceeded("max_blocks", limits.max_blocks, "number of blocks", nb));
  if (nb * (m + 1) > limits.max_incidence)
    cur.fail(InputLimits::exceeded("max_incidence", limits.max_incidence,
                                   "blocks x (variables + 1) =", nb * (m + 1)));
  std::vector<long> sizes(static_cast<size_t>(nb));
  long dense = 0;
  for (long b = 0; b < nb; ++b) {
    const std::string what = "size of block " + std::to_string(b + 1);
    sizes[size_t(b)] =
        cur.integer(what, -std::numeric_limits<int>::max(), std::numeric_limits<int>::max());
    const long n = std::abs(sizes[size_t(b)]);
    if (n == 0) cur.fail(what + ": a non-zero size expected, 0 found");
    if (n > limits.max_block_size)
      cur.fail(InputLimits::exceeded("max_block_size", limits.max_block_size, what, n));
    dense += n * (n + 1) / 2;
    if (dense > limits.max_dense_entries)
      cur.fail(InputLimits::exceeded("max_dense_entries", limits.max_dense_entries,
                                     "dense storage of the blocks so far", dense));
  }
  SdpProblem p;
  p.c.resize(m);
  for (long i = 0; i < m; ++i) p.c[i] = cur.real("c_" + std::to_string(i + 1));
  std::vector<std::vector<Eigen::Triplet<double>>> trip(static_cast<size_t>(nb));
  // Entries seen, per block: (matrix, i, j) packed into one 64-bit key (i, j <= max_block_size).
  std::vector<std::unordered_set<unsigned long long>> seen(static_cast<size_t>(nb));
  std::vector<char> used(static_cast<size_t>(m), 0);
  long entries = 0;
  while (!cur.done()) {
    const long mat = cur.integer("matrix number", 0, m);
    const long blk = cur.integer("block number", 1, nb);
    const long n = std::abs(sizes[size_t(blk - 1)]);
    const std::string where = " of block " + std::to_string(blk);
    long i = cur.integer("row index" + where, 1, n), j = cur.integer("column index" + where, 1, n);
    const double v = cur.real("entry value");
    if (++entries > limits.max_entries)
      cur.fail(
          InputLimits::exceeded("max_entries", limits.max_entries, "number of entries", entries));
    if (i > j) std::swap(i, j);
    if (sizes[size_t(blk - 1)] < 0 && i != j)
      cur.fail("block " + std::to_string(blk) + " is diagonal (LP): a diagonal entry expected, (" +
               std::to_string(i) + "," + std::to_string(j) + ") found");
    const auto key = (static_cast<unsigned long long>(mat) << 40) |
                     (static_cast<unsigned long long>(i) << 20) |
                     static_cast<unsigned long long>(j);
    if (!seen[size_t(blk - 1)].insert(key).second)
      cur.fail("entry (" + std::to_string(i) + "," + std::to_string(j) + ") of matrix " +
               std::to_string(mat) + ", block " + std::to_string(blk) + " given twice");
    if (mat > 0 && v != 0.0) used[size_t(mat - 1)] = 1;
    // F_0 = G_0, F_i = -G_i (see the header).
    const int col = mat == 0 ? int(m) : int(mat - 1);
    trip[size_t(blk - 1)].emplace_back(int(SdpBlock::packed_index(int(i - 1), int(j - 1))), col,
                                       mat == 0 ? v : -v);
  }
  for (long i = 0; i < m; ++i)
    if (!used[size_t(i)])
      throw std::invalid_argument(
          source + ": variable x" + std::to_string(i + 1) +
          " has no nonzero entry in any block (every variable must enter the constraints)");
  for (long b = 0; b < nb; ++b) {
    SdpBlock blk;
    blk.name = "block " + std::to_string(b + 1);
    blk.size = int(std::abs(sizes[size_t(b)]));
    blk.diagonal = sizes[size_t(b)] < 0;
    blk.data.resize(Eigen::Index(blk.size) * (blk.size + 1) / 2, m + 1);
    blk.data.setFromTriplets(trip[size_t(b)].begin(), trip[size_t(b)].end());
    blk.data.prune([](Eigen::Index, Eigen::Index, double v) { return v != 0.0; });
    p.blocks.push_back(std::move(blk));
  }
  for (long i = 0; i < m; ++i) p.variable_names.push_back("x" + std::to_string(i + 1));
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  return p;
}

SdpProblem read_sdpa(std::istream& in, const std::string& source, const InputLimits& limits) {
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, size_t(in.gcount()));
    if (long(text.size()) > limits.max_input_bytes)
      throw std::invalid_argument(source + ": " +
                                  InputLimits::exceeded("max_input_bytes", limits.max_input_bytes,
                                                        "input size", long(text.size())));
  }
  return read_sdpa_text(text, source, limits);
}

SdpProblem read_sdpa_file(const std::string& path, const InputLimits& limits) {
  return read_sdpa_text(read_input_file(path, limits), path, limits);
}

void write_sdpa(const SdpProblem& p, std::ostream& out) {
  p.validate();
  const int m = p.num_variables();
  char buf[64];
  out << "\"filtersynth SDPA export: min c'x s.t. sum x_i F_i - F_0 >= 0";
  if (p.c0 != 0.0) {
    std::snprintf(buf, sizeof buf, "%.17g", p.c0);
    out << "; objective constant c0 = " << buf << " not included";
  }
  out << "\n" << m << " =mDIM\n" << p.blocks.size() << " =nBLOCK\n";
  for (size_t b = 0; b < p.blocks.size(); ++b)
    out << (b ? " " : "") << (p.blocks[b].diagonal ? -p.blocks[b].size : p.blocks[b].size);
  out << " =bLOCKsTRUCT\n";
  for (int i = 0; i < m; ++i) {
    std::snprintf(buf, sizeof buf, "%.17g", p.c[i]);
    out << (i ? " " : "") << buf;
  }
  out << "\n";
  auto emit = [&](int mat, int col) {
    for (size_t b = 0; b < p.blocks.size(); ++b) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(p.blocks[b].data, col); it; ++it) {
        const auto [r, c] = SdpBlock::unpack_index(it.row());
        std::snprintf(buf, sizeof buf, "%.17g", mat == 0 ? it.value() : -it.value());
        out << mat << " " << b + 1 << " " << r + 1 << " " << c + 1 << " " << buf << "\n";
      }
    }
  };
  emit(0, m);
  for (int i = 0; i < m; ++i) emit(i + 1, i);
}

void write_sdpa_file(const SdpProblem& p, const std::string& path) {
  p.validate();
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error(path + ": cannot write (temporary file " + tmp + ")");
    write_sdpa(p, out);
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename " + tmp + " into place");
  }
}

}  // namespace filtersynth::synthesis
