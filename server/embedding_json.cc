#include "server/embedding_json.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <vector>

namespace kenning::server {
namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

class Scanner {
 public:
  explicit Scanner(std::string_view text) : s_(text) {}

  size_t pos() const { return i_; }
  bool done() const { return i_ >= s_.size(); }
  char peek() const { return done() ? '\0' : s_[i_]; }
  void SkipSpace() {
    while (!done() && IsSpace(s_[i_])) ++i_;
  }
  bool Take(char c) {
    SkipSpace();
    if (peek() != c) return false;
    ++i_;
    return true;
  }

  // A string token starting at '"'; `raw` is its text between the quotes,
  // escapes left as they are.
  bool String(std::string_view* raw) {
    if (peek() != '"') return false;
    const size_t start = ++i_;
    while (!done()) {
      const char c = s_[i_];
      if (c == '\\') {
        i_ += 2;
      } else if (c == '"') {
        *raw = s_.substr(start, i_ - start);
        ++i_;
        return true;
      } else {
        ++i_;
      }
    }
    return false;
  }

  // Any value other than the embedding: skipped up to the ',' or '}' that
  // ends the member (strings and nesting respected, syntax left to the
  // ordinary parser).
  bool SkipValue() {
    int depth = 0;
    while (!done()) {
      const char c = s_[i_];
      if (c == '"') {
        std::string_view ignored;
        if (!String(&ignored)) return false;
        continue;
      }
      if (c == '[' || c == '{') {
        ++depth;
      } else if (c == ']' || c == '}') {
        if (depth == 0) return true;
        --depth;
      } else if (c == ',' && depth == 0) {
        return true;
      }
      ++i_;
    }
    return false;
  }

  // One strict JSON number (RFC 8259 grammar), parsed as a double. Without
  // an exponent part and with at most 15 significant digits and 22 fraction
  // digits (a robot's "0.1234"), the digits m and the fraction length k are
  // exact doubles, so m / 10^k is one correctly rounded division: the value
  // from_chars gives, at a fraction of its cost. Anything else goes to
  // from_chars.
  bool Number(double* out) {
    const size_t start = i_;
    const bool negative = peek() == '-';
    if (negative) ++i_;
    uint64_t digits = 0;
    int counted = 0, fraction = 0;
    auto take_digits = [&](bool in_fraction) {
      while (IsDigit(peek())) {
        if (counted < 19) digits = digits * 10 + static_cast<uint64_t>(peek() - '0');
        counted += digits > 0 || counted > 0;  // leading zeros add no significance
        fraction += in_fraction;
        ++i_;
      }
    };
    if (peek() == '0') {
      ++i_;
    } else if (IsDigit(peek())) {
      take_digits(false);
    } else {
      return false;
    }
    if (peek() == '.') {
      ++i_;
      if (!IsDigit(peek())) return false;
      take_digits(true);
    }
    bool exponent = false;
    if (peek() == 'e' || peek() == 'E') {
      exponent = true;
      ++i_;
      if (peek() == '+' || peek() == '-') ++i_;
      if (!IsDigit(peek())) return false;
      while (IsDigit(peek())) ++i_;
    }
    static constexpr double kPowers[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                         1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                         1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    if (!exponent && counted <= 15 && fraction <= 22) {
      const double x = static_cast<double>(digits) / kPowers[fraction];
      *out = negative ? -x : x;
      return true;
    }
    const char* first = s_.data() + start;
    const char* last = s_.data() + i_;
    auto [end, ec] = std::from_chars(first, last, *out);
    return ec == std::errc() && end == last;
  }

 private:
  std::string_view s_;
  size_t i_ = 0;
};

// The numbers of a flat array starting at '['; false unless every element
// is a number finite as a float and there are 1..max of them.
bool Numbers(Scanner& in, size_t max_numbers, std::vector<float>* out) {
  if (!in.Take('[')) return false;
  for (;;) {
    in.SkipSpace();
    double x;
    if (out->size() >= max_numbers || !in.Number(&x)) return false;
    if (!std::isfinite(x) || std::abs(x) > 3.0e38) return false;
    out->push_back(static_cast<float>(x));
    if (in.Take(']')) return true;
    if (!in.Take(',')) return false;
  }
}

}  // namespace

std::optional<SplitBody> SplitEmbedding(std::string_view body, size_t max_numbers) {
  Scanner in(body);
  if (!in.Take('{')) return std::nullopt;
  thread_local std::vector<float> numbers;
  numbers.clear();
  size_t array_start = 0, array_end = 0;
  bool found = false;
  if (!in.Take('}')) {
    for (;;) {
      in.SkipSpace();
      std::string_view key;
      if (!in.String(&key) || !in.Take(':')) return std::nullopt;
      in.SkipSpace();
      if (key == "embedding") {
        if (found) return std::nullopt;  // a repeated key: the ordinary parser decides
        found = true;
        array_start = in.pos();
        if (!Numbers(in, max_numbers, &numbers)) return std::nullopt;
        array_end = in.pos();
      } else if (!in.SkipValue()) {
        return std::nullopt;
      }
      if (in.Take('}')) break;
      if (!in.Take(',')) return std::nullopt;
    }
  }
  if (!found) return std::nullopt;
  SplitBody out;
  out.embedding =
      Eigen::Map<const search::Vector>(numbers.data(), static_cast<Eigen::Index>(numbers.size()));
  out.rest.reserve(body.size() - (array_end - array_start) + 4);
  out.rest.append(body.substr(0, array_start)).append("null").append(body.substr(array_end));
  return out;
}

}  // namespace kenning::server
