// Scenarios, controllers and plants to step from Python, and the runs of the tool: inverse,
// simulate, simulate_open, stability, closed_form, and one sweep draw at a time.
#include "bindings.hpp"
#include "underact/studies/closed_form_table.hpp"
#include "underact/control/controller.hpp"
#include "underact/core/error.hpp"
#include "underact/io/closed_form_scenario.hpp"
#include "underact/io/control_scenario.hpp"
#include "underact/design/sweep.hpp"

namespace underact::python {

namespace {

using Scenario = io::ControlScenario;
using ScenarioPtr = std::shared_ptr<Scenario>;

std::shared_ptr<Model> mutable_model(const std::shared_ptr<const Model>& m) {
  return std::const_pointer_cast<Model>(m);
}

// A controller with what it refers to: the scenario keeps its model alive.
struct Controller {
  ScenarioPtr scenario;
  std::unique_ptr<InverseDynamicsSolver> solver;
};

// A plant: the simulator with its model.
struct Plant {
  std::shared_ptr<const Model> model;
  std::unique_ptr<Simulator> sim;
};

Plant make_plant(std::shared_ptr<const Model> model, const SimulatorSettings& s) {
  Plant p{std::move(model), nullptr};
  p.sim = std::make_unique<Simulator>(*p.model, s);
  return p;
}

SimulatorSettings plant_settings(const std::string& integrator, int substeps, double alpha,
                                 double beta) {
  SimulatorSettings s;
  s.integrator = parse_name<Integrator>(integrator, "integrator");
  s.substeps = substeps;
  s.alpha = alpha;
  s.beta = beta;
  return s;
}

// The summary: what the scenario was, and the run's figures under the keys of the CLI's
// summary.json (run_figures).
py::dict summary(const Scenario* s, const Model& model, const RunSummary& r) {
  py::dict d;
  d["status"] = r.status == Status::Ok ? std::string("ok") : r.reason;
  d["status_code"] = name_of(r.status);
  if (s) {
    d["scenario"] = s->name;
    d["formulation"] = name_of(s->controller.formulation);
    d["discretisation"] = s->controller.discretisation.name();
  }
  for (const auto& [key, value] : to_dict(run_figures(r, model))) d[key] = value;
  return d;
}

py::dict result(TableSink& rows, py::dict s) {
  py::dict d;
  d["table"] = rows.to_python();
  d["summary"] = s;
  return d;
}

py::dict inverse(const ScenarioPtr& s, std::optional<double> dt_in,
                 std::optional<double> t_end_in) {
  const double dt = dt_in.value_or(s->dt);
  const double t_end = t_end_in.value_or(s->loop.t_end);
  if (!(std::isfinite(dt) && dt > 0.0)) throw Error("must be a positive number of seconds", "dt");
  if (!(std::isfinite(t_end) && t_end > s->t_start))
    throw Error("must be a finite time after the scenario's t_start", "t_end");
  auto ctrl = io::make_solver(*s, s->task, zero_gains(*s->model), dt);
  std::optional<ClimberClosedForms> ref;
  if (s->reference.enabled) ref.emplace(s->reference, s->task, *s->model);
  TableSink rows;
  RunSummary r;
  {
    py::gil_scoped_release free;
    r = run_inverse(*ctrl, s->t_start, t_end, {ref ? &*ref : nullptr, s->input_limits, &rows});
  }
  py::dict d = summary(s.get(), *s->model, r);
  d["dt"] = dt;
  return result(rows, d);
}

py::dict simulate(const ScenarioPtr& s) {
  auto ctrl = io::make_solver(*s, s->task, s->gains, s->dt);
  Simulator plant(*s->plant_model, s->plant);
  std::optional<ClimberClosedForms> ref;
  if (s->reference.enabled) ref.emplace(s->reference, s->task, *s->model);
  TableSink rows;
  RunSummary r;
  {
    py::gil_scoped_release free;
    r = run_simulate(*ctrl, plant, s->t_start, s->initial_offset, s->loop,
                     {ref ? &*ref : nullptr, s->input_limits, &rows});
  }
  py::dict d = summary(s.get(), *s->model, r);
  d["dt"] = s->dt;
  return result(rows, d);
}

py::dict simulate_open(const std::shared_ptr<Model>& model, const std::vector<double>& t,
                       const Eigen::MatrixXd& u, std::optional<Eigen::VectorXd> q0,
                       std::optional<Eigen::VectorXd> v0, const std::string& integrator,
                       int substeps) {
  if (t.size() < 2) throw Error("needs at least two sample times", "t");
  if (u.rows() != Eigen::Index(t.size()) || u.cols() != model->l())
    throw Error("must have one row per sample time and one column per input (" +
                    std::to_string(t.size()) + " x " + std::to_string(model->l()) + ")",
                "u");
  for (size_t k = 0; k + 1 < t.size(); ++k)
    if (!(t[k + 1] > t[k]) || !std::isfinite(t[k + 1]))
      throw Error("sample times must be finite and increasing", "t");
  Simulator sim(*model, plant_settings(integrator, substeps, 10.0, 10.0));
  sim.reset(q0.value_or(model->initial_positions()), v0.value_or(model->initial_velocities()),
            t.front(), true);
  TableSink rows;
  RunSummary r;
  {
    py::gil_scoped_release free;
    r = run_open_loop(sim, {t, u, "u"}, {{}, {}, &rows});
  }
  py::dict d = summary(nullptr, *model, r);
  d["model"] = model->name();
  return result(rows, d);
}

py::dict stability(const ScenarioPtr& s) {
  const StabilityResult r = io::scenario_stability(*s);
  py::dict d;
  d["scenario"] = s->name;
  d["dt"] = s->dt;
  d["spectral_radius"] = r.spectral_radius;
  d["stable"] = r.spectral_radius < 1.0;
  d["dominant_growth_rate"] = r.growth_rate;
  d["dominant_frequency"] = r.frequency;
  d["eigenvalues"] = Eigen::VectorXcd(r.eigenvalues);
  py::list mode;
  for (const auto& c : r.dominant_mode) {
    py::dict e;
    e["coordinate"] = c.coordinate;
    e["magnitude"] = c.magnitude;
    e["phase_deg"] = c.phase_deg;
    mode.append(e);
  }
  d["dominant_mode"] = mode;
  return d;
}

py::list closed_form(const std::string& path) {
  const io::ClosedFormScenario s = io::load_closed_form_scenario(path);
  py::list out;
  for (size_t i = 0; i < s.paths.size(); ++i) {
    TableSink rows;
    const ClosedFormTable r =
        closed_form_table(s.paths[i], {s.m_su, s.m_cc, s.g, s.t_start, s.t_end, s.dt}, &rows);
    py::dict d;
    d["shape"] = s.shapes[i];
    d["status"] = r.ok ? std::string("ok") : r.reason;
    d["single_vs_double_x_cu_abs_max"] = r.single_vs_double_x_cu_abs_max;
    d["single_vs_double_y_cu_abs_max"] = r.single_vs_double_y_cu_abs_max;
    d["single_F_c_min"] = r.single_F_c_min;
    d["double_F_c1_min"] = r.double_F_c1_min;
    d["double_F_c2_min"] = r.double_F_c2_min;
    d["corners"] = r.corners;
    d["double_climber_velocity_jump_max"] = r.double_climber_velocity_jump_max;
    d["double_climber_acceleration_jump_max"] = r.double_climber_acceleration_jump_max;
    out.append(result(rows, d));
  }
  return out;
}

py::list sweep_samples(const ScenarioPtr& s, std::optional<int> runs) {
  SweepSettings w = s->sweep;
  if (runs) w.runs = *runs;
  w.validate();
  py::list out;
  for (const SweepSample& x : sample_sweep(w)) {
    py::dict d;
    d["factors"] = x.factors;
    d["noise_seed"] = x.noise_seed;
    d["delay"] = x.delay;
    out.append(d);
  }
  return out;
}

py::dict sweep_run(const ScenarioPtr& s, const std::vector<double>& factors, unsigned noise_seed,
                   int delay, std::optional<Eigen::MatrixXd> K_P,
                   std::optional<Eigen::MatrixXd> K_D) {
  SweepSettings w = s->sweep;
  w.threads = 1;
  if (factors.size() != w.parameters.size())
    throw Error("one factor per sweep parameter (" + std::to_string(w.parameters.size()) + ")",
                "factors");
  Gains g = s->gains;
  if (K_P) g.K_P = *K_P;
  if (K_D) g.K_D = *K_D;
  const Scenario& sc = *s;
  Sweep sweep([&](const std::vector<double>& f) { return io::plant_model_with(sc, f); },
              [&](const Task& t, const Gains& k) { return io::make_solver(sc, t, k, sc.dt); },
              sc.plant, sc.task, sc.dt, sc.t_start, sc.loop, sc.initial_offset, w);
  std::vector<SweepRun> runs;
  {
    py::gil_scoped_release free;
    runs = sweep.run(g, {SweepSample{factors, noise_seed, delay}});
  }
  const SweepRun& r = runs.front();
  py::dict d;
  d["ok"] = r.status == Status::Ok;
  d["status"] = name_of(r.status);
  d["reason"] = r.reason;
  d["t"] = r.t;
  d["output_error_peak"] = by_name(r.output_error_peak, s->model->output_names());
  d["input_peak"] = by_name(r.input_peak, s->model->input_names());
  d["tension_min"] = number_or_none(r.tension_min);
  return d;
}

}  // namespace

void bind_control(py::module_& m) {
  py::class_<Scenario, ScenarioPtr>(m, "Scenario",
                                    "A control scenario: model, task, controller, plant, run")
      .def_readonly("name", &Scenario::name)
      .def_readonly("file", &Scenario::file)
      .def_property_readonly("model", [](const Scenario& s) { return mutable_model(s.model); })
      .def_property_readonly("plant_model",
                             [](const Scenario& s) { return mutable_model(s.plant_model); })
      .def_property_readonly("formulation",
                             [](const Scenario& s) { return name_of(s.controller.formulation); })
      .def_property(
          "discretisation", [](const Scenario& s) { return s.controller.discretisation.name(); },
          [](Scenario& s, const std::string& name) {
            s.controller.discretisation =
                Discretisation::of(parse_name<DiscretisationKind>(name, "discretisation"));
            s.controller.servo_constraints.reset();  // the new discretisation's default
          })
      .def_readwrite("dt", &Scenario::dt, "sampling period of the controller, s")
      .def_readonly("t_start", &Scenario::t_start)
      .def_property(
          "t_end", [](const Scenario& s) { return s.loop.t_end; },
          [](Scenario& s, double t) { s.loop.t_end = t; }, "end of the run, s")
      .def_property_readonly("K_P", [](const Scenario& s) { return s.gains.K_P; })
      .def_property_readonly("K_D", [](const Scenario& s) { return s.gains.K_D; })
      .def_readonly("gains_designed", &Scenario::gains_designed)
      .def_readonly("initial_offset", &Scenario::initial_offset)
      .def(
          "controller",
          [](const ScenarioPtr& s, bool feedforward) {
            Controller c{s, nullptr};
            c.solver =
                io::make_solver(*s, s->task, feedforward ? zero_gains(*s->model) : s->gains, s->dt);
            return c;
          },
          py::arg("feedforward") = false,
          "The scenario's controller (its gains, or zero gains with feedforward=True)")
      .def(
          "plant", [](const ScenarioPtr& s) { return make_plant(s->plant_model, s->plant); },
          "The scenario's plant (its own model and integrator settings)")
      .def("__repr__", [](const Scenario& s) {
        return "<underact.Scenario '" + s.name + "' " + name_of(s.controller.formulation) +
               ", dt=" + std::to_string(s.dt) + " s>";
      });

  m.def(
      "load_scenario",
      [](const std::string& path) {
        return std::make_shared<Scenario>(io::load_control_scenario(path));
      },
      py::arg("path"), "Loads a control scenario; raises underact.Error with file, line, field");
  m.def(
      "load_scenario_text",
      [](const std::string& text, const std::string& source) {
        return std::make_shared<Scenario>(io::load_control_scenario_text(text, source));
      },
      py::arg("text"), py::arg("source") = "<string>",
      "Loads a control scenario from YAML text (model files relative to `source`)");

  py::class_<Controller>(m, "Controller", "A computed-torque controller to step from Python")
      .def(
          "initialise", [](Controller& c, double t0) { c.solver->initialise(t0); }, py::arg("t0"),
          "Consistent start at t0 (raises underact.Error if it fails)")
      .def(
          "step",
          [](Controller& c, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
            return std::string(name_of(c.solver->step(q, v)));
          },
          py::arg("q"), py::arg("v"),
          "One step to t + dt with the measured q, q'; returns the status ('ok' when fine)")
      .def_property_readonly("u", [](const Controller& c) { return c.solver->u(); })
      .def_property_readonly("q_desired", [](const Controller& c) { return c.solver->q_desired(); })
      .def_property_readonly("v_desired", [](const Controller& c) { return c.solver->v_desired(); })
      .def_property_readonly("multipliers", [](const Controller& c) { return c.solver->lambda(); })
      .def_property_readonly("t", [](const Controller& c) { return c.solver->t(); })
      .def_property_readonly("dt", [](const Controller& c) { return c.solver->dt(); })
      .def_property_readonly("iterations",
                             [](const Controller& c) { return c.solver->report().iterations; })
      .def(
          "describe_failure",
          [](const Controller& c) {
            return describe_failure(*c.solver, c.solver->report().status);
          },
          "Why the last step failed, in words (after step() returned something other than 'ok')");

  py::class_<Plant>(m, "Plant", "The forward simulator of a model (Baumgarte-stabilised (51))")
      .def(py::init([](const std::shared_ptr<Model>& model, const std::string& integrator,
                       int substeps, double alpha, double beta) {
             return make_plant(model, plant_settings(integrator, substeps, alpha, beta));
           }),
           py::arg("model"), py::arg("integrator") = "rk4", py::arg("substeps") = 10,
           py::arg("alpha") = 10.0, py::arg("beta") = 10.0)
      .def(
          "reset",
          [](Plant& p, const Eigen::VectorXd& q, const Eigen::VectorXd& v, double t, bool project) {
            p.sim->reset(q, v, t, project);
          },
          py::arg("q"), py::arg("v"), py::arg("t") = 0.0, py::arg("project") = true)
      .def(
          "advance",
          [](Plant& p, const Eigen::VectorXd& u, double dt) {
            return std::string(name_of(p.sim->advance(u, dt)));
          },
          py::arg("u"), py::arg("dt"),
          "Integrates over [t, t + dt] with u held; returns the status ('ok' when fine)")
      .def_property_readonly("q", [](const Plant& p) { return p.sim->q(); })
      .def_property_readonly("v", [](const Plant& p) { return p.sim->v(); })
      .def_property_readonly("t", [](const Plant& p) { return p.sim->t(); })
      .def_property_readonly("multipliers", [](const Plant& p) { return p.sim->lambda(); })
      .def_property_readonly("model", [](const Plant& p) { return mutable_model(p.model); });

  m.def(
      "start",
      [](Controller& c, Plant& p, double t0, const Eigen::VectorXd& offset) {
        start_closed_loop(*c.solver, *p.sim, t0, offset);
      },
      py::arg("controller"), py::arg("plant"), py::arg("t0"), py::arg("offset"),
      "The controller initialised at t0, the plant at its desired state moved by offset");
  m.def("_inverse", &inverse, py::arg("scenario"), py::arg("dt") = py::none(),
        py::arg("t_end") = py::none());
  m.def("_simulate", &simulate, py::arg("scenario"));
  m.def("_simulate_open", &simulate_open, py::arg("model"), py::arg("t"), py::arg("u"),
        py::arg("q0") = py::none(), py::arg("v0") = py::none(), py::arg("integrator") = "rk4",
        py::arg("substeps") = 10);
  m.def("stability", &stability, py::arg("scenario"),
        "The sampled closed loop linearised about the scenario's resting reference");
  m.def("_closed_form", &closed_form, py::arg("path"));
  m.def("sweep_samples", &sweep_samples, py::arg("scenario"), py::arg("runs") = py::none(),
        "The draws of the scenario's sweep: section (deterministic in its seed)");
  m.def("sweep_run", &sweep_run, py::arg("scenario"), py::arg("factors"), py::arg("noise_seed"),
        py::arg("delay"), py::arg("K_P") = py::none(), py::arg("K_D") = py::none(),
        "One closed-loop run of a sweep draw (the scenario's gains, or K_P and K_D)");
}

}  // namespace underact::python
