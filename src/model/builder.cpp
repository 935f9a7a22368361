#include "underact/model/builder.hpp"

#include "builder_impl.hpp"
#include "model_checks.hpp"
#include "underact/model/linear_expr.hpp"

namespace underact {
using namespace builder_detail;

ModelBuilder::ModelBuilder(int dim, std::string name) : impl_(std::make_unique<Impl>()) {
  if (dim != 2 && dim != 3)
    throw Error("must be 2 or 3 (got " + std::to_string(dim) + ")", "dimension");
  impl_->dim = dim;
  impl_->model.dim_ = dim;
  impl_->model.name_ = std::move(name);
  set_gravity(9.81);
}

ModelBuilder::~ModelBuilder() = default;

ModelBuilder& ModelBuilder::set_gravity(double g) {
  if (!std::isfinite(g)) throw Error("must be finite", "gravity");
  SpatialVector v = SpatialVector::Zero(impl_->dim);
  v[impl_->dim - 1] = -g;
  impl_->model.gravity_ = v;
  return *this;
}

ModelBuilder& ModelBuilder::set_gravity(const SpatialVector& g) {
  impl_->model.gravity_ = impl_->spatial(g, "gravity");
  return *this;
}

ModelBuilder& ModelBuilder::add_point(const std::string& name,
                                      const std::vector<std::string>& coordinates, double mass) {
  auto& I = *impl_;
  if (static_cast<int>(coordinates.size()) != I.dim)
    throw Error("a point of a " + std::to_string(I.dim) + "D model needs " + std::to_string(I.dim) +
                    " coordinates, got " + std::to_string(coordinates.size()),
                "coordinates");
  require_nonnegative(mass, "mass", "mass");
  PointMap p;
  p.name = name;
  p.offset = SpatialVector::Zero(I.dim);
  I.check_new_name(name, "name");
  if (I.point_by_name.count(name)) throw Error("point '" + name + "' is defined twice", "name");
  for (int k = 0; k < I.dim; ++k) {
    const int idx = I.new_coordinate(coordinates[k], "coordinates", name);
    SpatialVector e = SpatialVector::Zero(I.dim);
    e[k] = 1.0;
    p.terms.push_back({idx, e});
  }
  if (mass > 0.0) I.add_point_mass(p, mass, ElementKind::Point);
  I.new_point(std::move(p), "name");
  return *this;
}

ModelBuilder& ModelBuilder::add_anchor(const std::string& name, const SpatialVector& position) {
  PointMap p;
  p.name = name;
  p.offset = impl_->spatial(position, "position");
  impl_->new_point(std::move(p), "name");
  return *this;
}

ModelBuilder& ModelBuilder::add_carriage(const std::string& name, const std::string& coordinate,
                                         double mass, const SpatialVector& origin,
                                         const SpatialVector& direction) {
  auto& I = *impl_;
  require_positive(mass, "mass", "mass");
  SpatialVector o = I.spatial(origin, "origin");
  SpatialVector d = I.spatial(direction, "direction");
  if (d.norm() < 1e-12) throw Error("rail direction must not be zero", "direction");
  d.normalize();
  if (I.point_by_name.count(name)) throw Error("point '" + name + "' is defined twice", "name");
  const int idx = I.new_coordinate(coordinate, "coordinate", name);
  PointMap p;
  p.name = name;
  p.offset = o;
  p.terms.push_back({idx, d});
  I.add_point_mass(p, mass, ElementKind::Carriage);
  I.new_point(std::move(p), "name");
  return *this;
}

ModelBuilder& ModelBuilder::add_drum(const std::string& coordinate, double inertia) {
  require_positive(inertia, "inertia", "drum inertia");
  const int idx = impl_->new_coordinate(coordinate, "coordinate", coordinate);
  impl_->drums.push_back({idx, inertia});
  impl_->model.bodies_.push_back({coordinate, ElementKind::Drum, inertia});
  return *this;
}

ModelBuilder& ModelBuilder::add_rigid_body_2d(const RigidBody2DSpec& s) {
  auto& I = *impl_;
  if (I.dim != 2) throw Error("rigid_body_2d needs a planar (dimension 2) model", "kind");
  I.check_new_name(s.name, "name");
  if (I.bodies.count(s.name)) throw Error("body '" + s.name + "' is defined twice", "name");
  require_positive(s.mass, "mass", "mass");
  require_length(s.length, "length", "body length (distance of its two points)");
  require_nonnegative(s.inertia, "inertia", "moment of inertia");
  require_position(s.cg_xi, "cg");
  require_position(s.cg_eta, "cg");
  I.check_two_points(s.point_i, s.point_j);
  const std::string cname = s.constraint.empty() ? s.name : s.constraint;
  I.check_unique_constraint(cname);
  if (I.point_by_name.count(s.name + ".cg"))
    throw Error("point '" + s.name + ".cg' is defined already", "name");
  const PointMap& pi = I.point(s.point_i, "points[0]");
  const PointMap& pj = I.point(s.point_j, "points[1]");

  // Material point r = (1-a) r_i + a r_j + b R (r_j - r_i), a = xi/L, b = eta/L, so
  // r = C(a, b) [r_i; r_j] with C = C0 + a Ca + b Cb, C0 = [I 0], Ca = [-I I], Cb = [-R R].
  // Integrating C^T C over the body: M_b = m C0'C0 + m a_g (C0'Ca + Ca'C0)
  //   + m b_g (C0'Cb + Cb'C0) + (J_i / L^2) Ca'Ca, the a*b and (a^2 - b^2) moments cancel
  // because R^T R = I and R^T = -R (derivation in docs/model.md).
  const double L = s.length;
  const double a_g = s.cg_xi / L, b_g = s.cg_eta / L;
  const double J_i = s.inertia + s.mass * (s.cg_xi * s.cg_xi + s.cg_eta * s.cg_eta);
  const Eigen::Matrix2d Id = Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d R = planar_rotation();
  Eigen::Matrix<double, 2, 4> C0, Ca, Cb;
  C0 << Id, Eigen::Matrix2d::Zero();
  Ca << -Id, Id;
  Cb << -R, R;
  // Term by term (one long expression trips GCC 12's -Wmaybe-uninitialized inside Eigen).
  const Eigen::Matrix<double, 4, 2> C0t = C0.transpose(), Cat = Ca.transpose(),
                                    Cbt = Cb.transpose();
  Eigen::Matrix4d Mb = s.mass * (C0t * C0);
  Mb += (s.mass * a_g) * (C0t * Ca + Cat * C0);
  Mb += (s.mass * b_g) * (C0t * Cb + Cbt * C0);
  Mb += (J_i / (L * L)) * (Cat * Ca);
  const Eigen::Matrix<double, 2, 4> Cg = C0 + a_g * Ca + b_g * Cb;
  I.masses.push_back({{pi, pj}, Mb, s.mass * Cg.transpose(), s.name});
  I.model.bodies_.push_back({s.name, ElementKind::RigidBody2D, s.mass});
  I.bodies.emplace(s.name, BodyRecord{s, &pi, &pj});
  I.model.sketch_.bodies.push_back({s.name, ElementKind::RigidBody2D, {s.point_i, s.point_j}, {}});

  I.push(std::make_unique<DistanceConstraint>(cname, pi, pj, L));
  // The centre of gravity as a named point, usable in outputs (e.g. SU.cg.x).
  add_body_point(s.name + ".cg", s.name, s.cg_xi, s.cg_eta);
  return *this;
}

ModelBuilder& ModelBuilder::add_body_point(const std::string& name, const std::string& body,
                                           double xi, double eta) {
  auto& I = *impl_;
  auto it = I.bodies.find(body);
  if (it == I.bodies.end()) throw Error("unknown body '" + body + "'", "body");
  require_position(xi, "position");
  require_position(eta, "position");
  const double L = it->second.spec.length;
  const PointMap perp =
      PointMap::difference(*it->second.pj, *it->second.pi).transformed(planar_rotation());
  PointMap p = PointMap::combination(
      {{1.0 - xi / L, it->second.pi}, {xi / L, it->second.pj}, {eta / L, &perp}}, 2);
  p.name = name;
  I.new_point(std::move(p), "name");
  I.sketch_body_point(body, name);
  return *this;
}

ModelBuilder& ModelBuilder::add_distance(const std::string& name, const std::string& a,
                                         const std::string& b, double length) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_constraint(name);
  I.check_two_points(a, b);
  require_length(length, "length", "link length");
  I.push(std::make_unique<DistanceConstraint>(name, I.point(a, "points"), I.point(b, "points"),
                                              length));
  I.model.sketch_.lines.push_back({name, ElementKind::Distance, a, b});
  return *this;
}

