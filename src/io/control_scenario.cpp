#include "underact/io/control_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "model_document.hpp"
#include "mujoco_files.hpp"
#include "scenario_reader.hpp"
#include "trajectory_yaml.hpp"
#include "underact/core/resource_limits.hpp"
#include "underact/dynamics/mujoco_plant.hpp"
#include "underact/io/gains_file.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/io/text_file.hpp"
#include "underact/model/linear_expr.hpp"
#include "yaml_reader.hpp"

namespace underact::io {
namespace {

using detail::output_index;
using detail::position;
using detail::read_vector;

void read_task(const YamlReader& r, const YAML::Node& root, const Model& model, Task& task) {
  const YAML::Node node = r.require(root, "task", "");
  r.check_keys(node, {"outputs", "controlled"}, "task");
  const YAML::Node outs = r.require(node, "outputs", "task");
  r.require_map(outs, "task.outputs");
  task.outputs.assign(model.output_count(), nullptr);
  for (auto it = outs.begin(); it != outs.end(); ++it) {
    const std::string key = it->first.Scalar();
    const int k = output_index(model, key);
    if (k < 0) r.fail(it->first, "task.outputs." + excerpt(key), "not a servo output of the model");
    task.outputs[k] = read_trajectory(r, it->second, "task.outputs." + key);
  }
  for (int k = 0; k < model.output_count(); ++k)
    if (!task.outputs[k])
      r.fail(outs, "task.outputs." + model.outputs()[k].name, "missing desired trajectory");
  const YAML::Node c = node["controlled"];
  if (!c.IsDefined()) return;
  r.require_map(c, "task.controlled");
  const int no = model.output_count();
  std::vector<Eigen::VectorXd> rows;
  std::vector<double> offs;
  for (auto it = c.begin(); it != c.end(); ++it) {
    const std::string key = it->first.Scalar();
    const std::string field = "task.controlled." + excerpt(key);
    const int i = model.coordinate_index(key);
    if (i < 0) r.fail(it->first, field, "not a coordinate of the model");
    const std::string expr = r.string(it->second, field);
    NameResolver res = [&](const std::string& name, LinearForm& f) {
      f.coefficients = Eigen::VectorXd::Zero(no);
      f.constant = 0.0;
      const int k = output_index(model, name);
      if (k >= 0) {
        f.coefficients[k] = 1.0;
        return true;
      }
      auto p = r.parameters().find(name);
      if (p == r.parameters().end()) return false;
      f.constant = p->second;
      return true;
    };
    try {
      const LinearForm f = parse_linear_expression(expr, no, res);
      rows.push_back(f.coefficients);
      offs.push_back(f.constant);
    } catch (const Error& e) {
      r.fail(it->second, field, e.description() + " (use servo output names and parameters)");
    }
    task.controlled.push_back(i);
  }
  task.C.resize(static_cast<Eigen::Index>(rows.size()), no);
  task.c0.resize(static_cast<Eigen::Index>(rows.size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    task.C.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
    task.c0[static_cast<Eigen::Index>(i)] = offs[i];
  }
}

// H0 = H(q) at `gains.configuration`: `initial` (the model's initial positions, the default) or
// a mapping of coordinate positions (the others initial).
Eigen::VectorXd gain_configuration(const YamlReader& r, const YAML::Node& g, const Model& model) {
  Eigen::VectorXd q = model.initial_positions();
  const YAML::Node c = g["configuration"];
  const std::string path = "controller.gains.configuration";
  if (!c.IsDefined()) return q;
  if (c.IsScalar()) {
    if (c.Scalar() != "initial")
      r.fail(c, path, "expected 'initial' or a mapping of coordinate positions");
    return q;
  }
  r.require_map(c, path);
  for (auto it = c.begin(); it != c.end(); ++it) {
    const std::string key = it->first.Scalar();
    const int i = model.coordinate_index(key);
    if (i < 0) r.fail(it->first, path + "." + excerpt(key), "not a coordinate of the model");
    q[i] = position(r, it->second, path + "." + key);
  }
  return q;
}

// `controller.gains`: none, lqr (designed once the whole scenario is read), a gains file,
// K_P and K_D, or P, D and K_tilde.
void read_gains(const YamlReader& r, const YAML::Node& root, const YAML::Node& g,
                const Model& model, ControlScenario& s) {
  const int n = model.n();
  if (g.IsScalar()) {
    // `gains: none`: K_P = K_D = 0, the feedforward alone (what `inverse` computes; a closed
    // loop then has no feedback). `gains: lqr`: designed once the scenario is read.
    if (g.Scalar() != "none" && g.Scalar() != "lqr")
      r.fail(g, "controller.gains",
             "expected 'none', 'lqr' or a mapping (P, D and K_tilde; K_P and K_D; or file)");
    s.gains_source = g.Scalar() == "lqr" ? GainsSource::Lqr : GainsSource::None;
    s.gain_configuration = model.initial_positions();
    s.gains.K_P = Eigen::MatrixXd::Zero(n, n);
    s.gains.K_D = Eigen::MatrixXd::Zero(n, n);
  } else {
    r.check_keys(g, {"P", "D", "K_tilde", "configuration", "K_P", "K_D", "file"},
                 "controller.gains");
    s.gain_configuration = gain_configuration(r, g, model);
    if (g["file"].IsDefined()) {
      // gains from a file of their own (what `underact design-gains -o` writes): K_P and K_D
      for (const char* k : {"P", "D", "K_tilde", "K_P", "K_D"})
        if (g[k].IsDefined())
          r.fail(g[k], std::string("controller.gains.") + k,
                 "give the gains either in the file named by 'file' or here, not both");
      const std::string other = (std::filesystem::path(s.file).parent_path() /
                                 r.string(g["file"], "controller.gains.file"))
                                    .string();
      try {
        s.gains = load_gains_file(other, n, model.l(), s.gain_schedule, model.output_count());
      } catch (const Error& e) {
        if (e.line() > 0) throw;  // a problem inside the gains file
        r.fail(g["file"], "controller.gains.file",
               "the gains file '" + other + "': " + e.description());
      }
    } else if (g["K_P"].IsDefined() || g["K_D"].IsDefined()) {
      for (const char* k : {"P", "D", "K_tilde"})
        if (g[k].IsDefined())
          r.fail(g[k], std::string("controller.gains.") + k,
                 "give either K_P and K_D, or P, D and K_tilde, not both");
      if (s.gain_schedule == GainSchedule::Desired)
        r.fail(g["K_P"].IsDefined() ? g["K_P"] : g["K_D"], "controller.gains",
               "gain_schedule: desired needs the gains' structure (P, D and K_tilde, lqr, or a "
               "gains file with A and B), not K_P and K_D");
      s.gains.K_P = r.matrix(r.require(g, "K_P", "controller.gains"), "controller.gains.K_P", n, n);
      s.gains.K_D = r.matrix(r.require(g, "K_D", "controller.gains"), "controller.gains.K_D", n, n);
    } else {
      const Eigen::MatrixXd Kt = r.matrix(r.require(g, "K_tilde", "controller.gains"),
                                          "controller.gains.K_tilde", model.l(), n);
      const Eigen::VectorXd P =
          read_vector(r, r.require(g, "P", "controller.gains"), "controller.gains.P");
      const Eigen::VectorXd D =
          read_vector(r, r.require(g, "D", "controller.gains"), "controller.gains.D");
      try {
        if (s.gain_schedule == GainSchedule::Desired) {
          Eigen::MatrixXd A, B;
          ktilde_structure(model, P, D, Kt, A, B);
          s.gains = gains_of_structure(model, A, B, s.gain_schedule, s.gain_configuration);
        } else {
          s.gains = gains_from_ktilde(model, s.gain_configuration, P, D, Kt);
        }
      } catch (const Error& e) {
        if (!e.file().empty()) throw;
        r.fail_at(root, "controller.gains." + e.field(), e.description());
      }
    }
  }
}

// `controller.integral_limit`: one bound for every servo output, or a mapping by output, m s
// (the outputs left out unbounded).
Eigen::VectorXd integral_limit(const YamlReader& r, const YAML::Node& node, const Model& model) {
  const std::string f = "controller.integral_limit";
  const int no = model.output_count();
  auto bound = [&](const YAML::Node& v, const std::string& at) {
    const double b = r.number(v, at);
    if (!(b > 0.0) || !(b <= limits::kMaxNumber))
      r.fail(v, at, "must be a positive bound on the integrated error, m s");
    return b;
  };
  if (node.IsScalar()) return Eigen::VectorXd::Constant(no, bound(node, f));
  r.require_map(node, f);
  Eigen::VectorXd out = Eigen::VectorXd::Constant(no, limits::kMaxNumber);
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
    const auto& names = model.output_names();
    const auto at = std::find(names.begin(), names.end(), key);
    if (at == names.end())
      r.fail(it->first, f + "." + excerpt(key),
             "not a servo output of the model (its outputs: " + excerpt(detail::join_names(names)) +
                 ")");
    out[at - names.begin()] = bound(it->second, f + "." + key);
  }
  return out;
}

// controller.governor: true, or {bandwidth, preview, margin, min_rate, max_rate}
void read_governor(const YamlReader& r, const YAML::Node& root, ControlScenario& s) {
  const YAML::Node g = root["controller"]["governor"];
  if (!g.IsDefined()) return;
  const std::string f = "controller.governor";
  GovernorSettings& gs = s.governor;
  if (g.IsMap()) {
    r.check_keys(g, {"bandwidth", "preview", "margin", "min_rate", "max_rate"}, f);
    gs.enabled = true;
    gs.bandwidth = r.number(g, "bandwidth", f, gs.bandwidth);
    gs.preview = r.number(g, "preview", f, gs.preview);
    gs.margin = r.number(g, "margin", f, gs.margin);
    gs.min_rate = r.number(g, "min_rate", f, gs.min_rate);
    gs.max_rate = r.number(g, "max_rate", f, gs.max_rate);
    try {
      gs.validate();
    } catch (const Error& e) {
      const YAML::Node at = g[e.field()];
      r.fail(at.IsDefined() ? at : g, f + "." + e.field(), e.description());
    }
  } else {
    gs.enabled = r.boolean(g, f);
  }
  if (!gs.enabled) return;
  if (s.input_limits.empty())
    r.fail(g, f, "governs the path within limits:, which bounds no input");
  // the feedforward's error estimate runs the task as written at half the period: off on a
  // governed path, and refused when asked for
  // (run: may be absent: yaml-cpp answers a missing key with an invalid node, and indexing or
  // typing that node throws)
  const YAML::Node run = root["run"];
  if (s.error_estimate.enabled && run.IsDefined() && run.IsMap() &&
      run["error_estimate"].IsDefined())
    r.fail(g, f,
           "the error estimate (run.error_estimate) runs the task as written at half the "
           "period, not a governed path: remove one of them");
  s.error_estimate.enabled = false;
}

void read_controller(const YamlReader& r, const YAML::Node& root, const Model& model,
                     ControlScenario& s) {
  const YAML::Node ctl = r.require(root, "controller", "");
  r.check_keys(ctl,
               {"formulation", "dt", "gains", "newton", "discretisation", "servo_constraints",
                "prescribed", "gain_schedule", "integral_limit", "saturate", "governor", "inverse"},
               "controller");
  if (ctl["inverse"].IsDefined())
    s.inverse = r.choice<InverseMethod>(ctl["inverse"], "controller.inverse");
  if (const YAML::Node lim = ctl["integral_limit"]; lim.IsDefined())
    s.integral_limit = integral_limit(r, lim, model);
  if (ctl["gain_schedule"].IsDefined())
    s.gain_schedule = r.choice<GainSchedule>(ctl["gain_schedule"], "controller.gain_schedule");
  if (ctl["formulation"].IsDefined())
    s.controller.formulation = r.choice<Formulation>(ctl["formulation"], "controller.formulation");
  if (s.controller.formulation == Formulation::Partitioned && s.task.controlled.empty())
    r.fail(root["task"], "task.controlled",
           "the partitioned formulation needs the controlled coordinates");
  s.dt = r.number(ctl, "dt", "controller", 0.01);
  if (!(s.dt > 0.0)) r.fail(ctl["dt"], "controller.dt", "must be positive");
  if (ctl["discretisation"].IsDefined()) {
    s.controller.discretisation = Discretisation::of(
        r.choice<DiscretisationKind>(ctl["discretisation"], "controller.discretisation"));
  }
  if (ctl["servo_constraints"].IsDefined()) {
    const std::string f = "controller.servo_constraints";
    s.controller.servo_constraints = r.choice<ServoConstraints>(ctl["servo_constraints"], f);
    if (s.controller.formulation != Formulation::Full)
      r.fail(ctl["servo_constraints"], f,
             "applies to formulation: full (the partitioned formulation takes the controlled "
             "coordinates' derivatives from the task already)");
  }
  if (ctl["prescribed"].IsDefined()) {
    const std::string f = "controller.prescribed";
    if (s.controller.formulation != Formulation::Full ||
        (s.controller.servo() != ServoConstraints::MinimalExtension &&
         s.controller.servo() != ServoConstraints::FullExtension))
      r.fail(ctl["prescribed"], f,
             "the prescribed coordinates are the minimal or full extension's (formulation: full, "
             "servo_constraints: minimal_extension or full_extension)");
    const auto names = r.strings(ctl["prescribed"], f, -1);
    const bool full = s.controller.servo() == ServoConstraints::FullExtension;
    const size_t count = static_cast<size_t>(model.l() + (full ? model.m() : 0));
    if (names.size() != count)
      r.fail(ctl["prescribed"], f,
             std::string("the ") + name_of(s.controller.servo()) + " prescribes " +
                 std::to_string(count) + " coordinates (" + (full ? "m + l" : "l") + "), " +
                 std::to_string(names.size()) + " given");
    for (size_t i = 0; i < names.size(); ++i) {
      const int c = model.coordinate_index(names[i]);
      if (c < 0)
        r.fail(ctl["prescribed"][i], YamlReader::index(f, i),
               "not a coordinate of the model: '" + excerpt(names[i]) + "'");
      s.controller.prescribed.push_back(c);
    }
  }
  read_gains(r, root, r.require(ctl, "gains", "controller"), model, s);
  if (s.gains.integral()) s.gains.integral_limit = s.integral_limit;
  const YAML::Node nw = ctl["newton"];
  if (!nw.IsDefined()) return;
  const std::string np = "controller.newton";
  r.check_keys(
      nw,
      {"max_iterations", "tolerance", "step_tolerance", "svd_rcond", "svd_truncation", "scaling",
       "reuse_jacobian", "reuse_contraction", "refresh_spread", "linear_solver"},
      np);
  if (nw["max_iterations"].IsDefined())
    s.controller.newton.max_iterations =
        r.integer(nw["max_iterations"], np + ".max_iterations", 1, 1000);
  s.controller.newton.tolerance = r.number(nw, "tolerance", np, s.controller.newton.tolerance);
  s.controller.newton.step_tolerance =
      r.number(nw, "step_tolerance", np, s.controller.newton.step_tolerance);
  s.controller.newton.svd_rcond = r.number(nw, "svd_rcond", np, s.controller.newton.svd_rcond);
  s.controller.newton.svd_truncation =
      r.number(nw, "svd_truncation", np, s.controller.newton.svd_truncation);
  if (nw["scaling"].IsDefined())
    s.controller.newton.scaling = r.boolean(nw["scaling"], np + ".scaling");
  if (nw["reuse_jacobian"].IsDefined())
    s.controller.newton.reuse_jacobian = r.boolean(nw["reuse_jacobian"], np + ".reuse_jacobian");
  s.controller.newton.reuse_contraction =
      r.number(nw, "reuse_contraction", np, s.controller.newton.reuse_contraction);
  if (nw["refresh_spread"].IsDefined()) {
    s.controller.newton.refresh_spread =
        r.integer(nw["refresh_spread"], np + ".refresh_spread", 0, 16);
    if (s.controller.newton.refresh_spread == 1 || s.controller.newton.refresh_spread == 2)
      r.fail(nw["refresh_spread"], np + ".refresh_spread",
             "must be 0 (a refresh at once) or from 3 to 16 steps");
  }
  if (nw["linear_solver"].IsDefined()) {
    s.controller.newton.linear_solver =
        r.choice<LinearSolver>(nw["linear_solver"], np + ".linear_solver");
    if (s.controller.newton.linear_solver == LinearSolver::Sparse &&
        s.controller.formulation != Formulation::Full)
      r.fail(nw["linear_solver"], np + ".linear_solver",
             "the sparse linear solver needs formulation: full");
    if (s.controller.newton.linear_solver == LinearSolver::Sparse &&
        (s.controller.servo() == ServoConstraints::FullExtension ||
         s.controller.servo() == ServoConstraints::Projected))
      r.fail(nw["linear_solver"], np + ".linear_solver",
             std::string("servo_constraints: ") + name_of(s.controller.servo()) +
                 " works with the dense linear solver only");
  }
  try {
    s.controller.newton.validate();
  } catch (const Error& e) {
    r.fail_at(root, "controller.newton." + e.field(), e.description());
  }
}

// `plant.mujoco`: the MuJoCo model that is the plant, and what maps onto it. One plant is made
// here, so that a missing site, actuator or body, or a geometry that is not the model's, is
// reported at the line that names it.
void read_mujoco(const YamlReader& r, const YAML::Node& mj, ControlScenario& s) {
  const std::string f = "plant.mujoco";
  r.require_map(mj, f);
  r.check_keys(mj, {"file", "points", "inputs", "bodies", "forces"}, f);
  MujocoPlantSpec& spec = s.mujoco;
  spec.file = (std::filesystem::path(s.file).parent_path() /
               r.string(r.require(mj, "file", f), f + ".file"))
                  .string();
  auto names = [&](const char* key) {
    std::vector<std::pair<std::string, std::string>> out;
    const YAML::Node m = r.require(mj, key, f);
    r.require_map(m, f + "." + key);
    for (auto it = m.begin(); it != m.end(); ++it)
      out.emplace_back(it->first.Scalar(),
                       r.string(it->second, f + "." + key + "." + excerpt(it->first.Scalar())));
    return out;
  };
  spec.points = names("points");
  spec.inputs = names("inputs");
  if (mj["forces"].IsDefined()) spec.forces = names("forces");
  if (const YAML::Node b = mj["bodies"]; b.IsDefined()) {
    r.require_map(b, f + ".bodies");
    for (auto it = b.begin(); it != b.end(); ++it)
      spec.bodies.emplace_back(
          it->first.Scalar(),
          r.strings(it->second, f + ".bodies." + excerpt(it->first.Scalar()), -1));
  }
  try {
    // the file and every file it pulls in checked as every file the tool reads (regular files
    // within the size bound) before MuJoCo's own reader sees any: /dev/zero or a FIFO would
    // never end
    check_mujoco_files(spec.file);
  } catch (const Error& e) {
    const bool inner = e.line() > 0 || (!e.file().empty() && e.file() != spec.file);
    r.fail(mj["file"], f + ".file",
           "the MuJoCo model '" + spec.file +
               "': " + (inner ? e.file() + ":" + std::to_string(e.line()) + ": " : std::string()) +
               e.description());
  }
  try {
    s.plant_factory = mujoco_plant_factory(spec);
    s.plant_factory(*s.plant_model, s.plant);  // the mapping checked on the nominal plant
  } catch (const Error& e) {
    if (!e.file().empty()) throw;
    // the node the error names, else the section (rebound with reset: assigning a YAML::Node
    // overwrites the node it refers to)
    YAML::Node at;
    at.reset(mj);
    const std::string field = e.field();
    for (const char* key : {"file", "points", "inputs", "bodies", "forces"}) {
      const std::string prefix = f + "." + key;
      if (field.rfind(prefix, 0) != 0) continue;
      at.reset(mj[key]);
      const std::string rest = field.size() > prefix.size() ? field.substr(prefix.size() + 1) : "";
      if (!rest.empty() && at.IsMap() && at[rest].IsDefined()) at.reset(at[rest]);
    }
    r.fail(at, field.empty() ? f : field, e.description());
  }
}

// `limits:`: each input's bounds, one place for them (docs/scenario_format.md): a number b
// (|u| <= b), [lower, upper], or {min: lower, max: upper} (either); `cables: {min: T}` bounds
// every tension-only input not named on its own. Appended to s.input_limits (run.input_limits,
// read before, may not name an input again).
void read_limits(const YamlReader& r, const YAML::Node& root, const Model& model,
                 ControlScenario& s) {
  const YAML::Node node = root["limits"];
  if (!node.IsDefined()) return;
  r.require_map(node, "limits");
  const double inf = std::numeric_limits<double>::infinity();
  auto bounds = [&](const YAML::Node& v, const std::string& key) {
    double lo = -inf, hi = inf;
    if (v.IsScalar()) {
      const double b = r.number(v, key);
      if (!(b > 0.0)) r.fail(v, key, "a bound |u| <= b must be positive");
      lo = -b;
      hi = b;
    } else if (v.IsSequence()) {
      if (v.size() != 2) r.fail(v, key, "expected [lower, upper]");
      lo = r.number(v[0], YamlReader::index(key, 0));
      hi = r.number(v[1], YamlReader::index(key, 1));
    } else {
      r.require_map(v, key);
      r.check_keys(v, {"min", "max"}, key);
      if (!v["min"].IsDefined() && !v["max"].IsDefined())
        r.fail(v, key, "expected min:, max: or both");
      if (v["min"].IsDefined()) lo = r.number(v["min"], key + ".min");
      if (v["max"].IsDefined()) hi = r.number(v["max"], key + ".max");
    }
    if (!(lo < hi)) r.fail(v, key, "the lower bound must be below the upper bound");
    return std::pair{lo, hi};
  };
  auto add = [&](int k, const YAML::Node& at, const std::string& key, std::pair<double, double> b) {
    for (const InputLimit& l : s.input_limits)
      if (l.input == k)
        r.fail(at, key,
               "input '" + model.input_names()[size_t(k)] +
                   "' is bounded twice (run.input_limits and limits: are one list)");
    s.input_limits.push_back({k, b.first, b.second});
  };
  YAML::Node cables;  // a default node is a null one, defined: `has_cables` says whether given
  bool has_cables = false;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string name = it->first.Scalar(), key = "limits." + excerpt(name);
    const int k = model.input_index(name);
    if (k < 0 && name == "cables") {
      cables.reset(it->second);
      has_cables = true;
      continue;
    }
    if (k < 0)
      r.fail(it->first, key,
             "not an input of the model (its inputs: " +
                 excerpt(detail::join_names(model.input_names())) +
                 "; or cables: for every cable)");
    add(k, it->first, key, bounds(it->second, key));
  }
  if (has_cables) {
    const auto b = bounds(cables, "limits.cables");
    bool any = false;
    for (int k = 0; k < model.l(); ++k) {
      if (!model.inputs()[size_t(k)]->tension_only()) continue;
      any = true;
      if (!node[model.input_names()[size_t(k)]].IsDefined()) add(k, cables, "limits.cables", b);
    }
    if (!any) r.fail(cables, "limits.cables", "the model has no cable (tension-only input)");
  }
}

void read_plant(const YamlReader& r, const YAML::Node& root, const Model& model,
                ControlScenario& s) {
  s.initial_offset = Eigen::VectorXd::Zero(model.n());
  s.plant_model = s.model;
  s.plant_family = s.model_family;
  const YAML::Node pl = root["plant"];
  if (!pl.IsDefined()) return;
  r.check_keys(pl,
               {"model", "integrator", "substeps", "rtol", "atol", "alpha", "beta",
                "initial_offset", "measurement_noise", "delay_samples", "mujoco"},
               "plant");
  if (pl["model"].IsDefined()) {
    const auto other =
        (std::filesystem::path(s.file).parent_path() / r.string(pl["model"], "plant.model"))
            .string();
    try {
      LoadedModel plant = load_model_document(other);
      s.plant_model = std::make_shared<Model>(std::move(plant.model));
      s.plant_family = std::move(plant.family);
    } catch (const Error& e) {
      if (e.line() > 0) throw;  // a problem inside the plant's model file
      r.fail(pl["model"], "plant.model",
             "the plant model file '" + other + "': " + e.description());
    }
    // the controller's coordinates and inputs, and perhaps hidden states of its own
    for (const std::string& c : model.coordinate_names())
      if (s.plant_model->coordinate_index(c) < 0)
        r.fail(pl["model"], "plant.model",
               "the plant model has no coordinate '" + excerpt(c) +
                   "' of the controller's model (a plant may add coordinates, not leave any out)");
    std::vector<std::string> a = s.plant_model->input_names(), b = model.input_names();
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    if (a != b)
      r.fail(pl["model"], "plant.model", "the plant model must have the controller model's inputs");
  }
  if (pl["integrator"].IsDefined()) {
    s.plant.integrator = r.choice<Integrator>(pl["integrator"], "plant.integrator");
  }
  if (pl["substeps"].IsDefined())
    s.plant.substeps = r.integer(pl["substeps"], "plant.substeps", 1, limits::kMaxSubsteps);
  s.plant.rtol = r.number(pl, "rtol", "plant", s.plant.rtol);
  s.plant.atol = r.number(pl, "atol", "plant", s.plant.atol);
  s.plant.alpha = r.number(pl, "alpha", "plant", s.plant.alpha);
  s.plant.beta = r.number(pl, "beta", "plant", s.plant.beta);
  try {
    s.plant.validate();
  } catch (const Error& e) {
    r.fail_at(root, in_scenario(e, ScenarioPart::Plant).field(), e.description());
  }
  if (const YAML::Node mj = pl["mujoco"]; mj.IsDefined()) read_mujoco(r, mj, s);
  if (const YAML::Node off = pl["initial_offset"]; off.IsDefined()) {
    r.require_map(off, "plant.initial_offset");
    for (auto it = off.begin(); it != off.end(); ++it) {
      const std::string key = it->first.Scalar();
      const int i = model.coordinate_index(key);
      if (i < 0)
        r.fail(it->first, "plant.initial_offset." + excerpt(key), "not a coordinate of the model");
      s.initial_offset[i] = position(r, it->second, "plant.initial_offset." + key);
    }
  }
  if (const YAML::Node nz = pl["measurement_noise"]; nz.IsDefined()) {
    const std::string np = "plant.measurement_noise";
    r.check_keys(nz, {"position", "velocity", "seed"}, np);
    s.loop.position_noise = r.number(nz, "position", np, 0.0);
    s.loop.velocity_noise = r.number(nz, "velocity", np, 0.0);
    if (nz["seed"].IsDefined())
      s.loop.seed = static_cast<unsigned>(r.integer(nz["seed"], np + ".seed", 0, 2147483647));
  }
  if (pl["delay_samples"].IsDefined())
    s.loop.delay_samples = r.integer(pl["delay_samples"], "plant.delay_samples");
}

ControlScenario read_scenario(LoadedModel doc, const std::string& file) {
  ControlScenario s;
  s.file = file;
  const YamlReader& r = doc.reader;
  const YAML::Node& root = doc.root;
  if (root["model"].IsDefined())
    r.check_keys(root,
                 {"name", "description", "units", "parameters", "model", "task", "controller",
                  "plant", "run", "reference", "stability", "design", "sweep", "limits"},
                 "");
  s.model = std::make_shared<Model>(std::move(doc.model));
  s.model_family = std::move(doc.family);
  const Model& model = *s.model;
  // A parameter named like a servo output would make task.controlled ambiguous.
  for (const auto& o : model.outputs())
    if (r.parameters().count(o.name))
      r.fail_at(root, "parameters." + o.name,
                "names the servo output '" + o.name +
                    "' too: task.controlled could not tell them "
                    "apart; rename the parameter");
  s.name = root["name"].IsDefined() ? r.string(root["name"], "name") : model.name();
  read_task(r, root, model, s.task);
  read_controller(r, root, model, s);
  read_plant(r, root, model, s);
  if (const YAML::Node run = root["run"]; run.IsDefined()) {
    r.check_keys(run,
                 {"t_start", "t_end", "divergence_limit", "input_limits", "error_estimate",
                  "error_tolerance", "error_scale"},
                 "run");
    if (const YAML::Node sc = run["error_scale"]; sc.IsDefined()) {
      // per input, its units: the size its error estimate is judged against
      r.require_map(sc, "run.error_scale");
      s.error_estimate.scale = Eigen::VectorXd::Zero(model.l());
      for (auto it = sc.begin(); it != sc.end(); ++it) {
        const std::string key = "run.error_scale." + excerpt(it->first.Scalar());
        const int k = model.input_index(it->first.Scalar());
        if (k < 0) r.fail(it->first, key, "not an input of the model");
        const double v = r.number(it->second, key);
        if (!(v > 0.0) || !std::isfinite(v))
          r.fail(it->second, key, "a size must be a positive number (units of the input)");
        s.error_estimate.scale[k] = v;
      }
    }
    if (const YAML::Node e = run["error_estimate"]; e.IsDefined())
      s.error_estimate.enabled = r.boolean(e, "run.error_estimate");
    if (const YAML::Node e = run["error_tolerance"]; e.IsDefined()) {
      s.error_estimate.tolerance = r.number(e, "run.error_tolerance");
      if (!(s.error_estimate.tolerance > 0.0))
        r.fail(e, "run.error_tolerance", "the tolerance must be positive (a fraction, 0.1 = 10 %)");
    }
    s.t_start = r.number(run, "t_start", "run", 0.0);
    if (const YAML::Node lim = run["input_limits"]; lim.IsDefined()) {
      r.require_map(lim, "run.input_limits");
      for (auto it = lim.begin(); it != lim.end(); ++it) {
        const std::string key = "run.input_limits." + excerpt(it->first.Scalar());
        const int k = model.input_index(it->first.Scalar());
        if (k < 0) r.fail(it->first, key, "not an input of the model");
        const double v = r.number(it->second, key);
        if (!(v > 0.0)) r.fail(it->second, key, "a limit must be positive");
        s.input_limits.push_back(InputLimit::symmetric(k, v));
      }
    }
    s.loop.t_end = r.number(run, "t_end", "run", s.loop.t_end);
    s.loop.divergence_limit = r.number(run, "divergence_limit", "run", s.loop.divergence_limit);
  }
  read_limits(r, root, model, s);
  if (const YAML::Node sat = root["controller"]["saturate"];
      sat.IsDefined() && r.boolean(sat, "controller.saturate")) {
    // the applied inputs held within limits: (the integral frozen while they are)
    if (s.input_limits.empty())
      r.fail(sat, "controller.saturate", "holds the inputs within limits:, which bounds none");
    const double inf = std::numeric_limits<double>::infinity();
    s.controller.input_lower = Eigen::VectorXd::Constant(model.l(), -inf);
    s.controller.input_upper = Eigen::VectorXd::Constant(model.l(), inf);
    for (const InputLimit& l : s.input_limits) {
      s.controller.input_lower[l.input] = l.lower;
      s.controller.input_upper[l.input] = l.upper;
    }
  }
  read_governor(r, root, s);
  if (!(s.loop.t_end > s.t_start))
    r.fail_at(root, "run.t_end",
              "the end time (" + std::to_string(s.loop.t_end) + " s) must be after t_start (" +
                  std::to_string(s.t_start) + " s)");
  if (s.dt > s.loop.t_end - s.t_start)
    r.fail_at(root, "controller.dt",
              "the sampling period (" + std::to_string(s.dt) + " s) is longer than the run (" +
                  std::to_string(s.loop.t_end - s.t_start) + " s)");
  try {
    s.loop.validate();
  } catch (const Error& e) {
    r.fail_at(root, in_scenario(e, ScenarioPart::Loop).field(), e.description());
  }
  detail::read_reference(r, root, model, s);
  if (s.governor.enabled && s.reference.enabled)
    r.fail(root["controller"]["governor"], "controller.governor",
           "the closed-form reference (reference:) follows the task as written, not a governed "
           "path: remove one of them");
  // ---- stability reference
  s.stability_outputs.resize(model.output_count());
  s.task.desired_outputs(s.t_start, 0, s.stability_outputs);
  if (const YAML::Node st = root["stability"]; st.IsDefined()) {
    r.check_keys(st, {"outputs"}, "stability");
    if (const YAML::Node o = st["outputs"]; o.IsDefined()) {
      r.require_map(o, "stability.outputs");
      for (auto it = o.begin(); it != o.end(); ++it) {
        const std::string key = "stability.outputs." + excerpt(it->first.Scalar());
        const int k = output_index(model, it->first.Scalar());
        if (k < 0) r.fail(it->first, key, "not a servo output");
        s.stability_outputs[k] = position(r, it->second, key);
      }
    }
  }
  detail::read_design(r, root, model, s.plant_family, s.design);
  detail::read_sweep(r, root, s);
  try {
    s.task.validate(model, s.controller.formulation == Formulation::Partitioned);
  } catch (const Error& e) {
    // the task's fields, or the model's outputs (its `outputs:`)
    const bool of_model = e.field().rfind("model.", 0) == 0;
    r.fail_at(root, of_model ? e.field().substr(6) : "task." + e.field(), e.description());
  }
  return s;
}

}  // namespace

ControlScenario read_control_scenario(const std::string& file) {
  return read_scenario(load_model_document(file), file);
}

ControlScenario read_control_scenario_text(const std::string& text, const std::string& source) {
  return read_scenario(load_model_text(text, source), source);
}

bool is_control_scenario(const std::string& path) {
  // the top-level keys only: the model is not built again
  YamlReader r(path);
  const YAML::Node root = r.parse(read_text_file(path));
  return root.IsMap() && root["task"].IsDefined() && root["controller"].IsDefined();
}

}  // namespace underact::io
