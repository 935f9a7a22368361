#include "underact/scenario/control_scenario.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "underact/control/bounded_runs.hpp"
#include "underact/control/controller.hpp"
#include "underact/control/internal_dynamics.hpp"
#include "underact/control/plant_along_path.hpp"
#include "underact/core/resource_limits.hpp"
#include "underact/core/time_grid.hpp"
#include "underact/design/lqr.hpp"
#include "underact/design/path_lqr.hpp"
#include "underact/scenario/governor.hpp"
#include "underact/studies/climber_reference.hpp"

namespace underact::scenario {

namespace {

// Runs `body`, its errors (fields of the part's settings) named as the scenario's fields.
template <class F>
auto in(io::ScenarioPart part, F&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const Error& e) {
    throw io::in_scenario(e, part);
  }
}

// The rows of the scenario's run (its grid checked) and what a closed-loop row costs.
double run_rows(const ControlScenario& s) {
  return static_cast<double>(
             grid_steps(s.t_start, s.loop.t_end, s.dt, "run.t_end", "controller.dt")) +
         1.0;
}
double closed_loop_row(const ControlScenario& s) {
  return 1.0 + s.plant.work_per_period();
}

}  // namespace

namespace {
// controller.inverse: bounded when asked, or (auto) when the outputs are not minimum phase at
// the task's start, where the causal inverse diverges
void choose_inverse(ControlScenario& s) {
  s.bounded = false;
  if (s.inverse == InverseMethod::Causal) return;
  if (s.inverse == InverseMethod::Bounded) {
    if (s.governor.enabled)
      throw Error(
          "the bounded inverse follows the task as written, not a governed path "
          "(controller.governor)",
          "controller.inverse");
    s.bounded = true;
    return;
  }
  if (s.governor.enabled) return;
  try {
    const InternalDynamicsAlong a =
        internal_dynamics_along(*s.model, s.task, s.t_start, s.t_start, 1);
    s.bounded = a.kind == InternalDynamics::NonMinimumPhase;
  } catch (const Error&) {
    // outputs the classification cannot take (fewer inputs than outputs, no rest): the causal
    // inverse, which reports what it finds
  }
}
}  // namespace

void resolve_weight_scales(ControlScenario& s, const Budget& budget) {
  const Model& model = *s.model;
  const int l = model.l();
  GainDesignSettings& d = s.design;
  if (d.input_scale.size() == l) return;
  Eigen::VectorXd scale = Eigen::VectorXd::Constant(l, std::numeric_limits<double>::quiet_NaN());
  std::vector<std::string> source(static_cast<size_t>(l));
  for (const InputLimit& lim : s.input_limits) {
    double u = 0.0;
    for (double b : {lim.lower, lim.upper})
      if (std::isfinite(b)) u = std::max(u, std::abs(b));
    if (u > 0.0 && !(u <= scale[lim.input])) {  // the tighter of two limits of one input
      scale[lim.input] = u;
      source[static_cast<size_t>(lim.input)] = "limit";
    }
  }
  if (scale.array().isNaN().any()) {
    // the feedforward's peak over the task, for the inputs no limit scales (the rows it ran,
    // should it stop)
    budget.check(run_rows(s), 1.0, "the feedforward's peaks (the weights' scales)", "run.t_end");
    auto ff = feedforward_controller(s, s.task, s.dt);
    Eigen::VectorXd peak = Eigen::VectorXd::Zero(l);
    try {
      ff->initialise(s.t_start);
      peak = ff->u().cwiseAbs();
      const long steps = grid_steps(s.t_start, s.loop.t_end, s.dt, "run.t_end", "controller.dt");
      Eigen::VectorXd qm, vm;
      for (long k = 1; k <= steps; ++k) {
        qm = ff->q_desired();
        vm = ff->v_desired();
        if (ff->step(qm, vm) != Status::Ok) break;
        peak = peak.cwiseMax(ff->u().cwiseAbs());
      }
    } catch (const Error&) {
      // a start that fails: the runs report it; the weights fall back to one unit
    }
    for (int i = 0; i < l; ++i) {
      if (!std::isnan(scale[i])) continue;
      // an input the task leaves at round-off has no scale of its own: one unit
      const bool used = std::isfinite(peak[i]) && peak[i] > 1e-9;
      scale[i] = used ? peak[i] : 1.0;
      source[static_cast<size_t>(i)] = used ? "feedforward peak" : "one unit (unused by the task)";
    }
  }
  d.input_scale = scale;
  d.input_scale_source = source;
}

