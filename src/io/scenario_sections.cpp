#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "scenario_reader.hpp"
#include "trajectory_yaml.hpp"
#include "underact/core/resource_limits.hpp"
#include "underact/dynamics/plant.hpp"

namespace underact::io {

std::vector<std::string> parameters_the_plant_ignores(
    const ControlScenario& s, const std::vector<std::pair<std::string, double>>& parameters) {
  std::vector<std::string> ignored;
  if (!s.plant_factory) return ignored;
  for (const auto& [name, w] : parameters)
    if (!plant_follows(s.plant_factory, *s.plant_model, s.plant_family.scaled({{name, 1.0 + w}}),
                       s.plant, s.dt))
      ignored.push_back(name);
  return ignored;
}

namespace detail {

Eigen::VectorXd read_vector(const YamlReader& r, const YAML::Node& n, const std::string& path) {
  if (n.IsScalar()) return Eigen::VectorXd::Constant(1, r.number(n, path));
  const auto v = r.numbers(n, path, -1);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

int output_index(const Model& m, const std::string& name) {
  for (int i = 0; i < m.output_count(); ++i)
    if (m.outputs()[i].name == name) return i;
  return -1;
}

std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

double position(const YamlReader& r, const YAML::Node& n, const std::string& path) {
  const double v = r.number(n, path);
  if (std::abs(v) > limits::kMaxPosition)
    r.fail(n, path, "a position beyond 1e6 m (got " + excerpt(n.Scalar()) + ")");
  return v;
}

void read_reference(const YamlReader& r, const YAML::Node& root, const Model& model,
                    ControlScenario& s) {
  const YAML::Node ref = root["reference"];
  if (!ref.IsDefined()) return;
  r.check_keys(ref, {"closed_form"}, "reference");
  const YAML::Node cf = r.require(ref, "closed_form", "reference");
  const std::string base = "reference.closed_form";
  r.check_keys(cf, {"climber", "x", "y", "z", "h_cc", "m_su", "m_cc", "g"}, base);
  auto& R = s.reference;
  R.enabled = true;
  const YAML::Node cl = r.require(cf, "climber", base);
  const std::string cpath = base + ".climber";
  const bool spatial = model.dim() == 3;
  const std::vector<std::string> cnames =
      spatial ? r.strings(cl, cpath, 2) : std::vector<std::string>{r.string(cl, cpath)};
  for (size_t i = 0; i < cnames.size(); ++i) {
    const int c = model.coordinate_index(cnames[i]);
    if (c < 0)
      r.fail(cl, spatial ? YamlReader::index(cpath, i) : cpath, "not a coordinate of the model");
    (i == 0 ? R.climber : R.climber_y) = c;
  }
  // the spatial climber's position in the ceiling: two coordinates, not one twice
  if (spatial && R.climber == R.climber_y)
    r.fail(cl, YamlReader::index(cpath, 1),
           "the climber's x and y are the same coordinate '" + cnames[1] + "'");
  auto out = [&](const char* key) {
    const int k = output_index(model, r.string(r.require(cf, key, base), base + "." + key));
    if (k < 0) r.fail(cf[key], base + "." + key, "not a servo output of the model");
    return k;
  };
  R.x = out("x");
  if (spatial)
    R.y = out("y");
  else if (cf["y"].IsDefined())
    r.fail(cf["y"], base + ".y", "a planar model's reference has no y");
  R.z = out("z");
  R.h_cc = out("h_cc");
  // the unit's position: x, (y,) z and h_cc four outputs, not one output twice
  const std::vector<std::pair<const char*, int>> named{
      {"x", R.x}, {"y", spatial ? R.y : -1}, {"z", R.z}, {"h_cc", R.h_cc}};
  for (size_t i = 0; i < named.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (named[i].second >= 0 && named[i].second == named[j].second)
        r.fail(cf[named[i].first], base + "." + named[i].first,
               std::string("the same servo output as ") + named[j].first);
  auto positive = [&](const YAML::Node& n, const std::string& path) {
    const double v = r.number(n, path);
    if (!(v > 0.0)) r.fail(n, path, "must be positive (got " + excerpt(n.Scalar()) + ")");
    return v;
  };
  R.m_su = positive(r.require(cf, "m_su", base), base + ".m_su");
  R.m_cc = positive(r.require(cf, "m_cc", base), base + ".m_cc");
  R.g = cf["g"].IsDefined() ? positive(cf["g"], base + ".g") : 9.81;
}

namespace {

// A map of the plant's parameters to relative errors (`sweep.parameters`, `design.family`),
// each a parameter of the file that defines the plant model.
std::vector<std::pair<std::string, double>> read_parameter_errors(const YamlReader& r,
                                                                  const YAML::Node& p,
                                                                  const std::string& at,
                                                                  const ParametricModel& family) {
  r.require_map(p, at);
  std::vector<std::pair<std::string, double>> out;
  for (auto it = p.begin(); it != p.end(); ++it) {
    const std::string name = it->first.Scalar();
    out.emplace_back(name, r.number(it->second, at + "." + excerpt(name)));
  }
  for (auto it = p.begin(); it != p.end(); ++it)
    if (!family.has(it->first.Scalar())) {
      try {
        family.nominal(it->first.Scalar());
      } catch (const Error& e) {
        r.fail(it->first, at + "." + excerpt(it->first.Scalar()), e.description());
      }
    }
  return out;
}

// Input delays in samples, 0 or 1: one, or a list of them.
std::vector<int> read_delays(const YamlReader& r, const YAML::Node& d, const std::string& at) {
  std::vector<int> out;
  if (d.IsSequence()) {
    for (size_t i = 0; i < d.size(); ++i)
      out.push_back(r.integer(d[i], YamlReader::index(at, i), 0, 1));
  } else {
    out.push_back(r.integer(d, at, 0, 1));
  }
  return out;
}

}  // namespace

void read_design(const YamlReader& r, const YAML::Node& root, const Model& model,
                 const ParametricModel& plant_family, GainDesignSettings& d) {
  const YAML::Node node = root["design"];
  if (!node.IsDefined()) return;
  const std::string base = "design";
  r.check_keys(node,
               {"method", "spectral_radius", "output_weights", "input_weights", "output_tolerance",
                "noise", "iterations", "settle_time", "threads", "robust", "lqr", "family"},
               base);
  d.spectral_radius = r.number(node, "spectral_radius", base, d.spectral_radius);
  // `a_kind` says what one name is ("an input"), `kinds` what they are ("inputs")
  auto weights = [&](const YAML::Node& parent, const std::string& at, const char* key,
                     const std::vector<std::string>& names, const char* a_kind, const char* kinds,
                     double fallback) {
    Eigen::VectorXd w =
        Eigen::VectorXd::Constant(static_cast<Eigen::Index>(names.size()), fallback);
    const YAML::Node m = parent[key];
    if (!m.IsDefined()) return w;
    const std::string path = at + "." + key;
    r.require_map(m, path);
    for (auto it = m.begin(); it != m.end(); ++it) {
      const std::string name = it->first.Scalar();
      const auto at = std::find(names.begin(), names.end(), name);
      if (at == names.end())
        r.fail(it->first, path + "." + excerpt(name),
               std::string("not ") + a_kind + " of the model (its " + kinds + ": " +
                   excerpt(join_names(names)) + ")");
      w[at - names.begin()] = r.number(it->second, path + "." + name);
    }
    return w;
  };
  // a weight not given is NaN: Bryson's rule decides it (GainDesignSettings)
  constexpr double kNotGiven = std::numeric_limits<double>::quiet_NaN();
  if (node["output_weights"].IsDefined())
    d.output_weights = weights(node, base, "output_weights", model.output_names(), "a servo output",
                               "servo outputs", kNotGiven);
  if (node["input_weights"].IsDefined())
    d.input_weights =
        weights(node, base, "input_weights", model.input_names(), "an input", "inputs", kNotGiven);
  d.output_tolerance = r.number(node, "output_tolerance", base, d.output_tolerance);
  if (const YAML::Node lq = node["lqr"]; lq.IsDefined()) {
    // the LQR's own weights (per sampling step, unlike the runs' mean cost), else the above
    const std::string at = base + ".lqr";
    r.check_keys(lq,
                 {"output_weights", "input_weights", "rate_time", "regularisation", "integral_time",
                  "along_path", "path_spacing"},
                 at);
    if (lq["output_weights"].IsDefined())
      d.lqr_output_weights = weights(lq, at, "output_weights", model.output_names(),
                                     "a servo output", "servo outputs", kNotGiven);
    if (lq["input_weights"].IsDefined())
      d.lqr_input_weights =
          weights(lq, at, "input_weights", model.input_names(), "an input", "inputs", kNotGiven);
    d.rate_time = r.number(lq, "rate_time", at, d.rate_time);
    d.regularisation = r.number(lq, "regularisation", at, d.regularisation);
    d.integral_time = r.number(lq, "integral_time", at, d.integral_time);
    if (lq["along_path"].IsDefined())
      d.along_path = r.boolean(lq["along_path"], at + ".along_path");
    d.path_spacing = r.number(lq, "path_spacing", at, d.path_spacing);
  }
  if (const YAML::Node nz = node["noise"]; nz.IsDefined()) {
    r.check_keys(nz, {"position", "velocity", "weight", "delay_samples", "runs"}, base + ".noise");
    d.position_noise = r.number(nz, "position", base + ".noise", d.position_noise);
    d.velocity_noise = r.number(nz, "velocity", base + ".noise", d.velocity_noise);
    d.noise_weight = r.number(nz, "weight", base + ".noise", d.noise_weight);
    if (nz["delay_samples"].IsDefined())
      d.delay_samples = r.integer(nz["delay_samples"], base + ".noise.delay_samples", 0, 1);
    if (nz["runs"].IsDefined()) d.noise_runs = r.integer(nz["runs"], base + ".noise.runs", 0, 1000);
  }
  if (node["iterations"].IsDefined())
    d.iterations = r.integer(node["iterations"], base + ".iterations", 1, 10000);
  d.settle_time = r.number(node, "settle_time", base, d.settle_time);
  if (node["method"].IsDefined()) {
    d.method = r.choice<GainMethod>(node["method"], base + ".method");
  }
  if (node["threads"].IsDefined())
    d.threads = r.integer(node["threads"], base + ".threads", 0, 1024);
  if (const YAML::Node f = node["family"]; f.IsDefined()) {
    const std::string at = base + ".family";
    r.require_map(f, at);
    r.check_keys(f, {"parameters", "delay_samples"}, at);
    d.family_parameters =
        read_parameter_errors(r, r.require(f, "parameters", at), at + ".parameters", plant_family);
    if (d.family_parameters.empty())
      r.fail(f["parameters"], at + ".parameters", "names at least one parameter of the plant");
    if (const YAML::Node dl = f["delay_samples"]; dl.IsDefined())
      d.family_delays = read_delays(r, dl, at + ".delay_samples");
  }
  if (node["robust"].IsDefined()) d.robust = r.boolean(node["robust"], base + ".robust");
  if (d.robust && !root["sweep"].IsDefined() && d.family_parameters.empty())
    r.fail(node["robust"], base + ".robust",
           "the robust design draws its plants from design.family or the sweep: section, and "
           "neither is given");
  try {
    d.validate();
  } catch (const Error& e) {
    r.fail_at(root, in_scenario(e, ScenarioPart::Design).field(), e.description());
  }
}

void read_sweep(const YamlReader& r, const YAML::Node& root, ControlScenario& s) {
  const YAML::Node node = root["sweep"];
  if (!node.IsDefined()) return;
  const std::string base = "sweep";
  SweepSettings& w = s.sweep;
  r.check_keys(
      node,
      {"runs", "seed", "parameters", "noise", "delay_samples", "settle_time", "threads", "corners"},
      base);
  if (node["runs"].IsDefined()) w.runs = r.integer(node["runs"], base + ".runs", 1, 1000000);
  if (node["seed"].IsDefined())
    w.seed = static_cast<unsigned>(r.integer(node["seed"], base + ".seed", 0, 2147483647));
  if (const YAML::Node p = node["parameters"]; p.IsDefined()) {
    w.parameters = read_parameter_errors(r, p, base + ".parameters", s.plant_family);
    // a parameter the plant does not follow would leave every draw's plant the same while the
    // table lists the drawn factors
    if (const auto ignored = parameters_the_plant_ignores(s, w.parameters); !ignored.empty())
      r.fail(p[ignored.front()], base + ".parameters." + excerpt(ignored.front()),
             "the plant does not follow it (a MuJoCo plant's geometry is its XML's, and its "
             "masses follow the model's only through plant.mujoco.bodies): every run would "
             "have the same plant");
  }
  if (const YAML::Node nz = node["noise"]; nz.IsDefined()) {
    r.check_keys(nz, {"position", "velocity"}, base + ".noise");
    w.position_noise = r.number(nz, "position", base + ".noise", w.position_noise);
    w.velocity_noise = r.number(nz, "velocity", base + ".noise", w.velocity_noise);
  }
  if (const YAML::Node d = node["delay_samples"]; d.IsDefined())
    w.delays = read_delays(r, d, base + ".delay_samples");
  w.settle_time = r.number(node, "settle_time", base, w.settle_time);
  if (node["threads"].IsDefined())
    w.threads = r.integer(node["threads"], base + ".threads", 0, 1024);
  if (const YAML::Node c = node["corners"]; c.IsDefined()) {
    w.corners = r.boolean(c, base + ".corners");
    if (w.corners && node["runs"].IsDefined())
      r.fail(node["runs"], base + ".runs",
             "corners: true makes the runs (every corner with every delay): leave runs out");
    if (w.corners) {
      if (w.parameters.empty() || w.parameters.size() > 12)
        r.fail(c, base + ".corners", "corners need 1 to 12 parameters (3^k plants)");
      w.runs = w.corner_runs();
    }
  }
  try {
    w.validate();
  } catch (const Error& e) {
    r.fail_at(root, in_scenario(e, ScenarioPart::Sweep).field(), e.description());
  }
}

}  // namespace detail

Error in_scenario(const Error& e, ScenarioPart part) {
  if (!e.file().empty()) return e;
  const std::string& f = e.field();
  // the settings' fields that the file keeps elsewhere than under the part's own section
  static const std::map<ScenarioPart, std::map<std::string, std::string>> moved = {
      {ScenarioPart::Loop,
       {{"t_end", "run.t_end"},
        {"divergence_limit", "run.divergence_limit"},
        {"position_noise", "plant.measurement_noise.position"},
        {"velocity_noise", "plant.measurement_noise.velocity"},
        {"seed", "plant.measurement_noise.seed"},
        {"delay_samples", "plant.delay_samples"},
        {"max_steps", "run"}}},
      {ScenarioPart::Design,
       {{"position_noise", "design.noise.position"},
        {"velocity_noise", "design.noise.velocity"},
        {"noise_weight", "design.noise.weight"},
        {"delay_samples", "design.noise.delay_samples"},
        {"noise_runs", "design.noise.runs"},
        {"rate_time", "design.lqr.rate_time"},
        {"regularisation", "design.lqr.regularisation"},
        {"integral_time", "design.lqr.integral_time"},
        {"path_spacing", "design.lqr.path_spacing"},
        {"lqr_output_weights", "design.lqr.output_weights"},
        {"lqr_input_weights", "design.lqr.input_weights"},
        {"gains", "controller.gains"}}},
      {ScenarioPart::Sweep,
       {{"position_noise", "sweep.noise.position"},
        {"velocity_noise", "sweep.noise.velocity"},
        {"delays", "sweep.delay_samples"}}},
  };
  if (const auto it = moved.find(part); it != moved.end())
    if (const auto m = it->second.find(f); m != it->second.end())
      return Error(e.description(), m->second);
  switch (part) {
    case ScenarioPart::Controller:
      // a controller's fields; its task's are the scenario's task's, and the model's outputs
      // are the model's own `outputs:`
      if (f.rfind("task.", 0) == 0) return e;
      if (f.rfind("model.", 0) == 0) return Error(e.description(), f.substr(6));
      return e.within("controller");
    case ScenarioPart::Plant:
      return e.within("plant");
    case ScenarioPart::Loop:
      return e.within("run");
    case ScenarioPart::Design:
      return e.within("design");
    case ScenarioPart::Sweep:
      return e.within("sweep");
  }
  return e;
}

}  // namespace underact::io
