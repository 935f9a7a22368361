#pragma once
// Private: one element of a model file read into the builder, by the table of element kinds
// (each kind's keys, in the order of docs/model_format.md, and its reader).
#include <string>

#include "underact/model/builder.hpp"
#include "yaml_reader.hpp"

namespace underact::io {

/// Reads the element mapping `e` (at `path` of the file) into the builder; throws
/// underact::Error naming the field.
void read_element(YamlReader& r, ModelBuilder& b, const YAML::Node& e, const std::string& path,
                  int dim);

}  // namespace underact::io
