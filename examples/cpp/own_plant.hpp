// A plant written outside the library: the robot's drives deliver their commands with a gain of
// their own (a winch whose torque constant is not the data sheet's, a fan that pushes less than
// asked), in front of any other plant. With every gain 1 it is the plant it wraps, exactly.
// examples/cpp/own_plant.cpp drives it through the library's closed loop and sweep; the test
// OwnPlant.WrappingTheLibrarysPlantReproducesSimulate checks that it changes nothing at gain 1.
#pragma once

#include <memory>
#include <underact/dynamics/plant.hpp>

namespace example {

class DriveGainPlant final : public underact::Plant {
 public:
  /// Wraps `inner` (owned); `gains` has one factor per input (l).
  DriveGainPlant(std::unique_ptr<underact::Plant> inner, Eigen::VectorXd gains)
      : inner_(std::move(inner)), gains_(std::move(gains)), u_(gains_.size()) {}

  const underact::Model& model() const override { return inner_->model(); }
  void reset(const underact::VecIn& q, const underact::VecIn& v, double t, bool project) override {
    inner_->reset(q, v, t, project);
  }
  underact::Status advance_to(const underact::VecIn& u, double t_next) override {
    if (u.size() != gains_.size()) return underact::Status::InvalidArgument;
    u_ = gains_.cwiseProduct(u);  // what the drives deliver; no allocation (sized once)
    return inner_->advance_to(u_, t_next);
  }
  const Eigen::VectorXd& q() const override { return inner_->q(); }
  const Eigen::VectorXd& v() const override { return inner_->v(); }
  double t() const override { return inner_->t(); }

 private:
  std::unique_ptr<underact::Plant> inner_;
  Eigen::VectorXd gains_, u_;
};

}  // namespace example
