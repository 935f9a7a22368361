#pragma once
/// \file model/builder.hpp
/// C++ construction of a Model, the same vocabulary as the YAML format (docs/model_format.md).
/// Every method validates its arguments and throws underact::Error whose field() names the
/// offending argument; build() validates the whole model at its initial configuration.

#include <memory>
#include <string>
#include <vector>

#include "underact/model/model.hpp"

namespace underact {

/// A planar rigid body defined by two basic points (natural coordinates, de Jalon & Bayo).
/// Body frame: origin at point_i, xi axis towards point_j, eta axis xi rotated by +90 degrees
/// in the model plane (from x towards z).
struct RigidBody2DSpec {
  std::string name;
  std::string point_i, point_j;  ///< the two basic points (already defined)
  double mass = 0.0;             ///< kg, > 0
  double cg_xi = 0.0;            ///< centre of gravity along the body axis from point_i, m
  double cg_eta = 0.0;           ///< centre of gravity off the axis, m
  double inertia = 0.0;          ///< moment of inertia about the centre of gravity, kg m^2, >= 0
  double length = 0.0;           ///< |p_j - p_i|, m, > 0; adds the constraint (48)
  std::string constraint;        ///< name of the length constraint; defaults to `name`
};

/// A vector of a model: a named one (a `vector` with its own coordinates, or a body vector), or,
/// with an empty name, the fixed direction `fixed` (dim numbers, normalised).
struct VectorRef {
  std::string name;
  SpatialVector fixed = SpatialVector(0);
};

/// A spatial rigid body on basic points and unit vectors (natural coordinates, de Jalon & Bayo
/// 1994): 1 to 4 points and 4 - points vectors that span space (four non-coplanar points; three
/// points and a vector off their plane; two points and two vectors; one point and three
/// vectors). The points and vectors may be fixed (anchors, fixed directions: a body turning
/// about a fixed axis) or shared with other bodies (a revolute joint). The body frame is the
/// user's: `positions` gives each basic point's coordinates in it and `directions` each basic
/// vector's, and `cg` and `inertia` are in the same frame. The body adds its constant mass
/// matrix, its gravity, the constraints that keep its basic elements rigid (the distances
/// `<name>.<Pi>-<Pj>`, the vectors' dot products `<name>.<u>.<v>` and `<name>.<P1>-<Pk>.<v>`;
/// none between fixed elements, none another body has already) and a point `<name>.cg`.
struct RigidBody3DSpec {
  std::string name;
  std::vector<std::string> points;        ///< the basic points (already defined)
  std::vector<SpatialVector> positions;   ///< their body-frame coordinates (3 each), m
  std::vector<VectorRef> vectors;         ///< the basic unit vectors (already defined, or fixed)
  std::vector<SpatialVector> directions;  ///< their body-frame directions (3 each)
  double mass = 0.0;                      ///< kg, > 0
  SpatialVector cg;                       ///< centre of gravity in the body frame (3), m
  SpatialMatrix inertia;  ///< inertia tensor about the CG in body axes (3 x 3), kg m^2
};

/// The links of a revolute joint, as `joint_torque` names them: the link pivot -> tip, turned
/// by the joint, and optionally a reaction link (empty names: a joint on the ground); `axis` the
/// joint's fixed axis (3D; empty in a planar model, whose joints turn about the plane's normal).
struct JointLinks {
  std::string pivot, tip;
  std::string reaction_pivot, reaction_tip;
  SpatialVector axis = SpatialVector(0);
};

/// A spring-damper's force law along its measure (docs/model.md, "Force elements"):
/// f = k (s - s0) + c s' + F_c tanh(s' / v_c), opposing the extension.
struct SpringLaw {
  double stiffness = 0.0;      ///< k >= 0: N/m, N m/rad at a joint
  double damping = 0.0;        ///< c >= 0: N s/m, N m s/rad at a joint
  double rest = 0.0;           ///< s0: m (a rest length or position), rad at a joint
  double coulomb = 0.0;        ///< F_c >= 0: N, N m at a joint (friction only)
  double coulomb_speed = 0.0;  ///< v_c > 0 when F_c > 0: m/s, rad/s
};

/// Builds a Model element by element. Names of coordinates, points, constraints and inputs must
/// be unique; elements may only refer to names defined before them. The order in which
/// coordinates and inputs are introduced is their order in q and u.
class ModelBuilder {
 public:
  /// \param dim  2 (planar, components x and z, z up) or 3 (x, y, z, z up)
  explicit ModelBuilder(int dim, std::string name = "model");
  ~ModelBuilder();