std::string weights_text(const ControlScenario& s) {
  const Model& model = *s.model;
  const GainDesignSettings& d = s.design;
  const bool lqr = d.method == GainMethod::Lqr;
  const LqrWeights w = d.lqr_weights(model.output_count(), model.l());
  const Eigen::VectorXd Wu = lqr ? w.inputs : d.run_input_weights(model.l());
  const Eigen::VectorXd Wy = lqr ? w.outputs : d.run_output_weights(model.output_count());
  auto given = [](const Eigen::VectorXd& v, int i) { return v.size() > i && !std::isnan(v[i]); };
  std::ostringstream o;
  o.precision(4);
  o << "W_u";
  for (int i = 0; i < model.l(); ++i) {
    o << (i ? ", " : " ") << model.input_names()[static_cast<size_t>(i)] << " " << Wu[i];
    if ((lqr && given(d.lqr_input_weights, i)) || given(d.input_weights, i))
      o << " (given)";
    else if (d.input_scale.size() == model.l())
      o << " = 1/" << d.input_scale[i] << "^2 (" << d.input_scale_source[static_cast<size_t>(i)]
        << ")";
    else
      o << " (one unit)";
  }
  o << "; W_y";
  const std::vector<std::string> outs = model.output_names();
  for (int i = 0; i < model.output_count(); ++i) {
    o << (i ? ", " : " ") << outs[static_cast<size_t>(i)] << " " << Wy[i];
    if ((lqr && given(d.lqr_output_weights, i)) || given(d.output_weights, i))
      o << " (given)";
    else
      o << " = 1/(" << d.output_tolerance << ")^2 (tolerance)";
  }
  return o.str();
}

void resolve(ControlScenario& s, const Budget& budget) {
  govern(s,
         budget);  // the governed path's table, for this period and these limits (no gains in it)
  choose_inverse(s);
  if (s.gains_source != io::GainsSource::Lqr) return;
  try {
    resolve_weight_scales(s, budget);
    s.gains = lqr_gains(s, budget, &s.gains_design);
    s.gains_design += "; weights " + weights_text(s);
  } catch (const BudgetExceeded&) {
    throw;  // the budget's own kind, for the front ends to say how to raise it
  } catch (const Error& e) {
    // the robust design's own failures are its section's; the others the gains'
    throw Error(e.description(),
                e.field().rfind("design.", 0) == 0 ? e.field() : "controller.gains");
  }
}

ControlScenario load_control_scenario(const std::string& path, const Budget& budget) {
  ControlScenario s = io::read_control_scenario(path);
  resolve(s, budget);
  return s;
}

ControlScenario load_control_scenario_text(const std::string& text, const std::string& source,
                                           const Budget& budget) {
  ControlScenario s = io::read_control_scenario_text(text, source);
  resolve(s, budget);
  return s;
}

std::unique_ptr<InverseDynamicsSolver> make_controller(const ControlScenario& s, const Task& task,
                                                       const Gains& gains, double dt) {
  return in(io::ScenarioPart::Controller,
            [&] { return underact::make_controller(*s.model, task, gains, dt, s.controller); });
}

std::unique_ptr<InverseDynamicsSolver> feedforward_controller(const ControlScenario& s,
                                                              const Task& task, double dt) {
  ControllerSettings settings = s.controller;
  settings.input_lower.resize(0);
  settings.input_upper.resize(0);
  return in(io::ScenarioPart::Controller, [&] {
    return underact::make_controller(*s.model, task, zero_gains(*s.model), dt, settings);
  });
}

ClosedLoopProblem closed_loop_problem(const ControlScenario& s) {
  ClosedLoopProblem p;
  p.model = s.model;
  p.plant_model = s.plant_model;
  p.task = s.task;
  p.controller = s.controller;
  p.dt = s.dt;
  p.t_start = s.t_start;
  p.plant = s.plant;
  p.loop = s.loop;
  p.initial_offset = s.initial_offset;
  p.plant_factory = s.plant_factory;
  p.input_limits = s.input_limits;
  return p;
}

Task resting_task(const ControlScenario& s) {
  Task rest = s.task;
  for (int k = 0; k < s.model->output_count(); ++k)
    rest.outputs[k] = constant(s.stability_outputs[k]);
  return rest;
}

namespace {
// The member of a model family at `factors` of the family's parameters.
std::shared_ptr<const Model> family_member(const ParametricModel& models,
                                           const SweepSettings& family,
                                           const std::vector<double>& factors) {
  if (factors.size() != family.parameters.size())
    throw Error("needs one factor per parameter of the sweep", "sweep.parameters");
  std::vector<std::pair<std::string, double>> f;
  for (size_t i = 0; i < factors.size(); ++i)
    f.emplace_back(family.parameters[i].first, factors[i]);
  return std::make_shared<Model>(models.scaled(f));
}
}  // namespace

SampledLoop resting_plant_loop(const ControlScenario& s) {
  // the controller's model as the plant: the design knows no other; any gains give the same
  // plant part, zero ones the cheapest controller part
  const Model& model = *s.model;
  auto ctrl = feedforward_controller(s, resting_task(s), s.dt);
  Simulator plant(model, s.plant);
  return linearise_sampled_loop(*ctrl, plant, s.dt, s.t_start);
}

