// The spatial vocabulary of ModelBuilder: points moving in a plane, the rigid body on four basic
// points with its body-fixed points, vectors, forces and torques, joint torques between links
// and signed link forces. The derivations are in docs/model.md, "Spatial rigid bodies".
#include <Eigen/Dense>
#include <optional>

#include "builder_impl.hpp"
#include "underact/model/body_inputs.hpp"

namespace underact {
using namespace builder_detail;

namespace {

// A finite 3-vector (m) from a spatial argument.
Eigen::Vector3d body_vector3(const SpatialVector& v, const std::string& field) {
  if (v.size() != 3)
    throw Error("expected 3 body-frame components, got " + std::to_string(v.size()), field);
  for (int k = 0; k < 3; ++k) require_position(v[k], field);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

Eigen::Vector3d unit(const Eigen::Vector3d& v, const char* field, const char* what) {
  const double len = v.norm();
  if (!(len > 1e-12)) throw Error(std::string(what) + " must not be zero", field);
  return v / len;
}

// The spatial rigid body named `body`, or an error naming the field.
const Body3DRecord& spatial_body(const std::map<std::string, Body3DRecord>& bodies,
                                 const std::string& body) {
  const auto it = bodies.find(body);
  if (it == bodies.end()) throw Error("unknown spatial rigid body '" + body + "'", "body");
  return it->second;
}

// The combination sum_k w_k P_k of the body's basic points.
PointMap weighted(const Body3DRecord& body, const Eigen::Vector4d& w) {
  std::vector<std::pair<double, const PointMap*>> parts;
  for (int k = 0; k < 4; ++k) parts.push_back({w[k], body.basic[k]});
  return PointMap::combination(parts, 3);
}

}  // namespace

ModelBuilder& ModelBuilder::add_plane_point(const std::string& name,
                                            const std::vector<std::string>& coordinates,
                                            double mass, const SpatialVector& origin,
                                            const SpatialVector& e1, const SpatialVector& e2) {
  auto& I = *impl_;
  if (I.dim != 3)
    throw Error("plane_point needs a spatial (dimension 3) model; in a planar model use point",
                "kind");
  if (coordinates.size() != 2)
    throw Error(
        "a point moving in a plane needs 2 coordinates, got " + std::to_string(coordinates.size()),
        "coordinates");
  require_nonnegative(mass, "mass", "mass");
  const SpatialVector o = I.spatial(origin, "origin");
  const SpatialVector a = I.spatial(e1, "directions[0]");
  SpatialVector b = I.spatial(e2, "directions[1]");
  if (a.norm() < 1e-12) throw Error("direction must not be zero", "directions[0]");
  const SpatialVector u1 = a.normalized();
  b -= b.dot(u1) * u1;
  if (b.norm() < 1e-9 * std::max(1.0, e2.norm()))
    throw Error("the two directions are parallel: they span no plane", "directions");
  const SpatialVector u2 = b.normalized();
  I.check_new_name(name, "name");
  if (I.point_by_name.count(name)) throw Error("point '" + name + "' is defined twice", "name");
  if (coordinates[0] == coordinates[1])
    throw Error("coordinate '" + coordinates[0] + "' is given twice", "coordinates");
  PointMap p;
  p.name = name;
  p.offset = o;
  p.terms.push_back({I.new_coordinate(coordinates[0], "coordinates", name), u1});
  p.terms.push_back({I.new_coordinate(coordinates[1], "coordinates", name), u2});
  if (mass > 0.0) I.add_point_mass(p, mass, ElementKind::PlanePoint);
  I.new_point(std::move(p), "name");
  return *this;
}

ModelBuilder& ModelBuilder::add_rigid_body_3d(const RigidBody3DSpec& s) {
  auto& I = *impl_;
  if (I.dim != 3) throw Error("rigid_body_3d needs a spatial (dimension 3) model", "kind");
  I.check_new_name(s.name, "name");
  if (I.bodies.count(s.name) || I.bodies_3d.count(s.name))
    throw Error("body '" + s.name + "' is defined twice", "name");
  if (s.points.size() != 4)
    throw Error("a spatial rigid body needs 4 basic points, got " + std::to_string(s.points.size()),
                "points");
  if (s.positions.size() != 4)
    throw Error("give the body-frame positions of the 4 basic points, got " +
                    std::to_string(s.positions.size()),
                "positions");
  require_positive(s.mass, "mass", "mass");
  std::vector<const PointMap*> basic;
  for (int k = 0; k < 4; ++k) {
    const std::string field = "points[" + std::to_string(k) + "]";
    basic.push_back(&I.point(s.points[k], field.c_str()));
    for (int j = 0; j < k; ++j)
      if (s.points[j] == s.points[k])
        throw Error("basic point '" + s.points[k] + "' is given twice", "points");
  }
  Eigen::Matrix<double, 3, 4> b;
  for (int k = 0; k < 4; ++k)
    b.col(k) = body_vector3(s.positions[k], "positions[" + std::to_string(k) + "]");
  const Eigen::Vector3d cg = body_vector3(s.cg, "cg");
  if (s.inertia.rows() != 3 || s.inertia.cols() != 3)
    throw Error("the inertia tensor must be 3 x 3", "inertia");
  const Eigen::Matrix3d J = s.inertia;
  if (!J.allFinite()) throw Error("must be finite", "inertia");
  const double jscale = std::max(J.cwiseAbs().maxCoeff(), 1e-300);
  if ((J - J.transpose()).cwiseAbs().maxCoeff() > 1e-12 * jscale)
    throw Error("the inertia tensor must be symmetric", "inertia");

  // The four points must span space: B = [b2 - b1, b3 - b1, b4 - b1] invertible.
  Eigen::Matrix3d B;
  for (int k = 0; k < 3; ++k) B.col(k) = b.col(k + 1) - b.col(0);
  const double bscale = B.colwise().norm().maxCoeff();
  if (!(bscale > 0.0) || std::abs(B.determinant()) < 1e-9 * bscale * bscale * bscale)
    throw Error(
        "the four basic points are coplanar in the body frame: they do not fix the body's "
        "orientation",
        "positions");
  // The second moment about the CG, S = tr(J)/2 1 - J, is what the mass matrix needs; a mass
  // distribution exists for J only if S is positive semidefinite (the triangle inequalities
  // J_xx + J_yy >= J_zz ... on the principal moments).
  const Eigen::Matrix3d S = 0.5 * J.trace() * Eigen::Matrix3d::Identity() - J;
  const double smin = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S).eigenvalues().minCoeff();
  if (smin < -1e-12 * jscale)
    throw Error(
        "no mass distribution has this inertia tensor: its principal moments break the triangle "
        "inequality (each at most the sum of the other two)",
        "inertia");

