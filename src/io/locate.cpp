#include "underact/io/locate.hpp"

#include "underact/io/text_file.hpp"
#include "yaml_reader.hpp"

namespace underact::io {

Error locate_in_file(const Error& e, const std::string& file) {
  if (!e.file().empty()) return e;
  YAML::Node root;
  try {
    root = YamlReader(file).parse(read_text_file(file));
  } catch (const Error&) {
    return e.located(file, 0, "");
  }
  return Error(e.description(), e.field(), file, YamlReader::line_of(root, e.field()));
}

}  // namespace underact::io
