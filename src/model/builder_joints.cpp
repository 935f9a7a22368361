// The joints and constraints of natural coordinates in ModelBuilder (Garcia de Jalon & Bayo
// 1994): unit vectors with their own coordinates, points on lines and planes, constant angles,
// revolute and prismatic joints. Each is a DotConstraint, rows a(q) . b(q) = c of affine vectors
// (docs/model.md, "Joints and constraints").
#include <cmath>

#include "builder_impl.hpp"
#include "underact/model/dot_constraint.hpp"

namespace underact {
using namespace builder_detail;

namespace {

PointMap constant(const SpatialVector& v) {
  PointMap m;
  m.offset = v;
  return m;
}

Eigen::Vector3d as3(const SpatialVector& v) {
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

}  // namespace

PointMap ModelBuilder::Impl::vector_map(const VectorRef& v, const char* field) const {
  if (v.name.empty()) {
    const SpatialVector d = spatial(v.fixed, field);
    if (!(d.norm() > 1e-12)) throw Error("a fixed direction must not be zero", field);
    return constant(d.normalized());
  }
  const auto it = vector_by_name.find(v.name);
  if (it == vector_by_name.end())
    throw Error("unknown vector '" + v.name +
                    "' (vectors must be defined before use: a vector or a body_vector)",
                field);
  return it->second;
}

std::pair<PointMap, PointMap> ModelBuilder::Impl::normal_maps(const VectorRef& v,
                                                              const char* field) const {
  if (v.name.empty()) {
    const PointMap d = vector_map(v, field);
    const auto [n1, n2] = normals_of(as3(d.offset));
    return {constant(n1), constant(n2)};
  }
  vector_map(v, field);  // known
  const auto frame = vector_frames.find(v.name);
  if (frame == vector_frames.end())
    throw Error("vector '" + v.name +
                    "' is on no rigid body: its body-fixed normals (for the joint) are undefined",
                field);
  const Body3DRecord& body = spatial_body(frame->second.body, field);
  const auto [n1, n2] = normals_of(frame->second.direction);
  return {body.vector_along(n1), body.vector_along(n2)};
}

ModelBuilder& ModelBuilder::add_vector(const std::string& name,
                                       const std::vector<std::string>& coordinates,
                                       const SpatialVector& direction) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  if (static_cast<int>(coordinates.size()) != I.dim)
    throw Error("a vector of a " + std::to_string(I.dim) + "D model needs " +
                    std::to_string(I.dim) + " coordinates, got " +
                    std::to_string(coordinates.size()),
                "coordinates");
  if (I.point_by_name.count(name) || I.vector_by_name.count(name))
    throw Error("'" + name + "' is defined already (points and vectors share names)", "name");
  I.check_unique_constraint(name);
  const SpatialVector d = I.spatial(direction, "direction");
  if (!(d.norm() > 1e-12)) throw Error("direction must not be zero", "direction");
  PointMap v;
  v.name = name;
  v.offset = SpatialVector::Zero(I.dim);
  for (int k = 0; k < I.dim; ++k) {
    const int idx = I.new_coordinate(coordinates[k], "coordinates", name);
    v.terms.push_back({idx, SpatialVector::Unit(I.dim, k)});
    I.q0[static_cast<size_t>(idx)] = d[k] / d.norm();
  }
  I.push(std::make_unique<DotConstraint>(name, std::vector<DotRow>{{v, v, 1.0}}));
  I.vector_by_name.emplace(name, std::move(v));
  return *this;
}

ModelBuilder& ModelBuilder::add_point_on_line(const std::string& name, const std::string& point,
                                              const std::string& a, const std::string& b) {
  auto& I = *impl_;
  if (I.dim != 2)
    throw Error("a spatial point_on_line takes a body, an origin and a direction", "line");
  I.check_new_name(name, "name");
  I.check_unique_constraint(name);
  const PointMap& p = I.point(point, "point");
  I.check_two_points(a, b);
  const PointMap& pa = I.point(a, "line[0]");
  const PointMap& pb = I.point(b, "line[1]");
  const PointMap normal = PointMap::difference(pb, pa).transformed(planar_rotation());
  I.push(std::make_unique<DotConstraint>(
      name, std::vector<DotRow>{{PointMap::difference(p, pa), normal, 0.0}}));
  I.line_ends.push_back({name, {a, b}});
  return *this;
}

ModelBuilder& ModelBuilder::add_point_on_body_line(const std::string& name,
                                                   const std::string& point,
                                                   const std::string& body,
                                                   const SpatialVector& origin,
                                                   const SpatialVector& direction) {
  auto& I = *impl_;
  if (I.dim != 3) throw Error("a planar point_on_line takes two points: line: [a, b]", "body");
  I.check_new_name(name, "name");
  I.check_unique_constraint(name);
  const PointMap& p = I.point(point, "point");
  const Eigen::Vector3d o = body_vector3(origin, "origin");
  const Eigen::Vector3d d = unit(body_vector3(direction, "direction"), "direction", "direction");
  const auto [n1, n2] = normals_of(d);
  PointMap po, m1, m2;
  if (body.empty()) {
    po = constant(o);
    m1 = constant(n1);
    m2 = constant(n2);
  } else {
    const Body3DRecord& rec = I.spatial_body(body);
    po = rec.point_at(o);
    m1 = rec.vector_along(n1);
    m2 = rec.vector_along(n2);
  }
  const PointMap rel = PointMap::difference(p, po);
  I.push(
      std::make_unique<DotConstraint>(name, std::vector<DotRow>{{rel, m1, 0.0}, {rel, m2, 0.0}}));
  return *this;
}

ModelBuilder& ModelBuilder::add_point_on_plane(const std::string& name, const std::string& point,
                                               const std::string& body, const SpatialVector& origin,
                                               const SpatialVector& normal) {
  auto& I = *impl_;
  if (I.dim != 3) throw Error("point_on_plane needs a spatial (dimension 3) model", "kind");
  I.check_new_name(name, "name");
  I.check_unique_constraint(name);
  const PointMap& p = I.point(point, "point");
  const Eigen::Vector3d o = body_vector3(origin, "origin");
  const Eigen::Vector3d n = unit(body_vector3(normal, "normal"), "normal", "normal");
  PointMap po, mn;
  if (body.empty()) {
    po = constant(o);
    mn = constant(n);
  } else {
    const Body3DRecord& rec = I.spatial_body(body);
    po = rec.point_at(o);
    mn = rec.vector_along(n);
  }
  I.push(std::make_unique<DotConstraint>(
      name, std::vector<DotRow>{{PointMap::difference(p, po), mn, 0.0}}));
  return *this;
}

ModelBuilder& ModelBuilder::add_angle(const std::string& name, const VectorRef& u,
                                      const VectorRef& v, double angle) {
  auto& I = *impl_;
  if (I.dim != 3)
    throw Error("a planar angle is between two point pairs: vectors: [[a1, b1], [a2, b2]]",
                "vectors");
  I.check_new_name(name, "name");
  I.check_unique_constraint(name);
  if (!std::isfinite(angle) || std::abs(angle) > 100.0)
    throw Error("must be a finite angle in radians", "angle");
  const PointMap a = I.vector_map(u, "vectors[0]"), b = I.vector_map(v, "vectors[1]");
  if (!u.name.empty() && u.name == v.name)
    throw Error("the two vectors are the same vector '" + u.name + "'", "vectors");
  I.push(std::make_unique<DotConstraint>(name, std::vector<DotRow>{{a, b, std::cos(angle)}}));
  return *this;
}

ModelBuilder& ModelBuilder::add_planar_angle(const std::string& name, const std::string& a1,
                                             const std::string& b1, const std::string& a2,
                                             const std::string& b2, double angle) {
  auto& I = *impl_;
  if (I.dim != 2)
    throw Error("a spatial angle is between two unit vectors: vectors: [u, v]", "vectors");
  I.check_new_name(name, "name");
  I.check_unique_constraint(name);
  if (!std::isfinite(angle) || std::abs(angle) > 100.0)
    throw Error("must be a finite angle in radians", "angle");
  if (a1 == b1) throw Error("the first vector's two points are the same point", "vectors[0]");
  if (a2 == b2) throw Error("the second vector's two points are the same point", "vectors[1]");
  const PointMap d1 = PointMap::difference(I.point(b1, "vectors[0]"), I.point(a1, "vectors[0]"));
  const PointMap d2 = PointMap::difference(I.point(b2, "vectors[1]"), I.point(a2, "vectors[1]"));
  // d1 along R(angle) d2 <=> d1 normal to R(angle + pi/2) d2
  const double c = std::cos(angle + 0.5 * 3.14159265358979323846),
               s = std::sin(angle + 0.5 * 3.14159265358979323846);
  SpatialMatrix R(2, 2);
  R << c, -s, s, c;
  I.push(std::make_unique<DotConstraint>(name, std::vector<DotRow>{{d1, d2.transformed(R), 0.0}}));
  I.line_ends.push_back({name, {a1, b1}});
  I.line_ends.push_back({name, {a2, b2}});
  return *this;
}

ModelBuilder& ModelBuilder::add_revolute_joint(const std::string& name, const std::string& pa,
                                               const std::string& pb, const VectorRef& axis_a,
                                               const VectorRef& axis_b) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_constraint(name);
  I.check_two_points(pa, pb);
  const PointMap rel = PointMap::difference(I.point(pa, "points[0]"), I.point(pb, "points[1]"));
  std::vector<DotRow> rows;
  for (int k = 0; k < I.dim; ++k) rows.push_back({rel, constant(SpatialVector::Unit(I.dim, k)), 0});
  if (I.dim == 3) {
    const PointMap a = I.vector_map(axis_a, "axes[0]");
    const auto [n1, n2] = I.normal_maps(axis_b, "axes[1]");
    rows.push_back({a, n1, 0.0});
    rows.push_back({a, n2, 0.0});
  } else if (!axis_a.name.empty() || axis_a.fixed.size() || !axis_b.name.empty() ||
             axis_b.fixed.size()) {
    throw Error("a planar revolute joint turns about the plane's normal: give no axes", "axes");
  }
  I.push(std::make_unique<DotConstraint>(name, std::move(rows)));
  return *this;
}

ModelBuilder& ModelBuilder::add_prismatic_joint(const std::string& name, const std::string& pa,
                                                const std::string& pb, const VectorRef& axis_a,
                                                const VectorRef& axis_b,
                                                const VectorRef& reference_a,
                                                const VectorRef& reference_b) {
  auto& I = *impl_;
  if (I.dim != 3)
    throw Error("a planar slider is a point_on_line and an angle between the links", "kind");
  I.check_new_name(name, "name");
  I.check_unique_constraint(name);
  I.check_two_points(pa, pb);
  const PointMap rel = PointMap::difference(I.point(pa, "points[0]"), I.point(pb, "points[1]"));
  const PointMap a = I.vector_map(axis_a, "axes[0]");
  const auto [n1, n2] = I.normal_maps(axis_b, "axes[1]");
  const PointMap wa = I.vector_map(reference_a, "references[0]");
  const PointMap wb = I.vector_map(reference_b, "references[1]");
  I.push(std::make_unique<DotConstraint>(
      name, std::vector<DotRow>{
                {a, n1, 0.0}, {a, n2, 0.0}, {rel, n1, 0.0}, {rel, n2, 0.0}, {wa, wb, 0.0}}));
  return *this;
}

}  // namespace underact
