#pragma once
/// \file model/model.hpp
/// The immutable multibody model in natural coordinates:
///   M q'' + Phi_q(q)^T lambda = Q_g + Q_e(q, q') + H(q) u      (6), with the passive forces Q_e
///   phi(q) = 0                                    (7)
///   h(q) = A_h q + b_h  (servo outputs, (9))
/// Built by ModelBuilder (builder.hpp) or loaded from YAML (io/model_yaml.hpp); validated once.
/// All evaluation methods write into caller-provided storage and never allocate, so a Model
/// can be shared read-only between threads while each solver keeps its own workspace.

#include <memory>
#include <string>
#include <vector>

#include "underact/core/types.hpp"
#include "underact/model/element_kind.hpp"
#include "underact/model/elements.hpp"
#include "underact/model/force_elements.hpp"
#include "underact/model/point_map.hpp"
#include "underact/model/sketch.hpp"

namespace underact {

/// A servo output h_k(q) = coefficients . q + constant, linear in q (units of a position, m).
struct OutputDefinition {
  std::string name;
  std::string expression;        ///< as written by the user
  Eigen::VectorXd coefficients;  ///< n
  double constant = 0.0;
};

/// A mass-carrying element, kept for reports (its effect is already in M and Q_g).
struct BodyInfo {
  std::string name;
  ElementKind kind = ElementKind::Point;  ///< point, plane_point, carriage, drum, rigid_body_*
  double mass = 0.0;                      ///< kg (kg m^2 for a drum: rotary_inertia())
  /// A drum's "mass" is its rotary inertia, kg m^2.
  bool rotary_inertia() const { return kind == ElementKind::Drum; }
};

class ModelBuilder;

/// The model: dimensions, constant M (n x n), generalized gravity Q_g (n), point maps,
/// constraint and input elements, servo outputs, and a nominal initial state.
class Model {
 public:
  Model(Model&&) noexcept;
  Model& operator=(Model&&) noexcept;
  ~Model();

  /// Model name.
  const std::string& name() const { return name_; }
  /// Spatial dimension: 2 (components x, z; z up) or 3 (x, y, z; z up).
  int dim() const { return dim_; }
  /// Number of descriptor coordinates n.
  int n() const { return static_cast<int>(coordinates_.size()); }
  /// Number of geometric constraint equations m.
  int m() const { return m_; }
  /// Number of inputs l.
  int l() const { return static_cast<int>(inputs_.size()); }
  /// Degrees of freedom n - m (assuming independent constraints).
  int dof() const { return n() - m(); }
  /// Degree of under-actuation: dof - l.
  int underactuation() const { return dof() - l(); }

  const std::vector<std::string>& coordinate_names() const { return coordinates_; }
  /// Names of the m constraint equations (an element with several rows gives name.0, name.1 ...).
  const std::vector<std::string>& constraint_names() const { return constraint_names_; }
  const std::vector<std::string>& input_names() const { return input_names_; }
  /// Names of the servo outputs, in their order (outputs()[k].name).
  std::vector<std::string> output_names() const;
  /// Index of a coordinate by name, -1 if absent.
  int coordinate_index(const std::string& name) const;
  /// Index of an input by name, -1 if absent.
  int input_index(const std::string& name) const;

  /// Constant mass matrix M (n x n), kg (kg m^2 on drum coordinates).
  const Eigen::MatrixXd& mass_matrix() const { return M_; }
  /// Generalized gravity force Q_g (n), N.
  const Eigen::VectorXd& gravity_force() const { return Qg_; }
  /// Gravity vector (dim), m/s^2.
  const SpatialVector& gravity() const { return gravity_; }

  const std::vector<PointMap>& points() const { return points_; }
  /// Point map by name, nullptr if absent.
  const PointMap* point(const std::string& name) const;
  const std::vector<std::unique_ptr<ConstraintElement>>& constraints() const {
    return constraints_;
  }
  const std::vector<std::unique_ptr<InputElement>>& inputs() const { return inputs_; }
  /// The passive force elements (springs, dampers, elastic cables, friction).
  const std::vector<std::unique_ptr<ForceElement>>& forces() const { return forces_; }
  /// Names of the force elements, in their order.
  std::vector<std::string> force_names() const;
  /// Whether Q_e is not identically zero (the model has force elements).
  bool has_passive_forces() const { return !forces_.empty(); }
  /// Whether Q_e depends on the velocities (a damper or friction).
  bool has_velocity_forces() const;
  const std::vector<BodyInfo>& bodies() const { return bodies_; }
  /// Which elements join which points, for pictures of the model (model/sketch.hpp).
  const ModelSketch& sketch() const { return sketch_; }
  /// First row of each constraint element within phi.
  int constraint_row(int element) const { return constraint_rows_[element]; }

  const std::vector<OutputDefinition>& outputs() const { return outputs_; }
  /// Number of servo outputs declared.
  int output_count() const { return static_cast<int>(outputs_.size()); }
  /// A_h (outputs x n).
  const Eigen::MatrixXd& output_matrix() const { return A_h_; }
  /// b_h (outputs).
  const Eigen::VectorXd& output_offset() const { return b_h_; }

