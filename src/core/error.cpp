#include "underact/core/error.hpp"

#include <cstdio>

#include "underact/core/resource_limits.hpp"

namespace underact {

Error::Error(std::string what, std::string field, std::string file, int line)
    : std::runtime_error(format(what, field, file, line)),
      what_(std::move(what)),
      field_(std::move(field)),
      file_(std::move(file)),
      line_(line) {}

std::string Error::format(const std::string& what, const std::string& field,
                          const std::string& file, int line) {
  std::string s;
  if (!file.empty()) {
    s += file;
    if (line > 0) {  // two appends: `":" + to_string` trips GCC 12's -Wrestrict (bug 105329)
      s += ':';
      s += std::to_string(line);
    }
    s += ": ";
  }
  if (!field.empty()) {
    s += "field '";
    s += field;
    s += "': ";
  }
  s += what;
  return s;
}

Error Error::located(const std::string& file, int line, const std::string& prefix) const {
  if (!file_.empty()) return *this;
  std::string f = prefix;
  if (!field_.empty()) f = prefix.empty() ? field_ : prefix + "." + field_;
  return Error(what_, f, file, line);
}

Error Error::within(const std::string& prefix) const {
  if (!file_.empty()) return *this;
  return Error(what_, field_.empty() ? prefix : prefix + "." + field_, file_, line_);
}

std::string excerpt(std::string_view text) {
  if (text.size() <= limits::kMaxEcho) return std::string(text);
  return std::string(text.substr(0, limits::kMaxEcho)) + "... (" + std::to_string(text.size()) +
         " characters)";
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace underact
