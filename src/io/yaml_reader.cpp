#include "yaml_reader.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <set>

namespace underact::io {

YAML::Node YamlReader::parse(const std::string& text) const {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw Error("malformed YAML: " + e.msg, "", file_, e.mark.is_null() ? 0 : e.mark.line + 1);
  }
}

int YamlReader::line(const YAML::Node& n) {
  if (!n.IsDefined()) return 0;
  const YAML::Mark mk = n.Mark();
  return mk.is_null() ? 0 : mk.line + 1;
}

void YamlReader::fail(const YAML::Node& at, const std::string& field,
                      const std::string& what) const {
  throw Error(what, field, file_, line(at));
}

void YamlReader::require_map(const YAML::Node& node, const std::string& path) const {
  if (!node.IsMap()) fail(node, path, "expected a mapping (key: value)");
}

YAML::Node YamlReader::require(const YAML::Node& map, const std::string& key,
                               const std::string& path) const {
  require_map(map, path);
  YAML::Node n = map[key];
  if (!n.IsDefined() || n.IsNull()) fail(map, join(path, key), "missing required field");
  return n;
}

void YamlReader::check_keys(const YAML::Node& map, std::initializer_list<const char*> allowed,
                            const std::string& path) const {
  require_map(map, path);
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.Scalar();
    bool ok = false;
    for (const char* a : allowed) ok |= (key == a);
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(it->first, join(path, key), "unknown field (allowed here: " + list + ")");
    }
  }
}

namespace {

// Recursive-descent evaluator for number expressions.
class Expr {
 public:
  Expr(const std::string& s, const std::map<std::string, double>& p) : s_(s), p_(p) {}
  double run() {
    const double v = sum();
    skip();
    if (i_ != s_.size()) throw std::string("unexpected '") + s_[i_] + "'";
    return v;
  }

 private:
  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool eat(char c) {
    skip();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  double sum() {
    double v = product();
    for (;;) {
      if (eat('+'))
        v += product();
      else if (eat('-'))
        v -= product();
      else
        return v;
    }
  }
  double product() {
    double v = power();
    for (;;) {
      if (eat('*'))
        v *= power();
      else if (eat('/'))
        v /= power();
      else
        return v;
    }
  }
  double power() {
    const double b = unary();
    if (eat('^')) return std::pow(b, power());
    return b;
  }
  double unary() {
    if (eat('-')) return -unary();
    if (eat('+')) return unary();
    return atom();
  }
  double atom() {
    skip();
    if (eat('(')) {
      const double v = sum();
      if (!eat(')')) throw std::string("missing ')'");
      return v;
    }
    if (i_ >= s_.size()) throw std::string("expression ends early");
    const char c = s_[i_];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      const char* b = s_.c_str() + i_;
      char* e = nullptr;
      const double v = std::strtod(b, &e);
      i_ += static_cast<size_t>(e - b);
      return v;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const size_t st = i_;
      while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_'))
        ++i_;
      const std::string name = s_.substr(st, i_ - st);
      if (name == "sqrt") {
        if (!eat('(')) throw std::string("expected '(' after sqrt");
        const double v = sum();
        if (!eat(')')) throw std::string("missing ')'");
        return std::sqrt(v);
      }
      if (name == "pi") return std::numbers::pi;
      auto it = p_.find(name);
      if (it == p_.end()) throw "unknown parameter '" + name + "'";
      return it->second;
    }
    throw std::string("unexpected '") + c + "'";
  }
  const std::string& s_;
  const std::map<std::string, double>& p_;
  size_t i_ = 0;
};

}  // namespace

double YamlReader::evaluate(const std::string& text, const YAML::Node& at,
                            const std::string& path) const {
  try {
    return Expr(text, params_).run();
  } catch (const std::string& what) {
    fail(at, path, "not a number or a parameter expression ('" + text + "'): " + what);
  }
}

double YamlReader::number(const YAML::Node& node, const std::string& path) const {
  if (!node.IsDefined() || node.IsNull()) fail(node, path, "missing required number");
  if (!node.IsScalar()) fail(node, path, "expected a number");
  const std::string& s = node.Scalar();
  double v = 0.0;
  // Plain YAML numbers first; quoted or unparsable text goes to the expression evaluator.
  const char* b = s.c_str();
  char* e = nullptr;
  v = std::strtod(b, &e);
  bool plain = e != b;
  while (plain && *e && std::isspace(static_cast<unsigned char>(*e))) ++e;
  if (!(plain && *e == '\0')) v = evaluate(s, node, path);
  if (!std::isfinite(v)) fail(node, path, "must be finite (got '" + s + "')");
  return v;
}

double YamlReader::number(const YAML::Node& map, const std::string& key, const std::string& path,
                          double fallback) const {
  YAML::Node n = map[key];
  if (!n.IsDefined() || n.IsNull()) return fallback;
  return number(n, join(path, key));
}

int YamlReader::integer(const YAML::Node& node, const std::string& path) const {
  const double v = number(node, path);
  if (v != std::floor(v) || std::abs(v) > 1e9) fail(node, path, "expected an integer");
  return static_cast<int>(v);
}

std::string YamlReader::string(const YAML::Node& node, const std::string& path) const {
  if (!node.IsDefined() || node.IsNull()) fail(node, path, "missing required text");
  if (!node.IsScalar()) fail(node, path, "expected a name (text)");
  return node.Scalar();
}

bool YamlReader::boolean(const YAML::Node& node, const std::string& path) const {
  const std::string s = string(node, path);
  if (s == "true" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "no" || s == "off") return false;
  fail(node, path, "expected true or false (got '" + s + "')");
}

std::vector<double> YamlReader::numbers(const YAML::Node& node, const std::string& path,
                                        int size) const {
  if (!node.IsSequence()) fail(node, path, "expected a list of numbers, e.g. [0, 1]");
  if (size >= 0 && static_cast<int>(node.size()) != size)
    fail(node, path,
         "expected " + std::to_string(size) + " numbers, got " + std::to_string(node.size()));
  std::vector<double> v;
  for (size_t i = 0; i < node.size(); ++i) v.push_back(number(node[i], index(path, i)));
  return v;
}

std::vector<std::string> YamlReader::strings(const YAML::Node& node, const std::string& path,
                                             int size) const {
  if (!node.IsSequence()) fail(node, path, "expected a list of names, e.g. [a, b]");
  if (size >= 0 && static_cast<int>(node.size()) != size)
    fail(node, path,
         "expected " + std::to_string(size) + " names, got " + std::to_string(node.size()));
  std::vector<std::string> v;
  for (size_t i = 0; i < node.size(); ++i) v.push_back(string(node[i], index(path, i)));
  return v;
}

void YamlReader::read_parameters(const YAML::Node& node, const std::string& path) {
  require_map(node, path);
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (key.empty() || !(std::isalpha(static_cast<unsigned char>(key[0])) || key[0] == '_'))
      fail(it->first, join(path, key), "parameter names must start with a letter");
    params_[key] = number(it->second, join(path, key));
  }
}

}  // namespace underact::io
