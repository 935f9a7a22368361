#include "underact/io/control_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "model_document.hpp"
#include "underact/io/gains_file.hpp"
#include "trajectory_yaml.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/io/text_file.hpp"
#include "underact/core/resource_limits.hpp"
#include "underact/model/linear_expr.hpp"
#include "underact/control/sampled_loop.hpp"
#include "yaml_reader.hpp"

namespace underact::io {
namespace {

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

// A position or length read from a scenario: within limits::kMaxPosition.
double position(const YamlReader& r, const YAML::Node& n, const std::string& path) {
  const double v = r.number(n, path);
  if (std::abs(v) > limits::kMaxPosition)
    r.fail(n, path, "a position beyond 1e6 m (got " + excerpt(n.Scalar()) + ")");
  return v;
}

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
        s.gains = load_gains_file(other, n);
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
      s.gains.K_P =
          r.matrix(r.require(g, "K_P", "controller.gains"), "controller.gains.K_P", n, n);
      s.gains.K_D =
          r.matrix(r.require(g, "K_D", "controller.gains"), "controller.gains.K_D", n, n);
    } else {
      const Eigen::MatrixXd Kt = r.matrix(r.require(g, "K_tilde", "controller.gains"),
                                             "controller.gains.K_tilde", model.l(), n);
      const Eigen::VectorXd P =
          read_vector(r, r.require(g, "P", "controller.gains"), "controller.gains.P");
      const Eigen::VectorXd D =
          read_vector(r, r.require(g, "D", "controller.gains"), "controller.gains.D");
      try {
        s.gains = gains_from_ktilde(model, s.gain_configuration, P, D, Kt);
      } catch (const Error& e) {
        if (!e.file().empty()) throw;
        r.fail_at(root, "controller.gains." + e.field(), e.description());
      }
    }
  }
}

void read_controller(const YamlReader& r, const YAML::Node& root, const Model& model,
                     ControlScenario& s) {
  const YAML::Node ctl = r.require(root, "controller", "");
  r.check_keys(ctl, {"formulation", "dt", "gains", "newton", "discretisation", "servo_constraints"},
               "controller");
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
  read_gains(r, root, r.require(ctl, "gains", "controller"), model, s);
  const YAML::Node nw = ctl["newton"];
  if (!nw.IsDefined()) return;
  const std::string np = "controller.newton";
  r.check_keys(nw,
               {"max_iterations", "tolerance", "step_tolerance", "svd_rcond", "svd_truncation",
                "scaling", "reuse_jacobian", "reuse_contraction", "linear_solver"},
               np);
  if (nw["max_iterations"].IsDefined())
    s.controller.newton.max_iterations = r.integer(nw["max_iterations"], np + ".max_iterations", 1, 1000);
  s.controller.newton.tolerance = r.number(nw, "tolerance", np, s.controller.newton.tolerance);
  s.controller.newton.step_tolerance = r.number(nw, "step_tolerance", np, s.controller.newton.step_tolerance);
  s.controller.newton.svd_rcond = r.number(nw, "svd_rcond", np, s.controller.newton.svd_rcond);
  s.controller.newton.svd_truncation = r.number(nw, "svd_truncation", np, s.controller.newton.svd_truncation);
  if (nw["scaling"].IsDefined()) s.controller.newton.scaling = r.boolean(nw["scaling"], np + ".scaling");
  if (nw["reuse_jacobian"].IsDefined())
    s.controller.newton.reuse_jacobian = r.boolean(nw["reuse_jacobian"], np + ".reuse_jacobian");
  s.controller.newton.reuse_contraction = r.number(nw, "reuse_contraction", np, s.controller.newton.reuse_contraction);
  if (nw["linear_solver"].IsDefined()) {
    s.controller.newton.linear_solver =
        r.choice<LinearSolver>(nw["linear_solver"], np + ".linear_solver");
    if (s.controller.newton.linear_solver == LinearSolver::Sparse && s.controller.formulation != Formulation::Full)
      r.fail(nw["linear_solver"], np + ".linear_solver",
             "the sparse linear solver needs formulation: full");
  }
  try {
    s.controller.newton.validate();
  } catch (const Error& e) {
    r.fail_at(root, "controller.newton." + e.field(), e.description());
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
                "initial_offset", "measurement_noise", "delay_samples"},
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
    if (s.plant_model->coordinate_names() != model.coordinate_names() ||
        s.plant_model->input_names() != model.input_names())
      r.fail(pl["model"], "plant.model",
             "the plant model must have the controller model's coordinates and inputs");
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
  auto positive = [&](const YAML::Node& n, const std::string& path) {
    const double v = r.number(n, path);
    if (!(v > 0.0)) r.fail(n, path, "must be positive (got " + excerpt(n.Scalar()) + ")");
    return v;
  };
  R.m_su = positive(r.require(cf, "m_su", base), base + ".m_su");
  R.m_cc = positive(r.require(cf, "m_cc", base), base + ".m_cc");
  R.g = cf["g"].IsDefined() ? positive(cf["g"], base + ".g") : 9.81;
}

