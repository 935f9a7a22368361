#include "calls.hpp"

#include <cmath>

#include "underact/control/closed_loop.hpp"
#include "underact/control/gains.hpp"
#include "underact/core/error.hpp"
#include "underact/core/resource_limits.hpp"

namespace underact::python {

void expect_length(const Eigen::VectorXd& v, Eigen::Index n, const char* arg, const char* what) {
  if (v.size() != n)
    throw Error("has length " + std::to_string(v.size()) + ", expected " + std::to_string(n) +
                    " (" + what + ")",
                arg);
  expect_finite(v, arg);
}

void expect_shape(const Eigen::MatrixXd& a, Eigen::Index rows, Eigen::Index cols, const char* arg,
                  const char* what) {
  if (a.rows() != rows || a.cols() != cols)
    throw Error("has shape (" + std::to_string(a.rows()) + ", " + std::to_string(a.cols()) +
                    "), expected (" + std::to_string(rows) + ", " + std::to_string(cols) + ") (" +
                    what + ")",
                arg);
  expect_finite(a, arg);
}

void expect_finite(const Eigen::MatrixXd& a, const char* arg) {
  if (!a.allFinite()) throw Error("must be finite (it holds a NaN or an infinity)", arg);
}

void expect_time(double t, const char* arg) {
  if (!(std::abs(t) <= limits::kMaxNumber))
    throw Error("must be a finite time of at most 1e12 s in magnitude (got " + number_text(t) + ")",
                arg);
}

Controller make_controller(const ScenarioPtr& s, bool feedforward) {
  Controller c{s, nullptr};
  c.solver = feedforward ? scenario::feedforward_controller(*s, s->task, s->dt)
                         : scenario::make_controller(*s, s->task, s->gains, s->dt);
  return c;
}

Plant make_plant(SharedModel model, const SimulatorSettings& s) {
  Plant p{std::move(model), nullptr};
  p.plant = std::make_unique<Simulator>(*p.model, s);
  return p;
}

Plant make_plant(SharedModel model, const PlantFactory& factory, const SimulatorSettings& s) {
  Plant p{std::move(model), nullptr};
  p.plant = factory(*p.model, s);
  return p;
}

SimulatorSettings plant_settings(const std::string& integrator, int substeps, double alpha,
                                 double beta, double rtol, double atol) {
  SimulatorSettings s;
  s.integrator = parse_name<Integrator>(integrator, "integrator");
  s.substeps = substeps;
  s.alpha = alpha;
  s.beta = beta;
  s.rtol = rtol;
  s.atol = atol;
  s.validate();
  return s;
}

Eigen::VectorXd model_phi(const Model& model, const Eigen::VectorXd& q, double t) {
  expect_length(q, model.n(), "q", "one per coordinate");
  expect_time(t, "t");
  Eigen::VectorXd out(model.m());
  model.phi(q, t, out);
  return out;
}

Eigen::VectorXd model_h(const Model& model, const Eigen::VectorXd& q) {
  expect_length(q, model.n(), "q", "one per coordinate");
  Eigen::VectorXd out(model.output_count());
  model.output_values(q, out);
  return out;
}

void controller_initialise(Controller& c, double t0) {
  expect_time(t0, "t0");
  c.solver->initialise(t0);
}

Status controller_step(Controller& c, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  const int n = c.solver->model().n();
  expect_length(q, n, "q", "one per coordinate");
  expect_length(v, n, "v", "one per coordinate");
  return c.solver->step(q, v);
}

void plant_reset(Plant& p, const Eigen::VectorXd& q, const Eigen::VectorXd& v, double t,
                 bool project) {
  expect_length(q, p.model->n(), "q", "one per coordinate");
  expect_length(v, p.model->n(), "v", "one per coordinate");
  expect_time(t, "t");
  p.plant->reset(q, v, t, project);
}

Status plant_advance(Plant& p, const Eigen::VectorXd& u, double dt) {
  expect_length(u, p.model->l(), "u", "one per input");
  if (!(dt > 0.0 && dt <= limits::kMaxNumber))
    throw Error("must be a positive, finite step, s (got " + number_text(dt) + ")", "dt");
  // the simulator's own step; another plant's to the time one step on
  Simulator* sim = p.sim();
  return sim ? sim->advance(u, dt) : p.plant->advance_to(u, p.plant->t() + dt);
}

Status plant_advance_to(Plant& p, const Eigen::VectorXd& u, double t) {
  expect_length(u, p.model->l(), "u", "one per input");
  expect_time(t, "t");
  if (!(t > p.plant->t()))
    throw Error("must be after the plant's time " + number_text(p.plant->t()) + " s", "t");
  return p.plant->advance_to(u, t);
}

void start(Controller& c, Plant& p, double t0, const Eigen::VectorXd& offset) {
  const int n = c.solver->model().n();
  if (p.model->n() != n)
    throw Error("has " + std::to_string(p.model->n()) + " coordinates, the controller's model " +
                    std::to_string(n),
                "plant");
  expect_time(t0, "t0");
  expect_length(offset, n, "offset", "one per coordinate");
  start_closed_loop(*c.solver, *p.plant, t0, offset);
}

RunSummary simulate_open_run(const Model& model, const std::vector<double>& t,
                             const Eigen::MatrixXd& u, const std::optional<Eigen::VectorXd>& q0,
                             const std::optional<Eigen::VectorXd>& v0,
                             const SimulatorSettings& settings, RowSink& rows,
                             const Budget& budget) {
  if (t.size() < 2) throw Error("needs at least two sample times", "t");
  expect_shape(u, Eigen::Index(t.size()), model.l(), "u",
               "one row per sample time, one column per input");
  for (size_t k = 0; k < t.size(); ++k) {
    expect_time(t[k], "t");
    if (k > 0 && !(t[k] > t[k - 1])) throw Error("sample times must be increasing", "t");
  }
  if (q0) expect_length(*q0, model.n(), "q0", "one per coordinate");
  if (v0) expect_length(*v0, model.n(), "v0", "one per coordinate");
  budget.check(static_cast<double>(t.size()), settings.work_per_period(), "the open-loop run", "t");
  Simulator sim(model, settings);
  sim.reset(q0.value_or(model.initial_positions()), v0.value_or(model.initial_velocities()),
            t.front(), true);
  BudgetedRows sized(rows, budget, static_cast<double>(t.size()), "the open-loop table", "t");
  return run_open_loop(sim, {t, u, "u"}, {nullptr, {}, &sized});
}

}  // namespace underact::python
