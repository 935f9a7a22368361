#include "underact/control/task.hpp"

#include <Eigen/QR>
#include <algorithm>

#include "underact/core/error.hpp"

namespace underact {

std::vector<int> Task::uncontrolled(int n) const {
  std::vector<int> u;
  for (int i = 0; i < n; ++i)
    if (std::find(controlled.begin(), controlled.end(), i) == controlled.end()) u.push_back(i);
  return u;
}

void Task::desired_outputs(double t, int k, Eigen::VectorXd& out) const {
  for (size_t i = 0; i < outputs.size(); ++i)
    out[static_cast<Eigen::Index>(i)] = outputs[i]->derivative(t, k);
}

namespace {
// p (and p', p'') from one expansion of each output
template <class Expansion>
void outputs_of(const Task& task, const Expansion& expansion, Eigen::VectorXd& p,
                Eigen::VectorXd* pd, Eigen::VectorXd* pdd) {
  for (size_t i = 0; i < task.outputs.size(); ++i) {
    const Taylor e = expansion(*task.outputs[i]);
    const auto k = static_cast<Eigen::Index>(i);
    p[k] = e.derivative(0);
    if (pd) (*pd)[k] = e.derivative(1);
    if (pdd) (*pdd)[k] = e.derivative(2);
  }
}
}  // namespace

void Task::desired_outputs(double t, Eigen::VectorXd& p, Eigen::VectorXd* pd,
                           Eigen::VectorXd* pdd) const {
  outputs_of(
      *this, [t](const Trajectory& o) { return o.expand(t); }, p, pd, pdd);
}

void Task::controlled_coordinates(double t, int k, Eigen::VectorXd& out) const {
  out.setZero();
  for (size_t j = 0; j < outputs.size(); ++j) {
    const double pj = outputs[j]->derivative(t, k);
    for (Eigen::Index i = 0; i < out.size(); ++i) out[i] += C(i, static_cast<Eigen::Index>(j)) * pj;
  }
  if (k == 0) out += c0;
}

void Task::desired_outputs_along(const Taylor& s, Eigen::VectorXd& p, Eigen::VectorXd* pd,
                                 Eigen::VectorXd* pdd) const {
  outputs_of(
      *this, [&s](const Trajectory& o) { return o.along(s); }, p, pd, pdd);
}

namespace {
// q_c^d = C p + c0 and its first two derivatives from one expansion of each output
template <class Expansion>
void controlled_state_of(const Task& task, const Expansion& expansion, Eigen::VectorXd& q,
                         Eigen::VectorXd& v, Eigen::VectorXd& a, Eigen::VectorXd* p_out) {
  const auto& outputs = task.outputs;
  const Eigen::MatrixXd& C = task.C;
  q = task.c0;
  v.setZero();
  a.setZero();
  for (size_t j = 0; j < outputs.size(); ++j) {
    const Taylor p = expansion(*outputs[j]);
    const double p0 = p.derivative(0), p1 = p.derivative(1), p2 = p.derivative(2);
    if (p_out) (*p_out)[static_cast<Eigen::Index>(j)] = p0;
    const auto col = C.col(static_cast<Eigen::Index>(j));
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      q[i] += col[i] * p0;
      v[i] += col[i] * p1;
      a[i] += col[i] * p2;
    }
  }
}
}  // namespace

void Task::controlled_state(double t, Eigen::VectorXd& q, Eigen::VectorXd& v, Eigen::VectorXd& a,
                            Eigen::VectorXd* p_out) const {
  controlled_state_of(
      *this, [&](const Trajectory& p) { return p.expand(t); }, q, v, a, p_out);
}

void Task::controlled_state_along(const Taylor& s, Eigen::VectorXd& q, Eigen::VectorXd& v,
                                  Eigen::VectorXd& a, Eigen::VectorXd* p_out) const {
  controlled_state_of(
      *this, [&](const Trajectory& p) { return p.along(s); }, q, v, a, p_out);
}

Task time_scaled(const Task& task, double speed, double t0) {
  Task t = task;
  for (TrajectoryPtr& p : t.outputs) p = time_scaled(p, speed, t0);
  return t;
}

void check_outputs_independent(const Model& model) {
  // rank [Phi_q(q0); A_h] = m + outputs: each output moves a degree of freedom the constraints
  // leave and the other outputs do not. The first output that adds no rank is named.
  const int n = model.n(), m = model.m(), no = model.output_count();
  Eigen::MatrixXd S(m + no, n);
  model.constraint_jacobian(model.initial_positions(), 0.0, S.topRows(m));
  S.bottomRows(no) = model.output_matrix();
  auto rank = [&](int rows) {
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(S.topRows(rows));
    qr.setThreshold(1e-9);  // relative to the largest pivot
    return static_cast<int>(qr.rank());
  };
  if (rank(m + no) == m + no) return;
  for (int k = 0; k < no; ++k) {
    const auto& o = model.outputs()[k];
    if (o.coefficients.cwiseAbs().maxCoeff() == 0.0)
      throw Error("servo output '" + o.name + "' (" + o.expression +
                      ") does not depend on the coordinates: no input can steer it",
                  "model.outputs." + o.name);
    if (rank(m + k + 1) < m + k + 1)
      throw Error("servo output '" + o.name + "' (" + o.expression +
                      ") is fixed by the constraints and the outputs before it: the servo "
                      "constraints must be independent",
                  "model.outputs." + o.name);
  }
}

void Task::validate(const Model& model, bool partitioned) const {
  if (model.l() == 0)
    throw Error("the model has no inputs: computed-torque control needs at least one", "outputs");
  if (static_cast<int>(outputs.size()) != model.output_count())
    throw Error("the task gives " + std::to_string(outputs.size()) +
                    " desired outputs, the model declares " + std::to_string(model.output_count()),
                "outputs");
  for (const auto& p : outputs)
    if (!p) throw Error("missing trajectory", "outputs");
  if (model.output_count() != model.l())
    throw Error("computed-torque control needs as many servo outputs (" +
                    std::to_string(model.output_count()) + ") as inputs (" +
                    std::to_string(model.l()) + ")",
                "outputs");
  check_outputs_independent(model);
  if (!partitioned) return;
  // l of them, plus one per geometric constraint they fix on their own (the partitioned
  // formulation counts those)
  if (static_cast<int>(controlled.size()) < model.l())
    throw Error(
        "the partitioned formulation needs at least as many controlled coordinates as "
        "inputs (" +
            std::to_string(model.l()) + "), got " + std::to_string(controlled.size()),
        "controlled");
  for (size_t i = 0; i < controlled.size(); ++i) {
    if (controlled[i] < 0 || controlled[i] >= model.n())
      throw Error("coordinate index out of range", "controlled");
    for (size_t j = 0; j < i; ++j)
      if (controlled[j] == controlled[i])
        throw Error("coordinate '" + model.coordinate_names()[controlled[i]] + "' listed twice",
                    "controlled");
  }
  if (C.rows() != static_cast<Eigen::Index>(controlled.size()) ||
      C.cols() != model.output_count() || c0.size() != C.rows())
    throw Error("C must be n_c x outputs and c0 n_c", "controlled");
}

}  // namespace underact
