// The model as a picture (model/sketch.hpp): the sketch the builder recorded, every point map,
// and the outputs that are the position of a point.
#include "underact/model/sketch.hpp"

#include <cmath>
#include <map>

#include "underact/core/names.hpp"
#include "underact/model/model.hpp"

namespace underact {

namespace {

// Whether d is the unit vector along axis a.
bool is_axis(const SpatialVector& d, int a) {
  for (Eigen::Index k = 0; k < d.size(); ++k)
    if (d[k] != (k == a ? 1.0 : 0.0)) return false;
  return true;
}

// The coordinate that moves point p along axis a alone (a point's own coordinate), or -1.
int own_coordinate(const PointMap& p, int a) {
  for (const PointTerm& t : p.terms)
    if (is_axis(t.direction, a)) return t.index;
  return -1;
}

void add_map(Record& r, const PointMap& p, const Model& model) {
  r.numbers("offset", std::vector<double>(p.offset.data(), p.offset.data() + p.offset.size()));
  std::vector<std::string> coordinates;
  std::vector<std::vector<double>> directions;
  for (const PointTerm& t : p.terms) {
    coordinates.push_back(model.coordinate_names()[size_t(t.index)]);
    directions.emplace_back(t.direction.data(), t.direction.data() + t.direction.size());
  }
  r.texts("coordinates", std::move(coordinates));
  r.rows("directions", std::move(directions));
}

}  // namespace

std::vector<OutputPoint> output_points(const Model& model) {
  const int dim = model.dim(), n = model.n();
  // delta[a]: every point's own coordinates along axis a moved by 1 (a translation of the model)
  std::vector<Eigen::VectorXd> delta(size_t(dim), Eigen::VectorXd::Zero(n));
  for (const PointMap& p : model.points())
    for (int a = 0; a < dim; ++a)
      if (const int i = own_coordinate(p, a); i >= 0) delta[size_t(a)][i] = 1.0;
  // each output along one axis, with its weights on the points' own coordinates
  struct Candidate {
    int output, axis;
    std::map<std::string, double> weights;
  };
  std::vector<Candidate> candidates;
  constexpr double tol = 1e-12;
  for (int k = 0; k < model.output_count(); ++k) {
    const Eigen::VectorXd& c = model.outputs()[size_t(k)].coefficients;
    int axis = -1;
    bool clean = true;
    for (int a = 0; a < dim; ++a) {
      const double r = c.dot(delta[size_t(a)]);
      if (std::abs(r - 1.0) < tol && axis < 0)
        axis = a;
      else if (std::abs(r) > tol)
        clean = false;
    }
    if (axis < 0 || !clean) continue;
    Candidate cand{k, axis, {}};
    for (const PointMap& p : model.points())
      if (const int i = own_coordinate(p, axis); i >= 0 && c[i] != 0.0) cand.weights[p.name] = c[i];
    candidates.push_back(std::move(cand));
  }
  auto alike = [&](const Candidate& x, const Candidate& y) {
    if (x.weights.size() != y.weights.size()) return false;
    for (const auto& [name, w] : x.weights) {
      const auto it = y.weights.find(name);
      if (it == y.weights.end() || std::abs(it->second - w) > tol) return false;
    }
    return true;
  };
  std::vector<OutputPoint> points;
  std::vector<bool> used(candidates.size(), false);
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (used[i]) continue;
    std::vector<int> by_axis(size_t(dim), -1);
    by_axis[size_t(candidates[i].axis)] = int(i);
    for (size_t j = i + 1; j < candidates.size(); ++j)
      if (!used[j] && by_axis[size_t(candidates[j].axis)] < 0 &&
          alike(candidates[i], candidates[j]))
        by_axis[size_t(candidates[j].axis)] = int(j);
    bool complete = true;
    for (int j : by_axis) complete = complete && j >= 0;
    if (!complete) continue;
    OutputPoint op;
    for (int j : by_axis) {
      used[size_t(j)] = true;
      const std::string& name = model.outputs()[size_t(candidates[size_t(j)].output)].name;
      op.outputs.push_back(name);
      op.name += (op.name.empty() ? "" : ",") + name;
    }
    points.push_back(std::move(op));
  }
  return points;
}

Record scene_record(const Model& model) {
  Record r;
  r.text("model", model.name());
  r.integer("dimension", model.dim());
  r.texts("coordinates", model.coordinate_names());
  std::map<std::string, double> masses;
  for (const BodyInfo& b : model.bodies())
    if (b.kind != ElementKind::RigidBody2D && b.kind != ElementKind::RigidBody3D &&
        b.kind != ElementKind::Drum)
      masses[b.name] = b.mass;
  for (const PointMap& p : model.points()) {
    Record& x = r.append("points");
    x.text("name", p.name);
    add_map(x, p, model);
    const auto m = masses.find(p.name);
    x.number("mass", m == masses.end() ? 0.0 : m->second);
  }
  const ModelSketch& s = model.sketch();
  for (const SketchBody& b : s.bodies) {
    Record& x = r.append("bodies");
    x.text("name", b.name);
    x.text("kind", std::string(name_of(b.kind)));
    x.texts("points", b.points);
    for (const PointMap& f : b.frame) add_map(x.append("frame"), f, model);
  }
  for (const SketchLine& l : s.lines) {
    Record& x = r.append("lines");
    x.text("name", l.name);
    x.text("kind", std::string(name_of(l.kind)));
    x.texts("points", {l.a, l.b});
    // the column of its force: an input's value, a force element's force
    const bool input = l.kind == ElementKind::Cable || l.kind == ElementKind::LinkForce;
    const bool force = l.kind == ElementKind::Spring || l.kind == ElementKind::ElasticCable;
    x.text("column", input ? "u:" + l.name : force ? "f:" + l.name : "");
    x.flag("tension_only", l.kind == ElementKind::Cable || l.kind == ElementKind::ElasticCable);
  }
  for (const SketchArrow& a : s.arrows) {
    Record& x = r.append("arrows");
    x.text("input", a.input);
    x.text("kind", std::string(name_of(a.kind)));
    x.text("column", "u:" + a.input);
    x.flag("torque", a.kind == ElementKind::BodyTorque);
    add_map(x.nested("at"), a.at, model);
    add_map(x.nested("along"), a.along, model);
  }
  std::vector<std::string> outputs = model.output_names();
  r.texts("outputs", outputs);
  r.texts("inputs", model.input_names());
  for (const OutputPoint& p : output_points(model)) {
    Record& x = r.append("output_points");
    x.text("name", p.name);
    x.texts("outputs", p.outputs);
  }
  return r;
}

}  // namespace underact
