#include "underact/control/sampled_loop.hpp"

#include <Eigen/LU>

#include "underact/core/error.hpp"
#include "underact/dynamics/analysis.hpp"

namespace underact {
namespace {

// Full Newton while linearising: a simplified Newton step leaves an error of
// O(reuse_contraction * step_tolerance) that central differences would see as signal. The
// caller's settings come back however the function leaves.
struct FullNewton {
  explicit FullNewton(InverseDynamicsSolver& c) : c_(c), saved_(c.newton_settings()) {
    NewtonSettings full = saved_;
    full.reuse_jacobian = false;
    c_.set_newton_settings(full);
  }
  ~FullNewton() { c_.set_newton_settings(saved_); }
  InverseDynamicsSolver& c_;
  NewtonSettings saved_;
};

}  // namespace

Eigen::VectorXd loop_memory(const ControllerState& s) {
  Eigen::VectorXd m(s.memory.size() + s.integral.size());
  m << s.memory, s.integral;
  return m;
}

Eigen::MatrixXd SampledLoop::map(int delay) const {
  const int D = state_size(delay), s = 2 * d + memory;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(D, D);
  // the controller's map from the state [eta, zeta, memory]
  Eigen::MatrixXd C(l + memory, s);
  C << Cq * N, Cv * N, Cm;
  A.topLeftCorner(2 * d, 2 * d) = Px;
  A.block(2 * d, 0, memory, s) = C.bottomRows(memory);
  if (delay == 0) {
    A.topLeftCorner(2 * d, s) += Pu * C.topRows(l);
  } else {
    A.block(0, s, 2 * d, l) = Pu;  // the oldest input still to be applied
    for (int k = 1; k < delay; ++k) A.block(s + (k - 1) * l, s + k * l, l, l).setIdentity();
    A.block(s + (delay - 1) * l, 0, l, s) = C.topRows(l);  // the newest
  }
  return A;
}

Eigen::MatrixXd SampledLoop::noise_input(int delay) const {
  const int s = 2 * d + memory;
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(state_size(delay), 2 * n);
  Eigen::MatrixXd Cn(l + memory, 2 * n);
  Cn << Cq, Cv;
  G.middleRows(2 * d, memory) = Cn.bottomRows(memory);
  if (delay == 0)
    G.topRows(2 * d) = Pu * Cn.topRows(l);
  else
    G.middleRows(s + (delay - 1) * l, l) = Cn.topRows(l);
  return G;
}

Eigen::MatrixXd SampledLoop::input_of_state(int delay) const {
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(l, state_size(delay));
  E.leftCols(2 * d + memory) << Cq.topRows(l) * N, Cv.topRows(l) * N, Cm.topRows(l);
  return E;
}

Eigen::MatrixXd SampledLoop::input_of_noise() const {
  Eigen::MatrixXd E(l, 2 * n);
  E << Cq.topRows(l), Cv.topRows(l);
  return E;
}

Status linearise_plant(Simulator& plant, SampledLoop& L, const VecIn& v_ref, double t, double eps,
                       PlantDifferences how) {
  const int d = L.d;
  Status failed = Status::Ok;
  // the plant over one period from (eta, zeta) under u_ref + du, positions projected onto the
  // manifold first (exact to first order)
  auto plant_map = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& du) {
    plant.reset(L.q_ref + L.N * x.head(d), v_ref + L.N * x.tail(d), t, true);
    if (const Status ps = plant.advance(L.u_ref + du, L.dt);
        ps != Status::Ok && failed == Status::Ok)
      failed = ps;
    Eigen::VectorXd out(2 * d);
    out << L.N.transpose() * (plant.q() - L.q_ref), L.N.transpose() * (plant.v() - v_ref);
    return out;
  };
  L.Px.resize(2 * d, 2 * d);
  L.Pu.resize(2 * d, L.l);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * d), du = Eigen::VectorXd::Zero(L.l);
  const bool central = how == PlantDifferences::Central;
  const Eigen::VectorXd f0 = central ? Eigen::VectorXd() : plant_map(x, du);
  // the difference quotient of the map in one direction, `v` moved by eps there
  auto quotient = [&](double& v) -> Eigen::VectorXd {
    v = eps;
    const Eigen::VectorXd fp = plant_map(x, du);
    if (!central) {
      v = 0.0;
      return (fp - f0) / eps;
    }
    v = -eps;
    const Eigen::VectorXd fm = plant_map(x, du);
    v = 0.0;
    return (fp - fm) / (2 * eps);
  };
  for (int j = 0; j < 2 * d; ++j) L.Px.col(j) = quotient(x[j]);
  // inputs are of order 10 N: a step of eps N resolves them as well as eps m does positions
  for (int k = 0; k < L.l; ++k) L.Pu.col(k) = quotient(du[k]);
  return failed;
}

