#pragma once
// Private: trajectories from YAML nodes (grammar in docs/scenario_format.md).
#include <string>

#include "underact/model/trajectory.hpp"
#include "yaml_reader.hpp"

namespace underact::io {

/// Shape used by `moves` and `rest_to_rest` entries that do not name one: "c2", "c4",
/// "sixth_degree" or "c<k>".
TrajectoryPtr read_trajectory(const YamlReader& r, const YAML::Node& node, const std::string& path,
                              const std::string& default_shape = "c4");

}  // namespace underact::io