ModelBuilder& ModelBuilder::add_rope(const std::string& name, const std::string& a,
                                     const std::string& b, const std::string& drum, double radius,
                                     double offset) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_constraint(name);
  I.check_two_points(a, b);
  require_length(radius, "radius", "drum radius");
  require_position(offset, "offset");
  const int d = I.coordinate(drum, "drum");
  if (!I.is_drum(d)) throw Error("coordinate '" + drum + "' is not a drum", "drum");
  I.push(std::make_unique<RopeConstraint>(name, I.point(a, "points"), I.point(b, "points"), d,
                                          radius, offset));
  I.line_element(name, ElementKind::Rope, a, b);
  return *this;
}

ModelBuilder& ModelBuilder::add_cable(const std::string& name, const std::string& a,
                                      const std::string& b) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_input(name);
  I.check_two_points(a, b);
  I.push(std::make_unique<CableInput>(name, I.point(a, "points"), I.point(b, "points")));
  I.line_element(name, ElementKind::Cable, a, b);
  return *this;
}

ModelBuilder& ModelBuilder::add_force(const std::string& name, const std::string& coordinate) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_input(name);
  const int idx = I.coordinate(coordinate, "coordinate");
  I.push(std::make_unique<ForceInput>(name, idx));
  // drawn at the point that this coordinate moves alone (a carriage on its rail), if any
  for (const auto& [pname, p] : I.point_by_name)
    if (p.terms.size() == 1 && p.terms[0].index == idx) {
      I.model.sketch_.arrows.push_back(
          {name, ElementKind::Force, p, I.fixed_direction(p.terms[0].direction)});
      break;
    }
  return *this;
}

