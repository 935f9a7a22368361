#pragma once
/// \file io/closed_form_scenario.hpp
/// Closed-form scenario files (docs/scenario_format.md): a desired path of the swinging unit, the
/// pendulum parameters, a time grid, and optionally open-loop runs of a position-controlled
/// double-pendulum plant fed by the closed forms.

#include <string>
#include <vector>

#include "underact/studies/pendulum.hpp"

namespace underact::io {

/// A `closed_form:` scenario.
struct ClosedFormScenario {
  std::string name;
  std::string file;
  double m_su = 5.0;                             ///< swinging unit mass, kg
  double m_cc = 0.5;                             ///< cable connector mass, kg (double pendulum)
  double g = 9.81;                               ///< m/s^2
  double t_start = 0.0, t_end = 0.0, dt = 0.01;  ///< output grid, s
  /// Path variants: the path is read once per shape (`moves` and `rest_to_rest` entries
  /// without their own shape take it); a single unnamed variant when `shapes` is absent.
  std::vector<std::string> shapes;
  std::vector<PathTrajectories> paths;
  /// Open-loop plant runs (`open_loop:` present).
  bool open_loop = false;
  double plant_m_cu = 1.0;  ///< climber mass of the plant, kg (prescribed: only conditioning)
  double plant_m_cc = 0.5;  ///< connector mass of the plant, kg
  int substeps = 10;        ///< RK4 steps per output period
  std::vector<PendulumModel> feedforward{PendulumModel::Single, PendulumModel::Double};
};

/// Loads a closed-form scenario; throws underact::Error naming file, line and field.
ClosedFormScenario load_closed_form_scenario(const std::string& path);
/// The same from the text of a file named `source`.
ClosedFormScenario load_closed_form_scenario_text(const std::string& text,
                                                  const std::string& source);

}  // namespace underact::io
