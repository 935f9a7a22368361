#pragma once
/// \file model/elements.hpp
/// Element interfaces and the element kinds that carry constraints and inputs.
///
/// Mass-carrying elements (point masses, carriages, drums, planar rigid bodies) only add to the
/// constant mass matrix M and the generalized gravity Q_g when the model is built; they live in
/// builder.hpp. The elements here are evaluated at run time: each supplies its share of
/// phi (7), Phi_q, d(Phi_q^T lambda)/dq, the acceleration term Phi_q' q' of (51), and for inputs
/// its columns of H(q) (6) and d(H u)/dq. All evaluations write into caller-provided storage and
/// never allocate.

#include <memory>
#include <string>

#include "underact/core/types.hpp"
#include "underact/model/point_map.hpp"
#include "underact/model/trajectory.hpp"
#include "underact/model/two_point_length.hpp"

namespace underact {

/// Where ConstraintElement::residual_terms writes its rows of phi, Phi_q v, Phi_q a and gamma.
struct ConstraintTerms {
  double* phi;
  double* jv;
  double* ja;
  double* gamma;
};

/// A geometric constraint contributing `rows()` equations phi(q, t) = 0.
class ConstraintElement {
 public:
  virtual ~ConstraintElement() = default;
  /// Name of the constraint (used for `lambda:<name>` and `phi:<name>` columns).
  virtual const std::string& name() const = 0;
  /// Number of scalar equations.
  virtual int rows() const { return 1; }
  /// phi(q, t) (rows()).
  virtual void phi(const VecIn& q, double t, VecOut out) const = 0;
  /// Adds the element's rows of Phi_q = d phi / dq into `J` (rows() x n); J is zeroed by the
  /// caller.
  virtual void add_jacobian(const VecIn& q, double t, MatOut J) const = 0;
  /// f += Phi_q^T lambda for this element's multipliers `lambda` (rows()), f of size n: the
  /// constraint force without forming Phi_q.
  virtual void add_jacobian_transpose_times(const VecIn& q, double t, const VecIn& lambda,
                                            VecOut f) const = 0;
  /// out = (the element's rows of Phi_q) v (rows()), without forming the rows: the velocity
  /// term Phi_q v of the servo constraints' derivatives.
  virtual void jacobian_times(const VecIn& q, double t, const VecIn& v, VecOut out) const = 0;
  /// The constraint terms of the full extension's residual at once (rows() each, at the
  /// pointers, which point at the element's rows of the model's vectors): phi, Phi_q v,
  /// Phi_q a and gamma(q, v), and f += Phi_q^T lambda, each the value of its own call (which
  /// this default makes; an element may share their work).
  virtual void residual_terms(const VecIn& q, double t, const VecIn& v, const VecIn& a,
                              const double* lambda, const ConstraintTerms& out, VecOut f) const;
  /// Partial time derivative phi_t (rows()); zero for scleronomic constraints.
  virtual void phi_t(const VecIn& q, double t, VecOut out) const;
  /// Whether phi depends on t explicitly. An element that overrides phi_t with a nonzero
  /// derivative overrides this too: Model::phi_t takes phi_t = 0 for the others, unasked.
  virtual bool rheonomic() const { return false; }
  /// gamma = d/dt(Phi_q) q' + 2 Phi_qt q' + phi_tt (rows()), so that the second time
  /// derivative of phi is Phi_q q'' + gamma; (51) uses -gamma on its right-hand side.
  virtual void gamma(const VecIn& q, const VecIn& v, double t, VecOut out) const = 0;
  /// K += d(Phi_q^T lambda)/dq for this element's multipliers `lambda` (rows()); K is n x n.
  virtual void add_dPhiT_lambda_dq(const VecIn& q, double t, const VecIn& lambda,
                                   MatOut K) const = 0;
  /// The derivatives of the element's velocity and acceleration rows in closed form, for the
  /// servo constraints' extension: Vq += d(Phi_q v + phi_t)/dq, Aq += d(Phi_q a + gamma(q, v))/dq
  /// and Gv += d gamma/dv (rows() x n each, the element's rows). False, writing nothing, where
  /// the element has none (this default): the caller differences its rows.
  virtual bool add_rate_derivatives(const VecIn& q, double t, const VecIn& v, const VecIn& a,
                                    MatOut Vq, MatOut Aq, MatOut Gv) const;
};

/// A control input u_k contributing one column of H(q).
class InputElement {
 public:
  virtual ~InputElement() = default;
  /// Name of the input (used for `u:<name>` columns).
  virtual const std::string& name() const = 0;
  /// True for tension-only cables: a value <= 0 is infeasible.
  virtual bool tension_only() const { return false; }
  /// Writes the column H_k(q) (n) into `col` (overwrites).
  virtual void column(const VecIn& q, VecOut col) const = 0;
  /// f += H_k(q) u (n): the input's generalized force without forming the column.
  virtual void add_column_times(const VecIn& q, double u, VecOut f) const = 0;
  /// K += d(H_k(q) u_k)/dq (n x n).
  virtual void add_dHu_dq(const VecIn& q, double u, MatOut K) const = 0;
};

/// Fixed-length distance between two points (the paper's (48) form):
/// phi = |p_j - p_i|^2 - L^2. Its multiplier has units N/m (the force on p_j along
/// p_j - p_i is -2 lambda |p_j - p_i|).
class DistanceConstraint final : public ConstraintElement {
 public:
  DistanceConstraint(std::string name, const PointMap& pi, const PointMap& pj, double length);
  const std::string& name() const override { return name_; }
  void phi(const VecIn& q, double t, VecOut out) const override;
  void add_jacobian(const VecIn& q, double t, MatOut J) const override;
  void add_jacobian_transpose_times(const VecIn& q, double t, const VecIn& lambda,
                                    VecOut f) const override;
  void jacobian_times(const VecIn& q, double t, const VecIn& v, VecOut out) const override;
  void residual_terms(const VecIn& q, double t, const VecIn& v, const VecIn& a,
                      const double* lambda, const ConstraintTerms& out, VecOut f) const override;
  void gamma(const VecIn& q, const VecIn& v, double t, VecOut out) const override;
  void add_dPhiT_lambda_dq(const VecIn& q, double t, const VecIn& lambda, MatOut K) const override;
  /// Phi_q = 2 d^T D with d affine in q: Vq = 2 (D v)^T D, Aq = 2 (D a)^T D, Gv = 4 (D v)^T D.
  bool add_rate_derivatives(const VecIn& q, double t, const VecIn& v, const VecIn& a, MatOut Vq,
                            MatOut Aq, MatOut Gv) const override;
  double length() const { return length_; }