ModelBuilder& ModelBuilder::add_point_force(const std::string& name, const std::string& point,
                                            const SpatialVector& direction) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_input(name);
  SpatialVector d = I.spatial(direction, "direction");
  if (d.norm() < 1e-12) throw Error("force direction must not be zero", "direction");
  I.push(std::make_unique<ForceInput>(name, I.point(point, "point"), d.normalized()));
  I.model.sketch_.arrows.push_back(
      {name, ElementKind::Force, I.point(point, "point"), I.fixed_direction(d.normalized())});
  return *this;
}

ModelBuilder& ModelBuilder::add_coordinate_drive(const std::string& name,
                                                 const std::string& coordinate, TrajectoryPtr p) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_constraint(name);
  if (!p) throw Error("missing trajectory", "trajectory");
  const int i = I.coordinate(coordinate, "coordinate");
  I.push(std::make_unique<LinearDrive>(name, std::vector<std::pair<int, double>>{{i, 1.0}}, p));
  return *this;
}

ModelBuilder& ModelBuilder::add_length_drive(const std::string& name, const std::string& a,
                                             const std::string& b, TrajectoryPtr length) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_constraint(name);
  I.check_two_points(a, b);
  if (!length) throw Error("missing trajectory", "trajectory");
  I.push(std::make_unique<LengthDrive>(name, I.point(a, "points"), I.point(b, "points"), length));
  I.line_element(name, ElementKind::LengthDrive, a, b);
  return *this;
}

JointAxis ModelBuilder::Impl::joint_axis(const SpatialVector& axis, const char* field) const {
  JointAxis j;
  if (dim == 2) {
    if (axis.size() != 0)
      throw Error("a planar model's joints turn about the plane's normal: give no axis", field);
    j.cross = planar_rotation();
    j.projector = SpatialMatrix::Identity(2, 2);
    j.e1 = SpatialVector::Unit(2, 0);
    j.e2 = SpatialVector::Unit(2, 1);
    return j;
  }
  const SpatialVector k = spatial(axis, field);
  if (k.norm() < 1e-12) throw Error("axis must not be zero", field);
  const Eigen::Vector3d n = Eigen::Vector3d(k[0], k[1], k[2]).normalized();
  Eigen::Matrix3d K;
  K << 0, -n.z(), n.y(), n.z(), 0, -n.x(), -n.y(), n.x(), 0;
  j.cross = K;
  j.projector = Eigen::Matrix3d::Identity() - n * n.transpose();
  // e1: the world axis least aligned with k, made normal to it
  Eigen::Index least;
  n.cwiseAbs().minCoeff(&least);
  Eigen::Vector3d e1 = Eigen::Vector3d::Unit(least);
  e1 = (e1 - n * n.dot(e1)).normalized();
  j.e1 = e1;
  j.e2 = n.cross(e1);
  return j;
}

