#include "underact/model/parametric_model.hpp"

#include "underact/core/error.hpp"

namespace underact {

ParametricModel::ParametricModel(std::vector<std::pair<std::string, double>> nominal, Builder build)
    : nominal_(std::move(nominal)),
      build_(std::move(build)),
      lock_(std::make_shared<std::mutex>()) {}

bool ParametricModel::has(const std::string& name) const {
  for (const auto& p : nominal_)
    if (p.first == name) return true;
  return false;
}

double ParametricModel::nominal(const std::string& name) const {
  for (const auto& p : nominal_)
    if (p.first == name) return p.second;
  std::string known;
  for (const auto& p : nominal_) known += (known.empty() ? "" : ", ") + p.first;
  throw Error("'" + excerpt(name) + "' is not a parameter of the model (" +
                  (known.empty() ? std::string("it has none") : "its parameters: " + known) + ")",
              "parameters." + excerpt(name));
}

Model ParametricModel::build(const std::map<std::string, double>& values) const {
  if (!build_) throw Error("no model to build", "parameters");
  std::map<std::string, double> all;
  for (const auto& p : nominal_) all[p.first] = p.second;
  for (const auto& [name, v] : values) {
    nominal(name);  // throws for an unknown name
    all[name] = v;
  }
  const std::lock_guard<std::mutex> guard(*lock_);
  return build_(all);
}

Model ParametricModel::scaled(const std::vector<std::pair<std::string, double>>& factors) const {
  std::map<std::string, double> values;
  for (const auto& [name, f] : factors) values[name] = nominal(name) * f;
  return build(values);
}

}  // namespace underact
