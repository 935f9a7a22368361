#include "underact/dynamics/hidden_state_plant.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "underact/core/error.hpp"

namespace underact {

bool same_coordinates(const Model& plant, const Model& model) {
  return plant.coordinate_names() == model.coordinate_names() &&
         plant.input_names() == model.input_names();
}

HiddenStatePlant::HiddenStatePlant(std::unique_ptr<Plant> inner, const Model& view)
    : inner_(std::move(inner)), view_(view) {
  const Model& full = inner_->model();
  for (const std::string& c : view.coordinate_names()) {
    const int i = full.coordinate_index(c);
    if (i < 0)
      throw Error("the plant model has no coordinate '" + c +
                      "' of the controller's model: a plant may add coordinates, not leave any out",
                  "plant.model");
    coordinate_.push_back(i);
  }
  if (full.l() != view.l())
    throw Error("the plant model must have the controller model's inputs (" +
                    std::to_string(view.l()) + "), it has " + std::to_string(full.l()),
                "plant.model");
  for (const std::string& u : full.input_names()) {
    const int k = view.input_index(u);
    if (k < 0)
      throw Error("the plant model's input '" + u + "' is not one of the controller model's",
                  "plant.model");
    input_.push_back(k);
  }
  q_ = v_ = Eigen::VectorXd::Zero(view.n());
  q_full_ = full.initial_positions();
  v_full_ = full.initial_velocities();
  u_full_ = Eigen::VectorXd::Zero(full.l());
  std::vector<char> shared(static_cast<size_t>(full.n()), 0);
  for (const int i : coordinate_) shared[static_cast<size_t>(i)] = 1;
  for (int i = 0; i < full.n(); ++i)
    if (!shared[static_cast<size_t>(i)]) hidden_.push_back(i);
  // the force elements whose force a hidden coordinate moves, and their forces at the plant
  // model's initial configuration at rest
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(full.n());
  for (size_t e = 0; e < full.forces().size(); ++e) {
    const ForceElement& f = *full.forces()[e];
    bool involved = false;
    for (const int h : hidden_) {
      Eigen::VectorXd q = q_full_;
      const double d = 1e-6 * std::max(1.0, std::abs(q[h]));
      q[h] += d;
      const double fp = f.force(q, zero);
      q[h] -= 2 * d;
      involved = involved || fp != f.force(q, zero);
    }
    // (a measure a hidden coordinate moves: a slack rope's drum still moves its extension)
    if (const auto* m = dynamic_cast<const MeasureForce*>(&f); m && !involved)
      for (const int h : hidden_) {
        Eigen::VectorXd q = q_full_;
        const double d = 1e-6 * std::max(1.0, std::abs(q[h]));
        q[h] += d;
        involved = involved || m->measure().value(q) != m->measure().value(q_full_);
      }
    if (involved) forces_.push_back(static_cast<int>(e));
  }
  target_.resize(static_cast<Eigen::Index>(forces_.size()));
  for (size_t k = 0; k < forces_.size(); ++k) {
    const ForceElement& e = *full.forces()[static_cast<size_t>(forces_[k])];
    const auto* m = dynamic_cast<const MeasureForce*>(&e);
    target_[static_cast<Eigen::Index>(k)] =
        m ? m->measure().value(q_full_) : e.force(q_full_, zero);
  }
  gather();
}

void HiddenStatePlant::settle_hidden(bool rates) {
  if (forces_.empty() || hidden_.empty()) return;
  const Model& full = inner_->model();
  const Eigen::Index F = static_cast<Eigen::Index>(forces_.size()),
                     H = static_cast<Eigen::Index>(hidden_.size());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(full.n());
  // What each element is matched on: a measure's value (a rope's length less its drum's payout:
  // its extension, which moves with the drum even where the rope is slack) and its rate, else
  // its force (positions at rest, then velocities: the force at (q, v) as at rest).
  auto values = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    Eigen::VectorXd f(F);
    for (Eigen::Index k = 0; k < F; ++k) {
      const ForceElement& e = *full.forces()[static_cast<size_t>(forces_[static_cast<size_t>(k)])];
      if (const auto* m = dynamic_cast<const MeasureForce*>(&e))
        f[k] = rates ? m->measure().rate(q, v) : m->measure().value(q);
      else
        f[k] = e.force(q, rates ? v : zero);
    }
    return f;
  };
  Eigen::VectorXd goal = rates ? values(q_full_, zero) : target_;
  Eigen::VectorXd& x = rates ? v_full_ : q_full_;
  for (int it = 0; it < 30; ++it) {
    const Eigen::VectorXd r = values(q_full_, v_full_) - goal;
    if (!(r.cwiseAbs().maxCoeff() > 1e-13 * std::max(1.0, goal.cwiseAbs().maxCoeff()))) break;
    Eigen::MatrixXd J(F, H);
    for (Eigen::Index j = 0; j < H; ++j) {
      const int h = hidden_[static_cast<size_t>(j)];
      const double d = 1e-7 * std::max(1.0, std::abs(x[h]));
      x[h] += d;
      const Eigen::VectorXd fp = values(q_full_, v_full_);
      x[h] -= 2 * d;
      const Eigen::VectorXd fm = values(q_full_, v_full_);
      x[h] += d;
      J.col(j) = (fp - fm) / (2 * d);
    }
    const Eigen::VectorXd dx = J.completeOrthogonalDecomposition().solve(r);
    for (Eigen::Index j = 0; j < H; ++j) x[hidden_[static_cast<size_t>(j)]] -= dx[j];
  }
}

void HiddenStatePlant::gather() {
  const Eigen::VectorXd &q = inner_->q(), &v = inner_->v();
  for (size_t k = 0; k < coordinate_.size(); ++k) {
    q_[static_cast<Eigen::Index>(k)] = q[coordinate_[k]];
    v_[static_cast<Eigen::Index>(k)] = v[coordinate_[k]];
  }
}

void HiddenStatePlant::reset(const VecIn& q, const VecIn& v, double t, bool project) {
  if (q.size() != view_.n() || v.size() != view_.n())
    throw Error("state has the wrong size (expected n = " + std::to_string(view_.n()) + ")",
                "initial");
  const Model& full = inner_->model();
  q_full_ = full.initial_positions();
  v_full_ = full.initial_velocities();
  for (size_t k = 0; k < coordinate_.size(); ++k) {
    q_full_[coordinate_[k]] = q[static_cast<Eigen::Index>(k)];
    v_full_[coordinate_[k]] = v[static_cast<Eigen::Index>(k)];
  }
  settle_hidden(false);
  settle_hidden(true);
  inner_->reset(q_full_, v_full_, t, project);
  gather();
}

Status HiddenStatePlant::advance_to(const VecIn& u, double t_next) {
  if (u.size() != view_.l()) return Status::InvalidArgument;
  for (size_t k = 0; k < input_.size(); ++k) u_full_[static_cast<Eigen::Index>(k)] = u[input_[k]];
  const Status s = inner_->advance_to(u_full_, t_next);
  gather();
  return s;
}

}  // namespace underact