PointMap ModelBuilder::Impl::joint_link(const std::string& pivot, const std::string& tip,
                                        const char* field) const {
  const std::string f(field);
  if (pivot == tip)
    throw Error("the " + std::string(f == "link" ? "link" : "reaction link") +
                    "'s two points are the same point '" + pivot + "'",
                field);
  const PointMap& t = point(tip, (f + "[1]").c_str());  // the tip first, as before
  const PointMap& p = point(pivot, (f + "[0]").c_str());
  return PointMap::difference(t, p);
}

ModelBuilder& ModelBuilder::add_constraint(std::unique_ptr<ConstraintElement> e) {
  if (!e) throw Error("null constraint element", "constraint");
  impl_->check_unique_constraint(e->name());
  impl_->push(std::move(e));
  return *this;
}

ModelBuilder& ModelBuilder::add_input(std::unique_ptr<InputElement> e) {
  if (!e) throw Error("null input element", "input");
  impl_->check_unique_input(e->name());
  impl_->push(std::move(e));
  return *this;
}

ModelBuilder& ModelBuilder::add_output(const std::string& name, const std::string& expression) {
  impl_->check_new_name(name, "name");
  if (!impl_->output_names.insert(name).second)
    throw Error("output '" + name + "' is defined twice", "name");
  if (expression.empty()) throw Error("expression must not be empty", "expression");
  impl_->outputs.push_back({name, expression});
  return *this;
}

ModelBuilder& ModelBuilder::set_initial_position(const std::string& coordinate, double position) {
  const int i = impl_->coordinate(coordinate, "initial.positions");
  require_position(position, "initial.positions." + coordinate);
  impl_->q0[i] = position;
  return *this;
}

ModelBuilder& ModelBuilder::set_initial_velocity(const std::string& coordinate, double velocity) {
  const int i = impl_->coordinate(coordinate, "initial.velocities");
  require_position(velocity, "initial.velocities." + coordinate);
  impl_->v0[i] = velocity;
  return *this;
}

int ModelBuilder::coordinate(const std::string& name) const {
  return impl_->coordinate(name, "coordinate");
}

const PointMap& ModelBuilder::point(const std::string& name) const {
  return impl_->point(name, "point");
}

int ModelBuilder::coordinate_count() const {
  return static_cast<int>(impl_->model.coordinates_.size());
}