std::vector<LqrMember> lqr_family(const ControlScenario& s, const SampledLoop& model_loop,
                                  const Budget& budget) {
  std::vector<LqrMember> family;
  if (!s.design.robust) return family;
  const Model& model = *s.model;
  const LqrWeights w = s.design.lqr_weights(model.output_count(), model.l());
  const LqrProblem nominal = lqr_problem(model_loop, model.output_matrix(), w);
  SweepSettings corners = design_family(s);
  corners.corners = true;
  corners.runs = corners.corner_runs();
  // a bound on the work a file can ask for at load: 3^4 plants with two delays
  constexpr int kMostMembers = 162;
  if (corners.corner_runs() > kMostMembers)
    throw Error("the family has " + std::to_string(corners.corner_runs()) +
                    " plants with their delays; the robust LQR takes at most " +
                    std::to_string(kMostMembers) + " (4 parameters with two delays)",
                "design.robust");
  // each plant: its linearisation, 2 (2 (n - m) + l) plant periods and controller steps
  const double per_plant =
      2.0 + 2.0 * (2.0 * (model.n() - model.m()) + model.l()) * (1.0 + s.plant.work_per_period());
  budget.check(static_cast<double>(corners.corner_runs()) / corners.delays.size(), per_plant,
               "the robust LQR's plants (each linearised at its rest)", "design.robust");
  const std::vector<SweepSample> draws = sample_sweep(corners);
  const Task rest = resting_task(s);
  const size_t delays = corners.delays.size();
  for (size_t i = 0; i < draws.size(); i += delays) {  // each plant, then its delays
    std::string label;
    for (size_t k = 0; k < draws[i].factors.size(); ++k) {
      std::ostringstream o;
      o << (k ? ", " : "") << corners.parameters[k].first << " x" << draws[i].factors[k];
      label += o.str();
    }
    // a corner whose plant cannot be built or linearised is the family's, named by its factors
    try {
      // the plant family's member, or the controller model's where the plant has hidden states
      const std::shared_ptr<const Model> plant =
          same_coordinates(*s.plant_model, model)
              ? plant_model_with(s, corners, draws[i].factors)
              : family_member(s.model_family, corners, draws[i].factors);
      if (plant->n() != model.n() || plant->l() != model.l() || plant->m() != model.m())
        throw Error(
            "the robust LQR designs for plants of the controller's coordinates and inputs; the "
            "plant model has others",
            "design.robust");
      // the plant at its own rest: its model's controller holds the outputs there, its
      // controlled coordinates those of the model's rest moved least onto the plant's
      // constraints (another length moves them), the outputs held
      Task plant_rest = rest;
      {
        Eigen::VectorXd q = model_loop.q_ref, phi(plant->m()), r(plant->m() + model.output_count());
        Eigen::MatrixXd J(plant->m() + model.output_count(), plant->n());
        for (int it = 0; it < 20; ++it) {
          plant->phi(q, s.t_start, phi);
          if (!(phi.cwiseAbs().maxCoeff() > 1e-14)) break;
          plant->constraint_jacobian(q, s.t_start, J.topRows(plant->m()));
          J.bottomRows(model.output_count()) = model.output_matrix();
          r << phi, Eigen::VectorXd::Zero(model.output_count());
          q -= J.completeOrthogonalDecomposition().solve(r);
        }
        Eigen::VectorXd p(model.output_count());
        rest.desired_outputs(s.t_start, 0, p);
        for (size_t k = 0; k < rest.controlled.size(); ++k)
          plant_rest.c0[static_cast<Eigen::Index>(k)] =
              q[rest.controlled[k]] - rest.C.row(static_cast<Eigen::Index>(k)).dot(p);
      }
      auto ctrl = in(io::ScenarioPart::Controller, [&] {
        return underact::make_controller(*plant, plant_rest, zero_gains(*plant), s.dt,
                                         s.controller);
      });
      Simulator sim(*plant, s.plant);
      const SampledLoop loop = linearise_sampled_loop(*ctrl, sim, s.dt, s.t_start);
      for (size_t j = 0; j < delays; ++j) {
        const int delay = draws[i + j].delay;
        family.push_back(lqr_member(model_loop, nominal, loop, model.output_matrix(), w, delay,
                                    label + ", delay " + std::to_string(delay)));
      }
    } catch (const Error& e) {
      if (e.field().rfind("design.", 0) == 0) throw;
      throw Error("the family's plant at " + label + ": " + e.description(), "design.robust");
    }
  }
  return family;
}

bool lqr_along_path(const ControlScenario& s, std::string* why) {
  auto no = [&](const char* reason) {
    if (why) *why = reason;
    return false;
  };
  if (!s.design.along_path) return no("design.lqr.along_path is false");
  if (s.design.robust)
    return no("the robust design weighs its family's plants at their rests (design.robust)");
  if (s.bounded) return no("the bounded inverse's tracking takes the gains of one rest");
  if (s.governor.enabled)
    return no("the governed path's timing is decided while it runs (controller.governor)");
  return true;
}