  /// Nominal initial positions (n), as declared (not yet projected onto phi = 0).
  const Eigen::VectorXd& initial_positions() const { return q0_; }
  /// Nominal initial velocities (n).
  const Eigen::VectorXd& initial_velocities() const { return v0_; }

  /// Mechanical energy T + V = 1/2 v^T M v - Q_g^T q + sum V_e(q) (J): Q_g is constant, so its
  /// potential is -Q_g^T q; V_e are the springs' potentials.
  double energy(const VecIn& q, const VecIn& v) const;
  /// The power of the force elements' non-conservative parts (dampers, friction, a cable's
  /// one-sidedness), W: d(energy)/dt = this + (H u - Phi_q^T lambda) . v.
  double nonconservative_power(const VecIn& q, const VecIn& v) const;

  // ---- evaluation (no allocation) -------------------------------------------------------
  /// phi(q, t) (m).
  void phi(const VecIn& q, double t, VecOut out) const;
  /// Phi_q(q, t) (m x n).
  void constraint_jacobian(const VecIn& q, double t, MatOut out) const;
  /// out = Phi_q(q, t) v (m), without forming Phi_q.
  void constraint_jacobian_times(const VecIn& q, double t, const VecIn& v, VecOut out) const;
  /// The constraint terms of the full extension's residual at once: phi (m), Phi_q v and
  /// Phi_q a (m), gamma(q, v) (m) and f = Phi_q^T lambda (n, overwritten), each the value of its
  /// own call (phi, constraint_jacobian_times, gamma, constraint_forces) to the bit.
  void constraint_residual_terms(const VecIn& q, double t, const VecIn& v, const VecIn& a,
                                 const VecIn& lambda, VecOut phi, VecOut jv, VecOut ja,
                                 VecOut gamma, VecOut f) const;
  /// Phi_q(q, t)^T lambda (n, overwritten), without forming Phi_q.
  void constraint_forces(const VecIn& q, double t, const VecIn& lambda, VecOut out) const;
  /// phi_t(q, t) (m).
  void phi_t(const VecIn& q, double t, VecOut out) const;
  /// gamma(q, v, t) = d/dt(Phi_q) v + 2 Phi_qt v + phi_tt (m).
  void gamma(const VecIn& q, const VecIn& v, double t, VecOut out) const;
  /// d(Phi_q^T lambda)/dq (n x n, overwritten).
  void dPhiT_lambda_dq(const VecIn& q, double t, const VecIn& lambda, MatOut out) const;
  /// H(q) (n x l).
  void input_matrix(const VecIn& q, MatOut out) const;
  /// H(q) u (n, overwritten), without forming H.
  void input_forces(const VecIn& q, const VecIn& u, VecOut out) const;
  /// d(H(q) u)/dq (n x n, overwritten).
  void dHu_dq(const VecIn& q, const VecIn& u, MatOut out) const;
  /// Q_e(q, v) (n, overwritten): the force elements' generalized force.
  void passive_forces(const VecIn& q, const VecIn& v, VecOut out) const;
  /// f += Q_e(q, v) (n).
  void add_passive_forces(const VecIn& q, const VecIn& v, VecOut f) const;
  /// Kq = dQ_e/dq and Kv = dQ_e/dv (n x n each, overwritten).
  void passive_force_derivatives(const VecIn& q, const VecIn& v, MatOut Kq, MatOut Kv) const;
  /// Kq, Kv += the magnitudes of the entries dQ_e/dq and dQ_e/dv may have near q (the sparse
  /// Newton matrix's pattern; allocates).
  void add_passive_force_pattern(const VecIn& q, MatOut Kq, MatOut Kv) const;
  /// Servo outputs h(q) (output_count()).
  void output_values(const VecIn& q, VecOut out) const;
  /// The first tension-only input (a cable) whose value in u (l) is not positive, -1 if none:
  /// cables only pull, and a tension of exactly 0 (or NaN) is as infeasible as a push.
  int slack_input(const VecIn& u) const;

 private:
  friend class ModelBuilder;
  Model();

  std::string name_;
  int dim_ = 2;
  int m_ = 0;
  std::vector<std::string> coordinates_, constraint_names_, input_names_;
  Eigen::MatrixXd M_;
  Eigen::VectorXd Qg_;
  SpatialVector gravity_;
  std::vector<PointMap> points_;
  std::vector<std::unique_ptr<ConstraintElement>> constraints_;
  std::vector<int> constraint_rows_;
  std::vector<std::unique_ptr<InputElement>> inputs_;
  std::vector<std::unique_ptr<ForceElement>> forces_;
  std::vector<BodyInfo> bodies_;
  ModelSketch sketch_;
  std::vector<OutputDefinition> outputs_;
  Eigen::MatrixXd A_h_;
  Eigen::VectorXd b_h_;
  Eigen::VectorXd q0_, v0_;
};

}  // namespace underact
