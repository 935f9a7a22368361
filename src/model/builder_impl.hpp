#pragma once
// Private to the library: the state of a ModelBuilder and the argument checks its methods
// share. builder.cpp holds the elements of every dimension, builder_3d.cpp the spatial rigid
// body and the body-fixed and joint inputs.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <unordered_map>

#include "underact/core/error.hpp"
#include "underact/core/resource_limits.hpp"
#include "underact/model/builder.hpp"

namespace underact {
namespace builder_detail {

inline void require_positive(double v, const char* field, const char* what) {
  if (!std::isfinite(v) || v <= 0.0)
    throw Error(std::string(what) + " must be positive (got " + number_text(v) + ")", field);
}

// A length in metres: positive and within limits::kMaxPosition.
inline void require_length(double v, const char* field, const char* what) {
  require_positive(v, field, what);
  if (v > limits::kMaxPosition)
    throw Error(std::string(what) + " beyond 1e6 m (got " + number_text(v) + ")", field);
}

// A position or velocity component: finite and within limits::kMaxPosition.
inline void require_position(double v, const std::string& field) {
  if (!std::isfinite(v)) throw Error("must be finite", field);
  if (std::abs(v) > limits::kMaxPosition)
    throw Error("beyond 1e6 (m or m/s) (got " + number_text(v) + ")", field);
}

inline void require_nonnegative(double v, const char* field, const char* what) {
  if (!std::isfinite(v) || v < 0.0)
    throw Error(std::string(what) + " must not be negative (got " + number_text(v) + ")", field);
}

// +90 degree rotation in the model plane (x, z) -> (-z, x).
inline SpatialMatrix planar_rotation() {
  SpatialMatrix R(2, 2);
  R << 0.0, -1.0, 1.0, 0.0;
  return R;
}

// The geometry of a revolute joint's axis k: the matrices of d -> k x d and of d -> d less its
// part along k, and two directions e1, e2 = k x e1 of the plane normal to k (planar: k the
// plane's normal, e1 = x, e2 = z).
struct JointAxis {
  SpatialMatrix cross, projector;
  SpatialVector e1, e2;
};

// A finite 3-vector (m) from a spatial argument.
inline Eigen::Vector3d body_vector3(const SpatialVector& v, const std::string& field) {
  if (v.size() != 3)
    throw Error("expected 3 body-frame components, got " + std::to_string(v.size()), field);
  for (int k = 0; k < 3; ++k) require_position(v[k], field);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

inline Eigen::Vector3d unit(const Eigen::Vector3d& v, const char* field, const char* what) {
  const double len = v.norm();
  if (!(len > 1e-12)) throw Error(std::string(what) + " must not be zero", field);
  return v / len;
}

// Two unit vectors n1, n2 = d x n1 normal to the unit vector d (n1 from the axis least aligned
// with d).
inline std::pair<Eigen::Vector3d, Eigen::Vector3d> normals_of(const Eigen::Vector3d& d) {
  Eigen::Index least;
  d.cwiseAbs().minCoeff(&least);
  const Eigen::Vector3d n1 = d.cross(Eigen::Vector3d::Unit(least)).normalized();
  return {n1, d.cross(n1)};
}

}  // namespace builder_detail

// A mass-carrying element: kinetic energy 1/2 s'^T Mb s' of the stacked basic-point
// coordinates s = [p_1; p_2; ...] and generalized gravity fb on them.
struct MassRecord {
  std::vector<PointMap> points;
  Eigen::MatrixXd Mb;
  Eigen::MatrixXd G;  // generalized gravity on s is G g (g applied at build time)
  std::string body;   // the element (a point mass or a body), for the messages
};

struct BodyRecord {
  RigidBody2DSpec spec;
  const PointMap* pi;
  const PointMap* pj;
};

// A spatial rigid body on four basic elements s_k (its points, then its vectors): a material
// point at body-frame position rho is sum_k w_k(rho) s_k with the affine weights
// w(rho) = w0 + W rho (the points' weights sum to 1), and a body-fixed vector v is
// sum_k (W v)_k s_k.
struct Body3DRecord {
  std::vector<PointMap> basic;  // the four basic elements' maps
  Eigen::Vector4d w0;
  Eigen::Matrix<double, 4, 3> W;
  // The combination sum_k w_k s_k of the basic elements.
  PointMap weighted(const Eigen::Vector4d& w) const {
    std::vector<std::pair<double, const PointMap*>> parts;
    for (int k = 0; k < 4; ++k) parts.push_back({w[k], &basic[k]});
    return PointMap::combination(parts, 3);
  }
  // The body-fixed point at body-frame position rho, and the body-fixed vector v.
  PointMap point_at(const Eigen::Vector3d& rho) const { return weighted(w0 + W * rho); }
  PointMap vector_along(const Eigen::Vector3d& v) const { return weighted(W * v); }
};

// The body a named vector is fixed on and its direction there (a body vector, or a vector with
// coordinates that a body took as a basic vector): what a joint needs to find the vector's
// body-fixed normals.
struct VectorFrame {
  std::string body;
  Eigen::Vector3d direction;
};

struct ModelBuilder::Impl {
  Model model;
  int dim;
  std::vector<MassRecord> masses;
  std::vector<std::pair<int, double>> drums;
  std::map<std::string, BodyRecord> bodies;
  std::map<std::string, Body3DRecord> bodies_3d;
  // Named body-fixed vectors (usable in outputs as name.x, ...).
  std::map<std::string, PointMap> vector_by_name;
  std::map<std::string, VectorFrame> vector_frames;
  // The rigid pairs (and point pair and vector triples) the bodies have constrained so far, by
  // their sorted names: a second body that shares them adds no second constraint.
  std::set<std::string> rigid_keys;
  std::vector<std::pair<std::string, std::string>> outputs;  // name, expression
  std::vector<double> q0, v0;
  // Points in definition order; std::map node addresses are stable.
  std::map<std::string, PointMap> point_by_name;
  std::vector<std::string> point_order;
  // The two points of every element that acts along a line (ropes, drives, cables, joint torques,
  // link forces): they must be apart at the initial configuration.
  std::vector<std::pair<std::string, std::pair<std::string, std::string>>> line_ends;
  // Name lookups in constant time, so that building is linear in the model's size.
  std::unordered_map<std::string, int> coordinate_index;
  std::vector<std::string> coordinate_owner;  // the element that introduced each coordinate
  std::set<std::string> constraint_names, input_names, output_names, force_names;