// The `design:` section: what `design-gains` optimises (gain_design.hpp).
void read_design(const YamlReader& r, const YAML::Node& root, const Model& model,
                 GainDesignSettings& d) {
  const YAML::Node node = root["design"];
  if (!node.IsDefined()) return;
  const std::string base = "design";
  r.check_keys(node,
               {"method", "spectral_radius", "output_weights", "input_weights", "noise",
                "iterations", "settle_time", "threads", "robust", "lqr"},
               base);
  d.spectral_radius = r.number(node, "spectral_radius", base, d.spectral_radius);
  auto weights = [&](const YAML::Node& parent, const std::string& at, const char* key,
                     const std::vector<std::string>& names, double fallback) {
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
               std::string("not ") + (names.size() == static_cast<size_t>(model.l())
                                          ? "an input of the model"
                                          : "a servo output of the model"));
      w[at - names.begin()] = r.number(it->second, path + "." + name);
    }
    return w;
  };
  d.output_weights = weights(node, base, "output_weights", model.output_names(), 1e6);
  d.input_weights = weights(node, base, "input_weights", model.input_names(), 1.0);
  if (const YAML::Node lq = node["lqr"]; lq.IsDefined()) {
    // the LQR's own weights (per sampling step, unlike the runs' mean cost), else the above
    const std::string at = base + ".lqr";
    r.check_keys(lq, {"output_weights", "input_weights", "rate_time", "regularisation"}, at);
    if (lq["output_weights"].IsDefined())
      d.lqr_output_weights = weights(lq, at, "output_weights", model.output_names(), 1e6);
    if (lq["input_weights"].IsDefined())
      d.lqr_input_weights = weights(lq, at, "input_weights", model.input_names(), 1.0);
    d.rate_time = r.number(lq, "rate_time", at, d.rate_time);
    d.regularisation = r.number(lq, "regularisation", at, d.regularisation);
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
  if (node["robust"].IsDefined()) d.robust = r.boolean(node["robust"], base + ".robust");
  if (d.robust && !root["sweep"].IsDefined())
    r.fail(node["robust"], base + ".robust",
           "the robust design draws its plants from the sweep: section, which is missing");
  try {
    d.validate();
  } catch (const Error& e) {
    r.fail_at(root, in_scenario(e, ScenarioPart::Design).field(), e.description());
  }
}

