#include "underact/model/linear_expr.hpp"

#include <cctype>
#include <cstdlib>

#include "underact/core/error.hpp"
#include "underact/core/resource_limits.hpp"

namespace underact {
namespace {

class Parser {
 public:
  Parser(const std::string& s, int n, const NameResolver& r) : s_(s), n_(n), resolve_(r) {}

  LinearForm parse() {
    if (s_.size() > limits::kMaxExpressionLength)
      throw Error("expression longer than " + std::to_string(limits::kMaxExpressionLength) +
                  " characters ('" + excerpt(s_) + "')");
    LinearForm f = expr();
    skip();
    if (pos_ != s_.size()) fail("unexpected '" + std::string(1, s_[pos_]) + "'");
    return f;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw Error("in expression '" + excerpt(s_) + "' at column " + std::to_string(pos_ + 1) + ": " +
                what);
  }
  struct Nest {  // one level of recursion, bounded
    Nest(Parser& p) : p_(p) {
      if (++p_.depth_ > limits::kMaxExpressionDepth)
        p_.fail("nested deeper than " + std::to_string(limits::kMaxExpressionDepth) + " levels");
    }
    ~Nest() { --p_.depth_; }
    Parser& p_;
  };
  void skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  LinearForm constant(double c) const { return {Eigen::VectorXd::Zero(n_), c}; }
  static bool is_constant(const LinearForm& f) { return f.coefficients.isZero(0.0); }

  LinearForm expr() {
    LinearForm f = term();
    for (;;) {
      skip();
      if (pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-')) {
        const double sign = s_[pos_++] == '+' ? 1.0 : -1.0;
        LinearForm g = term();
        f.coefficients += sign * g.coefficients;
        f.constant += sign * g.constant;
      } else {
        return f;
      }
    }
  }

  LinearForm term() {
    LinearForm f = factor();
    for (;;) {
      skip();
      if (pos_ < s_.size() && (s_[pos_] == '*' || s_[pos_] == '/')) {
        const char op = s_[pos_++];
        const size_t at = pos_;
        LinearForm g = factor();
        if (op == '*') {
          if (is_constant(g)) {
            f.coefficients *= g.constant;
            f.constant *= g.constant;
          } else if (is_constant(f)) {
            g.coefficients *= f.constant;
            g.constant *= f.constant;
            f = g;
          } else {
            pos_ = at;
            fail("product of two terms that depend on q: the output must be linear in q");
          }
        } else {
          if (!is_constant(g)) {
            pos_ = at;
            fail("division by a term that depends on q: the output must be linear in q");
          }
          if (g.constant == 0.0) {
            pos_ = at;
            fail("division by zero");
          }
          f.coefficients /= g.constant;
          f.constant /= g.constant;
        }
      } else {
        return f;
      }
    }
  }

  // One level of nesting each: a parenthesis, a sign.
  LinearForm factor() {
    skip();
    if (pos_ >= s_.size()) fail("expression ends early");
    const char c = s_[pos_];
    if (c == '+' || c == '-') {
      ++pos_;
      Nest guard(*this);
      LinearForm f = factor();
      if (c == '-') {
        f.coefficients = -f.coefficients;
        f.constant = -f.constant;
      }
      return f;
    }
    if (c == '(') {
      ++pos_;
      Nest guard(*this);
      LinearForm f = expr();
      skip();
      if (pos_ >= s_.size() || s_[pos_] != ')') fail("missing ')'");
      ++pos_;
      return f;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      const char* begin = s_.c_str() + pos_;
      char* end = nullptr;
      const double v = std::strtod(begin, &end);
      if (end == begin) fail("bad number");
      pos_ += static_cast<size_t>(end - begin);
      return constant(v);
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const size_t start = pos_;
      while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) ||
                                  s_[pos_] == '_' || s_[pos_] == '.'))
        ++pos_;
      const std::string name = s_.substr(start, pos_ - start);
      LinearForm f = constant(0.0);
      if (!resolve_(name, f)) {
        pos_ = start;
        fail("unknown name '" + excerpt(name) +
             "' (expected a coordinate or a point component like P.x)");
      }
      return f;
    }
    fail("unexpected '" + std::string(1, c) + "'");
  }

  const std::string& s_;
  int n_;
  const NameResolver& resolve_;
  size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace

LinearForm parse_linear_expression(const std::string& text, int n, const NameResolver& resolve) {
  return Parser(text, n, resolve).parse();
}

}  // namespace underact