namespace {
// The LQR along the scenario's task: the plant (the controller's model) linearised along the
// feedforward's motion from t_start to run.t_end every design.lqr.path_spacing. Nothing (and
// `why`) when the feedforward stops before the end and no design holds on the instants before
// it: the runs then report where it stops.
std::optional<Gains> path_lqr_gains(const ControlScenario& s, const Budget& budget,
                                    const LqrWeights& w, std::string* how, std::string& why) {
  const Model& model = *s.model;
  const int every = std::max(1, static_cast<int>(std::lround(s.design.path_spacing / s.dt)));
  const double instants = run_rows(s) / every + 1.0;
  // an instant: its steps, and the plant over one period 2 (n - m) + l + 1 times
  const double per_instant =
      every + (2.0 * (model.n() - model.m()) + model.l() + 1.0) * (1.0 + s.plant.work_per_period());
  budget.check(instants, per_instant, "the LQR along the path", "design.lqr.path_spacing");
  auto ff = feedforward_controller(s, s.task, s.dt);
  Simulator plant(model, s.plant);
  const PlantAlongPath along = in(io::ScenarioPart::Controller, [&] {
    // forward differences of step 1e-7: truncation 5e-8 of the map's second derivative,
    // round-off 1e-9, far below what moves a gain; half the central differences' periods
    return linearise_plant_along_path(*ff, plant, s.t_start, s.loop.t_end, every, {}, 1e-7,
                                      PlantDifferences::Forward);
  });
  PathLqrReport r;
  GainPath path;
  try {
    if (along.samples.empty()) throw Error("no instant", "design");
    path = path_lqr(along, model.output_matrix(), w, s.design.spectral_radius, &r);
  } catch (const Error&) {
    if (along.status == Status::Ok) throw;
    why = "the feedforward stops before the task's end (" + along.reason + ")";
    return std::nullopt;
  }
  if (how) {
    std::ostringstream o;
    o << "LQR along the path: " << r.instants << " instants every " << every * s.dt << " s from "
      << s.t_start << " s to " << along.t0 + along.steps.back() * s.dt << " s";
    if (along.status != Status::Ok)
      o << " (the feedforward stops there: " << along.reason << "; the last gains held after it)";
    o << ", the gains changing by at most " << 100.0 * r.largest_relative_change
      << " % between instants (t = " << r.largest_change_t << " s)";
    *how = o.str();
  }
  Gains g = gains_along(path, model.n());
  if (g.integral()) g.integral_limit = s.integral_limit;
  return g;
}
}  // namespace

Gains lqr_gains(const ControlScenario& s, const Budget& budget, std::string* how) {
  const Model& model = *s.model;
  std::string why;
  if (lqr_along_path(s, &why))
    if (std::optional<Gains> g = path_lqr_gains(
            s, budget, s.design.lqr_weights(model.output_count(), model.l()), how, why))
      return *g;
  if (how)
    *how = "LQR about the rest of stability.outputs at t = " + number_text(s.t_start) +
           " s (not along the path: " + why + ")";
  const SampledLoop loop = resting_plant_loop(s);
  const LqrWeights w = s.design.lqr_weights(model.output_count(), model.l());
  Eigen::MatrixXd A, B, K_I;
  lqr_design(loop, model.output_matrix(), w, s.design.spectral_radius, lqr_family(s, loop, budget),
             A, B, K_I);
  Gains g = gains_of_structure(model, A, B, s.gain_schedule, s.gain_configuration);
  g.K_I = K_I;
  if (g.integral()) g.integral_limit = s.integral_limit;
  return g;
}

// The plant the linearisations take: the plant model, unless it has coordinates the controller's
// model has not (hidden states), whose sampled loop they cannot map: then the controller's.
const Model& analysis_plant(const ControlScenario& s) {
  return same_coordinates(*s.plant_model, *s.model) ? *s.plant_model : *s.model;
}

StabilityResult stability(const ControlScenario& s) {
  auto ctrl = make_controller(s, resting_task(s), s.gains, s.dt);
  Simulator plant(analysis_plant(s), s.plant);
  return analyse_stability(*ctrl, plant, s.dt, s.t_start);
}

PathStability stability_along_path(const ControlScenario& s, int every, const Budget& budget,
                                   const std::string& every_field,
                                   const std::function<void(double)>& progress) {
  if (every < 1) throw Error("must be a whole number of sampling periods, at least 1", every_field);
  // an instant: two controller steps, and the plant over one period 2 (2 (n - m) + l) times
  const Model& m = analysis_plant(s);
  const double per_instant =
      2.0 + 2.0 * (2.0 * (m.n() - m.m()) + m.l()) * (1.0 + s.plant.work_per_period());
  budget.check(run_rows(s) / every, per_instant, "the stability along the path", every_field);
  auto ctrl = make_controller(s, s.task, s.gains, s.dt);
  Simulator plant(m, s.plant);
  auto feedforward = feedforward_controller(s, s.task, s.dt);
  return analyse_stability_along_path(*ctrl, *feedforward, plant, s.t_start, s.loop.t_end, every,
                                      s.loop.delay_samples, progress);
}

FeedforwardRecursion feedforward_recursion(const ControlScenario& s, int every,
                                           const Budget& budget,
                                           const std::function<void(double)>& progress) {
  // a step each row, and at every `every`-th one the Newton matrix factorised once more
  budget.check(run_rows(s), 1.0 + 2.0 / every, "the feedforward's recursion", "run.t_end");
  auto ff = feedforward_controller(s, s.task, s.dt);
  return in(io::ScenarioPart::Controller, [&] {
    return analyse_feedforward_recursion(*ff, s.t_start, s.loop.t_end, every, progress);
  });
}

