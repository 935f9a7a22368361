#pragma once
// Private to the library: the state of a ModelBuilder and the argument checks its methods
// share. builder.cpp holds the elements of every dimension, builder_3d.cpp the spatial rigid
// body and the body-fixed and joint inputs.

#include <Eigen/Core>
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

// A spatial rigid body on four basic points: a material point at body-frame position rho is
// sum_k w_k(rho) P_k with the affine weights w(rho) = w0 + W rho (sum_k w_k = 1), and a
// body-fixed vector v is sum_k (W v)_k P_k.
struct Body3DRecord {
  std::vector<const PointMap*> basic;  // the four basic points
  Eigen::Vector4d w0;
  Eigen::Matrix<double, 4, 3> W;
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
  std::set<std::string> constraint_names, input_names, output_names;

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