  // An element along the line of two points that must be apart at the start (line_ends), drawn
  // as that line.
  void line_element(const std::string& name, ElementKind kind, const std::string& a,
                    const std::string& b) {
    line_ends.push_back({name, {a, b}});
    model.sketch_.lines.push_back({name, kind, a, b});
  }
  // A body point joins its body's picture (but not the CG, drawn on its own).
  void sketch_body_point(const std::string& body, const std::string& point) {
    if (point == body + ".cg") return;
    for (auto& b : model.sketch_.bodies)
      if (b.name == body) b.points.push_back(point);
  }
  // A fixed direction as a map: the vector in the offset, no terms.
  static PointMap fixed_direction(const SpatialVector& d) {
    PointMap p;
    p.offset = d;
    return p;
  }
  // A point mass on the point map p: M += m A^T A, Q_g += m A^T g.
  void add_point_mass(const PointMap& p, double mass, ElementKind kind) {
    const Eigen::MatrixXd mI = mass * Eigen::MatrixXd::Identity(dim, dim);
    masses.push_back({{p}, mI, mI, p.name});
    model.bodies_.push_back({p.name, kind, mass});
  }
  void check_new_name(const std::string& name, const char* field) const {
    if (name.empty()) throw Error("name must not be empty", field);
  }
  int new_coordinate(const std::string& name, const char* field, const std::string& owner) {
    check_new_name(name, field);
    if (coordinate_index.count(name))
      throw Error("coordinate '" + name + "' is defined twice", field);
    if (static_cast<int>(model.coordinates_.size()) >= limits::kMaxCoordinates)
      throw Error("more than " + std::to_string(limits::kMaxCoordinates) +
                      " coordinates: the limit of underact's dense model matrices",
                  field);
    coordinate_index.emplace(name, static_cast<int>(model.coordinates_.size()));
    coordinate_owner.push_back(owner);
    model.coordinates_.push_back(name);
    q0.push_back(0.0);
    v0.push_back(0.0);
    return static_cast<int>(model.coordinates_.size()) - 1;
  }
  void new_point(PointMap p, const char* field) {
    check_new_name(p.name, field);
    if (point_by_name.count(p.name)) throw Error("point '" + p.name + "' is defined twice", field);
    point_order.push_back(p.name);
    point_by_name.emplace(p.name, std::move(p));
  }
  const PointMap& point(const std::string& name, const char* field) const {
    auto it = point_by_name.find(name);
    if (it == point_by_name.end())
      throw Error("unknown point '" + name + "' (points must be defined before use)", field);
    return it->second;
  }
  int coordinate(const std::string& name, const char* field) const {
    const auto it = coordinate_index.find(name);
    if (it == coordinate_index.end())
      throw Error("unknown coordinate '" + name + "' (coordinates must be defined before use)",
                  field);
    return it->second;
  }
  void check_unique_constraint(const std::string& name) const {
    if (constraint_names.count(name))
      throw Error("constraint '" + name + "' is defined twice", "name");
  }
  void check_unique_input(const std::string& name) const {
    if (input_names.count(name)) throw Error("input '" + name + "' is defined twice", "name");
  }
  // Adds an element once every check has passed (a failed call leaves the builder unchanged).
  void push(std::unique_ptr<ConstraintElement> e) {
    constraint_names.insert(e->name());
    model.constraints_.push_back(std::move(e));
  }
  void push(std::unique_ptr<InputElement> e) {
    input_names.insert(e->name());
    model.inputs_.push_back(std::move(e));
  }
  void push(std::unique_ptr<ForceElement> e) {
    force_names.insert(e->name());
    model.forces_.push_back(std::move(e));
  }
  void check_unique_force(const std::string& name) const {
    if (force_names.count(name))
      throw Error("force element '" + name + "' is defined twice", "name");
  }
  // The axis of a joint (3 numbers in space; none in the plane), as `field`.
  builder_detail::JointAxis joint_axis(const SpatialVector& axis, const char* field) const;
  // tip - pivot of a joint's link as a map (the messages name `field`: link or reaction)
  PointMap joint_link(const std::string& pivot, const std::string& tip, const char* field) const;
  // The relative angle of a joint's links about its axis, as a force element's measure.
  std::unique_ptr<ScalarMeasure> joint_measure(const JointLinks& joint) const;
  // A vector reference as a map: a named vector, or a fixed direction (normalised), as `field`.
  PointMap vector_map(const VectorRef& v, const char* field) const;
  // Two maps of unit vectors normal to the vector `v` and fixed with it (on its body, or fixed
  // in space for a fixed direction); throws when `v` is on no body.
  std::pair<PointMap, PointMap> normal_maps(const VectorRef& v, const char* field) const;
  // The spatial body `body`, or an error naming `field`.
  const Body3DRecord& spatial_body(const std::string& body, const char* field = "body") const {
    const auto it = bodies_3d.find(body);
    if (it == bodies_3d.end()) throw Error("unknown spatial rigid body '" + body + "'", field);
    return it->second;
  }
  // Whether coordinate index `d` is a drum's.
  bool is_drum(int d) const {
    for (const auto& [idx, inertia] : drums)
      if (idx == d) return true;
    return false;
  }
  void check_two_points(const std::string& a, const std::string& b) const {
    point(a, "points[0]");
    point(b, "points[1]");
    if (a == b) throw Error("the two end points are the same point '" + a + "'", "points");
  }
  SpatialVector spatial(const SpatialVector& v, const char* field) const {
    if (v.size() != dim)
      throw Error(
          "expected " + std::to_string(dim) + " components, got " + std::to_string(v.size()),
          field);
    for (int i = 0; i < dim; ++i) builder_detail::require_position(v[i], field);
    return v;
  }
};

}  // namespace underact
