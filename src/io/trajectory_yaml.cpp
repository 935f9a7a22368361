#include "trajectory_yaml.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

#include "underact/core/resource_limits.hpp"
#include "underact/io/csv.hpp"
#include "underact/model/periodic_trajectory.hpp"
#include "underact/model/spline_trajectory.hpp"
#include "underact/studies/closed_form.hpp"

namespace underact::io {
namespace {

// The crosses of the sixth-degree fit when the file gives none: the segment's end points and
// the midpoint, (s, f) = (0, 0), (1/2, 1/2), (1, 1) (symmetric: the fit is the C2 quintic).
const std::vector<std::pair<double, double>> kDefaultCrosses = {{0, 0}, {0.5, 0.5}, {1, 1}};

// k of a rest-to-rest shape name c1 .. c8, 0 for any other name.
int rest_to_rest_order(const std::string& shape) {
  return shape.size() == 2 && shape[0] == 'c' && shape[1] >= '1' && shape[1] <= '8' ? shape[1] - '0'
                                                                                    : 0;
}

TrajectoryPtr segment(const YamlReader& r, const YAML::Node& node, const std::string& path,
                      const std::string& shape, double t0, double t1, double p0, double p1,
                      const std::vector<std::pair<double, double>>& crosses) {
  try {
    if (shape == "sixth_degree") return sixth_degree_fit(t0, t1, p0, p1, crosses);
    if (const int k = rest_to_rest_order(shape)) return rest_to_rest(t0, t1, p0, p1, k);
  } catch (const Error& e) {
    const bool keyed = node.IsMap() && !e.field().empty() && node[e.field()].IsDefined();
    r.fail(keyed ? node[e.field()] : node, keyed ? YamlReader::join(path, e.field()) : path,
           e.description());
  }
  r.fail(node, YamlReader::join(path, "shape"),
         "unknown shape '" + excerpt(shape) +
             "' (known: c1 .. c8, c2 = quintic, c4 = degree 9, sixth_degree)");
}

std::vector<std::pair<double, double>> read_crosses(const YamlReader& r, const YAML::Node& n,
                                                    const std::string& path) {
  if (!n.IsDefined()) return kDefaultCrosses;
  if (!n.IsSequence()) r.fail(n, path, "expected a list of [s, f] pairs");
  std::vector<std::pair<double, double>> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const auto v = r.numbers(n[i], YamlReader::index(path, i), 2);
    out.push_back({v[0], v[1]});
  }
  return out;
}

// The continuity order of a shape name c1 .. c8.
int shape_order(const YamlReader& r, const YAML::Node& node, const std::string& path,
                const std::string& fallback) {
  const std::string shape = node["shape"].IsDefined()
                                ? r.string(node["shape"], YamlReader::join(path, "shape"))
                                : fallback;
  if (const int k = rest_to_rest_order(shape)) return k;
  r.fail(node["shape"].IsDefined() ? node["shape"] : node, YamlReader::join(path, "shape"),
         "unknown blend shape '" + excerpt(shape) + "' (known: c1 .. c8)");
}

// A periodic motion blended in from rest at t0 and out to rest at t1 (model/periodic_trajectory).
TrajectoryPtr periodic(const YamlReader& r, const YAML::Node& node, const std::string& path,
                       TrajectoryPtr motion, const std::string& default_shape) {
  const double t0 = r.number(node, "t0", path, 0.0), blend = r.number(node, "blend", path, 0.0);
  const double offset = r.number(node, "offset", path, 0.0);
  if (blend == 0.0 && node["t1"].IsDefined())
    r.fail(node["t1"], YamlReader::join(path, "t1"),
           "an end needs a blend (s) to come to rest in: give 'blend'");
  const double t1 = node["t1"].IsDefined() ? r.number(node["t1"], YamlReader::join(path, "t1"))
                                           : std::numeric_limits<double>::infinity();
  if (blend != 0.0 && !node["t0"].IsDefined())
    r.fail(node, YamlReader::join(path, "t0"), "a blend needs the start time 't0' (s)");
  return blended(std::move(motion), offset, t0, t1, blend,
                 shape_order(r, node, path, default_shape));
}

// A spline through waypoints (model/spline_trajectory.hpp).
TrajectoryPtr read_waypoints(const YamlReader& r, const YAML::Node& node, const std::string& path) {
  auto num = [&](const char* key) {
    return r.number(r.require(node, key, path), YamlReader::join(path, key));
  };
  auto opt = [&](const char* key, double fallback) { return r.number(node, key, path, fallback); };
  r.check_keys(node, {"kind", "times", "values", "speed", "t0", "continuity"}, path);
  const YAML::Node v = r.require(node, "values", path);
  if (v.IsSequence() && v.size() > static_cast<size_t>(limits::kMaxTrajectoryParts))
    r.fail(v, YamlReader::join(path, "values"),
           "more than " + std::to_string(limits::kMaxTrajectoryParts) + " waypoints");
  const std::vector<double> values = r.numbers(v, YamlReader::join(path, "values"), -1);
  if (node["times"].IsDefined() == node["speed"].IsDefined())
    r.fail(node, YamlReader::join(path, "times"),
           "give either 'times' (s, one per value) or a mean 'speed' (units/s, with 't0')");
  std::vector<double> times;
  if (node["times"].IsDefined()) {
    if (node["t0"].IsDefined())
      r.fail(node["t0"], YamlReader::join(path, "t0"), "'t0' goes with 'speed', not 'times'");
    times = r.numbers(node["times"], YamlReader::join(path, "times"), -1);
  } else {
    times = waypoint_times(values, num("speed"), opt("t0", 0.0));
  }
  const double c = opt("continuity", 6.0);
  if (c != std::floor(c) || c < 0 || c > 100)
    r.fail(node["continuity"], YamlReader::join(path, "continuity"), "must be an even integer");
  return waypoint_spline(times, values, static_cast<int>(c));
}

// A spline fitted to a reference sampled in a CSV (model/spline_trajectory.hpp).
TrajectoryPtr read_sampled(const YamlReader& r, const YAML::Node& node, const std::string& path) {
  auto opt = [&](const char* key, double fallback) { return r.number(node, key, path, fallback); };
  // a reference sampled in a CSV, fitted by a spline of the given continuity
  r.check_keys(
      node, {"kind", "file", "column", "time_column", "continuity", "knot_spacing", "ends"}, path);
  const std::string file = r.string(r.require(node, "file", path), YamlReader::join(path, "file"));
  const std::string column =
      r.string(r.require(node, "column", path), YamlReader::join(path, "column"));
  const std::string time_column =
      node["time_column"].IsDefined()
          ? r.string(node["time_column"], YamlReader::join(path, "time_column"))
          : std::string("t");
  const std::string other =
      (std::filesystem::path(r.file()).parent_path() / file).lexically_normal().string();
  CsvSamples samples;
  try {
    samples = read_csv_samples(other, time_column, column);
  } catch (const Error& e) {
    if (e.line() > 0) throw;  // a problem inside the CSV, placed there
    r.fail(node["file"], YamlReader::join(path, "file"),
           "the samples file '" + other + "': " + e.description());
  }
  if (samples.t.size() > limits::kMaxReferenceSamples)
    r.fail(node["file"], YamlReader::join(path, "file"),
           std::to_string(samples.t.size()) + " samples: at most " +
               std::to_string(limits::kMaxReferenceSamples));
  const double c = opt("continuity", 6.0);
  if (c != std::floor(c) || c < 1 || c > kMaxSplineContinuity)
    r.fail(node["continuity"], YamlReader::join(path, "continuity"),
           "must be an integer 1 .. " + std::to_string(kMaxSplineContinuity));
  const double span = samples.t.back() - samples.t.front();
  const double spacing =
      opt("knot_spacing", 10.0 * span / static_cast<double>(samples.t.size() - 1));
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    r.fail(node["knot_spacing"], YamlReader::join(path, "knot_spacing"), "must be positive, s");
  const double segments = std::max(1.0, std::round(span / spacing));
  if (segments > limits::kMaxTrajectoryParts)
    r.fail(node["knot_spacing"].IsDefined() ? node["knot_spacing"] : node,
           YamlReader::join(path, "knot_spacing"),
           "more than " + std::to_string(limits::kMaxTrajectoryParts) + " knot intervals");
  std::vector<double> knots;
  for (int i = 0; i <= static_cast<int>(segments); ++i)
    knots.push_back(samples.t.front() + span * i / segments);
  knots.back() = samples.t.back();
  const std::string ends = node["ends"].IsDefined()
                               ? r.string(node["ends"], YamlReader::join(path, "ends"))
                               : std::string("free");
  if (ends != "free" && ends != "rest")
    r.fail(node["ends"], YamlReader::join(path, "ends"), "must be free or rest");
  try {
    return fit_spline(samples.t, samples.y, knots, static_cast<int>(c),
                      ends == "rest" ? static_cast<int>(c) : 0, file + ", column " + column);
  } catch (const Error& e) {
    r.fail(node["knot_spacing"].IsDefined() ? node["knot_spacing"] : node["file"],
           YamlReader::join(path, node["knot_spacing"].IsDefined() ? "knot_spacing" : "file"),
           e.description());
  }
}

}  // namespace

