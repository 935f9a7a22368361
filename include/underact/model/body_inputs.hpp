#pragma once
/// \file model/body_inputs.hpp
/// Inputs whose direction moves with the bodies: forces and torques fixed on a spatial rigid
/// body (ducted fans, thrusters), revolute joint torques between links, and a signed force
/// along a link (a telescopic drive). Their columns of H(q) depend on q, and d(H u)/dq is not
/// symmetric in general (docs/model.md, "Body-fixed inputs").

#include <string>
#include <vector>

#include "underact/model/elements.hpp"

namespace underact {

/// A force u (N) along a body-fixed direction e(q) applied at a body-fixed point p(q). In
/// natural coordinates both are linear in q (p = A_p q + p0, e = A_e q + e0), so the column
/// H_k = A_p^T e(q) is linear in q and d(H_k u)/dq = u A_p^T A_e (constant, not symmetric).
class BodyForceInput final : public InputElement {
 public:
  BodyForceInput(std::string name, const PointMap& point, const PointMap& direction);
  const std::string& name() const override { return name_; }
  void column(const VecIn& q, VecOut col) const override;
  void add_column_times(const VecIn& q, double u, VecOut f) const override;
  void add_dHu_dq(const VecIn& q, double u, MatOut K) const override;

 private:
  std::string name_;
  PointMap point_, direction_;
};

/// A torque u (N m) about the body-fixed axis a = e1 x e2, with e1, e2 body-fixed orthonormal
/// vectors (linear in q). Applied as the mean of two couples, u e2 at the tip of e1 and -u e1
/// at the tip of e2: H_k = (A_e1^T e2(q) - A_e2^T e1(q)) / 2, whose virtual work on a rigid
/// motion is u a . dtheta. d(H_k u)/dq = u (A_e1^T A_e2 - A_e2^T A_e1) / 2 is antisymmetric.
class BodyTorqueInput final : public InputElement {
 public:
  BodyTorqueInput(std::string name, const PointMap& e1, const PointMap& e2);
  const std::string& name() const override { return name_; }
  void column(const VecIn& q, VecOut col) const override;
  void add_column_times(const VecIn& q, double u, VecOut f) const override;
  void add_dHu_dq(const VecIn& q, double u, MatOut K) const override;

 private:
  std::string name_;
  PointMap e1_, e2_;
};

/// A revolute joint torque u (N m) about a fixed axis k. On a link d = tip - pivot it acts as
/// the force g(d) = k x d / |d_perp|^2 at the tip and -g at the pivot (d_perp: d without its
/// part along k), whose moment about the pivot has the component exactly 1 along k. The joint
/// turns its link by +u and its reaction link (if any) by -u. In a planar model k is the
/// plane's normal and k x d is d turned by +90 degrees.
class JointTorqueInput final : public InputElement {
 public:
  /// `link` = tip - pivot of the driven link; `reaction` the same for the link that takes the
  /// reaction (no terms and zero offset: none). `cross` is the matrix of d -> k x d and
  /// `projector` that of d -> d_perp (dim x dim).
  JointTorqueInput(std::string name, const PointMap& link, const PointMap* reaction,
                   const SpatialMatrix& cross, const SpatialMatrix& projector);
  const std::string& name() const override { return name_; }
  void column(const VecIn& q, VecOut col) const override;
  void add_column_times(const VecIn& q, double u, VecOut f) const override;
  void add_dHu_dq(const VecIn& q, double u, MatOut K) const override;

 private:
  struct Link {
    double sign;
    PointMap d;
  };
  std::string name_;
  std::vector<Link> links_;
  SpatialMatrix cross_, projector_;
};

/// A signed force u (N) along the line of two points, positive pushing them apart: a
/// telescopic drive or a strut (a cable that may also push).
class LinkForceInput final : public InputElement {
 public:
  LinkForceInput(std::string name, const PointMap& pi, const PointMap& pj);
  const std::string& name() const override { return name_; }
  void column(const VecIn& q, VecOut col) const override;
  void add_column_times(const VecIn& q, double u, VecOut f) const override;
  void add_dHu_dq(const VecIn& q, double u, MatOut K) const override;

 private:
  std::string name_;
  TwoPointLength line_;
};

}  // namespace underact
