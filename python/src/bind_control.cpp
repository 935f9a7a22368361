// Scenarios, controllers and plants to step from Python, and the studies of the tool through the
// scenario layer (inverse, simulate, simulate_open, stability, closed_form, design_gains, sweep):
// the figures are the library's records, as the CLI writes them.
#include <pybind11/complex.h>

#include <cmath>
#include <map>

#include "bindings.hpp"
#include "underact/control/controller.hpp"
#include "underact/control/internal_dynamics.hpp"
#include "underact/core/error.hpp"
#include "underact/core/resource_limits.hpp"
#include "underact/io/closed_form_scenario.hpp"
#include "underact/io/gains_file.hpp"
#include "underact/model/spline_trajectory.hpp"
#include "underact/scenario/closed_form_study.hpp"
#include "underact/scenario/control_scenario.hpp"

namespace underact::python {

namespace {

using Scenario = scenario::ControlScenario;

py::dict result(TableSink& rows, const Record& summary) {
  py::dict d;
  d["table"] = rows.to_python();
  d["summary"] = to_dict(summary);
  return d;
}

// What `inverse` and `simulate` may change of a scenario, as the CLI's --dt, --t-end,
// --discretisation and --servo-constraints (errors name the argument).
struct Overrides {
  std::optional<double> dt, t_end;
  std::optional<std::string> discretisation, servo_constraints;
};
Scenario with_overrides(const Scenario& s, const Overrides& v) {
  return scenario::with_options(
      s, scenario::run_options(v.dt, v.t_end, v.discretisation, v.servo_constraints), budget());
}

py::dict inverse(const ScenarioPtr& s, const Overrides& v) {
  const Scenario sc = with_overrides(*s, v);
  TableSink rows;
  RunSummary r;
  {
    py::gil_scoped_release free;
    r = scenario::run_inverse(sc, &rows, budget()).summary;
  }
  return result(rows, scenario::run_record(sc, r));
}

py::dict simulate(const ScenarioPtr& s, const Overrides& v) {
  const Scenario sc = with_overrides(*s, v);
  TableSink rows;
  RunSummary r;
  {
    py::gil_scoped_release free;
    r = scenario::run_simulate(sc, &rows, budget()).summary;
  }
  return result(rows, scenario::run_record(sc, r));
}

py::dict simulate_open(const SharedModel& model, const std::vector<double>& t,
                       const Eigen::MatrixXd& u, std::optional<Eigen::VectorXd> q0,
                       std::optional<Eigen::VectorXd> v0, const SimulatorSettings& settings) {
  TableSink rows;
  RunSummary r;
  {
    py::gil_scoped_release free;
    r = simulate_open_run(*model, t, u, q0, v0, settings, rows, budget());
  }
  return result(rows, open_loop_record(r, *model, settings));
}

// The tables of a closed-form study kept in memory, by name.
class TableSinks final : public scenario::StudyTables {
 public:
  RowSink* open(const std::string& name, bool) override { return &tables_[name]; }
  py::dict to_python() {
    py::dict d;
    for (auto& [name, t] : tables_) d[py::str(name)] = t.to_python();
    return d;
  }

