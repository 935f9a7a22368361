// The force elements of ModelBuilder: spring-dampers between points and on coordinates, elastic
// cables, torsion springs and friction at joints, and the winch motor (docs/model.md, "Force
// elements").
#include <optional>

#include "builder_impl.hpp"
#include "underact/model/force_elements.hpp"

namespace underact {
using namespace builder_detail;

namespace {

// The law's numbers checked: finite, non-negative, friction with its speed, rests in range; the
// fields named as the model format names them (`rest` and `damping` differ by kind).
ForceLaw checked_law(const SpringLaw& s, bool friction, const char* rest_key) {
  const char* damping_key = friction ? "viscous" : "damping";
  require_nonnegative(s.stiffness, "stiffness", "stiffness");
  require_nonnegative(s.damping, damping_key, "damping");
  require_position(s.rest, rest_key);
  require_nonnegative(s.coulomb, "coulomb", "Coulomb friction");
  if (s.stiffness > limits::kMaxNumber) throw Error("beyond 1e12", "stiffness");
  if (s.damping > limits::kMaxNumber) throw Error("beyond 1e12", damping_key);
  if (s.coulomb > limits::kMaxNumber) throw Error("beyond 1e12", "coulomb");
  if (!friction && s.coulomb > 0.0)
    throw Error("a spring takes no Coulomb friction (use a friction element)", "coulomb");
  if (s.coulomb > 0.0) require_positive(s.coulomb_speed, "speed", "the regularisation speed");
  ForceLaw law;
  law.stiffness = s.stiffness;
  law.damping = s.damping;
  law.rest = s.rest;
  law.coulomb = s.coulomb;
  law.coulomb_speed = s.coulomb > 0.0 ? s.coulomb_speed : 0.0;
  return law;
}

}  // namespace

ModelBuilder& ModelBuilder::add_spring(const std::string& name, const std::string& a,
                                       const std::string& b, const SpringLaw& s) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_force(name);
  I.check_two_points(a, b);
  ForceLaw law = checked_law(s, false, "rest_length");
  require_nonnegative(s.rest, "rest_length", "rest length");
  I.push(std::make_unique<MeasureForce>(
      name, std::make_unique<LengthMeasure>(I.point(a, "points"), I.point(b, "points")), law));
  I.line_element(name, ElementKind::Spring, a, b);
  return *this;
}

ModelBuilder& ModelBuilder::add_elastic_cable(const std::string& name, const std::string& a,
                                              const std::string& b, const SpringLaw& s,
                                              const std::string& drum, double radius) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_force(name);
  I.check_two_points(a, b);
  ForceLaw law = checked_law(s, false, drum.empty() ? "rest_length" : "offset");
  if (!(s.stiffness > 0.0)) throw Error("an elastic cable needs a positive stiffness", "stiffness");
  law.tension_only = true;
  int d = -1;
  if (!drum.empty()) {
    d = I.coordinate(drum, "drum");
    if (!I.is_drum(d)) throw Error("coordinate '" + drum + "' is not a drum", "drum");
    require_length(radius, "radius", "drum radius");
  } else {
    require_nonnegative(s.rest, "rest_length", "rest length");
  }
  I.push(std::make_unique<MeasureForce>(
      name,
      std::make_unique<LengthMeasure>(I.point(a, "points"), I.point(b, "points"), d,
                                      d >= 0 ? radius : 0.0),
      law));
  I.line_element(name, ElementKind::ElasticCable, a, b);
  return *this;
}

ModelBuilder& ModelBuilder::add_coordinate_spring(const std::string& name,
                                                  const std::string& coordinate,
                                                  const SpringLaw& s) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_force(name);
  const ForceLaw law = checked_law(s, false, "rest");
  const int i = I.coordinate(coordinate, "coordinate");
  I.push(std::make_unique<MeasureForce>(name, std::make_unique<CoordinateMeasure>(i), law));
  return *this;
}

ModelBuilder& ModelBuilder::add_friction(const std::string& name, const std::string& coordinate,
                                         const SpringLaw& s) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_force(name);
  if (s.stiffness != 0.0) throw Error("friction has no stiffness (use a spring)", "stiffness");
  const ForceLaw law = checked_law(s, true, "rest");
  const int i = I.coordinate(coordinate, "coordinate");
  I.push(std::make_unique<MeasureForce>(name, std::make_unique<CoordinateMeasure>(i), law));
  return *this;
}

std::unique_ptr<ScalarMeasure> ModelBuilder::Impl::joint_measure(const JointLinks& j) const {
  const PointMap link = joint_link(j.pivot, j.tip, "link");
  std::optional<PointMap> reaction;
  if (!j.reaction_pivot.empty() || !j.reaction_tip.empty())
    reaction = joint_link(j.reaction_pivot, j.reaction_tip, "reaction");
  const JointAxis k = joint_axis(j.axis, "axis");
  return std::make_unique<JointAngleMeasure>(link, reaction ? &*reaction : nullptr, k.cross,
                                             k.projector, k.e1, k.e2);
}

ModelBuilder& ModelBuilder::add_torsion_spring(const std::string& name, const JointLinks& j,
                                               const SpringLaw& s) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_force(name);
  const ForceLaw law = checked_law(s, false, "rest_angle");
  I.push(std::make_unique<MeasureForce>(name, I.joint_measure(j), law));
  I.line_ends.push_back({name, {j.pivot, j.tip}});
  if (!j.reaction_pivot.empty()) I.line_ends.push_back({name, {j.reaction_pivot, j.reaction_tip}});
  return *this;
}

ModelBuilder& ModelBuilder::add_joint_friction(const std::string& name, const JointLinks& j,
                                               const SpringLaw& s) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_force(name);
  if (s.stiffness != 0.0) throw Error("friction has no stiffness (use a spring)", "stiffness");
  const ForceLaw law = checked_law(s, true, "rest_angle");
  I.push(std::make_unique<MeasureForce>(name, I.joint_measure(j), law));
  I.line_ends.push_back({name, {j.pivot, j.tip}});
  if (!j.reaction_pivot.empty()) I.line_ends.push_back({name, {j.reaction_pivot, j.reaction_tip}});
  return *this;
}

ModelBuilder& ModelBuilder::add_winch(const std::string& name, const std::string& drum,
                                      double radius) {
  auto& I = *impl_;
  I.check_new_name(name, "name");
  I.check_unique_input(name);
  const int d = I.coordinate(drum, "drum");
  if (!I.is_drum(d)) throw Error("coordinate '" + drum + "' is not a drum", "drum");
  require_length(radius, "radius", "drum radius");
  I.push(std::make_unique<ForceInput>(name, d, -radius));
  return *this;
}

ModelBuilder& ModelBuilder::add_force_element(std::unique_ptr<ForceElement> e) {
  if (!e) throw Error("null force element", "force");
  impl_->check_new_name(e->name(), "name");
  impl_->check_unique_force(e->name());
  impl_->push(std::move(e));
  return *this;
}

}  // namespace underact
