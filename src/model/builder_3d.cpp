// The spatial vocabulary of ModelBuilder: points moving in a plane, the rigid body on basic
// points and vectors with its body-fixed points, vectors, forces and torques, joint torques between
// links and signed link forces. The derivations are in docs/model.md, "Spatial rigid bodies".
#include <Eigen/Dense>
#include <algorithm>
#include <optional>

#include "builder_impl.hpp"
#include "underact/model/body_inputs.hpp"
#include "underact/model/dot_constraint.hpp"

namespace underact {
using namespace builder_detail;

namespace {

bool fixed(const PointMap& m) {
  return m.terms.empty();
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
  const int P = static_cast<int>(s.points.size()), V = static_cast<int>(s.vectors.size());
  if (P < 1 || P > 4)
    throw Error("a spatial rigid body needs 1 to 4 basic points, got " + std::to_string(P),
                "points");
  if (P + V != 4)
    throw Error(V == 0 ? "a spatial rigid body needs 4 basic points, got " + std::to_string(P) +
                             " (or fewer points and unit vectors, 4 elements in all)"
                       : "a spatial rigid body takes 4 basic elements (points and vectors), got " +
                             std::to_string(P) + " points and " + std::to_string(V) + " vectors",
                V == 0 ? "points" : "vectors");
  if (static_cast<int>(s.positions.size()) != P)
    throw Error("give the body-frame positions of the " + std::to_string(P) +
                    " basic points, got " + std::to_string(s.positions.size()),
                "positions");
  if (static_cast<int>(s.directions.size()) != V)
    throw Error("give the body-frame directions of the " + std::to_string(V) +
                    " basic vectors, got " + std::to_string(s.directions.size()),
                "directions");
  require_positive(s.mass, "mass", "mass");
  // the basic elements: the points, then the vectors, each named once
  std::vector<PointMap> basic;
  std::vector<std::string> names, keys;  // their names in messages, and as rigidity keys
  for (int k = 0; k < P; ++k) {
    const std::string field = "points[" + std::to_string(k) + "]";
    basic.push_back(I.point(s.points[k], field.c_str()));
    names.push_back(s.points[k]);
    keys.push_back(s.points[k]);
  }
  for (int k = 0; k < V; ++k) {
    const std::string field = "vectors[" + std::to_string(k) + "]";
    basic.push_back(I.vector_map(s.vectors[k], field.c_str()));
    // a fixed direction is named by its place in the list, and known by its components
    const bool is_fixed = s.vectors[k].name.empty();
    names.push_back(is_fixed ? "vectors[" + std::to_string(k) + "]" : s.vectors[k].name);
    std::string key = s.vectors[k].name;
    if (is_fixed)
      for (Eigen::Index i = 0; i < basic.back().offset.size(); ++i)
        key += "(" + number_text(basic.back().offset[i]) + ")";
    keys.push_back(key);
  }
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < k; ++j)
      if (names[j] == names[k])
        throw Error("basic " + std::string(k < P ? "point" : "vector") + " '" + names[k] +
                        "' is given twice",
                    k < P ? "points" : "vectors");
  Eigen::Matrix<double, 3, 4> b = Eigen::Matrix<double, 3, 4>::Zero();  // points, then vectors
  for (int k = 0; k < P; ++k)
    b.col(k) = body_vector3(s.positions[k], "positions[" + std::to_string(k) + "]");
  for (int k = 0; k < V; ++k) {
    const std::string field = "directions[" + std::to_string(k) + "]";
    b.col(P + k) = unit(body_vector3(s.directions[k], field), field.c_str(), "direction");
  }
  const Eigen::Vector3d cg = body_vector3(s.cg, "cg");
  if (s.inertia.rows() != 3 || s.inertia.cols() != 3)
    throw Error("the inertia tensor must be 3 x 3", "inertia");
  const Eigen::Matrix3d J = s.inertia;
  if (!J.allFinite()) throw Error("must be finite", "inertia");
  const double jscale = std::max(J.cwiseAbs().maxCoeff(), 1e-300);
  if ((J - J.transpose()).cwiseAbs().maxCoeff() > 1e-12 * jscale)
    throw Error("the inertia tensor must be symmetric", "inertia");

  // The basic elements must span space: B = [b_2 - b_1, ..., b_P - b_1, d_1, ..., d_V]
  // invertible.
  Eigen::Matrix3d B;
  for (int k = 0; k < 3; ++k)
    B.col(k) = k + 1 < P ? Eigen::Vector3d(b.col(k + 1) - b.col(0)) : Eigen::Vector3d(b.col(k + 1));
  const double bscale = B.colwise().norm().maxCoeff();
  if (!(bscale > 0.0) || std::abs(B.determinant()) < 1e-9 * bscale * bscale * bscale)
    throw Error(P == 4 ? "the four basic points are coplanar in the body frame: they do not fix "
                         "the body's orientation"
                       : "the basic points and vectors do not span space in the body frame: they "
                         "do not fix the body's orientation",
                P == 4 ? "positions" : "directions");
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