SampledLoop linearise_sampled_loop(InverseDynamicsSolver& ctrl, Simulator& plant, double dt,
                                   double t0, double eps, LinearisationMethod how) {
  const Model& model = plant.model();
  SampledLoop L;
  L.dt = dt;
  L.n = model.n();
  L.l = model.l();
  const int m = model.m();
  {
    FullNewton full(ctrl);
    ctrl.initialise(t0);
  }
  L.q_ref = ctrl.q_desired();
  L.u_ref = ctrl.u();
  L.mem_ref = loop_memory(ctrl.state());
  L.memory = static_cast<int>(L.mem_ref.size());
  L.integral = static_cast<int>(ctrl.state().integral.size());
  L.N = tangent_basis(model, L.q_ref, t0);
  L.d = L.n - m;
  if (const Status ps = linearise_plant(plant, L, Eigen::VectorXd::Zero(L.n), t0, eps);
      ps != Status::Ok)
    throw Error(std::string("the plant's integration failed (") + name_of(ps) +
                    ") while linearising the closed loop: check the plant's settings",
                "plant");
  plant.reset(L.q_ref, Eigen::VectorXd::Zero(L.n), t0, false);
  relinearise_controller(L, ctrl, t0, how, eps);
  return L;
}

void relinearise_controller(SampledLoop& L, InverseDynamicsSolver& ctrl, double t0,
                            LinearisationMethod how, double eps) {
  FullNewton full(ctrl);
  ctrl.initialise(t0);
  if ((ctrl.q_desired() - L.q_ref).cwiseAbs().maxCoeff() > 1e-9 ||
      ctrl.memory().size() != L.memory - L.integral)
    throw Error("the controller rests elsewhere than the loop it is to be part of", "stability");
  // the integral action's states, if any, are this controller's (other gains may have none)
  L.mem_ref = loop_memory(ctrl.state());
  L.memory = static_cast<int>(L.mem_ref.size());
  L.integral = static_cast<int>(ctrl.state().integral.size());
  // the state at the reference: every step below starts from it (with its memory moved)
  const ControllerState reference = ctrl.state();
  if (how == LinearisationMethod::Analytic) {
    // the step at the reference, then its linearisation there
    const Status s = ctrl.step(L.q_ref, Eigen::VectorXd::Zero(L.n));
    if (s != Status::Ok && s != Status::SlackCable)
      throw Error(
          std::string("the controller step failed (") + name_of(s) + ") at the resting reference",
          "stability");
    controller_linearisation(ctrl, L.Cq, L.Cv, L.Cm);
    ctrl.restore(reference);
    return;
  }
  const int n = L.n, rows = L.l + L.memory;
  // one controller step from the reference with the measurement and memory perturbed
  ControllerState moved = reference;
  auto step = [&](const Eigen::VectorXd& dq, const Eigen::VectorXd& dv,
                  const Eigen::VectorXd& dmem) {
    const Eigen::VectorXd mem = L.mem_ref + dmem;
    moved.memory = mem.head(moved.memory.size());
    moved.integral = mem.tail(moved.integral.size());
    ctrl.restore(moved);
    const Status s = ctrl.step(L.q_ref + dq, dv);
    if (s != Status::Ok && s != Status::SlackCable)
      throw Error(std::string("the controller step failed (") + name_of(s) +
                      ") while linearising the closed loop about the resting reference",
                  "stability");
    Eigen::VectorXd out(rows);
    out << ctrl.u() - L.u_ref, loop_memory(ctrl.state()) - L.mem_ref;
    return out;
  };
  Eigen::VectorXd zq = Eigen::VectorXd::Zero(n), zv = zq, zm = Eigen::VectorXd::Zero(L.memory);
  L.Cq.resize(rows, n);
  L.Cv.resize(rows, n);
  L.Cm.resize(rows, L.memory);
  for (int j = 0; j < n; ++j) {
    zq[j] = eps;
    const Eigen::VectorXd fp = step(zq, zv, zm);
    zq[j] = -eps;
    L.Cq.col(j) = (fp - step(zq, zv, zm)) / (2 * eps);
    zq[j] = 0.0;
    zv[j] = eps;
    const Eigen::VectorXd gp = step(zq, zv, zm);
    zv[j] = -eps;
    L.Cv.col(j) = (gp - step(zq, zv, zm)) / (2 * eps);
    zv[j] = 0.0;
  }
  for (int j = 0; j < L.memory; ++j) {
    zm[j] = eps;
    const Eigen::VectorXd fp = step(zq, zv, zm);
    zm[j] = -eps;
    L.Cm.col(j) = (fp - step(zq, zv, zm)) / (2 * eps);
    zm[j] = 0.0;
  }
  ctrl.restore(reference);
}