  /// Gravity of magnitude g (m/s^2) along -z. Default 9.81.
  ModelBuilder& set_gravity(double g);
  /// Gravity vector (dim), m/s^2.
  ModelBuilder& set_gravity(const SpatialVector& g);

  /// A point with its own dim coordinates (natural coordinates), optionally a point mass (kg).
  ModelBuilder& add_point(const std::string& name, const std::vector<std::string>& coordinates,
                          double mass = 0.0);
  /// A fixed anchor point at `position` (dim, m).
  ModelBuilder& add_anchor(const std::string& name, const SpatialVector& position);
  /// A carriage: scalar coordinate s (m) along a rail, defining the point origin + dir * s;
  /// `direction` is normalised; mass in kg (gravity acts along the rail component).
  ModelBuilder& add_carriage(const std::string& name, const std::string& coordinate, double mass,
                             const SpatialVector& origin, const SpatialVector& direction);
  /// A winch drum: scalar angle coordinate (rad) with rotary inertia (kg m^2).
  ModelBuilder& add_drum(const std::string& coordinate, double inertia);
  /// A planar rigid body by two points (dim must be 2); also adds its length constraint.
  ModelBuilder& add_rigid_body_2d(const RigidBody2DSpec& spec);
  /// A point fixed on a planar rigid body at body coordinates (xi, eta), m.
  ModelBuilder& add_body_point(const std::string& name, const std::string& body, double xi,
                               double eta);
  /// A point moving in a plane: two new coordinates (s1, s2) (m), the point origin + s1 e1 +
  /// s2 e2 with e1, e2 the two directions made orthonormal (e2 loses its part along e1);
  /// optionally a point mass (kg).
  ModelBuilder& add_plane_point(const std::string& name,
                                const std::vector<std::string>& coordinates, double mass,
                                const SpatialVector& origin, const SpatialVector& e1,
                                const SpatialVector& e2);
  /// A spatial rigid body on four basic points (dim must be 3); also adds its six rigidity
  /// constraints and the point `<name>.cg`.
  ModelBuilder& add_rigid_body_3d(const RigidBody3DSpec& spec);
  /// A point fixed on a rigid body (planar: (xi, eta); spatial: three body-frame numbers), m.
  ModelBuilder& add_body_point(const std::string& name, const std::string& body,
                               const SpatialVector& position);
  /// A unit vector fixed on a spatial rigid body along `direction` (body frame), usable in
  /// outputs as `<name>.x`, `<name>.y`, `<name>.z`: its components are linear in q.
  ModelBuilder& add_body_vector(const std::string& name, const std::string& body,
                                const SpatialVector& direction);
  // ---- joints and constraints (docs/model_format.md, "Joints and constraints") -------------
  /// A unit vector with its own `dim` coordinates (natural coordinates' basic vector), and its
  /// unit-length constraint `name`; `direction` (dim numbers, normalised) sets the coordinates'
  /// initial values. Usable in outputs as `<name>.x`, ... and as a body's basic vector.
  ModelBuilder& add_vector(const std::string& name, const std::vector<std::string>& coordinates,
                           const SpatialVector& direction);
  /// A point on the line through two points (planar: (p - a) . R (b - a) = 0, one row; the
  /// points may move: a slider on a planar link).
  ModelBuilder& add_point_on_line(const std::string& name, const std::string& point,
                                  const std::string& line_a, const std::string& line_b);
  /// A point on a line fixed on a spatial body (`body` empty: fixed in space), through `origin`
  /// along `direction` (body frame): a prismatic joint's slider, two rows (p - o) . n_k = 0 with
  /// n_1, n_2 body-fixed normals of the line.
  ModelBuilder& add_point_on_body_line(const std::string& name, const std::string& point,
                                       const std::string& body, const SpatialVector& origin,
                                       const SpatialVector& direction);
  /// A point on a plane fixed on a spatial body (`body` empty: fixed in space), through `origin`
  /// with `normal` (body frame): (p - o) . n = 0.
  ModelBuilder& add_point_on_plane(const std::string& name, const std::string& point,
                                   const std::string& body, const SpatialVector& origin,
                                   const SpatialVector& normal);
  /// A constant angle (rad) between two vectors. Spatial: two unit vectors (named or fixed),
  /// u . v = cos(angle) (singular at 0 and pi: keep vectors parallel with a revolute joint).
  /// Planar: two point pairs [a1, b1], [a2, b2], the angle from b2 - a2 to b1 - a1, as
  /// (b1 - a1) . R(angle + pi/2) (b2 - a2) = 0 (regular at every angle).
  ModelBuilder& add_angle(const std::string& name, const VectorRef& u, const VectorRef& v,
                          double angle);
  ModelBuilder& add_planar_angle(const std::string& name, const std::string& a1,
                                 const std::string& b1, const std::string& a2,
                                 const std::string& b2, double angle);
  /// A revolute joint: the points p_a (on one body) and p_b (on the other, or an anchor)
  /// coincide, and in space the axes u_a, u_b (unit vectors on the bodies, or fixed) stay
  /// parallel: dim + 2 rows (planar: dim rows, no axes).
  ModelBuilder& add_revolute_joint(const std::string& name, const std::string& point_a,
                                   const std::string& point_b, const VectorRef& axis_a,
                                   const VectorRef& axis_b);
  /// A prismatic joint between spatial bodies: the axes u_a, u_b parallel (2 rows), p_a on the
  /// line through p_b along u_b (2 rows), and the reference vectors w_a, w_b (normal to the axis)
  /// kept perpendicular (1 row): the bodies slide along the axis and do not turn about it.
  ModelBuilder& add_prismatic_joint(const std::string& name, const std::string& point_a,
                                    const std::string& point_b, const VectorRef& axis_a,
                                    const VectorRef& axis_b, const VectorRef& reference_a,
                                    const VectorRef& reference_b);