 private:
  std::string name_;
  TwoPointLength line_;
  double length_;
};

/// Winch rope: the distance between two points equals the wound-off length
/// `offset + radius * theta` of a drum coordinate theta: phi = |p_j - p_i| - offset - r theta
/// (units m). Its multiplier is the rope tension in N (positive when the rope pulls).
class RopeConstraint final : public ConstraintElement {
 public:
  RopeConstraint(std::string name, const PointMap& pi, const PointMap& pj, int drum_index,
                 double radius, double offset);
  const std::string& name() const override { return name_; }
  void phi(const VecIn& q, double t, VecOut out) const override;
  void add_jacobian(const VecIn& q, double t, MatOut J) const override;
  void add_jacobian_transpose_times(const VecIn& q, double t, const VecIn& lambda,
                                    VecOut f) const override;
  void jacobian_times(const VecIn& q, double t, const VecIn& v, VecOut out) const override;
  void gamma(const VecIn& q, const VecIn& v, double t, VecOut out) const override;
  void add_dPhiT_lambda_dq(const VecIn& q, double t, const VecIn& lambda, MatOut K) const override;
  /// Those of L = |d| (the drum's term of Phi_q is constant).
  bool add_rate_derivatives(const VecIn& q, double t, const VecIn& v, const VecIn& a, MatOut Vq,
                            MatOut Aq, MatOut Gv) const override;

 private:
  std::string name_;
  TwoPointLength line_;
  int drum_;
  double radius_, offset_;
};

/// Tension cable between two points: the input is the tension T (N), pulling the two points
/// towards each other: generalized force -D^T n T with n = (p_j - p_i)/|p_j - p_i|.
class CableInput final : public InputElement {
 public:
  CableInput(std::string name, const PointMap& pi, const PointMap& pj);
  const std::string& name() const override { return name_; }
  bool tension_only() const override { return true; }
  void column(const VecIn& q, VecOut col) const override;
  void add_column_times(const VecIn& q, double u, VecOut f) const override;
  void add_dHu_dq(const VecIn& q, double u, MatOut K) const override;
  /// Current cable length |p_j - p_i| (m).
  double length(const VecIn& q) const;

