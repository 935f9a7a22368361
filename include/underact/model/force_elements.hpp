#pragma once
/// \file model/force_elements.hpp
/// Passive force elements: springs, dampers, elastic cables and friction. Each adds a
/// generalized force Q_e(q, q') to the right-hand side of (6),
///   M q'' + Phi_q^T lambda = Q_g + Q_e(q, q') + H(q) u,
/// and supplies its derivatives dQ_e/dq and dQ_e/dq' (for the inverse dynamics' Newton matrix and
/// the linearisations), its potential energy and its non-conservative power (for the energy
/// budget: T + V_g + sum V_e minus the work of the non-conservative forces is constant).
///
/// Every element here acts along one scalar measure s(q) of the configuration, a coordinate, the
/// distance of two points (less a drum's paid-out length) or the angle of a revolute joint, with
/// the generalized force Q_e = f(s, s') grad s: a force law f on the extension e = s - s0 and its
/// rate (docs/model.md, "Force elements"). Evaluations write into caller storage and never
/// allocate.

#include <memory>
#include <string>
#include <vector>

#include "underact/core/types.hpp"
#include "underact/model/point_map.hpp"
#include "underact/model/two_point_length.hpp"

namespace underact {

/// A passive force element: a generalized force Q_e(q, q') (n), N on length coordinates and
/// N m on angles.
class ForceElement {
 public:
  virtual ~ForceElement() = default;
  /// Name of the element (its `f:<name>` column).
  virtual const std::string& name() const = 0;
  /// f += Q_e(q, v) (n).
  virtual void add_force(const VecIn& q, const VecIn& v, VecOut f) const = 0;
  /// Kq += dQ_e/dq and Kv += dQ_e/dv at (q, v) (n x n each).
  virtual void add_derivatives(const VecIn& q, const VecIn& v, MatOut Kq, MatOut Kv) const = 0;
  /// Potential energy of the conservative part, V_e(q) (J; zero for a damper or friction).
  virtual double potential(const VecIn& q) const = 0;
  /// Power of the non-conservative part, Q_e . v + dV_e/dt (W; zero for an ideal spring,
  /// negative for a damper).
  virtual double nonconservative_power(const VecIn& q, const VecIn& v) const = 0;
  /// The element's own force f at (q, v): the tension of a spring or cable (N, positive when it
  /// pulls), a coordinate spring's or joint spring's restoring force or torque (N, N m), the
  /// friction force (against the motion), as reported in results.
  virtual double force(const VecIn& q, const VecIn& v) const = 0;
  /// Whether Q_e depends on the velocities (damping, friction).
  virtual bool velocity_dependent() const = 0;
  /// Kq and Kv += the magnitudes of the entries dQ_e/dq and dQ_e/dv can have near q, whatever
  /// the state (a slack cable's included): the structural pattern of a sparse Newton matrix.
  virtual void add_pattern(const VecIn& q, MatOut Kq, MatOut Kv) const = 0;
};

/// A scalar measure s(q) of the configuration: its value, its gradient g = ds/dq (n) and its
/// Hessian, used by the force elements that act along it.
class ScalarMeasure {
 public:
  virtual ~ScalarMeasure() = default;
  /// s(q): m for a coordinate or a length, rad for a joint angle.
  virtual double value(const VecIn& q) const = 0;
  /// s' = g . v.
  virtual double rate(const VecIn& q, const VecIn& v) const = 0;
  /// f += c g(q).
  virtual void add_gradient(const VecIn& q, double c, VecOut f) const = 0;
  /// K += c g g^T (n x n).
  virtual void add_outer(const VecIn& q, double c, MatOut K) const = 0;
  /// K += c d2s/dq2 (n x n, symmetric).
  virtual void add_hessian(const VecIn& q, double c, MatOut K) const = 0;
  /// K += c g (d2s/dq2 v)^T (n x n): c g times the derivative of the rate s' = g . v by q.
  virtual void add_rate_outer(const VecIn& q, const VecIn& v, double c, MatOut K) const = 0;
  /// Whether s is an angle (its extension is wrapped to (-pi, pi]).
  virtual bool angular() const { return false; }
};

/// s = q[index]: a carriage's or a drum's own coordinate.
class CoordinateMeasure final : public ScalarMeasure {
 public:
  explicit CoordinateMeasure(int index) : index_(index) {}
  double value(const VecIn& q) const override { return q[index_]; }
  double rate(const VecIn&, const VecIn& v) const override { return v[index_]; }
  void add_gradient(const VecIn&, double c, VecOut f) const override { f[index_] += c; }
  void add_outer(const VecIn&, double c, MatOut K) const override { K(index_, index_) += c; }
  void add_hessian(const VecIn&, double, MatOut) const override {}
  void add_rate_outer(const VecIn&, const VecIn&, double, MatOut) const override {}
  bool angular() const override { return angular_; }
  /// Marks the coordinate as an angle (a drum): its extension is wrapped.
  void set_angular(bool a) { angular_ = a; }

