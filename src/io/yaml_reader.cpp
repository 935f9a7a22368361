#include "yaml_reader.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <sstream>

#include "underact/core/resource_limits.hpp"

namespace underact::io {
namespace {

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

// One walk over the parsed tree: nesting depth, node count (an alias counts at every use),
// duplicate and non-scalar keys.
class TreeCheck {
 public:
  explicit TreeCheck(const YamlReader& r) : r_(r) {}
  void walk(const YAML::Node& n, const std::string& path, int depth) {
    if (++count_ > limits::kMaxYamlNodes)
      r_.fail(n, path,
              "the file holds more than " + std::to_string(limits::kMaxYamlNodes) +
                  " YAML nodes (aliases counted at each use)");
    if (!n.IsMap() && !n.IsSequence()) return;
    if (depth >= limits::kMaxYamlDepth)
      r_.fail(n, path, "nested deeper than " + std::to_string(limits::kMaxYamlDepth) + " levels");
    if (n.IsSequence()) {
      for (size_t i = 0; i < n.size(); ++i) walk(n[i], YamlReader::index(path, i), depth + 1);
      return;
    }
    std::map<std::string, int> seen;  // key -> line
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar())
        r_.fail(it->first, path, "a key must be a plain name, not a list or mapping");
      const std::string key = it->first.Scalar();
      const std::string sub = YamlReader::join(path, excerpt(key));
      const auto [at, fresh] = seen.emplace(key, YamlReader::line(it->first));
      if (!fresh)
        r_.fail(it->first, sub,
                "given twice in one mapping (first on line " + std::to_string(at->second) + ")");
      walk(it->second, sub, depth + 1);
    }
  }

 private:
  const YamlReader& r_;
  long count_ = 0;
};

