#include "underact/io/closed_form_scenario.hpp"

#include <cmath>

#include "trajectory_yaml.hpp"
#include "underact/core/resource_limits.hpp"
#include "underact/io/text_file.hpp"
#include "yaml_reader.hpp"

namespace underact::io {

ClosedFormScenario load_closed_form_scenario_text(const std::string& text,
                                                  const std::string& file) {
  YamlReader r(file);
  const YAML::Node root = r.parse(text);
  r.require_map(root, "");
  r.check_keys(root, {"name", "description", "parameters", "closed_form"}, "");
  if (root["parameters"].IsDefined()) r.read_parameters(root["parameters"], "parameters");
  ClosedFormScenario s;
  s.file = file;
  s.name = root["name"].IsDefined() ? r.string(root["name"], "name") : std::string("scenario");
  const YAML::Node cf = r.require(root, "closed_form", "");
  r.check_keys(cf, {"m_su", "m_cc", "g", "time", "shapes", "path", "open_loop"}, "closed_form");
  auto positive = [&](const YAML::Node& n, const char* key, double fallback) {
    const double v = r.number(n, key, "closed_form", fallback);
    if (!(v > 0.0)) r.fail(n[key], YamlReader::join("closed_form", key), "must be positive");
    return v;
  };
  s.m_su = positive(cf, "m_su", s.m_su);
  s.m_cc = positive(cf, "m_cc", s.m_cc);
  s.g = positive(cf, "g", s.g);
  const YAML::Node time = r.require(cf, "time", "closed_form");
  r.check_keys(time, {"start", "end", "step"}, "closed_form.time");
  s.t_start = r.number(time, "start", "closed_form.time", 0.0);
  s.t_end = r.number(r.require(time, "end", "closed_form.time"), "closed_form.time.end");
  s.dt = r.number(time, "step", "closed_form.time", 0.01);
  if (!(s.dt > 0.0)) r.fail_at(root, "closed_form.time.step", "must be positive");
  if (!(s.t_end > s.t_start))
    r.fail(time["end"], "closed_form.time.end", "must be after the start time");
  if (s.dt > s.t_end - s.t_start)
    r.fail_at(root, "closed_form.time.step",
              "the step (" + std::to_string(s.dt) + " s) is longer than the time span (" +
                  std::to_string(s.t_end - s.t_start) + " s)");

  if (cf["shapes"].IsDefined()) {
    s.shapes = r.strings(cf["shapes"], "closed_form.shapes", -1);
    if (s.shapes.empty()) r.fail(cf["shapes"], "closed_form.shapes", "expected at least one shape");
    for (size_t i = 0; i < s.shapes.size(); ++i)
      for (size_t k = 0; k < i; ++k)
        if (s.shapes[k] == s.shapes[i])
          r.fail(cf["shapes"][i], YamlReader::index("closed_form.shapes", i),
                 "shape '" + excerpt(s.shapes[i]) + "' is listed twice (its results would " +
                     "overwrite each other)");
  } else {
    s.shapes = {""};
  }
  const YAML::Node path = r.require(cf, "path", "closed_form");
  r.check_keys(path, {"x", "y", "z", "h_cc"}, "closed_form.path");
  for (const auto& shape : s.shapes) {
    const std::string def = shape.empty() ? "c4" : shape;
    auto axis = [&](const char* key, double fallback) -> TrajectoryPtr {
      const YAML::Node n = path[key];
      if (!n.IsDefined()) return constant(fallback);
      return read_trajectory(r, n, YamlReader::join("closed_form.path", key), def);
    };
    PathTrajectories p{axis("x", 0.0), axis("y", 0.0), nullptr, nullptr};
    p.z = read_trajectory(r, r.require(path, "z", "closed_form.path"), "closed_form.path.z", def);
    p.h_cc = read_trajectory(r, r.require(path, "h_cc", "closed_form.path"),
                             "closed_form.path.h_cc", def);
    s.paths.push_back(p);
  }
  if (const YAML::Node ol = cf["open_loop"]; ol.IsDefined()) {
    s.open_loop = true;
    r.check_keys(ol, {"m_cu", "m_cc", "substeps", "feedforward"}, "closed_form.open_loop");
    s.plant_m_cu = r.number(ol, "m_cu", "closed_form.open_loop", s.plant_m_cu);
    s.plant_m_cc = r.number(ol, "m_cc", "closed_form.open_loop", s.plant_m_cc);
    if (!(s.plant_m_cu > 0.0) || !(s.plant_m_cc > 0.0))
      r.fail(ol, "closed_form.open_loop", "plant masses must be positive");
    if (ol["substeps"].IsDefined())
      s.substeps =
          r.integer(ol["substeps"], "closed_form.open_loop.substeps", 1, limits::kMaxSubsteps);
    if (ol["feedforward"].IsDefined()) {
      s.feedforward.clear();
      const std::string at = "closed_form.open_loop.feedforward";
      const YAML::Node ff = ol["feedforward"];
      if (!ff.IsSequence()) r.fail(ff, at, "expected a list of names (single, double)");
      for (size_t i = 0; i < ff.size(); ++i)
        s.feedforward.push_back(r.choice<PendulumModel>(ff[i], YamlReader::index(at, i)));
    }
  }
  return s;
}

ClosedFormScenario load_closed_form_scenario(const std::string& file) {
  return load_closed_form_scenario_text(read_text_file(file), file);
}

}  // namespace underact::io