void controller_linearisation(InverseDynamicsSolver& ctrl, Eigen::MatrixXd& Cq, Eigen::MatrixXd& Cv,
                              Eigen::MatrixXd& Cm) {
  const int N = ctrl.unknowns(), n = ctrl.model().n(), l = ctrl.model().l();
  const int mem = static_cast<int>(ctrl.memory().size());
  Eigen::MatrixXd J(N, N), F(N, 2 * n + mem);
  ctrl.jacobian(ctrl.z(), J);
  ctrl.input_derivatives(F.leftCols(n), F.middleCols(n, n), F.rightCols(mem));
  const Eigen::MatrixXd dz = -J.fullPivLu().solve(F);  // N x (2n + mem)
  // the inputs and the newest memory block from z; the older blocks are the previous memory's
  // shifted down by one (the discretisation's k > 1)
  const int block = ctrl.memory_block();
  Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(l + mem, 2 * n + mem);
  rows.topRows(l) = dz.middleRows(ctrl.input_offset(), l);
  // the structure at the step's time (along the path, the instant's own)
  Eigen::MatrixXd A, B, K_I;
  ctrl.gains().structure_at(ctrl.t(), A, B, K_I);
  if (ctrl.gains().scheduled()) {
    // u = w + A (q^d - q) + B (q'^d - q'): q^d, q'^d through z, q, q' measured
    Eigen::MatrixXd Sq(n, N), Sv(n, N);
    ctrl.desired_selection(Sq, Sv);
    rows.topRows(l) += (A * Sq + B * Sv) * dz;
    rows.block(0, 0, l, n) -= A;
    rows.block(0, n, l, n) -= B;
  }
  rows.middleRows(l, block) = dz.middleRows(ctrl.memory_offset(), block);
  for (int i = 0; i < mem - block; ++i) rows(l + block + i, 2 * n + i) = 1.0;
  const int ni = static_cast<int>(ctrl.state().integral.size());
  Cq.resize(l + mem + ni, n);
  Cv.resize(l + mem + ni, n);
  Cm.resize(l + mem + ni, mem + ni);
  Cq.topRows(l + mem) = rows.leftCols(n);
  Cv.topRows(l + mem) = rows.middleCols(n, n);
  Cm.topLeftCorner(l + mem, mem) = rows.rightCols(mem);
  Cm.topRightCorner(l + mem, ni).setZero();
  if (ni == 0) return;
  // iota+ = iota + h (p - A_h q): its rows; u += K_I iota+ (the bounds inactive at the reference)
  const Eigen::MatrixXd diota_dq = -ctrl.dt() * ctrl.model().output_matrix();
  Cq.bottomRows(ni) = diota_dq;
  Cv.bottomRows(ni).setZero();
  Cm.bottomLeftCorner(ni, mem).setZero();
  Cm.bottomRightCorner(ni, ni).setIdentity();
  Cq.topRows(l) += K_I * diota_dq;
  Cm.block(0, mem, l, ni) = K_I;
}

}  // namespace underact
