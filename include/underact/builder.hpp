#pragma once
/// \file builder.hpp
/// C++ construction of a Model, the same vocabulary as the YAML format (docs/model_format.md).
/// Every method validates its arguments and throws underact::Error whose field() names the
/// offending argument; build() validates the whole model at its initial configuration.

#include <memory>
#include <string>
#include <vector>

#include "underact/model.hpp"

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
  /// Prescribed motion: coordinate follows p(t) (a position-controlled drive).
  ModelBuilder& add_coordinate_drive(const std::string& name, const std::string& coordinate,
                                     TrajectoryPtr p);
  /// Prescribed motion: |p_j - p_i| follows l(t) (a position-controlled winch).
  ModelBuilder& add_length_drive(const std::string& name, const std::string& point_i,
                                 const std::string& point_j, TrajectoryPtr length);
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
