#pragma once
// Private to the io layer: what the control scenario's readers share (control_scenario.cpp reads
// the model, task, controller and plant; scenario_sections.cpp the reference, design and sweep
// sections, and maps the library's field names onto the file's).
#include <Eigen/Core>
#include <string>

#include "underact/io/control_scenario.hpp"
#include "yaml_reader.hpp"

namespace underact::io::detail {

/// A number or a list of numbers.
Eigen::VectorXd read_vector(const YamlReader& r, const YAML::Node& n, const std::string& path);
/// The index of a servo output by name, -1 if absent.
int output_index(const Model& m, const std::string& name);
/// "a, b, c"
std::string join_names(const std::vector<std::string>& names);
/// A position or length read from a scenario: within limits::kMaxPosition.
double position(const YamlReader& r, const YAML::Node& n, const std::string& path);

/// The `reference:` section (the climber's closed forms, studies/climber_reference.hpp).
void read_reference(const YamlReader& r, const YAML::Node& root, const Model& model,
                    ControlScenario& s);
/// The `design:` section: what `design-gains` optimises (design/gain_design.hpp).
void read_design(const YamlReader& r, const YAML::Node& root, const Model& model,
                 const ParametricModel& plant_family, GainDesignSettings& d);
/// The `sweep:` section: what `underact sweep` samples (design/sweep.hpp); its parameters must
/// be the plant model's.
void read_sweep(const YamlReader& r, const YAML::Node& root, ControlScenario& s);

}  // namespace underact::io::detail