Record path_stability_record(const ControlScenario& s, const PathStability& r, int every) {
  Record j;
  j.text("scenario", s.name);
  j.number("dt", s.dt);
  j.text("discretisation", s.controller.discretisation.name());
  j.integer("every", every);
  j.text("status", name_of(r.status));
  if (r.status != Status::Ok) j.text("reason", r.reason);
  j.integer("state_dimension", r.state_dimension);
  j.integer("instants", static_cast<long>(r.points.size()));
  const PathStabilityPoint* worst = r.worst();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  j.number("spectral_radius_max", worst ? worst->spectral_radius : nan);
  j.number("spectral_radius_max_t", worst ? worst->t : nan);
  j.flag("stable_along_path", r.status == Status::Ok && worst && worst->spectral_radius < 1.0);
  double ff = -1.0;  // the feedforward's own recursion, where decoupled (scheduled gains)
  for (const PathStabilityPoint& p : r.points)
    if (std::isfinite(p.feedforward_radius)) ff = std::max(ff, p.feedforward_radius);
  if (ff >= 0.0) j.number("feedforward_radius_max", ff);
  // the intervals where the frozen loop is unstable, [from, to] in s
  std::vector<std::vector<double>> above;
  for (size_t k = 0; k < r.points.size(); ++k) {
    if (!(r.points[k].spectral_radius >= 1.0)) continue;
    if (k == 0 || !(r.points[k - 1].spectral_radius >= 1.0))
      above.push_back({r.points[k].t, r.points[k].t});
    above.back()[1] = r.points[k].t;
  }
  j.rows("unstable_intervals", above);
  return j;
}

Record stability_record(const ControlScenario& s, const StabilityResult& r) {
  Record j;
  j.text("scenario", s.name);
  j.number("dt", s.dt);
  j.text("discretisation", s.controller.discretisation.name());
  j.number("spectral_radius", r.spectral_radius);
  j.flag("stable", r.spectral_radius < 1.0);
  if (std::isfinite(r.feedforward_radius)) j.number("feedforward_radius", r.feedforward_radius);
  j.number("dominant_growth_rate", r.growth_rate);
  j.number("dominant_frequency", r.frequency);
  for (const auto& c : r.dominant_mode)
    j.append("dominant_mode")
        .text("coordinate", c.coordinate)
        .number("magnitude", c.magnitude)
        .number("phase_deg", c.phase_deg);
  // the eigenvalues, largest modulus first, as [real, imaginary]
  std::vector<int> order(static_cast<size_t>(r.eigenvalues.size()));
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return std::abs(r.eigenvalues[a]) > std::abs(r.eigenvalues[b]); });
  std::vector<std::vector<double>> ev;
  for (int i : order) ev.push_back({r.eigenvalues[i].real(), r.eigenvalues[i].imag()});
  j.rows("eigenvalues", ev);
  return j;
}

RunOptions run_options(std::optional<double> dt, std::optional<double> t_end,
                       const std::optional<std::string>& discretisation,
                       const std::optional<std::string>& servo_constraints,
                       const std::string& discretisation_field, const std::string& servo_field) {
  RunOptions o;
  o.dt = dt;
  o.t_end = t_end;
  if (discretisation)
    o.discretisation = parse_name<DiscretisationKind>(*discretisation, discretisation_field);
  if (servo_constraints)
    o.servo_constraints = parse_name<ServoConstraints>(*servo_constraints, servo_field);
  return o;
}

ControlScenario with_options(const ControlScenario& base, const RunOptions& o,
                             const Budget& budget) {
  ControlScenario s = base;
  // the scenario's servo constraints stay when it names them, else the new discretisation's
  // default applies
  if (o.discretisation) s.controller.discretisation = Discretisation::of(*o.discretisation);
  if (o.servo_constraints) {
    if (s.controller.formulation != Formulation::Full)
      throw Error("applies to formulation: full only (the scenario's is " +
                      std::string(name_of(s.controller.formulation)) + ")",
                  "servo_constraints");
    s.controller.servo_constraints = *o.servo_constraints;
  }
  if (o.dt) {
    // The design's bound on the spectral radius is a decay rate per period: kept as a rate,
    // rho^(dt'/dt), so that `gains: lqr` designed again at another period asks for the same
    // decay in 1/s (0.99 at 10 ms, 1.0 1/s, is 0.999 at 1 ms), not for a faster one.
    s.design.spectral_radius = std::pow(s.design.spectral_radius, *o.dt / s.dt);
    s.dt = *o.dt;
  }
  if (o.t_end) s.loop.t_end = s.path_end = *o.t_end;
  if (o.dt || o.t_end)  // the new grid, blamed on what was given
    grid_steps(s.t_start, s.loop.t_end, s.dt, o.t_end ? "t_end" : "run.t_end",
               o.dt ? "dt" : "controller.dt");
  if (o.dt || o.discretisation || o.servo_constraints || (o.t_end && s.governor.enabled))
    resolve(s, budget);  // lqr and the governor: for this loop
  return s;
}