  std::vector<std::string> cnames;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      cnames.push_back(s.name + "." + s.points[i] + "-" + s.points[j]);
      I.check_unique_constraint(cnames.back());
    }
  if (I.point_by_name.count(s.name + ".cg"))
    throw Error("point '" + s.name + ".cg' is defined already", "name");

  // Affine weights: rho = b1 + B c, w = [1 - 1^T c; c], so w = w0 + W rho.
  const Eigen::Matrix3d Bi = B.inverse();
  Body3DRecord rec;
  rec.basic = basic;
  rec.W.row(0) = -Bi.colwise().sum();
  rec.W.bottomRows<3>() = Bi;
  rec.w0 = -rec.W * b.col(0);
  rec.w0[0] += 1.0;
  // Mass matrix of the weights: int w w^T dm = m w_g w_g^T + W S W^T (the first moment about
  // the CG vanishes); on the stacked points it is that 4 x 4 matrix times the 3 x 3 identity.
  const Eigen::Vector4d wg = rec.w0 + rec.W * cg;
  const Eigen::Matrix4d Mw = s.mass * wg * wg.transpose() + rec.W * S * rec.W.transpose();
  Eigen::MatrixXd Mb = Eigen::MatrixXd::Zero(12, 12), G = Eigen::MatrixXd::Zero(12, 3);
  for (int i = 0; i < 4; ++i) {
    G.block<3, 3>(3 * i, 0) = (s.mass * wg[i]) * Eigen::Matrix3d::Identity();
    for (int j = 0; j < 4; ++j)
      Mb.block<3, 3>(3 * i, 3 * j) = Mw(i, j) * Eigen::Matrix3d::Identity();
  }
  I.masses.push_back({{*basic[0], *basic[1], *basic[2], *basic[3]}, Mb, G, s.name});
  I.model.bodies_.push_back({s.name, ElementKind::RigidBody3D, s.mass});
  I.bodies_3d.emplace(s.name, rec);

  int c = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      I.push(std::make_unique<DistanceConstraint>(cnames[c++], *basic[i], *basic[j],
                                                  (b.col(j) - b.col(i)).norm()));
  add_body_point(s.name + ".cg", s.name, s.cg);
  return *this;
}

ModelBuilder& ModelBuilder::add_body_point(const std::string& name, const std::string& body,
                                           const SpatialVector& position) {
  auto& I = *impl_;
  if (I.bodies.count(body)) {
    if (position.size() != 2)
      throw Error("a point on a planar body takes 2 numbers (xi, eta), got " +
                      std::to_string(position.size()),
                  "position");
    return add_body_point(name, body, position[0], position[1]);
  }
  const auto it = I.bodies_3d.find(body);
  if (it == I.bodies_3d.end()) throw Error("unknown body '" + body + "'", "body");
  const Eigen::Vector3d rho = body_vector3(position, "position");
  PointMap p = weighted(it->second, it->second.w0 + it->second.W * rho);
  p.name = name;
  I.new_point(std::move(p), "name");
  return *this;
}

