#pragma once
/// \file scenario/control_scenario.hpp
/// The scenario layer: a control scenario as read (io/control_scenario.hpp) made whole and
/// turned into the library's problems. It designs the gains a scenario asks to be designed
/// (`gains: lqr`), builds its controllers, plants and the plants of its sweeps, and runs its
/// feedforward, closed loop, stability analysis, gain design and sweep, with their figures as
/// the front ends present them. Errors name the scenario's fields (`controller.dt`), for the
/// file's line to be found (io::locate_in_file).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "underact/control/closed_loop_problem.hpp"
#include "underact/control/feedforward_recursion.hpp"
#include "underact/control/path_stability.hpp"
#include "underact/control/runs.hpp"
#include "underact/control/sampled_loop.hpp"
#include "underact/control/stability.hpp"
#include "underact/core/budget.hpp"
#include "underact/core/record.hpp"
#include "underact/design/gain_design.hpp"
#include "underact/design/sweep.hpp"
#include "underact/io/control_scenario.hpp"

namespace underact::scenario {

using io::ControlScenario;

/// Reads a control scenario file and resolves it (resolve()): the scenario as the tool runs it.
/// Throws underact::Error naming the file, line and field; BudgetExceeded when what resolving
/// takes (the governor's table, the robust LQR's family) exceeds the budget.
ControlScenario load_control_scenario(const std::string& path, const Budget& budget = {});
/// The same from the text of a file named `source`.
ControlScenario load_control_scenario_text(const std::string& text, const std::string& source,
                                           const Budget& budget = {});
/// Builds what a scenario's runs take before their first step, within the budget: the governed
/// path's table (`controller.governor`) and the gains a scenario asks to be designed (`gains:
/// lqr`: lqr_gains). Throws underact::Error naming `controller.gains` when no such gain exists.
void resolve(ControlScenario& s, const Budget& budget = {});
/// Each input's scale for Bryson's rule (design.input_scale, once): the largest |bound| of its
/// limits, else the feedforward's peak |u| over the task (one unit for an input the task
/// leaves at round-off). Within the budget.
void resolve_weight_scales(ControlScenario& s, const Budget& budget = {});
/// The design's weights in words, each with where it came from (given, limit, feedforward
/// peak, tolerance): what design-gains and check report.
std::string weights_text(const ControlScenario& s);

/// A controller of the scenario's model and settings for a task and gains at dt.
std::unique_ptr<InverseDynamicsSolver> make_controller(const ControlScenario& s, const Task& task,
                                                       const Gains& gains, double dt);
/// The feedforward's controller (zero gains, measured = desired) for a task at dt: the inputs
/// the task needs, never held at the inputs' bounds (`controller.saturate` acts in the closed
/// loop only: a held input would not realise the task, and the limits' figures, feasibility and
/// the governor would see it inside its bounds).
std::unique_ptr<InverseDynamicsSolver> feedforward_controller(const ControlScenario& s,
                                                              const Task& task, double dt);
/// The scenario's closed-loop problem: its models, task, controller settings, period, start,
/// plant, run and initial offset.
ClosedLoopProblem closed_loop_problem(const ControlScenario& s);
/// The task with its outputs held at `stability.outputs`: the resting reference about which
/// `stability` and `design-gains` linearise the loop.
Task resting_task(const ControlScenario& s);
/// The sampled loop linearised about the resting reference with zero gains: its plant part
/// Px, Pu, N is what the LQR designs on.
SampledLoop resting_plant_loop(const ControlScenario& s);
/// The plants the robust LQR weighs (`design.robust` with method lqr): the plant with the sweep's
/// parameters at every corner (each at 1 - w, 1, 1 + w: 3^p plants), each linearised about its
/// own rest and taken with every delay of the sweep, as members of the family the controller
/// of `model_loop` (resting_plant_loop) is designed for; empty when the design is not robust.
/// Within the budget: BudgetExceeded naming design.robust.
std::vector<LqrMember> lqr_family(const ControlScenario& s, const SampledLoop& model_loop,
                                  const Budget& budget = {});
/// The LQR gains of the scenario. Along the whole task (design/path_lqr.hpp) when
/// design.lqr.along_path (the default) and the runs follow the task as written with the causal
/// inverse and one plant: the plant linearised along the feedforward's motion every
/// design.lqr.path_spacing; else the sampled plant at rest, mapped onto K_P = H0 A, K_D = H0 B
/// (design/lqr.hpp), over the plants of lqr_family when the design is robust
/// (design/family_lqr.hpp). The design: section's weights and spectral radius bound either way.
/// `how`, if given, gets the design in words (ControlScenario::gains_design).
Gains lqr_gains(const ControlScenario& s, const Budget& budget = {}, std::string* how = nullptr);
/// Whether lqr_gains designs the scenario's gains along the path, and if not, why (`why`).
bool lqr_along_path(const ControlScenario& s, std::string* why = nullptr);
/// The sampled closed loop linearised about its resting reference with the scenario's gains
/// (`underact stability`).
StabilityResult stability(const ControlScenario& s);
/// The stability analysis's figures under their names (stability.json, Python's dict).
Record stability_record(const ControlScenario& s, const StabilityResult& r);
/// The sampled closed loop linearised along the scenario's task, at every `every`-th sampling
/// instant from t_start to run.t_end, with the scenario's gains (`underact stability
/// --along-path`); within the budget (BudgetExceeded naming `every_field`). `progress` as
/// analyse_stability_along_path's.
PathStability stability_along_path(const ControlScenario& s, int every, const Budget& budget = {},
                                   const std::string& every_field = "every",
                                   const std::function<void(double)>& progress = {});
/// Its figures: the largest frozen radius and where, the intervals above 1 and the points.
Record path_stability_record(const ControlScenario& s, const PathStability& r, int every);
/// The feedforward's own recursion along the scenario's task (zero gains), every `every`-th
/// step (`underact check` on a scenario); within the budget.
FeedforwardRecursion feedforward_recursion(const ControlScenario& s, int every,
                                           const Budget& budget = {},
                                           const std::function<void(double)>& progress = {});

/// What `inverse` and `simulate` may change of a scenario (each unset: the scenario's). A new dt
/// re-designs `gains: lqr` for it (the LQR's sampled plant is the one of that period).
struct RunOptions {
  std::optional<double> dt, t_end;
  std::optional<DiscretisationKind> discretisation;   ///< its default servo constraints with it
  std::optional<ServoConstraints> servo_constraints;  ///< full formulation only
};
/// The scenario with the options applied (checked: throws underact::Error naming the option by
/// its field here, dt, t_end or servo_constraints, or the scenario's field the new grid
/// conflicts with). What it resolves again (resolve) is within the budget.
ControlScenario with_options(const ControlScenario& s, const RunOptions& o,
                             const Budget& budget = {});
/// The options as a front end takes them, the discretisation and the servo constraints by
/// name (`bdf2`, `minimal_extension`); a name that is neither throws underact::Error naming
/// `discretisation_field` or `servo_field`.
RunOptions run_options(std::optional<double> dt, std::optional<double> t_end,
                       const std::optional<std::string>& discretisation,
                       const std::optional<std::string>& servo_constraints,
                       const std::string& discretisation_field = "discretisation",
                       const std::string& servo_field = "servo_constraints");

/// A run of a scenario: its summary and the climber's closed-form reference where it has one.
struct ScenarioRun {
  RunSummary summary;
  /// the reference's figures: instants where its closed forms were undefined
  long reference_undefined_rows = 0;
};
/// The bounded inverse of the scenario's task (control/bounded_inverse.hpp) from t_start to
/// run.t_end at its period, within the budget (BudgetExceeded naming run.t_end); errors name
/// the controller's fields.
BoundedInverse bounded_inverse(const ControlScenario& s, const Budget& budget = {});
/// The feedforward of the scenario (run_inverse), rows to `rows` if set; within the budget
/// (checked first: BudgetExceeded naming run.t_end). With the bounded inverse (s.bounded), its
/// rows (run_bounded_inverse) over its whole horizon.
ScenarioRun run_inverse(const ControlScenario& s, RowSink* rows = nullptr,
                        const Budget& budget = {});
/// The closed loop of the scenario (run_simulate), rows to `rows` if set, within the budget;
/// with the bounded inverse, the loop that follows it (run_tracking) over its horizon.
ScenarioRun run_simulate(const ControlScenario& s, RowSink* rows = nullptr,
                         const Budget& budget = {});
/// What the runs of a scenario do before and at their first sampling instant: the feedforward
/// (with its half-step estimate and the closed-form reference) and the closed loop (with its
/// plant: a MuJoCo model is loaded) built and taken over one period, no rows kept (`underact
/// check`). Throws what run_inverse and run_simulate would throw there, and BudgetExceeded when
/// the whole runs' work or tables would exceed the budget.
struct FirstSteps {
  RunSummary inverse, simulate;
};
FirstSteps first_steps(const ControlScenario& s, const Budget& budget = {});
/// A run's summary as summary.json and Python's summary dict hold it: status ("ok" or the
/// status's name), reason (when it stopped), the scenario's name, formulation, discretisation,
/// servo constraints (full formulation), dt, linear solver, and the run's figures.
Record run_record(const ControlScenario& s, const RunSummary& r);

/// What `design-gains` may change of a scenario's design: section (each unset: the
/// scenario's).
struct DesignOptions {
  std::optional<GainMethod> method;
  std::optional<double> input_weight;     ///< W_u of every input, 1/N^2
  std::optional<double> noise_weight;     ///< design.noise.weight
  std::optional<double> spectral_radius;  ///< design.spectral_radius
  std::optional<int> iterations;          ///< design.iterations
  bool robust = false;                    ///< design.robust: the sweep's plants
  bool start = false;  ///< the design starts from other gains (then method runs, unless set)
};
/// The scenario with the options applied (checked: throws underact::Error naming the option by
/// its field here: input_weight, noise_weight, spectral_radius, iterations, start, robust), the
/// inputs' scales for Bryson's rule resolved (resolve_weight_scales, within the budget).
ControlScenario with_options(const ControlScenario& s, const DesignOptions& o,
                             const Budget& budget = {});

/// The gain designer of the scenario (its design: section; the robust design's noisy runs on
/// the plants of the sweep's first draws), about its resting reference from its gains.
GainDesigner gain_designer(const ControlScenario& s, const Budget& budget = {});
/// A design's report under its names (design-gains' JSON, Python's dict): the scenario, the
/// design's settings, the figures of the scenario's gains and of the designed ones, the gains
/// evaluated and the seconds taken.
Record design_record(const ControlScenario& s, const GainFigures& scenario_gains,
                     const GainDesign& designed, double seconds);
/// W_u as the scenario's design uses it (per input, 1/N^2).
Eigen::VectorXd design_input_weights(const ControlScenario& s);
/// The sweep of the scenario (its sweep: section, the plants its plant family makes), its runs
/// for `gain_sets` sets of gains within the budget (BudgetExceeded naming sweep.runs).
Sweep sweep(const ControlScenario& s, const Budget& budget = {}, int gain_sets = 1);
/// One set of gains a sweep compares, and what its runs gave.
struct SweepGains {
  std::string label;  ///< "scenario", or the name a gains file gives it
  Gains gains;
  std::vector<SweepRun> runs;
  SweepStatistics statistics;
};
/// The sweep's summary as `underact sweep` writes it (summary.json, Python's dict): the
/// scenario, the runs and their seed, the parameter errors, the noise, the delays, the settle
/// time, and each gain set's figures (sweep_record) under its label.
Record sweep_summary(const ControlScenario& s, const std::vector<SweepGains>& sets);

/// The scenario's plant model with the sweep's parameters multiplied by `factors` (a draw).
std::shared_ptr<const Model> plant_model_with(const ControlScenario& s,
                                              const std::vector<double>& factors);
/// The same for the parameters of `family` (design_family's, or another sweep's).
std::shared_ptr<const Model> plant_model_with(const ControlScenario& s, const SweepSettings& family,
                                              const std::vector<double>& factors);
/// The family of plants the robust design weighs (`design.robust`): design.family's parameters
/// and delays, else the sweep's (the draws' count and seed are the sweep's).
SweepSettings design_family(const ControlScenario& s);
/// The parameters a scenario's plant does not follow (io/control_scenario.hpp).
using io::parameters_the_plant_ignores;

}  // namespace underact::scenario