// Counts the nodes of one document (events of yaml-cpp's parser) and notes where it starts.
class DocumentProbe : public YAML::EventHandler {
 public:
  int nodes = 0, line = 0;
  void OnDocumentStart(const YAML::Mark& m) override { line = m.line + 1; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { note(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { note(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                const std::string&) override {
    note(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    note(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    note(m);
  }
  void OnMapEnd() override {}

 private:
  void note(const YAML::Mark& m) {
    if (nodes++ == 0) line = m.line + 1;
  }
};

// The line where a second document with content starts, or 0. yaml-cpp 0.7's LoadAll never
// returns on some malformed inputs (its parser keeps reporting empty documents), so the first
// document is loaded alone and the parser is asked for at most one more, only when the text
// has a document marker at the start of a line.
int second_document_line(const std::string& text) {
  const bool marker = text.rfind("---", 0) == 0 || text.rfind("...", 0) == 0 ||
                      text.find("\n---") != std::string::npos ||
                      text.find("\n...") != std::string::npos;
  if (!marker) return 0;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentProbe first, second;
    if (!parser.HandleNextDocument(first) || !parser.HandleNextDocument(second)) return 0;
    return second.nodes > 0 ? std::max(second.line, 1) : 0;
  } catch (const YAML::Exception&) {
    return 0;  // what follows the first document is malformed: not a document
  }
}

// Recursive-descent evaluator for number expressions; the nesting depth is bounded.
class Expr {
 public:
  Expr(const std::string& s, const std::map<std::string, double>& p) : s_(s), p_(p) {}
  double run() {
    if (s_.size() > limits::kMaxExpressionLength)
      throw std::string("longer than " + std::to_string(limits::kMaxExpressionLength) +
                        " characters");
    const double v = sum();
    skip();
    if (i_ != s_.size()) throw std::string("unexpected '") + s_[i_] + "'";
    return v;
  }

 private:
  struct Nest {  // one level of recursion
    explicit Nest(int& d) : d_(d) {
      if (++d_ > limits::kMaxExpressionDepth)
        throw std::string("nested deeper than " + std::to_string(limits::kMaxExpressionDepth) +
                          " levels");
    }
    ~Nest() { --d_; }
    int& d_;
  };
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
  // One level of nesting each: a parenthesis, a sign, a power's exponent.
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
    if (eat('^')) {
      Nest guard(depth_);
      return std::pow(b, power());
    }
    return b;
  }
  double unary() {
    if (eat('-')) {
      Nest guard(depth_);
      return -unary();
    }
    if (eat('+')) {
      Nest guard(depth_);
      return unary();
    }
    return atom();
  }
  double atom() {
    skip();
    if (eat('(')) {
      Nest guard(depth_);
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
      if (e == b) throw std::string("bad number");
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
        Nest guard(depth_);
        const double v = sum();
        if (!eat(')')) throw std::string("missing ')'");
        return std::sqrt(v);
      }
      if (name == "pi") return std::numbers::pi;
      auto it = p_.find(name);
      if (it == p_.end()) throw "unknown parameter '" + excerpt(name) + "'";
      return it->second;
    }
    throw std::string("unexpected '") + c + "'";
  }
  const std::string& s_;
  const std::map<std::string, double>& p_;
  size_t i_ = 0;
  int depth_ = 0;
};

}  // namespace

YAML::Node YamlReader::parse(const std::string& text) const {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw Error("nested deeper than " + std::to_string(limits::kMaxYamlDepth) + " levels", "",
                file_, e.mark.is_null() ? 0 : e.mark.line + 1);
  } catch (const YAML::ParserException& e) {
    throw Error("malformed YAML: " + e.msg, "", file_, e.mark.is_null() ? 0 : e.mark.line + 1);
  }
  if (const int line = second_document_line(text); line > 0)
    throw Error(
        "a second YAML document ('---'): a file holds one model or scenario, its first document",
        "", file_, line);
  TreeCheck(*this).walk(root, "", 0);
  return root;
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

int YamlReader::line_of(const YAML::Node& root, const std::string& field) {
  YAML::Node at = root;
  int ln = line(root);
  size_t i = 0;
  while (i < field.size()) {
    const YAML::Node& cur = at;  // const lookups never add keys
    YAML::Node next;
    if (field[i] == '[') {
      const size_t close = field.find(']', i);
      if (close == std::string::npos || !cur.IsSequence()) break;
      const size_t k = std::strtoul(field.c_str() + i + 1, nullptr, 10);
      if (k >= cur.size()) break;
      next.reset(cur[k]);
      ln = line(next);
      i = close + 1;
    } else {
      if (field[i] == '.') ++i;
      const size_t end = field.find_first_of(".[", i);
      const std::string key = field.substr(i, end == std::string::npos ? end : end - i);
      if (!cur.IsMap()) break;
      bool found = false;
      for (auto it = cur.begin(); it != cur.end() && !found; ++it)
        if (it->first.IsScalar() && it->first.Scalar() == key) {
          next.reset(it->second);
          ln = line(it->first);  // the key's own line, not its block's first child
          found = true;
        }
      if (!found) break;
      i = end == std::string::npos ? field.size() : end;
    }
    at.reset(next);
  }
  return ln;
}

void YamlReader::fail_at(const YAML::Node& root, const std::string& field,
                         const std::string& what) const {
  throw Error(what, field, file_, line_of(root, field));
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

void YamlReader::check_keys(const YAML::Node& map, const std::vector<std::string>& allowed,
                            const std::string& path) const {
  require_map(map, path);
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.Scalar();
    bool ok = false;
    for (const std::string& a : allowed) ok |= (key == a);
    if (!ok) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(it->first, join(path, excerpt(key)), "unknown field (allowed here: " + list + ")");
    }
  }
}

double YamlReader::evaluate(const std::string& text, const YAML::Node& at,
                            const std::string& path) const {
  try {
    return Expr(text, params_).run();
  } catch (const std::string& what) {
    fail(at, path, "not a number or a parameter expression ('" + excerpt(text) + "'): " + what);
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
  if (!std::isfinite(v)) fail(node, path, "must be finite (got '" + excerpt(s) + "')");
  if (std::abs(v) > limits::kMaxNumber)
    fail(node, path,
         "'" + excerpt(s) + "' is beyond the range of numbers underact accepts (|x| <= 1e12)");
  return v;
}

double YamlReader::number(const YAML::Node& map, const std::string& key, const std::string& path,
                          double fallback) const {
  YAML::Node n = map[key];
  if (!n.IsDefined() || n.IsNull()) return fallback;
  return number(n, join(path, key));
}

int YamlReader::integer(const YAML::Node& node, const std::string& path, int lo, int hi) const {
  const double v = number(node, path);
  if (v != std::floor(v)) fail(node, path, "expected a whole number");
  if (v < lo || v > hi)
    fail(node, path,
         "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " +
             excerpt(node.Scalar()) + ")");
  return static_cast<int>(v);
}

std::string YamlReader::string(const YAML::Node& node, const std::string& path) const {
  if (!node.IsDefined() || node.IsNull()) fail(node, path, "missing required text");
  if (!node.IsScalar()) fail(node, path, "expected a name (text)");
  // a NUL byte (YAML's "\0") would end the text for the system: a file name would name another
  // file, a name print cut short
  if (node.Scalar().find('\0') != std::string::npos) fail(node, path, "the text holds a NUL byte");
  return node.Scalar();
}

bool YamlReader::boolean(const YAML::Node& node, const std::string& path) const {
  const std::string s = string(node, path);
  if (s == "true" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "no" || s == "off") return false;
  fail(node, path, "expected true or false (got '" + excerpt(s) + "')");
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

Eigen::MatrixXd YamlReader::matrix(const YAML::Node& n, const std::string& path, int rows,
                                   int cols) const {
  if (!n.IsSequence() || static_cast<int>(n.size()) != rows)
    fail(n, path, "expected " + std::to_string(rows) + " rows of " + std::to_string(cols));
  Eigen::MatrixXd M(rows, cols);
  for (int i = 0; i < rows; ++i) {
    const auto row = numbers(n[i], index(path, i), cols);
    for (int j = 0; j < cols; ++j) M(i, j) = row[j];
  }
  return M;
}

void YamlReader::read_parameters(const YAML::Node& node, const std::string& path) {
  require_map(node, path);
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
    const std::string field = join(path, excerpt(key));
    if (!is_identifier(key))
      fail(it->first, field,
           "a parameter name is a letter or '_' followed by letters, digits and '_'");
    if (key == "pi" || key == "sqrt")
      fail(it->first, field, "'" + key + "' is reserved (a constant or function of expressions)");
    if (params_.count(key))
      fail(it->first, field,
           "parameter '" + key +
               "' is defined already (by this file or by the model it refers to); give it "
               "another name");
    params_[key] = number(it->second, field);
    if (const auto o = overrides_.find(key); o != overrides_.end()) {
      params_[key] = o->second;
      overridden_.insert(key);
    }
    own_.emplace_back(key, params_[key]);
  }
}

}  // namespace underact::io
