#pragma once
// Private helper: typed, located access to yaml-cpp nodes. Every failure throws underact::Error
// naming the file, the 1-based line and the dotted field path.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <initializer_list>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "underact/core/error.hpp"
#include "underact/core/names.hpp"

namespace underact::io {

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  /// Parses a whole file's text (already read). Syntax errors are located; so are a second
  /// document (`---`), nesting deeper than limits::kMaxYamlDepth, more than
  /// limits::kMaxYamlNodes nodes (alias expansion included), a key given twice in one mapping and a
  /// key that is not a plain name.
  YAML::Node parse(const std::string& text) const;

  const std::string& file() const { return file_; }
  static int line(const YAML::Node& n);

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field,
                         const std::string& what) const;
  /// Fails at the deepest node of `root` along the dotted `field` (e.g. `plant.delay_samples`,
  /// `elements[2].mass`) that exists: for checks made after the field was read.
  [[noreturn]] void fail_at(const YAML::Node& root, const std::string& field,
                            const std::string& what) const;
  /// The line of the deepest key (or list entry) of `root` along the dotted path `field` that
  /// exists.
  static int line_of(const YAML::Node& root, const std::string& field);

  /// The child `key` of the mapping `map` (at path `path`); throws if missing.
  YAML::Node require(const YAML::Node& map, const std::string& key, const std::string& path) const;
  /// Rejects keys outside `allowed` (catches typos such as `mas:`).
  void check_keys(const YAML::Node& map, const std::vector<std::string>& allowed,
                  const std::string& path) const;
  void check_keys(const YAML::Node& map, std::initializer_list<const char*> allowed,
                  const std::string& path) const {
    check_keys(map, std::vector<std::string>(allowed.begin(), allowed.end()), path);
  }
  void require_map(const YAML::Node& node, const std::string& path) const;

  /// A number: a YAML number, or a string expression of parameters (+ - * / ^, parentheses,
  /// `pi`, sqrt(), e.g. "m_SU * L34^2 / 12"). Finite and at most limits::kMaxNumber in size.
  double number(const YAML::Node& node, const std::string& path) const;
  double number(const YAML::Node& map, const std::string& key, const std::string& path,
                double fallback) const;
  /// A whole number in [lo, hi].
  int integer(const YAML::Node& node, const std::string& path, int lo = -1000000000,
              int hi = 1000000000) const;
  std::string string(const YAML::Node& node, const std::string& path) const;
  /// One of the names of E's name table (core/names.hpp).
  template <class E>
  E choice(const YAML::Node& node, const std::string& path) const {
    const std::string text = string(node, path);
    try {
      return parse_name<E>(text, path);
    } catch (const Error& e) {
      fail(node, path, e.description());
    }
  }
  bool boolean(const YAML::Node& node, const std::string& path) const;
  /// A list of numbers; `size` < 0 accepts any length.
  std::vector<double> numbers(const YAML::Node& node, const std::string& path, int size) const;
  std::vector<std::string> strings(const YAML::Node& node, const std::string& path, int size) const;
  /// A rows x cols matrix as a list of `rows` lists of `cols` numbers.
  Eigen::MatrixXd matrix(const YAML::Node& node, const std::string& path, int rows, int cols) const;

  /// Named constants usable in number expressions.
  void set_parameter(const std::string& name, double value) { params_[name] = value; }
  const std::map<std::string, double>& parameters() const { return params_; }
  /// Reads a `parameters:` mapping (values may refer to earlier parameters). A name must be an
  /// identifier, not a reserved word (pi, sqrt), and not one already defined (a scenario may
  /// add parameters to its model's, not change them).
  void read_parameters(const YAML::Node& node, const std::string& path);
  /// Values that read_parameters gives the parameters of these names instead of the file's (a
  /// model built again with other parameters); `overridden()` names those met so far.
  void override_parameters(const std::map<std::string, double>& values) { overrides_ = values; }
  const std::set<std::string>& overridden() const { return overridden_; }
  /// The parameters read_parameters read from this file, in their order, with their values.
  const std::vector<std::pair<std::string, double>>& own_parameters() const { return own_; }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string index(const std::string& path, size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }

 private:
  double evaluate(const std::string& text, const YAML::Node& at, const std::string& path) const;
  std::string file_;
  std::map<std::string, double> params_;
  std::map<std::string, double> overrides_;
  std::set<std::string> overridden_;
  std::vector<std::pair<std::string, double>> own_;
};

}  // namespace underact::io