TrajectoryPtr read_trajectory(const YamlReader& r, const YAML::Node& node, const std::string& path,
                              const std::string& default_shape) {
  if (!node.IsDefined() || node.IsNull()) r.fail(node, path, "missing trajectory");
  if (node.IsScalar()) return constant(r.number(node, path));
  if (node.IsSequence()) r.fail(node, path, "expected a number or a mapping with 'kind'");
  const std::string kind =
      excerpt(r.string(r.require(node, "kind", path), YamlReader::join(path, "kind")));
  auto num = [&](const char* key) {
    return r.number(r.require(node, key, path), YamlReader::join(path, key));
  };
  auto opt = [&](const char* key, double fallback) { return r.number(node, key, path, fallback); };
  try {
    if (kind == "constant") {
      r.check_keys(node, {"kind", "value"}, path);
      return constant(num("value"));
    }
    if (kind == "ramp") {
      r.check_keys(node, {"kind", "value", "slope", "t0"}, path);
      return ramp(num("value"), num("slope"), opt("t0", 0.0));
    }
    if (kind == "atan_step") {
      r.check_keys(node, {"kind", "amplitude", "rate", "centre", "offset"}, path);
      return affine(atan_step(num("amplitude"), num("rate"), num("centre")), 1.0,
                    opt("offset", 0.0));
    }
    if (kind == "polynomial") {
      r.check_keys(node, {"kind", "coefficients", "t0"}, path);
      const YAML::Node c = r.require(node, "coefficients", path);
      if (c.IsSequence() && c.size() > static_cast<size_t>(limits::kMaxPolynomialCoefficients))
        r.fail(c, YamlReader::join(path, "coefficients"),
               std::to_string(c.size()) + " coefficients: at most " +
                   std::to_string(limits::kMaxPolynomialCoefficients));
      return polynomial(r.numbers(c, YamlReader::join(path, "coefficients"), -1), opt("t0", 0.0));
    }
    if (kind == "rest_to_rest") {
      r.check_keys(node, {"kind", "t0", "t1", "from", "to", "shape", "crosses"}, path);
      const std::string shape = node["shape"].IsDefined()
                                    ? r.string(node["shape"], YamlReader::join(path, "shape"))
                                    : default_shape;
      return segment(r, node, path, shape, num("t0"), num("t1"), num("from"), num("to"),
                     read_crosses(r, node["crosses"], YamlReader::join(path, "crosses")));
    }
    if (kind == "moves") {
      // A sequence of rest-to-rest moves [t0, t1, to] from `from`, holding in between.
      r.check_keys(node, {"kind", "from", "shape", "moves", "crosses"}, path);
      const std::string shape = node["shape"].IsDefined()
                                    ? r.string(node["shape"], YamlReader::join(path, "shape"))
                                    : default_shape;
      const auto crosses = read_crosses(r, node["crosses"], YamlReader::join(path, "crosses"));
      double p = num("from");
      const YAML::Node moves = r.require(node, "moves", path);
      if (!moves.IsSequence() || moves.size() == 0)
        r.fail(moves, YamlReader::join(path, "moves"), "expected a list of [t0, t1, to]");
      if (moves.size() > static_cast<size_t>(limits::kMaxTrajectoryParts))
        r.fail(moves, YamlReader::join(path, "moves"),
               "more than " + std::to_string(limits::kMaxTrajectoryParts) + " moves");
      std::vector<double> starts;
      std::vector<TrajectoryPtr> pieces;
      double last_end = -1e300;
      for (size_t i = 0; i < moves.size(); ++i) {
        const std::string mp = YamlReader::index(YamlReader::join(path, "moves"), i);
        const auto m = r.numbers(moves[i], mp, 3);
        if (!(m[0] >= last_end))
          r.fail(moves[i], mp, "moves must not overlap and must be in order");
        starts.push_back(m[0]);
        pieces.push_back(segment(r, moves[i], mp, shape, m[0], m[1], p, m[2], crosses));
        p = m[2];
        last_end = m[1];
      }
      return std::make_shared<Piecewise>(std::move(starts), std::move(pieces));
    }
    if (kind == "sine") {
      // offset + amplitude sin(2 pi frequency (t - t0) + phase), blended
      r.check_keys(
          node, {"kind", "amplitude", "frequency", "phase", "offset", "t0", "t1", "blend", "shape"},
          path);
      const double a = num("amplitude"), phase = opt("phase", 0.0);
      if (!std::isfinite(phase))
        r.fail(node["phase"], YamlReader::join(path, "phase"), "must be finite");
      return periodic(r, node, path,
                      fourier_series(num("frequency"), {a * std::sin(phase)}, {a * std::cos(phase)},
                                     opt("t0", 0.0)),
                      default_shape);
    }
    if (kind == "fourier") {
      r.check_keys(
          node, {"kind", "frequency", "cos", "sin", "offset", "t0", "t1", "blend", "shape"}, path);
      auto list = [&](const char* key) {
        const YAML::Node c = node[key];
        if (!c.IsDefined()) return std::vector<double>{};
        if (c.IsSequence() && c.size() > static_cast<size_t>(limits::kMaxTrajectoryParts))
          r.fail(c, YamlReader::join(path, key),
                 "more than " + std::to_string(limits::kMaxTrajectoryParts) + " harmonics");
        return r.numbers(c, YamlReader::join(path, key), -1);
      };
      if (!node["cos"].IsDefined() && !node["sin"].IsDefined())
        r.fail(node, YamlReader::join(path, "sin"),
               "give the harmonics' amplitudes: 'cos' and/or 'sin' (lists, k = 1, 2, ...)");
      return periodic(r, node, path,
                      fourier_series(num("frequency"), list("cos"), list("sin"), opt("t0", 0.0)),
                      default_shape);
    }
    if (kind == "waypoints") return read_waypoints(r, node, path);
    if (kind == "sampled") return read_sampled(r, node, path);
    if (kind == "sum") {
      r.check_keys(node, {"kind", "terms"}, path);
      const YAML::Node t = r.require(node, "terms", path);
      if (!t.IsSequence() || t.size() == 0)
        r.fail(t, YamlReader::join(path, "terms"), "expected a list of trajectories");
      if (t.size() > static_cast<size_t>(limits::kMaxTrajectoryParts))
        r.fail(t, YamlReader::join(path, "terms"),
               "more than " + std::to_string(limits::kMaxTrajectoryParts) + " terms");
      std::vector<TrajectoryPtr> terms;
      for (size_t i = 0; i < t.size(); ++i)
        terms.push_back(read_trajectory(
            r, t[i], YamlReader::index(YamlReader::join(path, "terms"), i), default_shape));
      return sum(std::move(terms));
    }
    if (kind == "double_pendulum_climber") {
      // the climber of the double pendulum's closed form along a path given inline (YAML
      // anchors and aliases can share the task's own trajectories)
      r.check_keys(node, {"kind", "component", "x", "y", "z", "h_cc", "m_su", "m_cc", "g"}, path);
      const std::string c =
          r.string(r.require(node, "component", path), YamlReader::join(path, "component"));
      if (c != "x" && c != "y")
        r.fail(node["component"], YamlReader::join(path, "component"), "must be x or y");
      auto part = [&](const char* key) {
        return read_trajectory(r, r.require(node, key, path), YamlReader::join(path, key),
                               default_shape);
      };
      return double_pendulum_climber(part("x"), part("y"), part("z"), part("h_cc"), num("m_su"),
                                     num("m_cc"), opt("g", 9.81), c == "x" ? 0 : 1);
    }
  } catch (const Error& e) {
    if (!e.file().empty()) throw;
    r.fail(node, YamlReader::join(path, e.field()), e.description());
  }
  r.fail(node["kind"], YamlReader::join(path, "kind"),
         "unknown trajectory kind '" + kind +
             "' (known: constant, ramp, atan_step, polynomial, rest_to_rest, moves, sine, fourier, "
             "waypoints, sampled, sum, double_pendulum_climber)");
}

}  // namespace underact::io
