#include "underact/io/scenario.hpp"

#include <cmath>
#include <filesystem>

#include "trajectory_yaml.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/linear_expr.hpp"
#include "yaml_reader.hpp"

namespace underact::io {

ClosedFormScenario load_closed_form_scenario(const std::string& file) {
  YamlReader r(file);
  const YAML::Node root = r.parse(read_text_file(file));
  r.require_map(root, "");
  r.check_keys(root, {"name", "description", "parameters", "closed_form"}, "");
  if (root["parameters"].IsDefined()) r.read_parameters(root["parameters"], "parameters");
  ClosedFormScenario s;
  s.file = file;
  s.name = root["name"].IsDefined() ? r.string(root["name"], "name") : std::string("scenario");
  const YAML::Node cf = r.require(root, "closed_form", "");
  r.check_keys(cf, {"m_su", "m_cc", "g", "time", "shapes", "path", "open_loop"}, "closed_form");
  auto positive = [&](const YAML::Node& n, const char* key, double fallback) {
    const double v = r.number(n, key, YamlReader::join("closed_form", key), fallback);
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
  if (!(s.dt > 0.0)) r.fail(time, "closed_form.time.step", "must be positive");
  if (!(s.t_end > s.t_start)) r.fail(time, "closed_form.time.end", "must be after start");

  if (cf["shapes"].IsDefined())
    s.shapes = r.strings(cf["shapes"], "closed_form.shapes", -1);
  else
    s.shapes = {""};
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
    if (ol["substeps"].IsDefined()) {
      s.substeps = r.integer(ol["substeps"], "closed_form.open_loop.substeps");
      if (s.substeps < 1) r.fail(ol["substeps"], "closed_form.open_loop.substeps", "must be >= 1");
    }
    if (ol["feedforward"].IsDefined()) {
      s.feedforward.clear();
      const auto names = r.strings(ol["feedforward"], "closed_form.open_loop.feedforward", -1);
      for (size_t i = 0; i < names.size(); ++i) {
        if (names[i] == "single")
          s.feedforward.push_back(PendulumModel::Single);
        else if (names[i] == "double")
          s.feedforward.push_back(PendulumModel::Double);
        else
          r.fail(ol["feedforward"][i], YamlReader::index("closed_form.open_loop.feedforward", i),
                 "expected single or double");
      }
    }
  }
  return s;
}

}  // namespace underact::io