namespace {

// The budget of the scenario's runs: their work checked at once, their tables' values when
// their columns are known (BudgetedRows).
constexpr const char* kInverseTable = "the feedforward's table";
constexpr const char* kLoopTable = "the closed loop's table";
void check_inverse_work(const ControlScenario& s, const Budget& budget) {
  // a row costs one step, and two more of the half-step run that estimates its error
  budget.check(run_rows(s), s.error_estimate.enabled ? 3.0 : 1.0, "the feedforward", "run.t_end");
}
void check_loop_work(const ControlScenario& s, const Budget& budget) {
  budget.check(run_rows(s), closed_loop_row(s), "the closed loop", "run.t_end");
}

// Rows not kept.
class DroppedRows final : public RowSink {
 public:
  void begin(const std::vector<std::string>&) override {}
  void row(const std::vector<double>&, Status) override {}
};

}  // namespace

namespace {
BoundedInverse bounded_at(const ControlScenario& s, double dt, const BoundedInverseSettings& bs,
                          const Budget& budget) {
  return in(io::ScenarioPart::Controller, [&] {
    return underact::bounded_inverse(
        *s.model, s.task, s.t_start, s.loop.t_end, dt, bs, [&](long instants) {
          // a row costs a Newton block of every iteration: about ten steps' work
          budget.check(double(instants), 10.0, "the bounded inverse", "run.t_end");
        });
  });
}
}  // namespace

BoundedInverse bounded_inverse(const ControlScenario& s, const Budget& budget) {
  return bounded_at(s, s.dt, {}, budget);
}

ScenarioRun run_inverse(const ControlScenario& s, RowSink* rows, const Budget& budget) {
  if (s.bounded) {
    const BoundedInverse b = bounded_inverse(s, budget);
    // the error estimate: the same inverse at half the period on the same horizon
    std::optional<BoundedInverse> half;
    if (s.error_estimate.enabled) {
      BoundedInverseSettings bs;
      bs.horizon_start = b.t[0];
      bs.horizon_end = b.t[b.t.size() - 1];
      half.emplace(bounded_at(s, 0.5 * s.dt, bs, budget));
    }
    std::optional<BudgetedRows> sized;
    if (rows) rows = &sized.emplace(*rows, budget, double(b.t.size()), kInverseTable, "run.t_end");
    ScenarioRun r;
    r.summary = run_bounded_inverse(
        *s.model, b, {nullptr, s.input_limits, rows, nullptr},
        {half ? &*half : nullptr, s.error_estimate.tolerance, s.error_estimate.scale});
    return r;
  }
  check_inverse_work(s, budget);
  const bool estimated = s.error_estimate.enabled;
  std::optional<BudgetedRows> sized;  // its width checked when known
  if (rows) rows = &sized.emplace(*rows, budget, run_rows(s), kInverseTable, "run.t_end");
  // feedforward only: measured = desired, so the PD terms of (33) vanish
  auto ctrl = feedforward_controller(s, s.task, s.dt);
  std::optional<ClimberClosedForms> ref;
  if (s.reference.enabled) ref.emplace(s.reference, s.task, *s.model);
  std::unique_ptr<InverseDynamicsSolver> half;
  std::optional<HalfStepEstimate> estimate;
  if (estimated) {
    half = feedforward_controller(s, s.task, 0.5 * s.dt);
    estimate.emplace(*half, s.error_estimate.tolerance, s.error_estimate.scale);
  }
  ScenarioRun r;
  r.summary = underact::run_inverse(
      *ctrl, s.t_start, s.loop.t_end,
      {ref ? &*ref : nullptr, s.input_limits, rows, estimate ? &*estimate : nullptr});
  if (ref) r.reference_undefined_rows = ref->undefined_rows();
  return r;
}

ScenarioRun run_simulate(const ControlScenario& s, RowSink* rows, const Budget& budget) {
  if (s.bounded) {
    const BoundedInverse b = bounded_inverse(s, budget);
    budget.check(double(b.t.size()), closed_loop_row(s), "the closed loop", "run.t_end");
    std::optional<BudgetedRows> sized;
    if (rows) rows = &sized.emplace(*rows, budget, double(b.t.size()), kLoopTable, "run.t_end");
    const std::unique_ptr<Plant> plant = closed_loop_problem(s).make_plant(*s.plant_model);
    ScenarioRun r;
    r.summary = run_tracking(*s.model, b, s.gains, *plant, s.initial_offset, s.loop,
                             {nullptr, s.input_limits, rows, nullptr});
    return r;
  }
  check_loop_work(s, budget);
  std::optional<BudgetedRows> sized;
  if (rows) rows = &sized.emplace(*rows, budget, run_rows(s), kLoopTable, "run.t_end");
  auto ctrl = make_controller(s, s.task, s.gains, s.dt);
  const std::unique_ptr<Plant> plant = closed_loop_problem(s).make_plant(*s.plant_model);
  std::optional<ClimberClosedForms> ref;
  if (s.reference.enabled) ref.emplace(s.reference, s.task, *s.model);
  ScenarioRun r;
  r.summary = underact::run_simulate(*ctrl, *plant, s.t_start, s.initial_offset, s.loop,
                                     {ref ? &*ref : nullptr, s.input_limits, rows});
  return r;
}

