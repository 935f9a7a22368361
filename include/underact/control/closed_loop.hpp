#pragma once
/// \file control/closed_loop.hpp
/// Controller (sampling period dt, zero-order hold) and plant (any Plant: the library's forward
/// simulator, whose model may differ from the controller's, or another) side by side; the
/// measured q, q' enter the PD compensator of (33).

#include <functional>
#include <random>
#include <string>

#include "underact/control/inverse_dynamics.hpp"
#include "underact/dynamics/simulator.hpp"

namespace underact {

/// Settings of a closed-loop run.
struct ClosedLoopSettings {
  double t_end = 12.0;            ///< s (the run starts at the controller's t)
  double divergence_limit = 0.5;  ///< m: stop once max |q - q^d| exceeds it (Status::Diverged)
  double position_noise = 0.0;    ///< std. deviation of additive measurement noise on q, m
  double velocity_noise = 0.0;    ///< on q', m/s
  unsigned seed = 1;              ///< noise generator seed
  int delay_samples = 0;          ///< 0, or 1: the input computed at t_k is applied at t_{k+1}
  /// Most sampling periods a run may take; a longer one stops before its first step with
  /// Status::LimitExceeded.
  double max_steps = 1e9;
  void validate() const;
};

/// One sampling instant, passed to the run's sink.
struct ClosedLoopSample {
  double t;
  const Eigen::VectorXd& q;       ///< plant positions (n)
  const Eigen::VectorXd& v;       ///< plant velocities (n)
  const Eigen::VectorXd& qd;      ///< controller's desired positions (n)
  const Eigen::VectorXd& vd;      ///< controller's desired velocities (n)
  const Eigen::VectorXd& u;       ///< input applied from t on (l)
  const Eigen::VectorXd& lambda;  ///< controller's multipliers (m)
  const Eigen::VectorXd& phi;     ///< plant constraint violation (m)
  const Eigen::VectorXd& h;       ///< plant servo outputs (outputs)
  const Eigen::VectorXd& p;       ///< desired servo outputs (outputs)
  int iterations;                 ///< Newton iterations of the controller step at t
  Status status;
  double step_time_us;  ///< wall time of the controller step at t, microseconds
};

/// Outcome of a run.
struct ClosedLoopOutcome {
  Status status = Status::Ok;
  double t = 0.0;      ///< time reached
  int steps = 0;       ///< controller steps taken
  std::string reason;  ///< empty when ok
};

/// Controller and plant side by side, with the workspace of the loop sized at construction
/// (the controller and the plant must outlive it; the task is copied).
class ClosedLoop {
 public:
  ClosedLoop(InverseDynamicsSolver& controller, Plant& plant, const Task& task, double dt,
             const ClosedLoopSettings& settings);
  /// Runs from the controller's current time (call initialise() and plant.reset() first) to
  /// settings.t_end, calling `sink` at every sampling instant (including the first). Stops at
  /// the first failure with a reason naming what and when. Allocates nothing unless it fails
  /// (the reason's text).
  ClosedLoopOutcome run(const std::function<void(const ClosedLoopSample&)>& sink);

 private:
  InverseDynamicsSolver& ctrl_;
  Plant& plant_;
  const Task task_;
  double dt_;
  ClosedLoopSettings s_;
  Eigen::VectorXd phi_, h_, p_, qm_, vm_, u_applied_, u_prev_;
  std::mt19937 rng_;
};

/// The start of a run at t0: the controller initialised there, the plant at its desired state
/// with the positions moved by `offset` (n, m) and then onto the plant's own constraints.
void start_closed_loop(InverseDynamicsSolver& controller, Plant& plant, double t0,
                       const VecIn& offset);

/// ClosedLoop(controller, plant, task, dt, settings).run(sink).
ClosedLoopOutcome run_closed_loop(InverseDynamicsSolver& controller, Plant& plant, const Task& task,
                                  double dt, const ClosedLoopSettings& settings,
                                  const std::function<void(const ClosedLoopSample&)>& sink);

}  // namespace underact
