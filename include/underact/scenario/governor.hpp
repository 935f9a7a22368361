#pragma once
/// \file scenario/governor.hpp
/// The governed path of a scenario (`controller.governor`, docs/control.md, "A governed
/// path"): the table of the rates at which its task can be followed within its limits, made
/// from the feedforward played at uniform rates (feasibility.hpp), and the governor built on it.

#include <memory>

#include "underact/control/path_governor.hpp"
#include "underact/scenario/control_scenario.hpp"

namespace underact::scenario {

/// The table of admissible rates along the scenario's path, at path times t_start + i dt to
/// its end: at each, the largest of the rates max_rate, max_rate / 2^(1/8), ... down to
/// min_rate at which the feedforward of the task played at that rate keeps every input inside
/// its bounds moved in by the margin, within one period of that path time. Throws
/// underact::Error (field controller.governor.min_rate) when a path time needs a rate below
/// min_rate, naming the input and the path time; BudgetExceeded (controller.governor) when
/// the runs down to min_rate could exceed the budget.
std::shared_ptr<const PathGovernor> make_governor(const ControlScenario& s,
                                                  const Budget& budget = {});

/// Governs the scenario's path when it asks for it (its governor set in the controller's
/// settings, the run lengthened until the governed path reaches its end); otherwise nothing.
/// scenario::resolve calls it.
void govern(ControlScenario& s, const Budget& budget = {});

}  // namespace underact::scenario