 private:
  std::map<std::string, TableSink> tables_;
};

py::dict closed_form(const std::string& path) {
  const io::ClosedFormScenario s = io::load_closed_form_scenario(path);
  TableSinks tables;
  scenario::ClosedFormStudy study;
  {
    py::gil_scoped_release free;
    study = scenario::run_closed_form_study(s, tables, budget());
  }
  py::dict d;
  d["summary"] = to_dict(study.summary);
  d["tables"] = tables.to_python();
  return d;
}

// A sweep's runs and threads as the sweep: section holds them.
void expect_sweep_counts(std::optional<int> runs, std::optional<int> threads) {
  if (runs && !(*runs >= 1 && *runs <= 1000000)) throw Error("must be in [1, 1000000]", "runs");
  if (threads && !(*threads >= 0 && *threads <= 1024))
    throw Error("must be in [0, 1024]", "threads");
}

py::list sweep_samples(const ScenarioPtr& s, std::optional<int> runs) {
  expect_sweep_counts(runs, std::nullopt);
  budget().check(runs.value_or(s->sweep.runs), 1.0, "the draws", "runs");
  SweepSettings w = s->sweep;
  if (runs) w.runs = *runs;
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

Gains gains_or_scenario(const Scenario& s, const std::optional<Eigen::MatrixXd>& K_P,
                        const std::optional<Eigen::MatrixXd>& K_D, const char* arg_P = "K_P",
                        const char* arg_D = "K_D") {
  Gains g = s.gains;
  const Eigen::Index n = s.model->n();
  if (K_P) expect_shape(*K_P, n, n, arg_P, "n x n, the model's coordinates");
  if (K_D) expect_shape(*K_D, n, n, arg_D, "n x n, the model's coordinates");
  if (K_P) g.K_P = *K_P;
  if (K_D) g.K_D = *K_D;
  return g;
}

py::dict sweep_run(const ScenarioPtr& s, const std::vector<double>& factors, unsigned noise_seed,
                   int delay, std::optional<Eigen::MatrixXd> K_P,
                   std::optional<Eigen::MatrixXd> K_D) {
  Scenario sc = *s;
  sc.sweep.threads = 1;
  if (factors.size() != sc.sweep.parameters.size())
    throw Error(
        "one factor per sweep parameter (" + std::to_string(sc.sweep.parameters.size()) + ")",
        "factors");
  for (double f : factors)
    if (!(f > 0.0 && f <= limits::kMaxNumber))
      throw Error("each factor must be positive and finite (a plant parameter's multiple)",
                  "factors");
  if (delay < 0 || delay > 1) throw Error("must be 0 or 1 (samples)", "delay");
  const Gains g = gains_or_scenario(sc, K_P, K_D);
  sc.sweep.runs = 1;
  const Sweep sweep = scenario::sweep(sc, budget());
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

// `underact sweep`: the scenario's gains and any others (label -> (K_P, K_D)) on the same draws.
py::dict sweep(const ScenarioPtr& s, std::optional<int> runs, std::optional<int> threads,
               const std::map<std::string, std::pair<Eigen::MatrixXd, Eigen::MatrixXd>>& others) {
  expect_sweep_counts(runs, threads);
  Scenario sc = *s;
  if (runs) sc.sweep.runs = *runs;
  if (threads) sc.sweep.threads = *threads;
  std::vector<scenario::SweepGains> sets{{"scenario", sc.gains, {}, {}}};
  for (const auto& [label, k] : others) {
    const std::string arg = "gains['" + excerpt(label) + "']";
    // every set comes back under its label: one named as the scenario's own would hide one
    if (label == "scenario" || label.empty())
      throw Error(label.empty() ? "a gain set needs a label"
                                : "'scenario' labels the scenario's own gains: give this set "
                                  "another label",
                  arg);
    sets.push_back(
        {label,
         gains_or_scenario(sc, k.first, k.second, (arg + "[0]").c_str(), (arg + "[1]").c_str()),
         {},
         {}});
  }
  const Sweep sw = scenario::sweep(sc, budget(), static_cast<int>(sets.size()));
  const std::vector<SweepSample> samples = sample_sweep(sc.sweep);
  py::dict tables;
  {
    py::gil_scoped_release free;
    for (auto& g : sets) {
      g.runs = sw.run(g.gains, samples);
      g.statistics = sweep_statistics(g.runs);
    }
  }
  for (auto& g : sets) {
    TableSink t;
    sweep_table(sc.sweep, samples, g.runs, *sc.model, t);
    tables[py::str(g.label)] = t.to_python();
  }
  py::dict d;
  d["summary"] = to_dict(scenario::sweep_summary(sc, sets));
  d["tables"] = tables;
  return d;
}

// `underact design-gains`: the design of the scenario's design: section with the options.
py::dict design_gains(const ScenarioPtr& s, std::optional<std::string> method,
                      std::optional<double> input_weight, std::optional<double> noise_weight,
                      std::optional<double> spectral_radius, std::optional<int> iterations,
                      bool robust, std::optional<Eigen::MatrixXd> start_K_P,
                      std::optional<Eigen::MatrixXd> start_K_D) {
  scenario::DesignOptions o;
  if (method) o.method = parse_name<GainMethod>(*method, "method");
  o.input_weight = input_weight;
  o.noise_weight = noise_weight;
  o.spectral_radius = spectral_radius;
  o.iterations = iterations;
  o.robust = robust;
  o.start = start_K_P.has_value() || start_K_D.has_value();
  const Scenario sc = scenario::with_options(*s, o, budget());
  const Gains start = gains_or_scenario(sc, start_K_P, start_K_D, "start_K_P", "start_K_D");
  py::dict d;
  {
    py::gil_scoped_release free;
    const GainDesigner designer = scenario::gain_designer(sc, budget());
    const auto [A0, B0] = designer.structure_of(sc.gains);
    const GainFigures before = designer.figures(A0, B0, true, sc.gains.K_I);
    const auto [As, Bs] = designer.structure_of(start);
    const GainDesign g =
        sc.design.method == GainMethod::Lqr
            ? designer.design_lqr(scenario::lqr_family(sc, designer.loop(), budget()))
            : designer.design(As, Bs);
    py::gil_scoped_acquire hold;
    d["K_P"] = g.gains.K_P;
    d["K_D"] = g.gains.K_D;
    d["A"] = g.A;
    d["B"] = g.B;
    d["K_I"] = g.K_I;
    d["report"] = to_dict(scenario::design_record(sc, before, g, NAN));
    d["file_text"] = io::gains_file_text(g.gains, g.A, g.B, "PD gains designed from Python");
  }
  return d;
}

}  // namespace

void bind_control(py::module_& m) {
  py::class_<ControllerState>(m, "ControllerState",
                              "A controller's state between steps: restore() goes on from it");
  py::class_<Scenario, ScenarioPtr>(m, "Scenario",
                                    "A control scenario: model, task, controller, plant, run")
      .def_readonly("name", &Scenario::name)
      .def_readonly("file", &Scenario::file)
      .def_property_readonly("model", [](const Scenario& s) { return SharedModel{s.model}; })
      .def_property_readonly("plant_model",
                             [](const Scenario& s) { return SharedModel{s.plant_model}; })
      .def_property_readonly("formulation",
                             [](const Scenario& s) { return name_of(s.controller.formulation); })
      .def_property(
          "discretisation", [](const Scenario& s) { return s.controller.discretisation.name(); },
          [](Scenario& s, const std::string& name) {
            scenario::RunOptions o;
            o.discretisation = parse_name<DiscretisationKind>(name, "discretisation");
            s = scenario::with_options(s, o,
                                       budget());  // its default servo constraints; lqr re-designed
          },
          "the controller's discretisation (backward_euler, bdf2, bdf3)")
      .def_property(
          "dt", [](const Scenario& s) { return s.dt; },
          [](Scenario& s, double dt) {
            scenario::RunOptions o;
            o.dt = dt;
            s = scenario::with_options(s, o,
                                       budget());  // checked as the reader checks; lqr re-designed
          },
          "sampling period of the controller, s")
      .def_readonly("t_start", &Scenario::t_start)
      .def_property(
          "t_end", [](const Scenario& s) { return s.loop.t_end; },
          [](Scenario& s, double t) {
            scenario::RunOptions o;
            o.t_end = t;
            s = scenario::with_options(s, o, budget());
          },
          "end of the run, s")
      .def_property_readonly("K_P", [](const Scenario& s) { return s.gains.K_P; })
      .def_property_readonly("K_D", [](const Scenario& s) { return s.gains.K_D; })
      .def_property_readonly(
          "gains_designed",
          [](const Scenario& s) { return s.gains_source == io::GainsSource::Lqr; })
      .def_readonly("gains_design", &Scenario::gains_design,
                    "how gains: lqr was designed, in words (along the path or about a rest, "
                    "each weight's source)")
      .def_property_readonly(
          "gain_path",
          [](const Scenario& s) {
            // the gains along the path: the instants' times and their A, B (l x n each)
            py::dict d;
            const GainPath& p = s.gains.path;
            d["times"] = p.times;
            py::list A, B;
            const Eigen::Index n = s.model->n();
            for (int i = 0; i < p.samples(); ++i) {
              A.append(Eigen::MatrixXd(p.A.middleCols(i * n, n)));
              B.append(Eigen::MatrixXd(p.B.middleCols(i * n, n)));
            }
            d["A"] = A;
            d["B"] = B;
            return d;
          },
          "the LQR along the path: times (s) and each instant's A, B (l x n); empty for gains "
          "of one rest")
      .def_readonly("initial_offset", &Scenario::initial_offset)
      .def_property_readonly(
          "parameters",
          [](const Scenario& s) {
            py::dict d;
            for (const auto& [name, v] : s.plant_family.parameters()) d[py::str(name)] = v;
            return d;
          },
          "The plant model's parameters and their nominal values (a sweep varies them)")
      .def(
          "controller",
          [](const ScenarioPtr& s, bool feedforward) { return make_controller(s, feedforward); },
          py::arg("feedforward") = false,
          "The scenario's controller (its gains, or zero gains with feedforward=True)")
      .def(
          "plant",
          [](const ScenarioPtr& s) {
            // the scenario's own plant: its MuJoCo model where it has one
            return s->plant_factory
                       ? make_plant(SharedModel{s->plant_model}, s->plant_factory, s->plant)
                       : make_plant(SharedModel{s->plant_model}, s->plant);
          },
          "The scenario's plant (its own model and integrator settings)")
      .def_property_readonly(
          "inverse", [](const Scenario& s) { return s.bounded ? "bounded" : "causal"; },
          "How the runs invert the outputs: 'bounded' (non-minimum-phase outputs, or "
          "controller.inverse: bounded) or 'causal'")
      .def(
          "internal_dynamics",
          [](const Scenario& s, int samples) {
            if (samples < 1 || samples > 10000)
              throw Error(
                  "must be a whole number in [1, 10000] (got " + std::to_string(samples) + ")",
                  "samples");
            const InternalDynamicsAlong a =
                internal_dynamics_along(*s.model, s.task, s.t_start, s.loop.t_end, samples);
            py::list kinds, eigenvalues;
            for (const ZeroDynamics& z : a.at) {
              kinds.append(internal_dynamics_name(z.kind));
              std::vector<std::complex<double>> ev(z.eigenvalues.data(),
                                                   z.eigenvalues.data() + z.eigenvalues.size());
              eigenvalues.append(ev);
            }
            py::dict d;
            d["kind"] = internal_dynamics_name(a.kind);
            d["t"] = a.t;
            d["kinds"] = kinds;
            d["eigenvalues"] = eigenvalues;
            d["worst"] = a.worst;
            d["growth_rate"] = a.at[size_t(a.worst)].growth_rate();
            d["free_motions"] = a.at.front().free_motions;
            return d;
          },
          py::arg("samples") = 9,
          "The servo outputs' internal dynamics along the task (docs/control.md): at the rests "
          "of the outputs held at p(t) for `samples` instants from t_start to t_end. A dict: "
          "kind (the worst: 'non-minimum phase', 'marginal', 'minimum phase' or 'flat'), t, "
          "kinds and eigenvalues (1/s, complex) per instant, worst (the instant of the largest "
          "growth rate), growth_rate (1/s), free_motions (n - m - l)")
      .def(
          "task",
          [](const Scenario& s, const std::vector<double>& times, int derivative) {
            if (derivative < 0 || derivative > kMaxDerivative)
              throw Error("must be a whole number in [0, " + std::to_string(kMaxDerivative) +
                              "] (got " + std::to_string(derivative) + ")",
                          "derivative");
            if (times.size() > limits::kMaxReferenceSamples)
              throw Error("at most " + std::to_string(limits::kMaxReferenceSamples) + " times",
                          "times");
            Eigen::MatrixXd out(static_cast<Eigen::Index>(times.size()),
                                static_cast<Eigen::Index>(s.task.outputs.size()));
            for (size_t k = 0; k < times.size(); ++k)
              for (size_t i = 0; i < s.task.outputs.size(); ++i)
                out(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(i)) =
                    s.task.outputs[i]->derivative(times[k], derivative);
            return out;
          },
          py::arg("times"), py::arg("derivative") = 0,
          "The task's outputs (a row per time, a column per output, in the model's order) or "
          "their exact derivative of order `derivative` (0 .. 6), units of the output per s^k")
      .def_property_readonly(
          "task_fits",
          [](const Scenario& s) {
            py::list fits;
            const std::vector<std::string> names = s.model->output_names();
            for (size_t i = 0; i < s.task.outputs.size() && i < names.size(); ++i) {
              const auto* p = dynamic_cast<const SplineTrajectory*>(s.task.outputs[i].get());
              if (!p) continue;
              const SplineFit& f = p->fit();
              py::dict d;
              d["output"] = names[i];
              d["continuity"] = f.continuity;
              d["degree"] = f.continuity + 1;
              d["segments"] = f.segments;
              d["samples"] = f.samples;
              d["source"] = f.source;
              d["max_residual"] = f.max_residual;
              d["max_residual_t"] = f.max_residual_t;
              d["rms_residual"] = f.rms_residual;
              fits.append(d);
            }
            return fits;
          },
          "The task's splines (waypoints, sampled references): one dict per such output with "
          "its degree, continuity, knot intervals, samples, source and the fit's residuals "
          "(largest, where, rms; units of the output)")
      .def("__repr__", [](const Scenario& s) {
        return "<underact.Scenario '" + s.name + "' " + name_of(s.controller.formulation) +
               ", dt=" + std::to_string(s.dt) + " s>";
      });

  m.def(
      "load_scenario",
      [](const std::string& path) {
        return std::make_shared<Scenario>(scenario::load_control_scenario(path, budget()));
      },
      py::arg("path"), "Loads a control scenario file (YAML)");
  m.def(
      "load_scenario_text",
      [](const std::string& text, const std::string& source) {
        return std::make_shared<Scenario>(
            scenario::load_control_scenario_text(text, source, budget()));
      },
      py::arg("text"), py::arg("source") = "<string>",
      "Loads a control scenario from YAML text (model files relative to `source`)");

  py::class_<Controller>(m, "Controller", "A computed-torque controller to step from Python")
      .def(
          "initialise", [](Controller& c, double t0) { controller_initialise(c, t0); },
          py::arg("t0"), "Consistent start at t0 (raises underact.Error if it fails)")
      .def(
          "step",
          [](Controller& c, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
            return std::string(name_of(controller_step(c, q, v)));
          },
          py::arg("q"), py::arg("v"),
          "One step to t + dt with the measured q, q'; returns the status ('ok' when fine)")
      .def(
          "state", [](const Controller& c) { return c.solver->state(); },
          "A copy of the state between steps (restore() goes on from it, bit for bit)")
      .def(
          "restore", [](Controller& c, const ControllerState& s) { c.solver->restore(s); },
          py::arg("state"), "Goes on from a state of this controller")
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

  py::class_<Plant>(m, "Plant",
                    "A plant: the forward simulator of a model (Baumgarte-stabilised (51)), or "
                    "a scenario's MuJoCo model (Scenario.plant())")
      .def(py::init([](const SharedModel& model, const std::string& integrator, int substeps,
                       double alpha, double beta, double rtol, double atol) {
             return make_plant(model,
                               plant_settings(integrator, substeps, alpha, beta, rtol, atol));
           }),
           py::arg("model").none(false), py::arg("integrator") = "rk4", py::arg("substeps") = 10,
           py::arg("alpha") = 10.0, py::arg("beta") = 10.0, py::arg("rtol") = 1e-9,
           py::arg("atol") = 1e-12)
      .def(
          "reset",
          [](Plant& p, const Eigen::VectorXd& q, const Eigen::VectorXd& v, double t, bool project) {
            plant_reset(p, q, v, t, project);
          },
          py::arg("q"), py::arg("v"), py::arg("t") = 0.0, py::arg("project") = true)
      .def(
          "advance",
          [](Plant& p, const Eigen::VectorXd& u, double dt) {
            return std::string(name_of(plant_advance(p, u, dt)));
          },
          py::arg("u"), py::arg("dt"),
          "Integrates over [t, t + dt] with u held; returns the status ('ok' when fine)")
      .def(
          "advance_to",
          [](Plant& p, const Eigen::VectorXd& u, double t) {
            return std::string(name_of(plant_advance_to(p, u, t)));
          },
          py::arg("u"), py::arg("t"),
          "Integrates to the time t with u held (a run's grid t0 + k dt, as simulate steps)")
      .def_property_readonly("q", [](const Plant& p) { return p.plant->q(); })
      .def_property_readonly("v", [](const Plant& p) { return p.plant->v(); })
      .def_property_readonly("t", [](const Plant& p) { return p.plant->t(); })
      .def_property_readonly("multipliers",
                             [](const Plant& p) {
                               if (!p.sim())
                                 throw Error(
                                     "a plant that is not the library's simulator (a "
                                     "MuJoCo model) has no multipliers",
                                     "multipliers");
                               return p.sim()->lambda();
                             })
      .def_property_readonly(
          "is_simulator", [](const Plant& p) { return p.sim() != nullptr; },
          "Whether the plant is the library's simulator (else a scenario's "
          "MuJoCo model)")
      .def_property_readonly("model", [](const Plant& p) { return p.model; });

  m.def(
      "start",
      [](Controller& c, Plant& p, double t0, const Eigen::VectorXd& offset) {
        start(c, p, t0, offset);
      },
      py::arg("controller").none(false), py::arg("plant").none(false), py::arg("t0"),
      py::arg("offset"),
      "The controller initialised at t0, the plant at its desired state moved by offset");
  using Run = py::dict (*)(const ScenarioPtr&, const Overrides&);
  for (const auto& [name, run] : {std::pair<const char*, Run>{"_inverse", &inverse},
                                  std::pair<const char*, Run>{"_simulate", &simulate}})
    m.def(
        name,
        [run = run](const ScenarioPtr& s, std::optional<double> dt, std::optional<double> t_end,
                    std::optional<std::string> discretisation,
                    std::optional<std::string> servo_constraints) {
          return run(s, Overrides{dt, t_end, discretisation, servo_constraints});
        },
        py::arg("scenario").none(false), py::arg("dt") = py::none(), py::arg("t_end") = py::none(),
        py::arg("discretisation") = py::none(), py::arg("servo_constraints") = py::none());
  m.def(
      "_simulate_open",
      [](const SharedModel& model, const std::vector<double>& t, const Eigen::MatrixXd& u,
         std::optional<Eigen::VectorXd> q0, std::optional<Eigen::VectorXd> v0,
         const std::string& integrator, int substeps, double alpha, double beta, double rtol,
         double atol) {
        return simulate_open(model, t, u, q0, v0,
                             plant_settings(integrator, substeps, alpha, beta, rtol, atol));
      },
      py::arg("model").none(false), py::arg("t"), py::arg("u"), py::arg("q0") = py::none(),
      py::arg("v0") = py::none(), py::arg("integrator") = "rk4", py::arg("substeps") = 10,
      py::arg("alpha") = 10.0, py::arg("beta") = 10.0, py::arg("rtol") = 1e-9,
      py::arg("atol") = 1e-12);
  m.def(
      "stability",
      [](const ScenarioPtr& s) {
        // a copy taken under the GIL: another thread may set the scenario's dt meanwhile
        const Scenario sc = *s;
        StabilityResult r;
        {
          py::gil_scoped_release free;
          r = scenario::stability(sc);
        }
        return to_dict(scenario::stability_record(sc, r));
      },
      py::arg("scenario").none(false),
      "The sampled closed loop linearised about the scenario's resting reference (the figures "
      "of `underact stability`'s stability.json)");
  m.def("_closed_form", &closed_form, py::arg("path"));
  m.def("sweep_samples", &sweep_samples, py::arg("scenario").none(false),
        py::arg("runs") = py::none(),
        "The draws of the scenario's sweep: section (deterministic in its seed)");
  m.def("sweep_run", &sweep_run, py::arg("scenario").none(false), py::arg("factors"),
        py::arg("noise_seed"), py::arg("delay"), py::arg("K_P") = py::none(),
        py::arg("K_D") = py::none(),
        "One closed-loop run of a sweep draw (the scenario's gains, or K_P and K_D)");
  m.def("_sweep", &sweep, py::arg("scenario").none(false), py::arg("runs") = py::none(),
        py::arg("threads") = py::none(),
        py::arg("gains") = std::map<std::string, std::pair<Eigen::MatrixXd, Eigen::MatrixXd>>{});
  m.def("design_gains", &design_gains, py::arg("scenario").none(false),
        py::arg("method") = py::none(), py::arg("input_weight") = py::none(),
        py::arg("noise_weight") = py::none(), py::arg("spectral_radius") = py::none(),
        py::arg("iterations") = py::none(), py::arg("robust") = false,
        py::arg("start_K_P") = py::none(), py::arg("start_K_D") = py::none(),
        "The gains of the scenario's design: section (`underact design-gains`): K_P, K_D, A, B, "
        "the report of design-gains' JSON, and the text of a gains file");
}

}  // namespace underact::python