Model ModelBuilder::build() {
  auto& I = *impl_;
  Model& md = I.model;
  const int n = static_cast<int>(md.coordinates_.size());
  if (n == 0) throw Error("the model has no coordinates", "elements");

  // M = sum over bodies of T^T Mb T and Q_g = sum T^T (G g), T stacking the bodies' point maps,
  // scattered term by term (a body touches a handful of coordinates).
  md.M_ = Eigen::MatrixXd::Zero(n, n);
  md.Qg_ = Eigen::VectorXd::Zero(n);
  const int d = I.dim;
  for (const auto& rec : I.masses) {
    const Eigen::VectorXd fg = rec.G * Eigen::VectorXd(md.gravity_);
    for (size_t a = 0; a < rec.points.size(); ++a) {
      for (const auto& ta : rec.points[a].terms) {
        md.Qg_[ta.index] += ta.direction.dot(fg.segment(a * d, d));
        for (size_t b = 0; b < rec.points.size(); ++b) {
          const SpatialMatrix Mab = rec.Mb.block(a * d, b * d, d, d);
          for (const auto& tb : rec.points[b].terms)
            md.M_(ta.index, tb.index) += ta.direction.dot(Mab * tb.direction);
        }
      }
    }
  }
  for (const auto& [idx, inertia] : I.drums) md.M_(idx, idx) += inertia;

  md.m_ = 0;
  md.constraint_rows_.clear();
  md.constraint_names_.clear();
  for (const auto& c : md.constraints_) {
    md.constraint_rows_.push_back(md.m_);
    if (c->rows() == 1) {
      md.constraint_names_.push_back(c->name());
    } else {
      for (int r = 0; r < c->rows(); ++r)
        md.constraint_names_.push_back(c->name() + "." + std::to_string(r));
    }
    md.m_ += c->rows();
  }
  md.input_names_.clear();
  for (const auto& u : md.inputs_) md.input_names_.push_back(u->name());

  for (const auto& name : I.point_order) md.points_.push_back(I.point_by_name.at(name));

  md.q0_ = Eigen::Map<const Eigen::VectorXd>(I.q0.data(), n);
  md.v0_ = Eigen::Map<const Eigen::VectorXd>(I.v0.data(), n);

  // Servo outputs.
  const char* comp2[] = {"x", "z"};
  const char* comp3[] = {"x", "y", "z"};
  NameResolver resolve = [&](const std::string& name, LinearForm& f) {
    if (const auto c = I.coordinate_index.find(name); c != I.coordinate_index.end()) {
      f.coefficients = Eigen::VectorXd::Unit(n, c->second);
      f.constant = 0.0;
      return true;
    }
    const auto dot = name.rfind('.');
    if (dot == std::string::npos) return false;
    const std::string pname = name.substr(0, dot), comp = name.substr(dot + 1);
    const PointMap* p = nullptr;
    if (const auto found = I.point_by_name.find(pname); found != I.point_by_name.end())
      p = &found->second;
    else if (const auto vec = I.vector_by_name.find(pname); vec != I.vector_by_name.end())
      p = &vec->second;
    else
      return false;
    for (int k = 0; k < I.dim; ++k) {
      if (comp == (I.dim == 2 ? comp2[k] : comp3[k])) {
        f.coefficients = p->matrix(n).row(k).transpose();
        f.constant = p->offset[k];
        return true;
      }
    }
    return false;
  };
  md.A_h_.resize(static_cast<Eigen::Index>(I.outputs.size()), n);
  md.b_h_.resize(static_cast<Eigen::Index>(I.outputs.size()));
  for (size_t k = 0; k < I.outputs.size(); ++k) {
    LinearForm f;
    try {
      f = parse_linear_expression(I.outputs[k].second, n, resolve);
    } catch (const Error& e) {
      throw Error(e.description(), "outputs." + I.outputs[k].first);
    }
    md.outputs_.push_back({I.outputs[k].first, I.outputs[k].second, f.coefficients, f.constant});
    md.A_h_.row(static_cast<Eigen::Index>(k)) = f.coefficients.transpose();
    md.b_h_[static_cast<Eigen::Index>(k)] = f.constant;
  }

  // Checks at the nominal initial configuration.
  for (const auto& [name, pts] : I.line_ends) {
    const SpatialVector d = I.point_by_name.at(pts.second).position(md.q0_) -
                            I.point_by_name.at(pts.first).position(md.q0_);
    if (d.norm() < 1e-9)
      throw Error("the end points '" + pts.first + "' and '" + pts.second +
                      "' coincide at the initial configuration (cable direction undefined)",
                  name);
  }
  if (md.m_ > n)
    throw Error("more constraint equations (" + std::to_string(md.m_) + ") than coordinates (" +
                    std::to_string(n) + ")",
                "elements");
  // the rigid body each coordinate belongs to (a body's inertia is the likelier culprit of a
  // singular mass matrix than the point that introduced the coordinate)
  std::vector<std::string> body_of(static_cast<size_t>(n));
  for (const auto& rec : I.masses)
    if (rec.points.size() > 1)
      for (const auto& p : rec.points)
        for (const auto& t : p.terms) body_of[static_cast<size_t>(t.index)] = rec.body;
  check_initial_configuration(md, I.coordinate_owner, body_of);

  Model out = std::move(md);
  impl_ = std::make_unique<Impl>();
  impl_->dim = out.dim_;
  return out;
}

}  // namespace underact
