#include "underact/io/locate.hpp"

#include "underact/io/text_file.hpp"
#include "yaml_reader.hpp"

namespace underact::io {

Error locate_in_file(const Error& e, const std::string& file) {
  // located already, or a command-line option ("--runs"), which no line of the file holds
  if (!e.file().empty() || e.field().rfind("--", 0) == 0) return e;
  YAML::Node root;
  try {
    root = YamlReader(file).parse(read_text_file(file));
  } catch (const Error&) {
    return e.located(file, 0, "");
  }
  return Error(e.description(), e.field(), file, YamlReader::line_of(root, e.field()));
}

}  // namespace underact::io
