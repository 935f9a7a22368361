#include "underact/scenario/governor.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "underact/core/error.hpp"
#include "underact/core/resource_limits.hpp"
#include "underact/scenario/feasibility.hpp"

namespace underact::scenario {
namespace {

// One uniform rate's feedforward: the path's cells it leaves (a bound moved in by the margin
// passed within one period of the cell's path time, or the run stopped before it), and the first
// such instant, in words.
struct RateRun {
  std::vector<bool> bad;
  std::string first;
};

class RateSink final : public RowSink {
 public:
  RateSink(const Model& model, const std::vector<InputLimit>& bounds, double t0, double ds,
           double rate, size_t cells)
      : model_(model), bounds_(bounds), t0_(t0), ds_(ds), rate_(rate) {
    run_.bad.assign(cells, false);
  }
  void begin(const std::vector<std::string>& columns) override {
    for (size_t k = 0; k < columns.size(); ++k)
      if (columns[k].rfind("u:", 0) == 0) inputs_.push_back(k);
  }
  void row(const std::vector<double>& v, Status status) override {
    const double s = t0_ + rate_ * (v[0] - t0_);  // the path time of this instant
    last_ = s;
    if (status != Status::Ok) return;
    for (const InputLimit& b : bounds_) {
      const double u = v[inputs_[size_t(b.input)]];
      if (u >= b.lower && u <= b.upper) continue;
      mark(s - ds_, s + ds_);
      if (run_.first.empty())
        run_.first = "'" + model_.input_names()[size_t(b.input)] + "' at " + number_text(u) +
                     " outside [" + number_text(b.lower) + ", " + number_text(b.upper) +
                     "] at path time " + number_text(s) + " s";
    }
  }
  // a run that stopped: every cell from its last instant on
  RateRun finish(const RunSummary& r) {
    if (r.status != Status::Ok) {
      mark(last_ - ds_, std::numeric_limits<double>::infinity());
      if (run_.first.empty()) run_.first = r.reason;
    }
    return std::move(run_);
  }

 private:
  void mark(double from, double to) {
    const double n = static_cast<double>(run_.bad.size());
    const double lo = std::max(0.0, std::ceil((from - t0_) / ds_ - 1e-9));
    const double hi = std::min(n - 1.0, std::floor((to - t0_) / ds_ + 1e-9));
    for (double i = lo; i <= hi; ++i) run_.bad[size_t(i)] = true;
  }
  const Model& model_;
  const std::vector<InputLimit>& bounds_;
  double t0_, ds_, rate_, last_ = 0.0;
  std::vector<size_t> inputs_;
  RateRun run_;
};

}  // namespace

std::shared_ptr<const PathGovernor> make_governor(const ControlScenario& s, const Budget& budget) {
  require_limits(s);
  const GovernorSettings& g = s.governor;
  try {
    g.validate();
  } catch (const Error& e) {
    throw e.within("controller.governor");
  }
  // the task as written (no governor), to its own end; its bounds moved in by the margin
  ControlScenario c = s;
  c.controller.governor = nullptr;
  c.loop.t_end = c.path_end = s.task_end();
  std::vector<InputLimit> bounds = s.input_limits;
  for (InputLimit& b : bounds) {
    if (std::isfinite(b.lower)) b.lower += g.margin * std::abs(b.lower);
    if (std::isfinite(b.upper)) b.upper -= g.margin * std::abs(b.upper);
  }
  // the rates tried, fastest first, and the work of them all
  const double factor = std::pow(2.0, 0.125);
  std::vector<double> rates;
  for (double r = g.max_rate; r > g.min_rate * (1.0 + 1e-12); r /= factor) rates.push_back(r);
  rates.push_back(g.min_rate);
  const double cells_d = std::round((c.path_end - s.t_start) / s.dt) + 1.0;
  double work = 0.0;
  for (double r : rates) work += 1.0 / r;
  const double steps = cells_d * work;  // at most, if every rate down to min_rate is needed
  if (!(steps <= limits::kMaxGovernorSteps))
    throw Error("the table would take up to " + number_text(steps) +
                    " feedforward steps, more than " + number_text(limits::kMaxGovernorSteps) +
                    ": raise min_rate, shorten the run or lengthen the period",
                "controller.governor.min_rate");
  budget.check(steps, 1.0, "the governor's table (the feedforward at each rate)",
               "controller.governor");
  const auto cells = static_cast<size_t>(cells_d);
  std::vector<double> table(cells, std::numeric_limits<double>::quiet_NaN());
  size_t open = cells;
  RateRun last;
  for (double r : rates) {
    RateSink sink(*s.model, bounds, s.t_start, s.dt, r, cells);
    const ControlScenario scaled = time_scaled(c, r);
    // the feedforward (measured = desired), its rows read as they come and not kept
    auto ctrl = feedforward_controller(scaled, scaled.task, s.dt);
    last = sink.finish(underact::run_inverse(*ctrl, scaled.t_start, scaled.loop.t_end,
                                             {nullptr, {}, &sink, nullptr}));
    for (size_t i = 0; i < cells; ++i)
      if (std::isnan(table[i]) && !last.bad[i]) {
        table[i] = r;
        --open;
      }
    if (open == 0) break;
  }
  if (open > 0) {
    size_t i = 0;
    while (!std::isnan(table[i])) ++i;
    throw Error("the path cannot be followed within the limits at path time " +
                    number_text(s.t_start + static_cast<double>(i) * s.dt) + " s, even at rate " +
                    number_text(g.min_rate) + ": " + last.first,
                "controller.governor.min_rate");
  }
  return std::make_shared<const PathGovernor>(s.t_start, s.dt, std::move(table), s.dt, g);
}

void govern(ControlScenario& s, const Budget& budget) {
  if (!s.governor.enabled) return;
  s.controller.governor = nullptr;
  s.loop.t_end = s.path_end = s.task_end();
  auto g = make_governor(s, budget);
  const double end = g->completion(s.t_start, s.path_end, s.loop.max_steps);
  if (std::isnan(end))
    throw Error("the governed path would take more than run.max_steps = " +
                    number_text(s.loop.max_steps) + " periods to reach its end",
                "controller.governor");
  s.loop.t_end = std::max(s.path_end, end);
  s.controller.governor = std::move(g);
}

}  // namespace underact::scenario