 private:
  int index_;
  bool angular_ = false;
};

/// s = |p_j - p_i| - r theta: the distance of two points, less the length r theta a drum has
/// paid out (r = 0: the distance alone).
class LengthMeasure final : public ScalarMeasure {
 public:
  LengthMeasure(const PointMap& pi, const PointMap& pj, int drum = -1, double radius = 0.0);
  double value(const VecIn& q) const override;
  double rate(const VecIn& q, const VecIn& v) const override;
  void add_gradient(const VecIn& q, double c, VecOut f) const override;
  void add_outer(const VecIn& q, double c, MatOut K) const override;
  void add_hessian(const VecIn& q, double c, MatOut K) const override;
  void add_rate_outer(const VecIn& q, const VecIn& v, double c, MatOut K) const override;

 private:
  // the unit vector n from p_i to p_j and the length at q
  double direction(const VecIn& q, double* n) const;
  PointMap d_;  // p_j - p_i
  TwoPointLength line_;
  int drum_;
  double radius_;
};

/// s = the angle of a link (tip - pivot) about the axis k, less that of its reaction link
/// (if any), rad: each measured in the plane normal to k from a fixed direction e1 of it
/// towards e2 = k x e1. Its gradient is the joint torque's column (docs/model.md).
class JointAngleMeasure final : public ScalarMeasure {
 public:
  /// `link`, `reaction`: tip - pivot as maps (reaction null: a joint on the ground). `cross`:
  /// the matrix of d -> k x d; `projector`: I - k k^T; `e1`, `e2`: the plane's directions (dim).
  JointAngleMeasure(const PointMap& link, const PointMap* reaction, const SpatialMatrix& cross,
                    const SpatialMatrix& projector, const SpatialVector& e1,
                    const SpatialVector& e2);
  double value(const VecIn& q) const override;
  double rate(const VecIn& q, const VecIn& v) const override;
  void add_gradient(const VecIn& q, double c, VecOut f) const override;
  void add_outer(const VecIn& q, double c, MatOut K) const override;
  void add_hessian(const VecIn& q, double c, MatOut K) const override;
  void add_rate_outer(const VecIn& q, const VecIn& v, double c, MatOut K) const override;
  bool angular() const override { return true; }

 private:
  struct Link {
    double sign;
    PointMap d;
  };
  // for one link at q: g = k x d / s (dim), s = d^T P d, and, given w = A_d v, (dg/dd) w
  void link_terms(const Link& link, const VecIn& q, const VecIn* v, double* g, double* gw) const;
  std::vector<Link> links_;
  SpatialMatrix cross_, projector_;
  SpatialVector e1_, e2_;
};

/// The force law of a spring-damper with friction along a measure:
///   f(e, e') = -(k e + c e' + F_c tanh(e' / v_c)),  e = s - s0,
/// or, tension only (an elastic cable), f = -max(0, k e + c e') while e > 0 and 0 otherwise
/// (slack at or below its rest length). Units: k in N/m (N m/rad), c in N s/m (N m s/rad),
/// F_c in N (N m), v_c in m/s (rad/s).
struct ForceLaw {
  double stiffness = 0.0;      ///< k >= 0
  double damping = 0.0;        ///< c >= 0
  double rest = 0.0;           ///< s0
  double coulomb = 0.0;        ///< F_c >= 0
  double coulomb_speed = 0.0;  ///< v_c > 0 when F_c > 0: the speed at which friction reaches 76 %
  bool tension_only = false;   ///< an elastic cable: only pulls, slack at or below its rest
};

/// A force element along a measure with a force law (the spring-dampers, elastic cables,
/// torsion springs and friction of docs/model_format.md).
class MeasureForce final : public ForceElement {
 public:
  MeasureForce(std::string name, std::unique_ptr<ScalarMeasure> measure, const ForceLaw& law);
  const std::string& name() const override { return name_; }
  void add_force(const VecIn& q, const VecIn& v, VecOut f) const override;
  void add_derivatives(const VecIn& q, const VecIn& v, MatOut Kq, MatOut Kv) const override;
  double potential(const VecIn& q) const override;
  double nonconservative_power(const VecIn& q, const VecIn& v) const override;
  double force(const VecIn& q, const VecIn& v) const override;
  bool velocity_dependent() const override { return law_.damping > 0.0 || law_.coulomb > 0.0; }
  void add_pattern(const VecIn& q, MatOut Kq, MatOut Kv) const override;
  const ScalarMeasure& measure() const { return *measure_; }
  const ForceLaw& law() const { return law_; }

 private:
  // f and its partial derivatives by e and e' at the extension e and rate r
  struct Value {
    double f, f_e, f_r;
  };
  Value evaluate(double e, double r) const;
  double extension(const VecIn& q) const;
  std::string name_;
  std::unique_ptr<ScalarMeasure> measure_;
  ForceLaw law_;
};

}  // namespace underact
