#pragma once
// Private: a model file read with its `model:` references resolved, for the scenario loader.
#include <set>
#include <string>

#include "underact/model/model.hpp"
#include "yaml_reader.hpp"

namespace underact::io {

/// A file's model and what its other sections need to be read.
struct LoadedModel {
  Model model;
  /// A reader of the file holding every parameter its sections may use: those of the model
  /// (from the file it refers to, or its own) and the file's own, none defined twice.
  YamlReader reader;
  YAML::Node root;  ///< the file's top-level mapping
  /// The parameters multiplied by factors as they were read (load_model_file with factors), and
  /// the file that defines the model.
  std::set<std::string> scaled;
  std::string defined_in;
};

/// Loads the model of a model or scenario file, following `model:` (a file name relative to
/// the referring file, or an inline mapping) with cycle detection. Throws underact::Error.
LoadedModel load_model_document(const std::string& path);
/// The same for the text of a file named `source` (its `model:` references are resolved
/// relative to it).
LoadedModel load_model_text(const std::string& text, const std::string& source);

}  // namespace underact::io
