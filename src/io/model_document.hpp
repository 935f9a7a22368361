#pragma once
// Private: a model file read with its `model:` references resolved, for the scenario loader.
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "underact/model/model.hpp"
#include "underact/model/parametric_model.hpp"
#include "yaml_reader.hpp"

namespace underact::io {

/// A file's model and what its other sections need to be read.
struct LoadedModel {
  Model model;
  /// A reader of the file holding every parameter its sections may use: those of the model
  /// (from the file it refers to, or its own) and the file's own, none defined twice.
  YamlReader reader;
  YAML::Node root;  ///< the file's top-level mapping
  /// The file that defines the model, and its parameters in their order with the values the
  /// model was built with.
  std::string defined_in;
  std::vector<std::pair<std::string, double>> parameters;
  /// The parameters given other values (the builds of the model's ParametricModel).
  std::set<std::string> overridden;
  /// The model as a function of those parameters: built again from the parsed files.
  ParametricModel family;
};

/// Loads the model of a model or scenario file, following `model:` (a file name relative to
/// the referring file, or an inline mapping) with cycle detection. Throws underact::Error.
LoadedModel load_model_document(const std::string& path);
/// The same for the text of a file named `source` (its `model:` references are resolved
/// relative to it).
LoadedModel load_model_text(const std::string& text, const std::string& source);

}  // namespace underact::io