FirstSteps first_steps(const ControlScenario& s, const Budget& budget) {
  // the whole runs' work and tables within the budget, as the runs check them
  check_inverse_work(s, budget);
  check_loop_work(s, budget);
  DroppedRows dropped;
  BudgetedRows inverse_rows(dropped, budget, run_rows(s), kInverseTable, "run.t_end");
  BudgetedRows loop_rows(dropped, budget, run_rows(s), kLoopTable, "run.t_end");
  // the run's grid shortened to one period, what the runs build left as it is (the governed
  // path's table and the gains are the scenario's, not made again for the shorter run)
  ControlScenario one = s;
  one.loop.t_end = std::min(s.loop.t_end, s.t_start + s.dt);
  FirstSteps f;
  f.inverse = run_inverse(one, &inverse_rows, budget).summary;
  // the error estimate judges each input against its own size over the whole run, which one
  // period does not show (a motion from rest has inputs at round-off there): its verdict is the
  // whole feedforward's, which `check` runs beside this; here only that the half step runs
  if (f.inverse.status == Status::Inaccurate && f.inverse.inputs_held_rows == 0 &&
      f.inverse.error_estimate.rows_over > 0) {
    f.inverse.status = Status::Ok;
    f.inverse.reason.clear();
  }
  f.simulate = run_simulate(one, &loop_rows, budget).summary;
  return f;
}

Record run_record(const ControlScenario& s, const RunSummary& r) {
  Record j;
  j.text("scenario", s.name);
  j.text("formulation", name_of(s.controller.formulation));
  j.text("discretisation", s.controller.discretisation.name());
  if (s.controller.formulation == Formulation::Full)
    j.text("servo_constraints", name_of(s.controller.servo()));
  j.number("dt", s.dt);
  j.text("linear_solver", name_of(s.controller.newton.linear_solver));
  j.text("units", "SI: m, s, N; step times in microseconds (wall clock, this machine)");
  j.update(run_figures(r, *s.model));
  return j;
}

ControlScenario with_options(const ControlScenario& base, const DesignOptions& o,
                             const Budget& budget) {
  // the options' ranges, the same for every front end (the CLI's options, Python's arguments)
  auto within = [](const std::optional<double>& v, double lo, double hi, const char* field) {
    if (v && !(*v >= lo && *v <= hi))
      throw Error("must be a finite number in [" + number_text(lo) + ", " + number_text(hi) +
                      "] (got " + number_text(*v) + ")",
                  field);
  };
  within(o.input_weight, limits::kMinInputWeight, limits::kMaxInputWeight, "input_weight");
  within(o.noise_weight, 0.0, limits::kMaxNoiseWeight, "noise_weight");
  within(o.spectral_radius, limits::kMinSpectralRadius, 1.0, "spectral_radius");
  if (o.iterations && (*o.iterations < 1 || *o.iterations > limits::kMaxDesignIterations))
    throw Error("must be a whole number in [1, " + std::to_string(limits::kMaxDesignIterations) +
                    "] (got " + std::to_string(*o.iterations) + ")",
                "iterations");
  ControlScenario s = base;
  GainDesignSettings& d = s.design;
  if (o.noise_weight) d.noise_weight = *o.noise_weight;
  if (o.spectral_radius) d.spectral_radius = *o.spectral_radius;
  if (o.iterations) d.iterations = *o.iterations;
  if (o.method)
    d.method = *o.method;
  else if (o.start)
    d.method = GainMethod::Runs;  // a start is where the runs' minimisation begins
  if (o.input_weight) {
    const Eigen::VectorXd w = Eigen::VectorXd::Constant(s.model->l(), *o.input_weight);
    (d.method == GainMethod::Lqr ? d.lqr_input_weights : d.input_weights) = w;
  }
  if (d.method == GainMethod::Lqr && o.start)
    throw Error("a start applies to method runs (the LQR needs none)", "start");
  if (o.robust) {
    if (design_family(s).parameters.empty())
      throw Error(
          "the robust design draws its plants from design.family or the sweep: section's "
          "parameters, and neither has any",
          "robust");
    d.robust = true;
  }
  try {  // the options' values (the scenario's own were checked when read)
    d.validate();
  } catch (const Error& e) {
    const bool weight = e.field() == "input_weights" || e.field() == "lqr_input_weights";
    throw Error(e.description(), weight ? "input_weight" : e.field());
  }
  resolve_weight_scales(s, budget);  // Bryson's rule for the weights not given
  return s;
}

Eigen::VectorXd design_input_weights(const ControlScenario& s) {
  if (s.design.method == GainMethod::Lqr)
    return s.design.lqr_weights(s.model->output_count(), s.model->l()).inputs;
  return s.design.run_input_weights(s.model->l());
}

