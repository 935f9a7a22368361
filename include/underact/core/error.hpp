#pragma once
/// \file core/error.hpp
/// The one exception type of underact. Only construction and loading throw; solver steps
/// report a Status instead.

#include <stdexcept>
#include <string>
#include <string_view>

namespace underact {

/// Error raised while building or loading a model, scenario or input file.
/// The message names the file, line and field where they are known, in the form
/// `file:line: field 'path.to.field': what is wrong`.
class Error : public std::runtime_error {
 public:
  /// \param what   what is wrong, in plain words
  /// \param field  dotted path of the offending field (e.g. `elements[3].mass`), may be empty
  /// \param file   the file being read, may be empty (builder API)
  /// \param line   1-based line number, 0 when unknown
  explicit Error(std::string what, std::string field = {}, std::string file = {}, int line = 0);

  /// The bare description without location.
  const std::string& description() const { return what_; }
  /// Dotted field path, possibly empty.
  const std::string& field() const { return field_; }
  /// File name, possibly empty.
  const std::string& file() const { return file_; }
  /// 1-based line, 0 when unknown.
  int line() const { return line_; }

  /// The same error placed in a file at a line, with `prefix` prepended to its field path
  /// (`prefix.field`). Fields already located in a file are kept.
  Error located(const std::string& file, int line, const std::string& prefix) const;
  /// The same error with `prefix` prepended to its field path, unless it is located in a file
  /// already: a field of a part (`dt`) as a field of the whole (`controller.dt`).
  Error within(const std::string& prefix) const;

 private:
  static std::string format(const std::string& what, const std::string& field,
                            const std::string& file, int line);
  std::string what_, field_, file_;
  int line_;
};

/// A piece of input text for an error message: the text itself when it is short, else its first
/// limits::kMaxEcho characters and its length ("1234567... (10485760 characters)"), so that a
/// huge field never floods the terminal.
std::string excerpt(std::string_view text);

/// A number for an error message, to six significant digits ("0", "2.5e-07", "nan").
std::string number_text(double v);

}  // namespace underact
