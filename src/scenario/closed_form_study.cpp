#include "underact/scenario/closed_form_study.hpp"

#include <limits>
#include <optional>

#include "underact/core/time_grid.hpp"
#include "underact/studies/closed_form_table.hpp"

namespace underact::scenario {

ClosedFormStudy run_closed_form_study(const io::ClosedFormScenario& s, StudyTables& tables,
                                      const Budget& budget) {
  const double rows =
      static_cast<double>(
          grid_steps(s.t_start, s.t_end, s.dt, "closed_form.time.end", "closed_form.time.step")) +
      1.0;
  const double shapes = static_cast<double>(s.shapes.size());
  budget.check(rows, 1.0, "the closed-form table", "closed_form.time.end", shapes);
  // an RK4 substep evaluates the driven plant four times, each with the climber's closed form
  // and its derivatives along the path: about 50 us a substep measured (some 12 units an
  // evaluation), so 40 units a substep
  if (s.open_loop)
    budget.check(rows, 40.0 * s.substeps, "the open-loop plant runs",
                 "closed_form.open_loop.substeps",
                 shapes * static_cast<double>(s.feedforward.size()));
  ClosedFormStudy out;
  out.summary.text("scenario", s.name);
  out.summary.number("m_su", s.m_su);
  out.summary.number("m_cc", s.m_cc);
  const ClosedFormGrid grid{s.m_su, s.m_cc, s.g, s.t_start, s.t_end, s.dt};
  for (size_t i = 0; i < s.shapes.size(); ++i) {
    const std::string tag = s.shapes[i].empty() ? "" : "_" + s.shapes[i];
    const std::string key = s.shapes[i].empty() ? "path" : s.shapes[i];
    const std::string table = "closed_form" + tag;
    // each table's width checked against the budget when it begins
    auto sized = [&](const std::string& name) {
      RowSink* sink = tables.open(name, false);
      return sink ? std::optional<BudgetedRows>(std::in_place, *sink, budget, rows,
                                                "the table " + name, "closed_form.time.end")
                  : std::nullopt;
    };
    std::optional<BudgetedRows> cf_rows = sized(table);
    const ClosedFormTable r = closed_form_table(s.paths[i], grid, cf_rows ? &*cf_rows : nullptr);
    if (!r.ok()) {
      out.summary.number(key, std::numeric_limits<double>::quiet_NaN());  // null: no figures
      tables.closed(table, Record{});
      out.status = r.status;
      out.reason = r.reason;
      break;
    }
    Record& v = out.summary.nested(key);
    v = closed_form_record(r);
    tables.closed(table, v);
    if (!s.open_loop) continue;
    for (PendulumModel m : s.feedforward) {
      const std::string ff = name_of(m);
      const std::string run = "open_loop" + tag + "_" + ff;
      std::optional<BudgetedRows> run_rows = sized(run);
      const DrivenPendulumRun d =
          driven_pendulum_run(s.paths[i], m, grid, {s.plant_m_cu, s.plant_m_cc, s.substeps},
                              run_rows ? &*run_rows : nullptr);
      const Record figures = driven_run_record(d);
      v.nested("open_loop_feedforward_" + ff) = figures;
      tables.closed(run, figures);
      if (!d.ok() && out.ok()) {
        out.status = d.status;
        out.reason = d.reason;
      }
    }
  }
  out.summary.text("status", name_of(out.status));
  if (!out.ok()) out.summary.text("reason", out.reason);
  return out;
}

}  // namespace underact::scenario
