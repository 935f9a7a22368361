#pragma once
/// \file model/parametric_model.hpp
/// A model as a function of its named parameters (masses, lengths, offsets, inertias): built
/// again with other values without reading or parsing any file, for robustness sweeps, robust
/// gain design and parameter estimation. A model file's `parameters:` are its parameters
/// (io::load_model_family); a model built in code has whatever its builder function takes.

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "underact/model/model.hpp"

namespace underact {

class ParametricModel {
 public:
  /// Builds the model with the given parameter values (a value for every parameter).
  using Builder = std::function<Model(const std::map<std::string, double>& values)>;

  /// No model: empty() is true, build() throws.
  ParametricModel() = default;
  /// `nominal`: the parameters in their order with their nominal values; `build` makes the model
  /// of any values. The builder is called under a lock of this object's (copies share it): it
  /// may read shared data that is not safe to read from several threads at once.
  ParametricModel(std::vector<std::pair<std::string, double>> nominal, Builder build);

  bool empty() const { return !build_; }
  /// The parameters and their nominal values, in their order.
  const std::vector<std::pair<std::string, double>>& parameters() const { return nominal_; }
  /// Whether `name` is a parameter.
  bool has(const std::string& name) const;
  /// The nominal value of `name`; throws underact::Error (field `parameters.<name>`) when it is
  /// not a parameter.
  double nominal(const std::string& name) const;

  /// The model with the parameters of `values` set to them and the others nominal (whatever
  /// depends on them follows). Throws underact::Error (field `parameters.<name>`) for a name
  /// that is not a parameter, and whatever the builder throws (a value that makes the model
  /// invalid). Safe to call from several threads at once.
  Model build(const std::map<std::string, double>& values = {}) const;
  /// The model with each named parameter multiplied by its factor (a sweep's draw).
  Model scaled(const std::vector<std::pair<std::string, double>>& factors) const;

 private:
  std::vector<std::pair<std::string, double>> nominal_;
  Builder build_;
  std::shared_ptr<std::mutex> lock_;
};

}  // namespace underact