namespace underact::io {
namespace {

Eigen::MatrixXd read_matrix(const YamlReader& r, const YAML::Node& n, const std::string& path,
                            int rows, int cols) {
  if (!n.IsSequence() || static_cast<int>(n.size()) != rows)
    r.fail(n, path, "expected " + std::to_string(rows) + " rows of " + std::to_string(cols));
  Eigen::MatrixXd M(rows, cols);
  for (int i = 0; i < rows; ++i) {
    const auto row = r.numbers(n[i], YamlReader::index(path, i), cols);
    for (int j = 0; j < cols; ++j) M(i, j) = row[j];
  }
  return M;
}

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

}  // namespace

ControlScenario load_control_scenario(const std::string& file) {
  ControlScenario s;
  s.file = file;
  s.model = std::make_shared<Model>(load_model_file(file));
  const Model& model = *s.model;
  const int n = model.n();
  YamlReader r(file);
  const YAML::Node root = r.parse(read_text_file(file));
  if (root["parameters"].IsDefined()) r.read_parameters(root["parameters"], "parameters");
  // the model's parameters are usable in the scenario sections too
  if (const YAML::Node mdl = root["model"]; mdl.IsDefined()) {
    if (mdl.IsMap() && mdl["parameters"].IsDefined()) {
      r.read_parameters(mdl["parameters"], "model.parameters");
    } else if (mdl.IsScalar()) {
      const auto other = (std::filesystem::path(file).parent_path() / mdl.Scalar()).string();
      YamlReader mr(other);
      const YAML::Node mroot = mr.parse(read_text_file(other));
      if (mroot.IsMap() && mroot["parameters"].IsDefined()) {
        mr.read_parameters(mroot["parameters"], "parameters");
        for (const auto& [k, v] : mr.parameters()) r.set_parameter(k, v);
      }
    }
    if (root["parameters"].IsDefined()) r.read_parameters(root["parameters"], "parameters");
  }
  s.name = root["name"].IsDefined() ? r.string(root["name"], "name") : model.name();

  // ---- task
  const YAML::Node task = r.require(root, "task", "");
  r.check_keys(task, {"outputs", "controlled"}, "task");
  const YAML::Node outs = r.require(task, "outputs", "task");
  r.require_map(outs, "task.outputs");
  s.task.outputs.assign(model.output_count(), nullptr);
  for (auto it = outs.begin(); it != outs.end(); ++it) {
    const std::string key = it->first.Scalar();
    const int k = output_index(model, key);
    if (k < 0) r.fail(it->first, "task.outputs." + key, "not a servo output of the model");
    s.task.outputs[k] = read_trajectory(r, it->second, "task.outputs." + key);
  }
  for (int k = 0; k < model.output_count(); ++k)
    if (!s.task.outputs[k])
      r.fail(outs, "task.outputs." + model.outputs()[k].name, "missing desired trajectory");
  if (const YAML::Node c = task["controlled"]; c.IsDefined()) {
    r.require_map(c, "task.controlled");
    const int no = model.output_count();
    std::vector<Eigen::VectorXd> rows;
    std::vector<double> offs;
    for (auto it = c.begin(); it != c.end(); ++it) {
      const std::string key = it->first.Scalar();
      const int i = model.coordinate_index(key);
      if (i < 0) r.fail(it->first, "task.controlled." + key, "not a coordinate of the model");
      const std::string expr = r.string(it->second, "task.controlled." + key);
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
        r.fail(it->second, "task.controlled." + key,
               e.description() + " (use servo output names and parameters)");
      }
      s.task.controlled.push_back(i);
    }
    s.task.C.resize(static_cast<Eigen::Index>(rows.size()), no);
    s.task.c0.resize(static_cast<Eigen::Index>(rows.size()));
    for (size_t i = 0; i < rows.size(); ++i) {
      s.task.C.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
      s.task.c0[static_cast<Eigen::Index>(i)] = offs[i];
    }
  }

  // ---- controller
  const YAML::Node ctl = r.require(root, "controller", "");
  r.check_keys(ctl, {"formulation", "dt", "gains", "newton"}, "controller");
  if (ctl["formulation"].IsDefined())
    s.formulation = r.string(ctl["formulation"], "controller.formulation");
  if (s.formulation != "partitioned" && s.formulation != "full")
    r.fail(ctl["formulation"], "controller.formulation", "must be partitioned or full");
  if (s.formulation == "partitioned" && s.task.controlled.empty())
    r.fail(task, "task.controlled", "the partitioned formulation needs the controlled coordinates");
  s.dt = r.number(ctl, "dt", "controller", 0.01);
  if (!(s.dt > 0.0)) r.fail(ctl["dt"], "controller.dt", "must be positive");
  const YAML::Node g = r.require(ctl, "gains", "controller");
  r.check_keys(g, {"P", "D", "K_tilde", "configuration", "K_P", "K_D"}, "controller.gains");
  if (g["K_P"].IsDefined() || g["K_D"].IsDefined()) {
    s.gains.K_P =
        read_matrix(r, r.require(g, "K_P", "controller.gains"), "controller.gains.K_P", n, n);
    s.gains.K_D =
        read_matrix(r, r.require(g, "K_D", "controller.gains"), "controller.gains.K_D", n, n);
  } else {
    const Eigen::MatrixXd Kt = read_matrix(r, r.require(g, "K_tilde", "controller.gains"),
                                           "controller.gains.K_tilde", model.l(), n);
    const Eigen::VectorXd P =
        read_vector(r, r.require(g, "P", "controller.gains"), "controller.gains.P");
    const Eigen::VectorXd D =
        read_vector(r, r.require(g, "D", "controller.gains"), "controller.gains.D");
    try {
      s.gains = gains_from_ktilde(model, model.initial_positions(), P, D, Kt);
    } catch (const Error& e) {
      r.fail(g, e.field(), e.description());
    }
  }
  if (const YAML::Node nw = ctl["newton"]; nw.IsDefined()) {
    r.check_keys(nw,
                 {"max_iterations", "tolerance", "step_tolerance", "svd_rcond", "svd_truncation",
                  "scaling", "reuse_jacobian", "reuse_contraction", "linear_solver"},
                 "controller.newton");
    if (nw["max_iterations"].IsDefined())
      s.newton.max_iterations = r.integer(nw["max_iterations"], "controller.newton.max_iterations");
    s.newton.tolerance = r.number(nw, "tolerance", "controller.newton", s.newton.tolerance);
    s.newton.step_tolerance =
        r.number(nw, "step_tolerance", "controller.newton", s.newton.step_tolerance);
    s.newton.svd_rcond = r.number(nw, "svd_rcond", "controller.newton", s.newton.svd_rcond);
    s.newton.svd_truncation =
        r.number(nw, "svd_truncation", "controller.newton", s.newton.svd_truncation);
    if (nw["scaling"].IsDefined())
      s.newton.scaling = r.boolean(nw["scaling"], "controller.newton.scaling");
    if (nw["reuse_jacobian"].IsDefined())
      s.newton.reuse_jacobian = r.boolean(nw["reuse_jacobian"], "controller.newton.reuse_jacobian");
    s.newton.reuse_contraction =
        r.number(nw, "reuse_contraction", "controller.newton", s.newton.reuse_contraction);
    if (nw["linear_solver"].IsDefined()) {
      const std::string ls = r.string(nw["linear_solver"], "controller.newton.linear_solver");
      if (ls != "dense" && ls != "sparse")
        r.fail(nw["linear_solver"], "controller.newton.linear_solver", "must be dense or sparse");
      s.newton.linear_solver = ls == "sparse" ? LinearSolver::Sparse : LinearSolver::Dense;
      if (s.newton.linear_solver == LinearSolver::Sparse && s.formulation != "full")
        r.fail(nw["linear_solver"], "controller.newton.linear_solver",
               "the sparse linear solver needs formulation: full");
    }
    try {
      s.newton.validate();
    } catch (const Error& e) {
      r.fail(nw, e.field(), e.description());
    }
  }

