#pragma once
/// \file io/model_yaml.hpp
/// Loading models from YAML files (format: docs/model_format.md).

#include <map>
#include <string>
#include <vector>

#include "underact/model/element_kind.hpp"
#include "underact/model/model.hpp"
#include "underact/model/parametric_model.hpp"

namespace underact::io {

/// An element kind of the model format and the keys it takes besides `kind`.
struct ElementSchema {
  ElementKind kind;
  std::vector<std::string> keys;
};
/// Every element kind the reader accepts, with its keys, in the order of
/// docs/model_format.md (a test holds the docs to this table).
const std::vector<ElementSchema>& element_schemas();

/// Loads and validates a model file. A scenario file whose `model:` key holds a mapping (the
/// model inline) or a path (relative to the scenario file; chains of such references are
/// followed, cycles refused) is accepted too.
/// Throws underact::Error naming the file, line and field of the first problem.
Model load_model_file(const std::string& path);

/// The model of a model or scenario file as a function of the parameters of the file that
/// defines it (`parameters:`; expressions of them follow): built again with other values from
/// the files as parsed once, without reading them again.
ParametricModel load_model_family(const std::string& path);

/// The same from YAML text; `source` names it in error messages.
Model load_model_string(const std::string& yaml, const std::string& source = "<string>");

}  // namespace underact::io