 private:
  std::string name_;
  TwoPointLength line_;
};

/// A generalized force on a scalar coordinate (drive force in N on a carriage, torque in N m
/// on a drum, or a winch's rope tension u as the torque scale * u on its drum), or a force along
/// a fixed direction applied at a point. H_k is constant.
class ForceInput final : public InputElement {
 public:
  /// Generalized force scale * u on coordinate `index`.
  ForceInput(std::string name, int index, double scale = 1.0);
  /// Force along the unit vector `direction` applied at the point `p`.
  ForceInput(std::string name, const PointMap& p, const SpatialVector& direction);
  const std::string& name() const override { return name_; }
  void column(const VecIn& q, VecOut col) const override;
  void add_column_times(const VecIn& q, double u, VecOut f) const override;
  void add_dHu_dq(const VecIn&, double, MatOut) const override {}

 private:
  std::string name_;
  PointMap map_;  // the force's line of action as a map of one "point"
  SpatialVector direction_;
  int index_ = -1;
  double scale_ = 1.0;
};

/// Driving constraint (prescribed motion): a linear function of q follows a trajectory,
/// phi = c . q - p(t), with c given as (index, coefficient) pairs. A position-controlled
/// carriage is c = e_i. phi_t = -p', gamma = -p''.
class LinearDrive final : public ConstraintElement {
 public:
  LinearDrive(std::string name, std::vector<std::pair<int, double>> coefficients, TrajectoryPtr p);
  const std::string& name() const override { return name_; }
  void phi(const VecIn& q, double t, VecOut out) const override;
  void add_jacobian(const VecIn& q, double t, MatOut J) const override;
  void add_jacobian_transpose_times(const VecIn& q, double t, const VecIn& lambda,
                                    VecOut f) const override;
  void jacobian_times(const VecIn& q, double t, const VecIn& v, VecOut out) const override;
  void phi_t(const VecIn& q, double t, VecOut out) const override;
  bool rheonomic() const override { return true; }
  void gamma(const VecIn& q, const VecIn& v, double t, VecOut out) const override;
  void add_dPhiT_lambda_dq(const VecIn&, double, const VecIn&, MatOut) const override {}
  /// Phi_q is constant, phi_t and gamma do not depend on q or v: all three are zero.
  bool add_rate_derivatives(const VecIn&, double, const VecIn&, const VecIn&, MatOut, MatOut,
                            MatOut) const override {
    return true;
  }

 private:
  std::string name_;
  std::vector<std::pair<int, double>> c_;
  TrajectoryPtr p_;
};

/// Driving constraint: the distance between two points follows a trajectory (a
/// position-controlled winch): phi = |p_j - p_i| - l(t), multiplier = rope tension (N).
class LengthDrive final : public ConstraintElement {
 public:
  LengthDrive(std::string name, const PointMap& pi, const PointMap& pj, TrajectoryPtr length);
  const std::string& name() const override { return name_; }
  void phi(const VecIn& q, double t, VecOut out) const override;
  void add_jacobian(const VecIn& q, double t, MatOut J) const override;
  void add_jacobian_transpose_times(const VecIn& q, double t, const VecIn& lambda,
                                    VecOut f) const override;
  void jacobian_times(const VecIn& q, double t, const VecIn& v, VecOut out) const override;
  void phi_t(const VecIn& q, double t, VecOut out) const override;
  bool rheonomic() const override { return true; }
  void gamma(const VecIn& q, const VecIn& v, double t, VecOut out) const override;
  void add_dPhiT_lambda_dq(const VecIn& q, double t, const VecIn& lambda, MatOut K) const override;
  /// Those of L = |d| (phi_t = -l' and the -l'' of gamma depend on t only).
  bool add_rate_derivatives(const VecIn& q, double t, const VecIn& v, const VecIn& a, MatOut Vq,
                            MatOut Aq, MatOut Gv) const override;

 private:
  std::string name_;
  TwoPointLength line_;
  TrajectoryPtr l_;
};

}  // namespace underact
