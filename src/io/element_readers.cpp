// The model format's element kinds: each kind's keys (in the order of docs/model_format.md)
// and its reader into the ModelBuilder.
#include "element_readers.hpp"

#include "trajectory_yaml.hpp"
#include "underact/io/model_yaml.hpp"

namespace underact::io {
namespace {

// An inertia tensor: three principal moments [Ixx, Iyy, Izz] (body axes principal), or the
// full symmetric 3 x 3 matrix as three rows.
SpatialMatrix inertia_tensor(YamlReader& r, const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence() || node.size() != 3)
    r.fail(node, path, "expected 3 principal moments, or 3 rows of 3 numbers (kg m^2)");
  SpatialMatrix J = SpatialMatrix::Zero(3, 3);
  if (node[0].IsSequence()) {
    for (size_t i = 0; i < 3; ++i) {
      const auto row = r.numbers(node[i], YamlReader::index(path, i), 3);
      for (size_t j = 0; j < 3; ++j)
        J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = row[j];
    }
  } else {
    const auto d = r.numbers(node, path, 3);
    for (int i = 0; i < 3; ++i) J(i, i) = d[static_cast<size_t>(i)];
  }
  return J;
}

// One element's mapping, read field by field: every accessor names the field in its errors.
struct ElementFields {
  YamlReader& r;
  const YAML::Node& e;
  const std::string& path;
  int dim;

  std::string at(const char* key) const { return YamlReader::join(path, key); }
  YAML::Node need(const char* key) const { return r.require(e, key, path); }
  bool has(const char* key) const { return e[key].IsDefined(); }
  std::string str(const char* key) const { return r.string(need(key), at(key)); }
  double num(const char* key) const { return r.number(need(key), at(key)); }
  double num(const char* key, double fallback) const { return r.number(e, key, path, fallback); }
  std::vector<std::string> names(const char* key, int count) const {
    return r.strings(need(key), at(key), count);
  }
  /// `dim` numbers (a position or direction in the model's frame).
  SpatialVector vec(const char* key) const {
    return spatial_vector(r.numbers(need(key), at(key), dim));
  }
  /// 2 or 3 numbers (a body-frame position: 2 on a planar body, 3 in space; the builder checks
  /// which the body needs).
  SpatialVector free_vec(const char* key) const {
    const YAML::Node node = need(key);
    const std::vector<double> v = r.numbers(node, at(key), -1);
    if (v.size() < 2 || v.size() > 3)
      r.fail(
          node, at(key),
          "expected 2 numbers (on a planar body) or 3 (in space), got " + std::to_string(v.size()));
    return spatial_vector(v);
  }
  /// `count` rows of 3 numbers (body-frame positions, directions).
  std::vector<SpatialVector> rows(const char* key, size_t count) const {
    const YAML::Node node = need(key);
    if (!node.IsSequence() || node.size() != count)
      r.fail(node, at(key), "expected a list of " + std::to_string(count) + " rows of 3 numbers");
    std::vector<SpatialVector> out;
    for (size_t k = 0; k < count; ++k)
      out.push_back(spatial_vector(r.numbers(node[k], YamlReader::index(at(key), k), 3)));
    return out;
  }
  std::vector<std::string> two_points() const { return names("points", 2); }
  /// A vector: a name (a vector or body vector of the model) or `dim` numbers (a fixed
  /// direction).
  VectorRef vector_ref(const YAML::Node& node, const std::string& at_path) const {
    if (node.IsSequence()) return {"", spatial_vector(r.numbers(node, at_path, dim))};
    return {r.string(node, at_path), SpatialVector(0)};
  }
  /// `count` vectors (names or fixed directions) under `key`.
  std::vector<VectorRef> vector_refs(const char* key, size_t count) const {
    const YAML::Node node = need(key);
    if (!node.IsSequence() || node.size() != count)
      r.fail(node, at(key),
             "expected a list of " + std::to_string(count) +
                 " vectors (names, or lists of numbers for fixed directions)");
    std::vector<VectorRef> out;
    for (size_t k = 0; k < count; ++k)
      out.push_back(vector_ref(node[k], YamlReader::index(at(key), k)));
    return out;
  }
  /// A spring's law: stiffness, damping and the rest value under `rest_key` (default 0 unless
  /// required), friction's viscous, coulomb and speed.
  SpringLaw law(const char* rest_key, bool rest_required) const {
    SpringLaw l;
    l.stiffness = num("stiffness", 0.0);
    l.damping = num("damping", 0.0);
    l.rest = rest_required ? num(rest_key) : num(rest_key, 0.0);
    return l;
  }
  SpringLaw friction() const {
    SpringLaw l;
    l.damping = num("viscous", 0.0);
    l.coulomb = num("coulomb", 0.0);
    l.coulomb_speed = num("speed", 0.0);
    if (l.damping == 0.0 && l.coulomb == 0.0)
      r.fail(e, path, "friction needs 'viscous' or 'coulomb' (or both)");
    return l;
  }
  /// A joint's links and axis (joint_torque's keys: link, reaction, axis).
  JointLinks joint() const {
    const auto link = names("link", 2);
    JointLinks j{link[0], link[1], "", "", SpatialVector(0)};
    if (has("reaction")) {
      const auto reaction = names("reaction", 2);
      j.reaction_pivot = reaction[0];
      j.reaction_tip = reaction[1];
    }
    if (dim == 3)
      j.axis = vec("axis");
    else if (has("axis"))
      r.fail(e["axis"], at("axis"),
             "a planar model's joints turn about the plane's normal: give no axis");
    return j;
  }