ModelBuilder& ModelBuilder::add_body_vector(const std::string& name, const std::string& body,
                                            const SpatialVector& direction) {
  auto& I = *impl_;
  const Body3DRecord& rec = spatial_body(I.bodies_3d, body);
  I.check_new_name(name, "name");
  if (I.point_by_name.count(name) || I.vector_by_name.count(name))
    throw Error("'" + name + "' is defined already (points and vectors share names)", "name");
  const Eigen::Vector3d d = unit(body_vector3(direction, "direction"), "direction", "direction");
  PointMap v = weighted(rec, rec.W * d);
  v.name = name;
  I.vector_by_name.emplace(name, std::move(v));
  return *this;
}

ModelBuilder& ModelBuilder::add_body_force(const std::string& name, const std::string& body,
                                           const SpatialVector& position,
                                           const SpatialVector& direction) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_input(name);
  const Body3DRecord& rec = spatial_body(I.bodies_3d, body);
  const Eigen::Vector3d rho = body_vector3(position, "position");
  const Eigen::Vector3d d = unit(body_vector3(direction, "direction"), "direction", "direction");
  I.push(std::make_unique<BodyForceInput>(name, weighted(rec, rec.w0 + rec.W * rho),
                                          weighted(rec, rec.W * d)));
  return *this;
}

ModelBuilder& ModelBuilder::add_body_torque(const std::string& name, const std::string& body,
                                            const SpatialVector& axis) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_input(name);
  const Body3DRecord& rec = spatial_body(I.bodies_3d, body);
  const Eigen::Vector3d a = unit(body_vector3(axis, "axis"), "axis", "axis");
  // e1 normal to a (from the basis vector least aligned with it), e2 = a x e1: e1 x e2 = a.
  Eigen::Index least;
  a.cwiseAbs().minCoeff(&least);
  const Eigen::Vector3d e1 = a.cross(Eigen::Vector3d::Unit(least)).normalized();
  const Eigen::Vector3d e2 = a.cross(e1);
  I.push(std::make_unique<BodyTorqueInput>(name, weighted(rec, rec.W * e1),
                                           weighted(rec, rec.W * e2)));
  return *this;
}

ModelBuilder& ModelBuilder::add_joint_torque(const std::string& name, const std::string& pivot,
                                             const std::string& tip, const SpatialVector& axis,
                                             const std::string& reaction_pivot,
                                             const std::string& reaction_tip) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_input(name);
  if (pivot == tip) throw Error("the link's two points are the same point '" + pivot + "'", "link");
  const PointMap link = PointMap::difference(I.point(tip, "link[1]"), I.point(pivot, "link[0]"));
  std::optional<PointMap> reaction;
  if (!reaction_pivot.empty() || !reaction_tip.empty()) {
    if (reaction_pivot == reaction_tip)
      throw Error("the reaction link's two points are the same point '" + reaction_pivot + "'",
                  "reaction");
    reaction = PointMap::difference(I.point(reaction_tip, "reaction[1]"),
                                    I.point(reaction_pivot, "reaction[0]"));
  }
  SpatialMatrix cross, projector;
  if (I.dim == 2) {
    if (axis.size() != 0)
      throw Error("a planar model's joints turn about the plane's normal: give no axis", "axis");
    cross = planar_rotation();
    projector = SpatialMatrix::Identity(2, 2);
  } else {
    const SpatialVector k = I.spatial(axis, "axis");
    if (k.norm() < 1e-12) throw Error("axis must not be zero", "axis");
    const Eigen::Vector3d n = Eigen::Vector3d(k[0], k[1], k[2]).normalized();
    Eigen::Matrix3d K;
    K << 0, -n.z(), n.y(), n.z(), 0, -n.x(), -n.y(), n.x(), 0;
    cross = K;
    projector = Eigen::Matrix3d::Identity() - n * n.transpose();
  }
  I.push(std::make_unique<JointTorqueInput>(name, link, reaction ? &*reaction : nullptr, cross,
                                            projector));
  I.line_ends.push_back({name, {pivot, tip}});
  if (reaction) I.line_ends.push_back({name, {reaction_pivot, reaction_tip}});
  return *this;
}

ModelBuilder& ModelBuilder::add_link_force(const std::string& name, const std::string& a,
                                           const std::string& b) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_input(name);
  I.check_two_points(a, b);
  I.push(std::make_unique<LinkForceInput>(name, I.point(a, "points"), I.point(b, "points")));
  I.line_ends.push_back({name, {a, b}});
  return *this;
}

}  // namespace underact
