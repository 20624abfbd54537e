#include "filtersynth/lmi/sdpa.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unordered_set>
#include <vector>

namespace filtersynth::synthesis {
namespace {

struct Token {
  std::string text;
  int line;
};

std::vector<Token> tokenize(std::istream& in) {
  std::vector<Token> out;
  std::string line;
  int n = 0;
  bool header_done = false;
  while (std::getline(in, line)) {
    ++n;
    if (!header_done) {
      const auto first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos) continue;
      if (line[first] == '"' || line[first] == '*') continue;  // leading comment lines
      header_done = true;
    }
    // Split by hand: an istringstream per line was most of the reading time of dense files.
    auto separator = [](char ch) {
      return ch == ' ' || ch == ',' || ch == '{' || ch == '}' || ch == '(' || ch == ')' ||
             ch == '\r' || ch == '\t';
    };
    for (size_t k = 0; k < line.size();) {
      while (k < line.size() && separator(line[k])) ++k;
      if (k == line.size()) break;
      const size_t e = std::find_if(line.begin() + long(k), line.end(), separator) - line.begin();
      if (line[k] == '=' || line[k] == '"' || line[k] == '*')
        break;  // "=mDIM"-style remarks end the line
      out.push_back({line.substr(k, e - k), n});
      k = e;
    }
  }
  return out;
}

class Cursor {
 public:
  Cursor(std::vector<Token> t, std::string src) : t_(std::move(t)), src_(std::move(src)) {}
  bool done() const { return k_ >= t_.size(); }
  [[noreturn]] void fail(const std::string& what) const {
    const int line = k_ < t_.size() ? t_[k_].line : (t_.empty() ? 0 : t_.back().line);
    throw std::invalid_argument(src_ + ":" + std::to_string(line) + ": " + what);
  }
  long integer(const std::string& what) {
    if (done()) fail(what + " expected, end of file found");
    const std::string& s = t_[k_].text;
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (errno || *end != '\0') {
      // Accept integral reals such as "2.0" for counts.
      const double d = std::strtod(s.c_str(), &end);
      if (*end != '\0' || d != std::floor(d) || std::abs(d) > 1e9)
        fail(what + " (an integer) expected, '" + s + "' found");
      ++k_;
      return long(d);
    }
    ++k_;
    return v;
  }
  double real(const std::string& what) {
    if (done()) fail(what + " expected, end of file found");
    const std::string& s = t_[k_].text;
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (*end != '\0') fail(what + " (a number) expected, '" + s + "' found");
    if (!std::isfinite(v)) fail(what + ": finite number expected, '" + s + "' found");
    ++k_;
    return v;
  }

 private:
  std::vector<Token> t_;
  std::string src_;
  size_t k_ = 0;
};

}  // namespace

SdpProblem read_sdpa(std::istream& in, const std::string& source) {
  Cursor cur(tokenize(in), source);
  if (cur.done()) cur.fail("SDPA data expected, empty input found");
  const long m = cur.integer("number of constraint matrices m");
  if (m < 0 || m > 10000000)
    cur.fail("number of constraint matrices m >= 0 expected, " + std::to_string(m) + " found");
  const long nb = cur.integer("number of blocks");
  if (nb < 1 || nb > 1000000)
    cur.fail("number of blocks >= 1 expected, " + std::to_string(nb) + " found");
  SdpProblem p;
  std::vector<long> sizes(nb);
  for (long b = 0; b < nb; ++b) {
    sizes[b] = cur.integer("size of block " + std::to_string(b + 1));
    if (sizes[b] == 0 || std::abs(sizes[b]) > 100000)
      cur.fail("size of block " + std::to_string(b + 1) + ": non-zero size expected");
  }
  p.c.resize(m);
  for (long i = 0; i < m; ++i) p.c[i] = cur.real("c_" + std::to_string(i + 1));
  std::vector<std::vector<Eigen::Triplet<double>>> trip(nb);
  // Entries seen, per block: hash set of (matrix, i, j) packed into one 64-bit key.
  std::vector<std::unordered_set<unsigned long long>> seen(static_cast<size_t>(nb));
  while (!cur.done()) {
    const long mat = cur.integer("matrix number");
    if (mat < 0 || mat > m)
      cur.fail("matrix number in 0.." + std::to_string(m) + " expected, " + std::to_string(mat) +
               " found");
    const long blk = cur.integer("block number");
    if (blk < 1 || blk > nb)
      cur.fail("block number in 1.." + std::to_string(nb) + " expected, " + std::to_string(blk) +
               " found");
    const long n = std::abs(sizes[blk - 1]);
    long i = cur.integer("row index"), j = cur.integer("column index");
    if (i < 1 || i > n || j < 1 || j > n) {
      cur.fail("entry (" + std::to_string(i) + "," + std::to_string(j) + ") of block " +
               std::to_string(blk) + ": indices in 1.." + std::to_string(n) + " expected");
    }
    const double v = cur.real("entry value");
    if (i > j) std::swap(i, j);
    if (sizes[blk - 1] < 0 && i != j) {
      cur.fail("block " + std::to_string(blk) + " is diagonal (LP): off-diagonal entry (" +
               std::to_string(i) + "," + std::to_string(j) + ") found");
    }
    const unsigned long long key =
        (static_cast<unsigned long long>(mat) * 100001ULL + static_cast<unsigned long long>(i)) *
            100001ULL +
        static_cast<unsigned long long>(j);
    if (!seen[size_t(blk - 1)].insert(key).second) {
      cur.fail("entry (" + std::to_string(i) + "," + std::to_string(j) + ") of matrix " +
               std::to_string(mat) + ", block " + std::to_string(blk) + " given twice");
    }
    // F_0 = G_0, F_i = -G_i (see the header).
    const int col = mat == 0 ? int(m) : int(mat - 1);
    trip[blk - 1].emplace_back(int(SdpBlock::packed_index(int(i - 1), int(j - 1))), col,
                               mat == 0 ? v : -v);
  }
  for (long b = 0; b < nb; ++b) {
    SdpBlock blk;
    blk.name = "block " + std::to_string(b + 1);
    blk.size = int(std::abs(sizes[b]));
    blk.diagonal = sizes[b] < 0;
    blk.data.resize(Eigen::Index(blk.size) * (blk.size + 1) / 2, m + 1);
    blk.data.setFromTriplets(trip[b].begin(), trip[b].end());
    blk.data.prune([](Eigen::Index, Eigen::Index, double v) { return v != 0.0; });
    p.blocks.push_back(std::move(blk));
  }
  for (long i = 0; i < m; ++i) p.variable_names.push_back("x" + std::to_string(i + 1));
  p.validate();
  return p;
}

SdpProblem read_sdpa_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open SDPA file");
  return read_sdpa(in, path);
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