  // The rigidity constraints: the points' distances, each vector's dot products with the
  // point differences from the first point and with the other vectors. None between fixed
  // elements (their values checked), none a body has already.
  struct Rigid {
    std::string name, key;
    int i, j;       // basic elements (a distance: points i, j; else a . b below)
    PointMap a, b;  // the dot product's vectors
    double value;   // the distance, or the dot product's value
    bool distance;
  };
  std::vector<Rigid> rigid;
  auto key_of = [](std::vector<std::string> parts) {
    std::sort(parts.begin(), parts.end());
    std::string k;
    for (const auto& p : parts) k += p + '\n';
    return k;
  };
  for (int i = 0; i < P; ++i)
    for (int j = i + 1; j < P; ++j)
      rigid.push_back({s.name + "." + names[i] + "-" + names[j],
                       key_of({keys[i], keys[j]}),
                       i,
                       j,
                       {},
                       {},
                       (b.col(j) - b.col(i)).norm(),
                       true});
  for (int v = P; v < 4; ++v) {
    for (int k = 1; k < P; ++k)
      rigid.push_back({s.name + "." + names[0] + "-" + names[k] + "." + names[v],
                       "pair and vector\n" + key_of({keys[0], keys[k]}) + keys[v], k, v,
                       PointMap::difference(basic[k], basic[0]), basic[v],
                       (b.col(k) - b.col(0)).dot(b.col(v)), false});
    for (int w = v + 1; w < 4; ++w)
      rigid.push_back({s.name + "." + names[v] + "." + names[w], key_of({keys[v], keys[w]}), v, w,
                       basic[v], basic[w], b.col(v).dot(b.col(w)), false});
  }
  std::vector<Rigid> kept;
  for (Rigid& r : rigid) {
    const bool still =
        r.distance ? fixed(basic[r.i]) && fixed(basic[r.j]) : fixed(r.a) && fixed(r.b);
    if (still) {
      // between fixed elements: the frame must agree with where they are
      const double actual =
          r.distance ? (basic[r.j].offset - basic[r.i].offset).norm() : r.a.offset.dot(r.b.offset);
      if (std::abs(actual - r.value) > 1e-9 * std::max(1.0, std::abs(r.value)))
        throw Error("the body frame puts its fixed elements " + names[r.i] + " and " + names[r.j] +
                        " apart by " + number_text(r.value) + " (" +
                        (r.distance ? "m" : "dot product") + ") but they are fixed at " +
                        number_text(actual),
                    "positions");
      continue;
    }
    if (I.rigid_keys.count(r.key)) continue;  // another body keeps them rigid already
    I.check_unique_constraint(r.name);
    kept.push_back(std::move(r));
  }
  if (I.point_by_name.count(s.name + ".cg"))
    throw Error("point '" + s.name + ".cg' is defined already", "name");

  // Affine weights: rho = b_1 + B c, w = [1 - (the points' c summed); c], so w = w0 + W rho.
  const Eigen::Matrix3d Bi = B.inverse();
  Body3DRecord rec;
  rec.basic = basic;
  rec.W.row(0) = -Bi.topRows(P - 1).colwise().sum();
  rec.W.bottomRows<3>() = Bi;
  rec.w0 = -rec.W * b.col(0);
  rec.w0[0] += 1.0;
  // Mass matrix of the weights: int w w^T dm = m w_g w_g^T + W S W^T (the first moment about
  // the CG vanishes); on the stacked elements it is that 4 x 4 matrix times the 3 x 3 identity.
  const Eigen::Vector4d wg = rec.w0 + rec.W * cg;
  const Eigen::Matrix4d Mw = s.mass * wg * wg.transpose() + rec.W * S * rec.W.transpose();
  Eigen::MatrixXd Mb = Eigen::MatrixXd::Zero(12, 12), G = Eigen::MatrixXd::Zero(12, 3);
  for (int i = 0; i < 4; ++i) {
    G.block<3, 3>(3 * i, 0) = (s.mass * wg[i]) * Eigen::Matrix3d::Identity();
    for (int j = 0; j < 4; ++j)
      Mb.block<3, 3>(3 * i, 3 * j) = Mw(i, j) * Eigen::Matrix3d::Identity();
  }
  I.masses.push_back({basic, Mb, G, s.name});
  I.model.bodies_.push_back({s.name, ElementKind::RigidBody3D, s.mass});
  I.bodies_3d.emplace(s.name, rec);
  // drawn as its points' frame and its axes at the CG
  SketchBody sb{s.name, ElementKind::RigidBody3D, {s.points.begin(), s.points.end()}, {}};
  sb.frame.push_back(rec.point_at(cg));
  for (int k = 0; k < 3; ++k) sb.frame.push_back(rec.vector_along(Eigen::Vector3d::Unit(k)));
  I.model.sketch_.bodies.push_back(std::move(sb));
  for (int k = 0; k < V; ++k)
    if (!s.vectors[k].name.empty() && !I.vector_frames.count(s.vectors[k].name))
      I.vector_frames.emplace(s.vectors[k].name, VectorFrame{s.name, b.col(P + k)});

