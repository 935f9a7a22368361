#pragma once
// The command line's overrides of a control scenario (--dt, --t-end, --discretisation,
// --servo-constraints), shared by simulate, inverse and stability.
#include "commands.hpp"
#include "underact/scenario/control_scenario.hpp"

/// The scenario with the overrides applied: an option found wrong is named as typed, the run's
/// rows are checked against the budget, blamed on the option when given; says on stdout when
/// `gains: lqr` is designed again for a new --dt.
underact::io::ControlScenario with_run_overrides(const underact::io::ControlScenario& base,
                                                 const RunOverrides& over);
