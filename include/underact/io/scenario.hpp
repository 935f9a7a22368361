#pragma once
/// \file io/scenario.hpp
/// Scenario files (docs/scenario_format.md): both kinds.

#include "underact/io/closed_form_scenario.hpp"
#include "underact/io/control_scenario.hpp"