  TrajectoryPtr trajectory() const {
    return read_trajectory(r, need("trajectory"), at("trajectory"));
  }
};

void read_rigid_body_2d(const ElementFields& f, ModelBuilder& b) {
  RigidBody2DSpec s;
  s.name = f.str("name");
  const auto pts = f.two_points();
  s.point_i = pts[0];
  s.point_j = pts[1];
  s.mass = f.num("mass");
  s.length = f.num("length");
  s.inertia = f.num("inertia");
  const auto cg = f.r.numbers(f.need("cg"), f.at("cg"), 2);
  s.cg_xi = cg[0];
  s.cg_eta = cg[1];
  if (f.has("constraint")) s.constraint = f.str("constraint");
  b.add_rigid_body_2d(s);
}

void read_rigid_body_3d(const ElementFields& f, ModelBuilder& b) {
  RigidBody3DSpec s;
  s.name = f.str("name");
  s.points = f.names("points", -1);
  if (s.points.empty() || s.points.size() > 4)
    f.r.fail(f.e["points"], f.at("points"),
             "expected 1 to 4 basic points (with 4 - points basic vectors)");
  s.positions = f.rows("positions", s.points.size());
  if (f.has("vectors") || f.has("directions")) {
    const YAML::Node v = f.need("vectors");
    if (!v.IsSequence()) f.r.fail(v, f.at("vectors"), "expected a list of vectors");
    s.vectors = f.vector_refs("vectors", v.size());
    s.directions = f.rows("directions", v.size());
  }
  s.mass = f.num("mass");
  s.cg = spatial_vector(f.r.numbers(f.need("cg"), f.at("cg"), 3));
  s.inertia = inertia_tensor(f.r, f.need("inertia"), f.at("inertia"));
  b.add_rigid_body_3d(s);
}

void read_joint_torque(const ElementFields& f, ModelBuilder& b) {
  const JointLinks j = f.joint();
  b.add_joint_torque(f.str("name"), j.pivot, j.tip, j.axis, j.reaction_pivot, j.reaction_tip);
}

void read_elastic_cable(const ElementFields& f, ModelBuilder& b) {
  const auto p = f.two_points();
  if (f.has("drum")) {
    if (f.has("rest_length"))
      f.r.fail(f.e, f.path,
               "give either 'rest_length' or 'drum' with 'radius' (and 'offset'), not both");
    b.add_elastic_cable(f.str("name"), p[0], p[1], f.law("offset", false), f.str("drum"),
                        f.num("radius"));
  } else {
    for (const char* k : {"radius", "offset"})
      if (f.has(k)) f.r.fail(f.e[k], f.at(k), "'" + std::string(k) + "' goes with 'drum'");
    b.add_elastic_cable(f.str("name"), p[0], p[1], f.law("rest_length", true));
  }
}

void read_friction(const ElementFields& f, ModelBuilder& b) {
  if (f.has("coordinate")) {
    for (const char* k : {"link", "reaction", "axis"})
      if (f.has(k))
        f.r.fail(f.e[k], f.at(k), "give either 'coordinate' or a joint's 'link', not both");
    b.add_friction(f.str("name"), f.str("coordinate"), f.friction());
  } else {
    b.add_joint_friction(f.str("name"), f.joint(), f.friction());
  }
}

void read_point_on_line(const ElementFields& f, ModelBuilder& b) {
  if (f.dim == 2) {
    for (const char* k : {"body", "origin", "direction"})
      if (f.has(k))
        f.r.fail(f.e[k], f.at(k),
                 "a planar point_on_line takes the line's two points: line: [a, b]");
    const auto line = f.names("line", 2);
    b.add_point_on_line(f.str("name"), f.str("point"), line[0], line[1]);
    return;
  }
  if (f.has("line"))
    f.r.fail(f.e["line"], f.at("line"),
             "a spatial point_on_line takes 'origin' and 'direction' (and 'body': on a body)");
  b.add_point_on_body_line(f.str("name"), f.str("point"), f.has("body") ? f.str("body") : "",
                           f.free_vec("origin"), f.free_vec("direction"));
}

void read_angle(const ElementFields& f, ModelBuilder& b) {
  if (f.dim == 3) {
    const auto v = f.vector_refs("vectors", 2);
    b.add_angle(f.str("name"), v[0], v[1], f.num("angle"));
    return;
  }
  const YAML::Node v = f.need("vectors");
  if (!v.IsSequence() || v.size() != 2)
    f.r.fail(v, f.at("vectors"), "expected two point pairs [[a1, b1], [a2, b2]]");
  const auto u1 = f.r.strings(v[0], YamlReader::index(f.at("vectors"), 0), 2);
  const auto u2 = f.r.strings(v[1], YamlReader::index(f.at("vectors"), 1), 2);
  b.add_planar_angle(f.str("name"), u1[0], u1[1], u2[0], u2[1], f.num("angle"));
}

void read_revolute_joint(const ElementFields& f, ModelBuilder& b) {
  const auto p = f.two_points();
  if (f.dim == 2) {
    if (f.has("axes"))
      f.r.fail(f.e["axes"], f.at("axes"),
               "a planar revolute joint turns about the plane's normal: give no axes");
    b.add_revolute_joint(f.str("name"), p[0], p[1], {}, {});
    return;
  }
  const auto a = f.vector_refs("axes", 2);
  b.add_revolute_joint(f.str("name"), p[0], p[1], a[0], a[1]);
}

void read_prismatic_joint(const ElementFields& f, ModelBuilder& b) {
  const auto p = f.two_points();
  const auto a = f.vector_refs("axes", 2);
  const auto w = f.vector_refs("references", 2);
  b.add_prismatic_joint(f.str("name"), p[0], p[1], a[0], a[1], w[0], w[1]);
}

void read_force(const ElementFields& f, ModelBuilder& b) {
  if (f.has("coordinate")) {
    if (f.has("point"))
      f.r.fail(f.e, f.path, "give either 'coordinate' or 'point' with 'direction', not both");
    b.add_force(f.str("name"), f.str("coordinate"));
  } else {
    b.add_point_force(f.str("name"), f.str("point"), f.vec("direction"));
  }
}

// Each kind of element: the keys it takes besides `kind` (in the order of
// docs/model_format.md) and how it is read into the builder.
struct ElementReader {
  ElementKind kind;
  std::vector<std::string> keys;
  void (*read)(const ElementFields&, ModelBuilder&);
};

const std::vector<ElementReader>& element_readers() {
  using F = const ElementFields&;
  using B = ModelBuilder&;
  static const std::vector<ElementReader> table = {
      {ElementKind::Point,
       {"name", "coordinates", "mass"},
       [](F f, B b) {
         b.add_point(f.str("name"), f.names("coordinates", f.dim), f.num("mass", 0.0));
       }},
      {ElementKind::Anchor,
       {"name", "position"},
       [](F f, B b) { b.add_anchor(f.str("name"), f.vec("position")); }},
      {ElementKind::Carriage,
       {"name", "coordinate", "mass", "origin", "direction"},
       [](F f, B b) {
         b.add_carriage(f.str("name"), f.str("coordinate"), f.num("mass"), f.vec("origin"),
                        f.vec("direction"));
       }},
      {ElementKind::Drum,
       {"coordinate", "inertia"},
       [](F f, B b) { b.add_drum(f.str("coordinate"), f.num("inertia")); }},
      {ElementKind::RigidBody2D,
       {"name", "points", "mass", "length", "cg", "inertia", "constraint"},
       read_rigid_body_2d},
      {ElementKind::BodyPoint,
       {"name", "body", "position"},
       [](F f, B b) { b.add_body_point(f.str("name"), f.str("body"), f.free_vec("position")); }},
      {ElementKind::Distance,
       {"name", "points", "length"},
       [](F f, B b) {
         const auto p = f.two_points();
         b.add_distance(f.str("name"), p[0], p[1], f.num("length"));
       }},
      {ElementKind::Rope,
       {"name", "points", "drum", "radius", "offset"},
       [](F f, B b) {
         const auto p = f.two_points();
         b.add_rope(f.str("name"), p[0], p[1], f.str("drum"), f.num("radius"),
                    f.num("offset", 0.0));
       }},
      {ElementKind::Cable,
       {"name", "points"},
       [](F f, B b) {
         const auto p = f.two_points();
         b.add_cable(f.str("name"), p[0], p[1]);
       }},
      {ElementKind::Force, {"name", "coordinate", "point", "direction"}, read_force},
      {ElementKind::CoordinateDrive,
       {"name", "coordinate", "trajectory"},
       [](F f, B b) {
         b.add_coordinate_drive(f.str("name"), f.str("coordinate"), f.trajectory());
       }},
      {ElementKind::LengthDrive,
       {"name", "points", "trajectory"},
       [](F f, B b) {
         const auto p = f.two_points();
         b.add_length_drive(f.str("name"), p[0], p[1], f.trajectory());
       }},
      {ElementKind::PlanePoint,
       {"name", "coordinates", "mass", "origin", "directions"},
       [](F f, B b) {
         const auto dirs = f.rows("directions", 2);
         b.add_plane_point(f.str("name"), f.names("coordinates", 2), f.num("mass", 0.0),
                           f.vec("origin"), dirs[0], dirs[1]);
       }},
      {ElementKind::RigidBody3D,
       {"name", "points", "positions", "vectors", "directions", "mass", "cg", "inertia"},
       read_rigid_body_3d},
      {ElementKind::BodyVector,
       {"name", "body", "direction"},
       [](F f, B b) { b.add_body_vector(f.str("name"), f.str("body"), f.free_vec("direction")); }},
      {ElementKind::BodyForce,
       {"name", "body", "position", "direction"},
       [](F f, B b) {
         b.add_body_force(f.str("name"), f.str("body"), f.free_vec("position"),
                          f.free_vec("direction"));
       }},
      {ElementKind::BodyTorque,
       {"name", "body", "axis"},
       [](F f, B b) { b.add_body_torque(f.str("name"), f.str("body"), f.free_vec("axis")); }},
      {ElementKind::JointTorque, {"name", "link", "reaction", "axis"}, read_joint_torque},
      {ElementKind::LinkForce,
       {"name", "points"},
       [](F f, B b) {
         const auto p = f.two_points();
         b.add_link_force(f.str("name"), p[0], p[1]);
       }},
      {ElementKind::Vector,
       {"name", "coordinates", "direction"},
       [](F f, B b) {
         b.add_vector(f.str("name"), f.names("coordinates", f.dim), f.vec("direction"));
       }},
      {ElementKind::Spring,
       {"name", "points", "stiffness", "damping", "rest_length"},
       [](F f, B b) {
         const auto p = f.two_points();
         b.add_spring(f.str("name"), p[0], p[1], f.law("rest_length", true));
       }},
      {ElementKind::ElasticCable,
       {"name", "points", "stiffness", "damping", "rest_length", "drum", "radius", "offset"},
       read_elastic_cable},
      {ElementKind::CoordinateSpring,
       {"name", "coordinate", "stiffness", "damping", "rest"},
       [](F f, B b) {
         b.add_coordinate_spring(f.str("name"), f.str("coordinate"), f.law("rest", false));
       }},
      {ElementKind::TorsionSpring,
       {"name", "link", "reaction", "axis", "stiffness", "damping", "rest_angle"},
       [](F f, B b) {
         b.add_torsion_spring(f.str("name"), f.joint(), f.law("rest_angle", false));
       }},
      {ElementKind::Friction,
       {"name", "coordinate", "link", "reaction", "axis", "viscous", "coulomb", "speed"},
       read_friction},
      {ElementKind::Winch,
       {"name", "drum", "radius"},
       [](F f, B b) { b.add_winch(f.str("name"), f.str("drum"), f.num("radius")); }},
      {ElementKind::PointOnLine,
       {"name", "point", "line", "body", "origin", "direction"},
       read_point_on_line},
      {ElementKind::PointOnPlane,
       {"name", "point", "body", "origin", "normal"},
       [](F f, B b) {
         b.add_point_on_plane(f.str("name"), f.str("point"), f.has("body") ? f.str("body") : "",
                              f.free_vec("origin"), f.free_vec("normal"));
       }},
      {ElementKind::Angle, {"name", "vectors", "angle"}, read_angle},
      {ElementKind::RevoluteJoint, {"name", "points", "axes"}, read_revolute_joint},
      {ElementKind::PrismaticJoint, {"name", "points", "axes", "references"}, read_prismatic_joint},
  };
  return table;
}

}  // namespace

void read_element(YamlReader& r, ModelBuilder& b, const YAML::Node& e, const std::string& path,
                  int dim) {
  r.require_map(e, path);
  const std::string kind = r.string(r.require(e, "kind", path), YamlReader::join(path, "kind"));
  for (const ElementReader& reader : element_readers()) {
    if (kind != name_of(reader.kind)) continue;
    std::vector<std::string> allowed{"kind"};
    allowed.insert(allowed.end(), reader.keys.begin(), reader.keys.end());
    r.check_keys(e, allowed, path);
    reader.read(ElementFields{r, e, path, dim}, b);
    return;
  }
  std::string known;
  for (const std::string& n : names_of<ElementKind>()) known += (known.empty() ? "" : ", ") + n;
  r.fail(e["kind"], YamlReader::join(path, "kind"),
         "unknown element kind '" + excerpt(kind) + "' (known: " + known + ")");
}

const std::vector<ElementSchema>& element_schemas() {
  static const std::vector<ElementSchema> schemas = [] {
    std::vector<ElementSchema> v;
    for (const ElementReader& r : element_readers()) v.push_back({r.kind, r.keys});
    return v;
  }();
  return schemas;
}

}  // namespace underact::io