  // ---- plant
  s.initial_offset = Eigen::VectorXd::Zero(n);
  s.plant_model = s.model;
  if (const YAML::Node pl = root["plant"]; pl.IsDefined()) {
    r.check_keys(pl,
                 {"model", "integrator", "substeps", "rtol", "atol", "alpha", "beta",
                  "initial_offset", "measurement_noise", "delay_samples"},
                 "plant");
    if (pl["model"].IsDefined()) {
      const auto other =
          (std::filesystem::path(file).parent_path() / r.string(pl["model"], "plant.model"))
              .string();
      s.plant_model = std::make_shared<Model>(load_model_file(other));
      if (s.plant_model->coordinate_names() != model.coordinate_names() ||
          s.plant_model->input_names() != model.input_names())
        r.fail(pl["model"], "plant.model",
               "the plant model must have the controller model's coordinates and inputs");
    }
    if (pl["integrator"].IsDefined()) {
      const std::string in = r.string(pl["integrator"], "plant.integrator");
      if (in == "rk4")
        s.plant.integrator = Integrator::RK4;
      else if (in == "dopri45")
        s.plant.integrator = Integrator::DormandPrince45;
      else
        r.fail(pl["integrator"], "plant.integrator", "must be rk4 or dopri45");
    }
    if (pl["substeps"].IsDefined()) s.plant.substeps = r.integer(pl["substeps"], "plant.substeps");
    s.plant.rtol = r.number(pl, "rtol", "plant", s.plant.rtol);
    s.plant.atol = r.number(pl, "atol", "plant", s.plant.atol);
    s.plant.alpha = r.number(pl, "alpha", "plant", s.plant.alpha);
    s.plant.beta = r.number(pl, "beta", "plant", s.plant.beta);
    try {
      s.plant.validate();
    } catch (const Error& e) {
      r.fail(pl, e.field(), e.description());
    }
    if (const YAML::Node off = pl["initial_offset"]; off.IsDefined()) {
      r.require_map(off, "plant.initial_offset");
      for (auto it = off.begin(); it != off.end(); ++it) {
        const std::string key = it->first.Scalar();
        const int i = model.coordinate_index(key);
        if (i < 0)
          r.fail(it->first, "plant.initial_offset." + key, "not a coordinate of the model");
        s.initial_offset[i] = r.number(it->second, "plant.initial_offset." + key);
      }
    }
    if (const YAML::Node nz = pl["measurement_noise"]; nz.IsDefined()) {
      r.check_keys(nz, {"position", "velocity", "seed"}, "plant.measurement_noise");
      s.loop.position_noise = r.number(nz, "position", "plant.measurement_noise", 0.0);
      s.loop.velocity_noise = r.number(nz, "velocity", "plant.measurement_noise", 0.0);
      if (nz["seed"].IsDefined())
        s.loop.seed = static_cast<unsigned>(r.integer(nz["seed"], "plant.measurement_noise.seed"));
    }
    if (pl["delay_samples"].IsDefined())
      s.loop.delay_samples = r.integer(pl["delay_samples"], "plant.delay_samples");
  }
  // ---- run
  if (const YAML::Node run = root["run"]; run.IsDefined()) {
    r.check_keys(run, {"t_start", "t_end", "divergence_limit"}, "run");
    s.t_start = r.number(run, "t_start", "run", 0.0);
    s.loop.t_end = r.number(run, "t_end", "run", s.loop.t_end);
    s.loop.divergence_limit = r.number(run, "divergence_limit", "run", s.loop.divergence_limit);
    if (!(s.loop.t_end > s.t_start)) r.fail(run, "run.t_end", "must be after t_start");
  }
  try {
    s.loop.validate();
  } catch (const Error& e) {
    r.fail(root, e.field(), e.description());
  }
  // ---- reference (closed-form climber, Fig. 5a)
  if (const YAML::Node ref = root["reference"]; ref.IsDefined()) {
    const YAML::Node cf = r.require(ref, "closed_form", "reference");
    r.check_keys(cf, {"climber", "x", "z", "h_cc", "m_su", "m_cc", "g"}, "reference.closed_form");
    auto& R = s.reference;
    R.enabled = true;
    const std::string base = "reference.closed_form";
    R.climber = model.coordinate_index(r.string(r.require(cf, "climber", base), base + ".climber"));
    if (R.climber < 0) r.fail(cf["climber"], base + ".climber", "not a coordinate of the model");
    auto out = [&](const char* key) {
      const int k = output_index(model, r.string(r.require(cf, key, base), base + "." + key));
      if (k < 0) r.fail(cf[key], base + "." + key, "not a servo output of the model");
      return k;
    };
    R.x = out("x");
    R.z = out("z");
    R.h_cc = out("h_cc");
    R.m_su = r.number(r.require(cf, "m_su", base), base + ".m_su");
    R.m_cc = r.number(r.require(cf, "m_cc", base), base + ".m_cc");
    R.g = r.number(cf, "g", base, 9.81);
  }
  // ---- stability reference
  s.stability_outputs.resize(model.output_count());
  s.task.desired_outputs(s.t_start, 0, s.stability_outputs);
  if (const YAML::Node st = root["stability"]; st.IsDefined()) {
    r.check_keys(st, {"outputs"}, "stability");
    if (const YAML::Node o = st["outputs"]; o.IsDefined()) {
      r.require_map(o, "stability.outputs");
      for (auto it = o.begin(); it != o.end(); ++it) {
        const int k = output_index(model, it->first.Scalar());
        if (k < 0)
          r.fail(it->first, "stability.outputs." + it->first.Scalar(), "not a servo output");
        s.stability_outputs[k] = r.number(it->second, "stability.outputs." + it->first.Scalar());
      }
    }
  }
  try {
    s.task.validate(model, s.formulation == "partitioned");
  } catch (const Error& e) {
    r.fail(task, e.field(), e.description());
  }
  return s;
}

std::unique_ptr<InverseDynamicsSolver> make_solver(const ControlScenario& s, const Task& task,
                                                   const Gains& gains, double dt) {
  if (s.formulation == "full")
    return std::make_unique<FullInverseDynamics>(*s.model, task, gains, dt, s.newton);
  return std::make_unique<PartitionedInverseDynamics>(*s.model, task, gains, dt, s.newton);
}

}  // namespace underact::io