  for (const Rigid& r : kept) {
    I.rigid_keys.insert(r.key);
    if (r.distance)
      I.push(std::make_unique<DistanceConstraint>(r.name, basic[r.i], basic[r.j], r.value));
    else
      I.push(std::make_unique<DotConstraint>(r.name, std::vector<DotRow>{{r.a, r.b, r.value}}));
  }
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
  PointMap p = it->second.point_at(rho);
  p.name = name;
  I.new_point(std::move(p), "name");
  I.sketch_body_point(body, name);
  return *this;
}

ModelBuilder& ModelBuilder::add_body_vector(const std::string& name, const std::string& body,
                                            const SpatialVector& direction) {
  auto& I = *impl_;
  const Body3DRecord& rec = I.spatial_body(body);
  I.check_new_name(name, "name");
  if (I.point_by_name.count(name) || I.vector_by_name.count(name))
    throw Error("'" + name + "' is defined already (points and vectors share names)", "name");
  const Eigen::Vector3d d = unit(body_vector3(direction, "direction"), "direction", "direction");
  PointMap v = rec.vector_along(d);
  v.name = name;
  I.vector_by_name.emplace(name, std::move(v));
  I.vector_frames.emplace(name, VectorFrame{body, d});
  return *this;
}

ModelBuilder& ModelBuilder::add_body_force(const std::string& name, const std::string& body,
                                           const SpatialVector& position,
                                           const SpatialVector& direction) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_input(name);
  const Body3DRecord& rec = I.spatial_body(body);
  const Eigen::Vector3d rho = body_vector3(position, "position");
  const Eigen::Vector3d d = unit(body_vector3(direction, "direction"), "direction", "direction");
  I.push(std::make_unique<BodyForceInput>(name, rec.point_at(rho), rec.vector_along(d)));
  I.model.sketch_.arrows.push_back(
      {name, ElementKind::BodyForce, rec.point_at(rho), rec.vector_along(d)});
  return *this;
}

ModelBuilder& ModelBuilder::add_body_torque(const std::string& name, const std::string& body,
                                            const SpatialVector& axis) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_input(name);
  const Body3DRecord& rec = I.spatial_body(body);
  const Eigen::Vector3d a = unit(body_vector3(axis, "axis"), "axis", "axis");
  // e1 normal to a (from the basis vector least aligned with it), e2 = a x e1: e1 x e2 = a.
  Eigen::Index least;
  a.cwiseAbs().minCoeff(&least);
  const Eigen::Vector3d e1 = a.cross(Eigen::Vector3d::Unit(least)).normalized();
  const Eigen::Vector3d e2 = a.cross(e1);
  I.push(std::make_unique<BodyTorqueInput>(name, rec.vector_along(e1), rec.vector_along(e2)));
  if (const auto cg = I.point_by_name.find(body + ".cg"); cg != I.point_by_name.end())
    I.model.sketch_.arrows.push_back(
        {name, ElementKind::BodyTorque, cg->second, rec.vector_along(a)});
  return *this;
}

ModelBuilder& ModelBuilder::add_joint_torque(const std::string& name, const std::string& pivot,
                                             const std::string& tip, const SpatialVector& axis,
                                             const std::string& reaction_pivot,
                                             const std::string& reaction_tip) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_input(name);
  const PointMap link = I.joint_link(pivot, tip, "link");
  std::optional<PointMap> reaction;
  if (!reaction_pivot.empty() || !reaction_tip.empty())
    reaction = I.joint_link(reaction_pivot, reaction_tip, "reaction");
  const JointAxis k = I.joint_axis(axis, "axis");
  I.push(std::make_unique<JointTorqueInput>(name, link, reaction ? &*reaction : nullptr, k.cross,
                                            k.projector));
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
  I.line_element(name, ElementKind::LinkForce, a, b);
  return *this;
}

}  // namespace underact
