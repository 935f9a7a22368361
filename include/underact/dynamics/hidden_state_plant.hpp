#pragma once
/// \file dynamics/hidden_state_plant.hpp
/// A plant with more coordinates than the controller knows: a plant model that adds states the
/// controller's model leaves out (a winch drum's angle behind an elastic cable, a flexible link's
/// inner points), seen through the controller model's coordinates. The loop measures the
/// coordinates the two models share (by name) and drives the inputs by name. At every reset the
/// hidden states are set where the force elements that involve them carry the forces they carry
/// at the plant model's initial configuration, at rest (their measures at the values they have
/// there): a rope's drum where the rope keeps its
/// initial tension, paying out as fast as the rope's end moves (so that a unit started 1 cm off
/// does not start on ropes stretched by it); hidden states no force element involves start at the
/// plant model's initial positions and velocities (give the initial state there).

#include <memory>
#include <vector>

#include "underact/dynamics/plant.hpp"

namespace underact {

class HiddenStatePlant final : public Plant {
 public:
  /// `inner`: a plant of the larger model, which must have every coordinate and every input of
  /// `view` (by name; throws underact::Error, field "plant.model", otherwise). Both models must
  /// outlive the plant.
  HiddenStatePlant(std::unique_ptr<Plant> inner, const Model& view);
  /// The controller's model: the loop's phi and h are its constraints and outputs at the shared
  /// coordinates.
  const Model& model() const override { return view_; }
  /// The shared coordinates from (q, v), the hidden ones from the plant model's initial state.
  void reset(const VecIn& q, const VecIn& v, double t, bool project) override;
  Status advance_to(const VecIn& u, double t_next) override;
  const Eigen::VectorXd& q() const override { return q_; }
  const Eigen::VectorXd& v() const override { return v_; }
  double t() const override { return inner_->t(); }
  /// The plant of the larger model (its hidden states, its force elements).
  const Plant& inner() const { return *inner_; }

 private:
  void gather();
  // the hidden states: the force elements' forces at (q_full_, v) matched to their targets by
  // Gauss-Newton on the hidden positions (velocities: `rates`)
  void settle_hidden(bool rates);
  std::vector<int> hidden_;  ///< the inner model's coordinates the view has not
  std::vector<int> forces_;  ///< the force elements that involve a hidden coordinate
  /// their measures' values (a rope's extension; other elements: their forces at rest) at the
  /// plant model's initial configuration
  Eigen::VectorXd target_;
  std::unique_ptr<Plant> inner_;
  const Model& view_;
  std::vector<int> coordinate_;  ///< for each of view's coordinates, its index in the inner model
  std::vector<int> input_;       ///< for each of the inner model's inputs, its index in view's
  Eigen::VectorXd q_, v_, q_full_, v_full_, u_full_;
};

/// Whether `plant` has exactly the coordinates and inputs of `model` (by name, in order).
bool same_coordinates(const Model& plant, const Model& model);

}  // namespace underact