  /// Fixed distance |p_j - p_i| = length (m, > 0).
  ModelBuilder& add_distance(const std::string& name, const std::string& point_i,
                             const std::string& point_j, double length);
  /// Winch rope: |p_j - p_i| = offset + radius * theta for the drum coordinate theta.
  ModelBuilder& add_rope(const std::string& name, const std::string& point_i,
                         const std::string& point_j, const std::string& drum, double radius,
                         double offset = 0.0);
  /// Tension cable input (N) between two distinct points.
  ModelBuilder& add_cable(const std::string& name, const std::string& point_i,
                          const std::string& point_j);
  /// Generalized force input on a scalar coordinate (N on a carriage, N m on a drum).
  ModelBuilder& add_force(const std::string& name, const std::string& coordinate);
  /// Force input (N) along a fixed direction applied at a point.
  ModelBuilder& add_point_force(const std::string& name, const std::string& point,
                                const SpatialVector& direction);
  /// Force input (N) along a body-fixed unit direction (body frame) at a body-fixed point
  /// (body frame, m) of a spatial rigid body: a thruster or a ducted fan.
  ModelBuilder& add_body_force(const std::string& name, const std::string& body,
                               const SpatialVector& position, const SpatialVector& direction);
  /// Torque input (N m) about a body-fixed unit axis (body frame) of a spatial rigid body.
  ModelBuilder& add_body_torque(const std::string& name, const std::string& body,
                                const SpatialVector& axis);
  /// Torque input (N m) of a revolute joint with the fixed axis `axis` (3D; ignored in 2D,
  /// where the axis is normal to the plane): +tau turns the link pivot -> tip, and -tau the
  /// reaction link (optional: empty names for a joint on the ground). The links may be
  /// massless; their ends carry the forces.
  ModelBuilder& add_joint_torque(const std::string& name, const std::string& pivot,
                                 const std::string& tip, const SpatialVector& axis,
                                 const std::string& reaction_pivot = "",
                                 const std::string& reaction_tip = "");
  /// Signed force input (N) along the line of two points (a telescopic link or a strut):
  /// positive pushes them apart.
  ModelBuilder& add_link_force(const std::string& name, const std::string& point_i,
                               const std::string& point_j);
  /// Prescribed motion: coordinate follows p(t) (a position-controlled drive).
  ModelBuilder& add_coordinate_drive(const std::string& name, const std::string& coordinate,
                                     TrajectoryPtr p);
  /// Prescribed motion: |p_j - p_i| follows l(t) (a position-controlled winch).
  ModelBuilder& add_length_drive(const std::string& name, const std::string& point_i,
                                 const std::string& point_j, TrajectoryPtr length);
  // ---- force elements (docs/model_format.md, "Force elements") ----------------------------
  /// A spring-damper between two points: tension k (|p_j - p_i| - rest) + c d|p_j - p_i|/dt
  /// (N), pulling the points together when positive and pushing them apart when negative.
  ModelBuilder& add_spring(const std::string& name, const std::string& point_i,
                           const std::string& point_j, const SpringLaw& law);
  /// An elastic cable: the spring-damper of add_spring that only pulls, slack at or below its
  /// rest length. With a drum (`drum` a drum coordinate theta, `radius` > 0) the rest length is
  /// law.rest + radius * theta: the cable a winch pays out.
  ModelBuilder& add_elastic_cable(const std::string& name, const std::string& point_i,
                                  const std::string& point_j, const SpringLaw& law,
                                  const std::string& drum = "", double radius = 0.0);
  /// A spring-damper on a scalar coordinate (a carriage, a drum): force -k (s - rest) - c s'.
  ModelBuilder& add_coordinate_spring(const std::string& name, const std::string& coordinate,
                                      const SpringLaw& law);
  /// A torsion spring-damper at a revolute joint: torque -k (theta - rest) - c theta' on the
  /// link, the opposite on its reaction link, theta the angle from the reaction link (or from
  /// the ground's reference direction) to the link about the axis.
  ModelBuilder& add_torsion_spring(const std::string& name, const JointLinks& joint,
                                   const SpringLaw& law);
  /// Viscous and regularised Coulomb friction on a scalar coordinate: -c s' - F_c tanh(s'/v_c)
  /// (law.stiffness must be 0).
  ModelBuilder& add_friction(const std::string& name, const std::string& coordinate,
                             const SpringLaw& law);
  /// The same friction at a revolute joint, on its relative angle.
  ModelBuilder& add_joint_friction(const std::string& name, const JointLinks& joint,
                                   const SpringLaw& law);
  /// A user-defined force element.
  ModelBuilder& add_force_element(std::unique_ptr<ForceElement> element);
  /// A winch motor on a drum coordinate: an input u (N), the rope tension the motor pulls with,
  /// applied as the torque -radius * u on the drum (it winds the rope in).
  ModelBuilder& add_winch(const std::string& name, const std::string& drum, double radius);

  /// A user-defined constraint element (coordinates are referred to by index).
  ModelBuilder& add_constraint(std::unique_ptr<ConstraintElement> element);
  /// A user-defined input element.
  ModelBuilder& add_input(std::unique_ptr<InputElement> element);
  /// A servo output h(q) given as a linear expression of coordinates and point components.
  ModelBuilder& add_output(const std::string& name, const std::string& expression);
  /// Nominal initial position of a coordinate (unset ones are 0).
  ModelBuilder& set_initial_position(const std::string& coordinate, double position);
  /// Nominal initial velocity of a coordinate (unset ones are 0).
  ModelBuilder& set_initial_velocity(const std::string& coordinate, double velocity);

  /// Index of a coordinate defined so far, or throws.
  int coordinate(const std::string& name) const;
  /// Point map defined so far, or throws.
  const PointMap& point(const std::string& name) const;
  /// Number of coordinates defined so far.
  int coordinate_count() const;

  /// Validates and returns the model; the builder is left empty. Checks, at the initial
  /// configuration: cable end points apart, Phi_q of full row rank, and the constrained mass
  /// matrix nonsingular (every motion the constraints allow has inertia).
  Model build();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace underact
