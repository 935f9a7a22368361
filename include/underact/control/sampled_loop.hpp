#pragma once
/// \file control/sampled_loop.hpp
/// The sampled closed loop (controller step, zero-order hold, plant over one period) linearised
/// about a resting reference, in two parts so that other gains need only the controller's part
/// again: the plant over one period in tangent coordinates, and the controller step as a map
/// from its measurement and memory to its inputs and next memory (docs/control.md, "Stability"
/// and "Gain design").

#include <Eigen/Core>

#include "underact/control/inverse_dynamics.hpp"
#include "underact/dynamics/simulator.hpp"

namespace underact {

/// The linearised parts of the sampled loop about a rest at q_ref with inputs u_ref.
/// Tangent coordinates: q = q_ref + N eta, q' = N zeta, N an orthonormal basis of ker Phi_q.
struct SampledLoop {
  double dt = 0.0;                      ///< sampling period, s
  int n = 0, d = 0, memory = 0, l = 0;  ///< coordinates, n - m, controller memory, inputs
  /// Of the controller's memory, the last `integral` values are the integral action's
  /// integrated output errors (ControllerState::integral), the others the discretisation's.
  int integral = 0;
  Eigen::MatrixXd N;  ///< n x d
  Eigen::VectorXd q_ref, u_ref, mem_ref;
  /// Plant over one period: [eta; zeta]+ = Px [eta; zeta] + Pu du (2d x 2d, 2d x l).
  Eigen::MatrixXd Px, Pu;
  /// Controller step: [du; dmem+] = Cq dq_meas + Cv dv_meas + Cm dmem, the measurements in
  /// descriptor coordinates (n each); rows l + memory.
  Eigen::MatrixXd Cq, Cv, Cm;

  /// Size of the loop's state with `delay` samples of input delay: 2d + memory + delay l.
  int state_size(int delay = 0) const { return 2 * d + memory + delay * l; }
  /// The closed-loop map x_k -> x_{k+1}, x = [eta, zeta, memory, the inputs still to be applied
  /// (delay of them, oldest first)]: the controller measures the plant's state exactly.
  Eigen::MatrixXd map(int delay = 0) const;
  /// How measurement noise [n_q; n_v] (2n) enters the state: x_{k+1} = map x_k + noise_input n_k.
  Eigen::MatrixXd noise_input(int delay = 0) const;
  /// The inputs computed at step k: du_k = input_of_state x_k + input_of_noise n_k.
  Eigen::MatrixXd input_of_state(int delay = 0) const;
  Eigen::MatrixXd input_of_noise() const;
};

/// The controller's memory as the loop sees it: the discretisation's, then the integral
/// action's integrated errors.
Eigen::VectorXd loop_memory(const ControllerState& state);

/// How the controller's part is linearised: from its Newton matrix and the residual's
/// derivatives (one factorisation), or by central differences of whole steps (2 (2n + memory)
/// Newton solves; the reference of the test).
enum class LinearisationMethod { Analytic, Differences };

/// Linearises the loop about the controller's reference by central differences (step `eps`,
/// m and m/s): the controller (constructed for a task whose outputs are constant) is
/// initialised at t0; the plant rests at its desired configuration under its inputs.
/// Restores the controller's reference before returning; throws underact::Error (field
/// "stability" or "plant") when a step fails.
SampledLoop linearise_sampled_loop(InverseDynamicsSolver& controller, Simulator& plant, double dt,
                                   double t0, double eps = 1e-6,
                                   LinearisationMethod how = LinearisationMethod::Analytic);

/// How the plant's part is differenced: central differences (2 (2d + l) periods of the plant,
/// error O(eps^2)), or forward differences (2d + l + 1 periods, error O(eps): what a design,
/// not an eigenvalue to 1e-8, needs).
enum class PlantDifferences { Central, Forward };

/// The plant's part of `loop` (Px, Pu) about the state (loop.q_ref, v_ref) at t under
/// loop.u_ref, over loop.dt, in the tangent coordinates loop.N (loop.d of them; q from q_ref +
/// N eta projected onto the manifold, q' = v_ref + N zeta), by differences of step eps.
/// Returns the status of the first integration that failed (Ok when none did).
Status linearise_plant(Simulator& plant, SampledLoop& loop, const VecIn& v_ref, double t,
                       double eps, PlantDifferences how = PlantDifferences::Central);

/// The controller's part again, for another controller of the same model and task (other gains,
/// with or without integral action) about the same reference; the plant's part of `loop` is
/// kept.
void relinearise_controller(SampledLoop& loop, InverseDynamicsSolver& controller, double t0,
                            LinearisationMethod how = LinearisationMethod::Analytic,
                            double eps = 1e-6);

/// The controller's linearisation at its last step, from its Newton matrix and the residual's
/// derivatives (InverseDynamicsSolver::input_derivatives): [du; dmem+] = Cq dq + Cv dv + Cm dmem
/// (rows l + memory, the memory as loop_memory orders it: with integral action its integrated
/// errors iota+ = iota + h (p - A_h q) last, the bounds inactive). It equals the differences of
/// whole steps to their accuracy (test SampledLoop.AnalyticEqualsDifferences). It evaluates the
/// Newton matrix in the controller's workspace; the controller's state is left as it is.
void controller_linearisation(InverseDynamicsSolver& controller, Eigen::MatrixXd& Cq,
                              Eigen::MatrixXd& Cv, Eigen::MatrixXd& Cm);

}  // namespace underact
