#include "underact/control/closed_loop.hpp"

#include <chrono>
#include <cmath>

#include "underact/core/error.hpp"

namespace underact {

void ClosedLoopSettings::validate() const {
  if (!(divergence_limit > 0.0) || !std::isfinite(divergence_limit))
    throw Error("must be positive and finite", "divergence_limit");
  if (!std::isfinite(t_end)) throw Error("must be finite", "t_end");
  if (!(position_noise >= 0.0) || !std::isfinite(position_noise))
    throw Error("a standard deviation must be finite and not negative", "position_noise");
  if (!(velocity_noise >= 0.0) || !std::isfinite(velocity_noise))
    throw Error("a standard deviation must be finite and not negative", "velocity_noise");
  if (!(max_steps >= 0.0) || !(max_steps <= 1e15)) throw Error("must be in [0, 1e15]", "max_steps");
  if (delay_samples != 0 && delay_samples != 1)
    throw Error("must be 0 or 1 (got " + std::to_string(delay_samples) + ")", "delay_samples");
}

ClosedLoop::ClosedLoop(InverseDynamicsSolver& ctrl, Plant& plant, const Task& task, double dt,
                       const ClosedLoopSettings& s)
    : ctrl_(ctrl), plant_(plant), task_(task), dt_(dt), s_(s), rng_(s.seed) {
  s.validate();
  const Model& model = plant.model();
  phi_.resize(model.m());
  h_.resize(model.output_count());
  p_.resize(model.output_count());
  qm_.resize(model.n());
  vm_.resize(model.n());
  u_applied_.resize(model.l());
  u_prev_.resize(model.l());
}

void start_closed_loop(InverseDynamicsSolver& ctrl, Plant& plant, double t0, const VecIn& offset) {
  ctrl.initialise(t0);
  plant.reset(ctrl.q_desired() + offset, ctrl.v_desired(), t0, true);
}

ClosedLoopOutcome run_closed_loop(InverseDynamicsSolver& ctrl, Plant& plant, const Task& task,
                                  double dt, const ClosedLoopSettings& s,
                                  const std::function<void(const ClosedLoopSample&)>& sink) {
  return ClosedLoop(ctrl, plant, task, dt, s).run(sink);
}

ClosedLoopOutcome ClosedLoop::run(const std::function<void(const ClosedLoopSample&)>& sink) {
  InverseDynamicsSolver& ctrl = ctrl_;
  Plant& plant = plant_;
  const Task& task = task_;
  const double dt = dt_;
  const ClosedLoopSettings& s = s_;
  const Model& model = plant.model();
  const int n = model.n();
  Eigen::VectorXd &phi = phi_, &h = h_, &p = p_, &qm = qm_, &vm = vm_;
  Eigen::VectorXd &u_applied = u_applied_, &u_prev = u_prev_;
  u_applied = ctrl.u();
  u_prev = ctrl.u();
  std::mt19937& rng = rng_;
  std::normal_distribution<double> gauss(0.0, 1.0);
  ClosedLoopOutcome out;
  int iterations = 0;
  double step_us = 0.0;
  Status status = ctrl.report().status;
  auto emit = [&]() {
    model.phi(plant.q(), plant.t(), phi);
    model.output_values(plant.q(), h);
    if (ctrl.governor())
      ctrl.desired_outputs(p);  // along the governed path, at the controller's time (the plant's)
    else
      task.desired_outputs(plant.t(), 0, p);
    sink({plant.t(), plant.q(), plant.v(), ctrl.q_desired(), ctrl.v_desired(), u_applied,
          ctrl.lambda(), phi, h, p, iterations, status, step_us});
  };
  auto fail = [&](Status st, const std::string& why) {
    out.status = st;
    out.reason = why;
    out.t = plant.t();
    return out;
  };
  if (status == Status::SlackCable) {
    emit();
    return fail(status, describe_failure(ctrl, status));
  }
  const double span = (s.t_end - plant.t()) / dt;  // sampling periods to go
  if (!(span <= s.max_steps)) {
    emit();
    return fail(Status::LimitExceeded,
                "the run would take " + number_text(span) +
                    " sampling periods, more than max_steps = " + number_text(s.max_steps));
  }
  emit();
  const long steps = std::lround(span);
  const double t_start = plant.t();  // the grid: t_k = t_start + k dt, no rounded sums
  for (long k = 0; k < steps; ++k) {
    const Status ps = plant.advance_to(u_applied, t_start + static_cast<double>(k + 1) * dt);
    if (ps != Status::Ok) {
      emit();
      return fail(ps, std::string("plant integration failed (") + name_of(ps) +
                          ") at t = " + number_text(plant.t()) + " s");
    }
    qm = plant.q();
    vm = plant.v();
    if (s.position_noise > 0.0)
      for (int i = 0; i < n; ++i) qm[i] += s.position_noise * gauss(rng);
    if (s.velocity_noise > 0.0)
      for (int i = 0; i < n; ++i) vm[i] += s.velocity_noise * gauss(rng);
    const auto t0 = std::chrono::steady_clock::now();
    status = ctrl.step(qm, vm);
    step_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    iterations = ctrl.report().iterations;
    ++out.steps;
    if (s.delay_samples == 1) {
      u_applied = u_prev;
      u_prev = ctrl.u();
    } else {
      u_applied = ctrl.u();
    }
    emit();
    if (status != Status::Ok) return fail(status, describe_failure(ctrl, status));
    const double err = (plant.q() - ctrl.q_desired()).cwiseAbs().maxCoeff();
    if (!(err <= s.divergence_limit))
      return fail(Status::Diverged, "diverged at t = " + number_text(plant.t()) +
                                        " s: max |q - q^d| = " + number_text(err) +
                                        " m exceeds the limit " + number_text(s.divergence_limit) +
                                        " m");
  }
  out.t = plant.t();
  return out;
}

}  // namespace underact