// The `sweep:` section: what `underact sweep` samples (sweep.hpp). The parameters must be the
// plant model's: checked by loading it once with them.
void read_sweep(const YamlReader& r, const YAML::Node& root, ControlScenario& s) {
  const YAML::Node node = root["sweep"];
  if (!node.IsDefined()) return;
  const std::string base = "sweep";
  SweepSettings& w = s.sweep;
  r.check_keys(node,
               {"runs", "seed", "parameters", "noise", "delay_samples", "settle_time", "threads"},
               base);
  if (node["runs"].IsDefined()) w.runs = r.integer(node["runs"], base + ".runs", 1, 1000000);
  if (node["seed"].IsDefined())
    w.seed = static_cast<unsigned>(r.integer(node["seed"], base + ".seed", 0, 2147483647));
  if (const YAML::Node p = node["parameters"]; p.IsDefined()) {
    r.require_map(p, base + ".parameters");
    for (auto it = p.begin(); it != p.end(); ++it) {
      const std::string name = it->first.Scalar();
      const std::string field = base + ".parameters." + excerpt(name);
      w.parameters.emplace_back(name, r.number(it->second, field));
    }
    // the plant model's parameters (of the file that defines it)
    for (auto it = p.begin(); it != p.end(); ++it)
      if (!s.plant_family.has(it->first.Scalar())) {
        try {
          s.plant_family.nominal(it->first.Scalar());
        } catch (const Error& e) {
          r.fail(it->first, base + ".parameters." + excerpt(it->first.Scalar()), e.description());
        }
      }
  }
  if (const YAML::Node nz = node["noise"]; nz.IsDefined()) {
    r.check_keys(nz, {"position", "velocity"}, base + ".noise");
    w.position_noise = r.number(nz, "position", base + ".noise", w.position_noise);
    w.velocity_noise = r.number(nz, "velocity", base + ".noise", w.velocity_noise);
  }
  if (const YAML::Node d = node["delay_samples"]; d.IsDefined()) {
    w.delays.clear();
    if (d.IsSequence()) {
      for (size_t i = 0; i < d.size(); ++i)
        w.delays.push_back(r.integer(d[i], YamlReader::index(base + ".delay_samples", i), 0, 1));
    } else {
      w.delays.push_back(r.integer(d, base + ".delay_samples", 0, 1));
    }
  }
  w.settle_time = r.number(node, "settle_time", base, w.settle_time);
  if (node["threads"].IsDefined())
    w.threads = r.integer(node["threads"], base + ".threads", 0, 1024);
  try {
    w.validate();
  } catch (const Error& e) {
    r.fail_at(root, in_scenario(e, ScenarioPart::Sweep).field(), e.description());
  }
}

ControlScenario read_scenario(LoadedModel doc, const std::string& file) {
  ControlScenario s;
  s.file = file;
  const YamlReader& r = doc.reader;
  const YAML::Node& root = doc.root;
  if (root["model"].IsDefined())
    r.check_keys(root,
                 {"name", "description", "units", "parameters", "model", "task", "controller",
                  "plant", "run", "reference", "stability", "design", "sweep"},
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
    r.check_keys(run, {"t_start", "t_end", "divergence_limit", "input_limits"}, "run");
    s.t_start = r.number(run, "t_start", "run", 0.0);
    if (const YAML::Node lim = run["input_limits"]; lim.IsDefined()) {
      r.require_map(lim, "run.input_limits");
      for (auto it = lim.begin(); it != lim.end(); ++it) {
        const std::string key = "run.input_limits." + excerpt(it->first.Scalar());
        const int k = model.input_index(it->first.Scalar());
        if (k < 0) r.fail(it->first, key, "not an input of the model");
        const double v = r.number(it->second, key);
        if (!(v > 0.0)) r.fail(it->second, key, "a limit must be positive");
        s.input_limits.push_back({k, v});
      }
    }
    s.loop.t_end = r.number(run, "t_end", "run", s.loop.t_end);
    s.loop.divergence_limit = r.number(run, "divergence_limit", "run", s.loop.divergence_limit);
  }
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
  read_reference(r, root, model, s);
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
  read_design(r, root, model, s.design);
  read_sweep(r, root, s);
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
