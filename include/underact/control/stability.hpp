#pragma once
/// \file control/stability.hpp
/// Stability of the sampled closed loop (not in the paper, whose gains were tuned "by trial
/// and error"): the map from one sampling instant to the next, x_k -> x_{k+1} with
/// x = [plant positions and velocities on the constraint manifold, controller memory], is
/// linearised about a resting reference by central differences and its eigenvalues computed.

#include <limits>
#include <string>
#include <vector>

#include "underact/control/inverse_dynamics.hpp"
#include "underact/dynamics/simulator.hpp"

namespace underact {

/// One coordinate's share of a mode.
struct ModeComponent {
  std::string coordinate;
  double magnitude;  ///< relative to the largest component (1)
  double phase_deg;  ///< relative to the largest component
};

struct StabilityResult {
  Eigen::VectorXcd eigenvalues;  ///< of the sampled closed-loop map (dimensionless)
  double spectral_radius = 0.0;  ///< max |eigenvalue|; < 1: asymptotically stable
  int dominant = 0;              ///< index of the eigenvalue of largest modulus
  /// Growth rate ln|mu| / dt (1/s) and frequency arg(mu) / dt (rad/s) of the dominant mode.
  double growth_rate = 0.0, frequency = 0.0;
  /// The dominant mode's plant positions, coordinates sorted by magnitude.
  std::vector<ModeComponent> dominant_mode;
  int state_dimension = 0;
  /// When the controller's memory does not depend on the measurement (scheduled gains: the
  /// desired motion is the feedforward's), the map is block triangular and the memory's block
  /// is the feedforward's own recursion, which no disturbance of the plant or noise reaches: its
  /// radius is reported here, and the figures above are those of the rest of the loop
  /// (docs/control.md, "Gains scheduled with the configuration"). NaN when coupled.
  double feedforward_radius = std::numeric_limits<double>::quiet_NaN();
};

/// Linearises about the reference: the controller (already constructed for a task whose
/// outputs are constant) is initialised at t0, the plant rests at the controller's desired
/// configuration, the input is the controller's. `step` is the central-difference step
/// (m, m/s).
StabilityResult analyse_stability(InverseDynamicsSolver& controller, Simulator& plant, double dt,
                                  double t0, double step = 1e-6);

struct SampledLoop;

/// The eigenvalues and the dominant mode of a linearised sampled loop (sampled_loop.hpp), with
/// `delay` samples of input delay.
StabilityResult stability_of(const SampledLoop& loop, const Model& model, int delay = 0);

/// A short description of a mode: the two or three coordinates it moves most, e.g.
/// "z3 (1.00), z4 (1.00, 180 deg)".
std::string describe_mode(const std::vector<ModeComponent>& mode, int count = 3);

/// A mode's shape as components named `names` (one per entry of `shape`), relative to its
/// largest component, sorted by magnitude, largest first.
std::vector<ModeComponent> mode_components(const Eigen::VectorXcd& shape,
                                           const std::vector<std::string>& names);

}  // namespace underact
