#pragma once
/// \file scenario/closed_form_study.hpp
/// A closed-form scenario (io/closed_form_scenario.hpp) as one study: for each path shape the
/// table of both pendulum closed forms and, with `open_loop:`, the runs of the double-pendulum
/// plant driven by each; its summary as `underact closed-form` writes it.

#include <string>

#include "underact/core/budget.hpp"
#include "underact/core/record.hpp"
#include "underact/core/table.hpp"
#include "underact/io/closed_form_scenario.hpp"

namespace underact::scenario {

/// Where a study's tables go: open() a sink for a table by its name (`closed_form[_<shape>]`,
/// `open_loop[_<shape>]_<single|double>`), closed() when its rows are written, with its figures.
class StudyTables {
 public:
  virtual ~StudyTables() = default;
  /// The sink of the named table (or null: the rows are not kept). `status_column`: whether
  /// its rows' status means anything (false: the closed-form tables have none).
  virtual RowSink* open(const std::string& name, bool status_column) = 0;
  virtual void closed(const std::string& /*name*/, const Record& /*figures*/) {}
};

/// What a study found: its summary (the scenario, the masses, each shape's figures, and status:
/// "ok" or the first reason a closed form or a plant stopped) and whether it reached its end.
struct ClosedFormStudy {
  Record summary;              ///< with status (ok or the first failure's status name) and reason
  Status status = Status::Ok;  ///< the first failure's, else ok
  bool ok() const { return status == Status::Ok; }
  std::string reason;
};

/// Runs the study, within the budget (its grid and its plant runs checked first); stops at the
/// first shape whose closed forms have no solution.
ClosedFormStudy run_closed_form_study(const io::ClosedFormScenario& s, StudyTables& tables,
                                      const Budget& budget = {});

}  // namespace underact::scenario