Record design_record(const ControlScenario& s, const GainFigures& before, const GainDesign& d,
                     double seconds) {
  Record j;
  j.text("scenario", s.name);
  j.nested("settings")
      .text("method", name_of(s.design.method))
      .number("input_weight_first", design_input_weights(s)[0])
      .text("weights", weights_text(s))
      .number("spectral_radius", s.design.spectral_radius)
      .number("noise_weight", s.design.noise_weight)
      .integer("noise_runs", s.design.noise_runs)
      .number("position_noise", s.design.position_noise)
      .number("velocity_noise", s.design.velocity_noise)
      .integer("delay_samples", s.design.delay_samples)
      .flag("robust", s.design.robust);
  if (s.design.robust && s.design.method == GainMethod::Runs && s.design.noise_runs > 0)
    if (const auto ignored = parameters_the_plant_ignores(s, design_family(s).parameters);
        !ignored.empty())
      j.nested("settings").texts("runs_plant_ignores", ignored);
  j.nested("scenario_gains") = gain_figures_record(before, *s.model);
  j.nested("designed") = gain_figures_record(d.figures, *s.model);
  if (!d.family_labels.empty()) {
    // the robust LQR: each plant of the family with its radius at rest, the model's LQR's and
    // the designed gains'
    Record& f = j.nested("family");
    f.number("cost_start", d.family.cost_start).number("cost", d.family.cost);
    f.integer("iterations", d.family.iterations);
    Record& plants = f.nested("spectral_radius");
    for (size_t i = 0; i < d.family_labels.size(); ++i)
      plants.numbers(d.family_labels[i], {d.family.radii_start[i], d.family.radii[i]});
  }
  j.integer("evaluations", d.evaluations);
  j.number("seconds", seconds);
  j.text("units", "SI: m, N, 1/s; output error peaks from t_start + settle_time");
  return j;
}

GainDesigner gain_designer(const ControlScenario& s, const Budget& budget) {
  // what the design will run: its runs (the one from the offset and the noisy ones) for the
  // figures, and for the method runs every gradient and line search of every iteration
  const GainDesignSettings& d = s.design;
  const double unknowns = 2.0 * s.model->l() * s.model->n();
  const double evaluations =
      d.method == GainMethod::Lqr ? 2.0 : 2.0 + d.iterations * (unknowns + 11.0);
  budget.check(run_rows(s), closed_loop_row(s), "the gain design", "design.iterations",
               evaluations * (1.0 + d.noise_runs));
  std::vector<std::shared_ptr<const Model>> plants;
  if (s.design.robust && s.design.noise_runs > 0) {
    SweepSettings w = design_family(s);
    // the runs on the scenario's plant vary what it follows (design_record names the others,
    // which the robust LQR's models still vary)
    const std::vector<std::string> ignored = parameters_the_plant_ignores(s, w.parameters);
    std::erase_if(w.parameters, [&](const auto& p) {
      return std::find(ignored.begin(), ignored.end(), p.first) != ignored.end();
    });
    w.runs = s.design.noise_runs;  // the design's plants are random draws of the family
    for (const SweepSample& x : sample_sweep(w))
      plants.push_back(plant_model_with(s, w, x.factors));
  }
  return in(io::ScenarioPart::Design, [&] {
    return GainDesigner(closed_loop_problem(s), resting_task(s), s.gain_configuration,
                        s.gain_schedule, s.gains, s.design, plants);
  });
}

Sweep sweep(const ControlScenario& s, const Budget& budget, int gain_sets) {
  budget.check(s.sweep.runs, 1.0, "the sweep's table of runs", "sweep.runs");
  budget.check(run_rows(s), closed_loop_row(s), "the sweep", "sweep.runs",
               static_cast<double>(s.sweep.runs) * gain_sets);
  budget.check_values(s.sweep.runs,
                      static_cast<double>(sweep_table_columns(s.sweep, *s.model).size()),
                      "the sweep's table of runs", "sweep.runs");
  return in(io::ScenarioPart::Sweep,
            [&] { return Sweep(closed_loop_problem(s), s.plant_family, s.sweep); });
}

Record sweep_summary(const ControlScenario& s, const std::vector<SweepGains>& sets) {
  Record j;
  const SweepSettings& w = s.sweep;
  j.text("scenario", s.name);
  j.integer("runs", w.runs);
  j.integer("seed", w.seed);
  for (const auto& [name, e] : w.parameters) j.nested("parameter_relative_error").number(name, e);
  j.nested("noise").number("position", w.position_noise).number("velocity", w.velocity_noise);
  j.integers("delay_samples", std::vector<long>(w.delays.begin(), w.delays.end()));
  j.number("settle_time", w.settle_time);
  j.text("units", "SI: m, N; output errors from t_start + settle_time");
  for (const SweepGains& g : sets)
    j.nested("gains").nested(g.label) = sweep_record(g.statistics, g.runs, *s.model);
  return j;
}

std::shared_ptr<const Model> plant_model_with(const ControlScenario& s,
                                              const std::vector<double>& factors) {
  return plant_model_with(s, s.sweep, factors);
}

std::shared_ptr<const Model> plant_model_with(const ControlScenario& s, const SweepSettings& family,
                                              const std::vector<double>& factors) {
  if (family.parameters.empty()) return s.plant_model;
  return family_member(s.plant_family, family, factors);
}

SweepSettings design_family(const ControlScenario& s) {
  SweepSettings w = s.sweep;
  w.corners = false;
  if (!s.design.family_parameters.empty()) {
    w.parameters = s.design.family_parameters;
    w.delays = s.design.family_delays;
  }
  return w;
}

}  // namespace underact::scenario
