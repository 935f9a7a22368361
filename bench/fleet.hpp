#pragma once
// A fleet of K planar ACROBOTER units side by side on one ceiling rail (the scaling study of
// the benchmarks): unit k is the Section 6 model of examples/acroboter_planar.yaml shifted by
// 2 k m along the rail, with its own payload mass and its own task, so n = 7K, l = 4K, m = K.
// The units do not interact; the Newton matrix is block-structured, which sparse LU exploits.
#include <sstream>
#include <string>

namespace underact::fleet {

/// Scenario YAML (model, task, controller) for K units; `formulation` is partitioned or full,
/// `linear_solver` dense or sparse.
inline std::string scenario_yaml(int K, const std::string& formulation = "full",
                                 const std::string& linear_solver = "dense") {
  std::ostringstream y;
  y << "name: fleet_" << K << "\ndimension: 2\ngravity: 9.81\n"
    << "parameters: {m_CU: 1.0, m_CC: 0.5, L34: 0.5}\nelements:\n";
  auto X = [](int k) { return 2.0 * k; };                        // m, rail position of unit k
  auto payload = [](int k) { return 5.0 + 0.5 * (k % 4); };      // kg
  auto amplitude = [](int k) { return 0.25 + 0.05 * (k % 3); };  // m
  for (int k = 0; k < K; ++k) {
    const std::string s = "_" + std::to_string(k);
    y << "  - {kind: carriage, name: CU" << s << ", coordinate: x1" << s
      << ", mass: m_CU, origin: [" << X(k) << ", 0], direction: [1, 0]}\n"
      << "  - {kind: force, name: F_L" << s << ", coordinate: x1" << s << "}\n"
      << "  - {kind: point, name: P2" << s << ", coordinates: [x2" << s << ", z2" << s
      << "], mass: m_CC}\n"
      << "  - {kind: point, name: P3" << s << ", coordinates: [x3" << s << ", z3" << s << "]}\n"
      << "  - {kind: point, name: P4" << s << ", coordinates: [x4" << s << ", z4" << s << "]}\n"
      << "  - {kind: rigid_body_2d, name: SU" << s << ", points: [P3" << s << ", P4" << s
      << "], mass: " << payload(k) << ", length: L34, cg: [L34/2, 0], inertia: " << payload(k)
      << "*L34^2/12, constraint: L34" << s << "}\n"
      << "  - {kind: cable, name: F1" << s << ", points: [CU" << s << ", P2" << s << "]}\n"
      << "  - {kind: cable, name: F2" << s << ", points: [P2" << s << ", P3" << s << "]}\n"
      << "  - {kind: cable, name: F3" << s << ", points: [P2" << s << ", P4" << s << "]}\n";
  }
  y << "outputs:\n";
  for (int k = 0; k < K; ++k) {
    const std::string s = "_" + std::to_string(k);
    y << "  x" << s << ": (x3" << s << " + x4" << s << ")/2 - " << X(k) << "\n"
      << "  z" << s << ": (z3" << s << " + z4" << s << ")/2\n"
      << "  h_cc" << s << ": z2" << s << " - (z3" << s << " + z4" << s << ")/2\n"
      << "  tilt" << s << ": z3" << s << " - z4" << s << "\n";
  }
  y << "initial:\n  positions:\n";
  for (int k = 0; k < K; ++k) {
    const std::string s = "_" + std::to_string(k);
    y << "    x1" << s << ": 0\n    x2" << s << ": " << X(k) << "\n    z2" << s << ": -1\n    x3"
      << s << ": " << X(k) << " - L34/2\n    z3" << s << ": -1.5\n    x4" << s << ": " << X(k)
      << " + L34/2\n    z4" << s << ": -1.5\n";
  }
  y << "task:\n  outputs:\n";
  for (int k = 0; k < K; ++k) {
    const std::string s = "_" + std::to_string(k);
    y << "    x" << s << ": {kind: atan_step, amplitude: " << amplitude(k)
      << ", rate: 2.5, centre: 6}\n"
      << "    z" << s << ": {kind: ramp, value: -1.5, slope: 0.02}\n"
      << "    h_cc" << s << ": 0.5\n    tilt" << s << ": 0\n";
  }
  y << "  controlled:\n";
  for (int k = 0; k < K; ++k) {
    const std::string s = "_" + std::to_string(k);
    y << "    z2" << s << ": z" << s << " + h_cc" << s << "\n"
      << "    x3" << s << ": x" << s << " + " << X(k) << " - L34/2\n"
      << "    z3" << s << ": z" << s << " + tilt" << s << "/2\n"
      << "    z4" << s << ": z" << s << " - tilt" << s << "/2\n";
  }
  // Gains: the default Section 6 gains per unit, K_tilde (52) block-diagonal.
  y << "controller:\n  formulation: " << formulation << "\n  dt: 0.01\n  gains:\n"
    << "    configuration: initial\n    P: [";
  for (int k = 0; k < K; ++k) y << (k ? ", " : "") << "0.25, 10, 10, 10";
  y << "]\n    D: [";
  for (int k = 0; k < K; ++k) y << (k ? ", " : "") << "0.2, 1, 0.3, 0.3";
  y << "]\n    K_tilde:\n";
  const int block[4][7] = {{120, -30, 0, 5, 0, 5, 0},
                           {0, 0, 20, 0, 0, 0, 0},
                           {0, 0, 0, 0, 10, 0, 0},
                           {0, 0, 0, 0, 0, 0, 10}};
  for (int k = 0; k < K; ++k)
    for (int r = 0; r < 4; ++r) {
      y << "      - [";
      for (int c = 0; c < 7 * K; ++c) {
        const int j = c - 7 * k;
        y << (c ? ", " : "") << (j >= 0 && j < 7 ? block[r][j] : 0);
      }
      y << "]\n";
    }
  y << "  newton: {linear_solver: " << linear_solver << "}\n";
  return y.str();
}

}  // namespace underact::fleet
