#include "underact/io/model_yaml.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "model_document.hpp"
#include "trajectory_yaml.hpp"
#include "underact/model/builder.hpp"
#include "underact/io/text_file.hpp"
#include "underact/core/resource_limits.hpp"

namespace underact::io {
namespace {

SpatialVector to_spatial(const std::vector<double>& v) {
  SpatialVector s(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) s[static_cast<Eigen::Index>(i)] = v[i];
  return s;
}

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

void read_element(YamlReader& r, ModelBuilder& b, const YAML::Node& e, const std::string& path,
                  int dim) {
  r.require_map(e, path);
  const std::string kind = r.string(r.require(e, "kind", path), YamlReader::join(path, "kind"));
  auto str = [&](const char* key) {
    return r.string(r.require(e, key, path), YamlReader::join(path, key));
  };
  auto num = [&](const char* key) {
    return r.number(r.require(e, key, path), YamlReader::join(path, key));
  };
  auto vec = [&](const char* key) {
    return to_spatial(r.numbers(r.require(e, key, path), YamlReader::join(path, key), dim));
  };
  // A list of numbers of any length (a body-frame position: 2 on a planar body, 3 in space).
  auto free_vec = [&](const char* key) {
    return to_spatial(r.numbers(r.require(e, key, path), YamlReader::join(path, key), -1));
  };
  // `count` rows of 3 numbers (body-frame positions, directions).
  auto rows = [&](const char* key, size_t count) {
    const YAML::Node node = r.require(e, key, path);
    const std::string at = YamlReader::join(path, key);
    if (!node.IsSequence() || node.size() != count)
      r.fail(node, at, "expected a list of " + std::to_string(count) + " rows of 3 numbers");
    std::vector<SpatialVector> out;
    for (size_t k = 0; k < count; ++k)
      out.push_back(to_spatial(r.numbers(node[k], YamlReader::index(at, k), 3)));
    return out;
  };
  auto two_points = [&]() {
    return r.strings(r.require(e, "points", path), YamlReader::join(path, "points"), 2);
  };

  if (kind == "point") {
    r.check_keys(e, {"kind", "name", "coordinates", "mass"}, path);
    b.add_point(
        str("name"),
        r.strings(r.require(e, "coordinates", path), YamlReader::join(path, "coordinates"), dim),
        r.number(e, "mass", path, 0.0));
  } else if (kind == "anchor") {
    r.check_keys(e, {"kind", "name", "position"}, path);
    b.add_anchor(str("name"), vec("position"));
  } else if (kind == "carriage") {
    r.check_keys(e, {"kind", "name", "coordinate", "mass", "origin", "direction"}, path);
    b.add_carriage(str("name"), str("coordinate"), num("mass"), vec("origin"), vec("direction"));
  } else if (kind == "drum") {
    r.check_keys(e, {"kind", "coordinate", "inertia"}, path);
    b.add_drum(str("coordinate"), num("inertia"));
  } else if (kind == "rigid_body_2d") {
    r.check_keys(e, {"kind", "name", "points", "mass", "cg", "inertia", "length", "constraint"},
                 path);
    RigidBody2DSpec s;
    s.name = str("name");
    const auto pts = two_points();
    s.point_i = pts[0];
    s.point_j = pts[1];
    s.mass = num("mass");
    s.length = num("length");
    s.inertia = num("inertia");
    const auto cg = r.numbers(r.require(e, "cg", path), YamlReader::join(path, "cg"), 2);
    s.cg_xi = cg[0];
    s.cg_eta = cg[1];
    if (e["constraint"].IsDefined()) s.constraint = str("constraint");
    b.add_rigid_body_2d(s);
  } else if (kind == "rigid_body_3d") {
    r.check_keys(e, {"kind", "name", "points", "positions", "mass", "cg", "inertia"}, path);
    RigidBody3DSpec s;
    s.name = str("name");
    s.points = r.strings(r.require(e, "points", path), YamlReader::join(path, "points"), 4);
    s.positions = rows("positions", 4);
    s.mass = num("mass");
    s.cg = to_spatial(r.numbers(r.require(e, "cg", path), YamlReader::join(path, "cg"), 3));
    s.inertia = inertia_tensor(r, r.require(e, "inertia", path), YamlReader::join(path, "inertia"));
    b.add_rigid_body_3d(s);
  } else if (kind == "body_point") {
    r.check_keys(e, {"kind", "name", "body", "position"}, path);
    b.add_body_point(str("name"), str("body"), free_vec("position"));
  } else if (kind == "plane_point") {
    r.check_keys(e, {"kind", "name", "coordinates", "mass", "origin", "directions"}, path);
    const auto dirs = rows("directions", 2);
    b.add_plane_point(
        str("name"),
        r.strings(r.require(e, "coordinates", path), YamlReader::join(path, "coordinates"), 2),
        r.number(e, "mass", path, 0.0), vec("origin"), dirs[0], dirs[1]);
  } else if (kind == "body_vector") {
    r.check_keys(e, {"kind", "name", "body", "direction"}, path);
    b.add_body_vector(str("name"), str("body"), free_vec("direction"));
  } else if (kind == "body_force") {
    r.check_keys(e, {"kind", "name", "body", "position", "direction"}, path);
    b.add_body_force(str("name"), str("body"), free_vec("position"), free_vec("direction"));
  } else if (kind == "body_torque") {
    r.check_keys(e, {"kind", "name", "body", "axis"}, path);
    b.add_body_torque(str("name"), str("body"), free_vec("axis"));
  } else if (kind == "joint_torque") {
    r.check_keys(e, {"kind", "name", "link", "reaction", "axis"}, path);
    const auto link = r.strings(r.require(e, "link", path), YamlReader::join(path, "link"), 2);
    std::vector<std::string> reaction(2);
    if (e["reaction"].IsDefined())
      reaction = r.strings(e["reaction"], YamlReader::join(path, "reaction"), 2);
    SpatialVector axis(0);
    if (dim == 3)
      axis = vec("axis");
    else if (e["axis"].IsDefined())
      r.fail(e["axis"], YamlReader::join(path, "axis"),
             "a planar model's joints turn about the plane's normal: give no axis");
    b.add_joint_torque(str("name"), link[0], link[1], axis, reaction[0], reaction[1]);
  } else if (kind == "link_force") {
    r.check_keys(e, {"kind", "name", "points"}, path);
    const auto pts = two_points();
    b.add_link_force(str("name"), pts[0], pts[1]);
  } else if (kind == "distance") {
    r.check_keys(e, {"kind", "name", "points", "length"}, path);
    const auto pts = two_points();
    b.add_distance(str("name"), pts[0], pts[1], num("length"));
  } else if (kind == "rope") {
    r.check_keys(e, {"kind", "name", "points", "drum", "radius", "offset"}, path);
    const auto pts = two_points();
    b.add_rope(str("name"), pts[0], pts[1], str("drum"), num("radius"),
               r.number(e, "offset", path, 0.0));
  } else if (kind == "cable") {
    r.check_keys(e, {"kind", "name", "points"}, path);
    const auto pts = two_points();
    b.add_cable(str("name"), pts[0], pts[1]);
  } else if (kind == "force") {
    r.check_keys(e, {"kind", "name", "coordinate", "point", "direction"}, path);
    if (e["coordinate"].IsDefined()) {
      if (e["point"].IsDefined())
        r.fail(e, path, "give either 'coordinate' or 'point' with 'direction', not both");
      b.add_force(str("name"), str("coordinate"));
    } else {
      b.add_point_force(str("name"), str("point"), vec("direction"));
    }
  } else if (kind == "coordinate_drive") {
    r.check_keys(e, {"kind", "name", "coordinate", "trajectory"}, path);
    b.add_coordinate_drive(
        str("name"), str("coordinate"),
        read_trajectory(r, r.require(e, "trajectory", path), YamlReader::join(path, "trajectory")));
  } else if (kind == "length_drive") {
    r.check_keys(e, {"kind", "name", "points", "trajectory"}, path);
    const auto pts = two_points();
    b.add_length_drive(
        str("name"), pts[0], pts[1],
        read_trajectory(r, r.require(e, "trajectory", path), YamlReader::join(path, "trajectory")));
  } else {
    r.fail(e["kind"], YamlReader::join(path, "kind"),
           "unknown element kind '" + excerpt(kind) +
               "' (known: point, anchor, carriage, drum, rigid_body_2d, body_point, distance, "
               "rope, cable, force, coordinate_drive, length_drive, plane_point, "
               "rigid_body_3d, body_vector, body_force, body_torque, joint_torque, link_force)");
  }
}

// The keys of a model mapping, and those a scenario file adds beside them.
#define UNDERACT_MODEL_KEYS                                                                      \
  "name", "dimension", "gravity", "parameters", "elements", "outputs", "initial", "description", \
      "units"
#define UNDERACT_SCENARIO_KEYS \
  "task", "controller", "plant", "run", "reference", "stability", "design", "sweep"

// A variant of a model file made by the file that refers to it (`model: {file, without,
// outputs}`): elements left out by name, and servo outputs that replace the file's. Its nodes
// belong to the referring file, and so do the errors about them.
struct Variant {
  std::string file;    // the referring file
  YAML::Node without;  // a list of element names (or undefined)
  YAML::Node outputs;  // a mapping name: expression (or undefined)
  std::set<std::string> left_out;
  std::set<std::string> met;  // the names of `without` that matched an element
};

// `scenario_root`: the mapping is a whole file, which may hold a scenario's sections too (read
// by load_control_scenario); an inline `model:` mapping holds the model keys only.
Model read_model(YamlReader& r, const YAML::Node& root, bool scenario_root,
                 Variant* variant = nullptr) {
  if (scenario_root)
    r.check_keys(root, {UNDERACT_MODEL_KEYS, UNDERACT_SCENARIO_KEYS}, "");
  else
    r.check_keys(root, {UNDERACT_MODEL_KEYS}, "model");
  const std::string at = scenario_root ? "" : "model";
  if (root["parameters"].IsDefined())
    r.read_parameters(root["parameters"], YamlReader::join(at, "parameters"));
  const int dim = r.integer(r.require(root, "dimension", at), YamlReader::join(at, "dimension"));
  const std::string name =
      root["name"].IsDefined() ? r.string(root["name"], "name") : std::string("model");
  std::unique_ptr<ModelBuilder> bp;
  try {
    bp = std::make_unique<ModelBuilder>(dim, name);
  } catch (const Error& e) {
    throw e.located(r.file(), YamlReader::line(root["dimension"]), "");
  }
  ModelBuilder& b = *bp;
  if (YAML::Node g = root["gravity"]; g.IsDefined()) {
    if (g.IsSequence())
      b.set_gravity(to_spatial(r.numbers(g, "gravity", dim)));
    else
      b.set_gravity(r.number(g, "gravity"));
  }
  const YAML::Node elements = r.require(root, "elements", "");
  if (!elements.IsSequence()) r.fail(elements, "elements", "expected a list of elements");
  if (elements.size() > static_cast<size_t>(limits::kMaxElements))
    r.fail(elements, "elements",
           std::to_string(elements.size()) + " elements: more than the limit of " +
               std::to_string(limits::kMaxElements));
  for (size_t i = 0; i < elements.size(); ++i) {
    const std::string path = YamlReader::index("elements", i);
    if (variant && elements[i].IsMap() && elements[i]["name"].IsScalar() &&
        variant->left_out.count(elements[i]["name"].Scalar())) {
      variant->met.insert(elements[i]["name"].Scalar());
      continue;
    }
    try {
      read_element(r, b, elements[i], path, dim);
    } catch (const Error& e) {
      // Point at the offending field's own line where the element has it.
      int ln = YamlReader::line(elements[i]);
      const std::string base = e.field().substr(0, e.field().find_first_of(".["));
      if (e.file().empty() && !base.empty() && elements[i].IsMap() && elements[i][base].IsDefined())
        ln = YamlReader::line(elements[i][base]);
      throw e.located(r.file(), ln, path);
    }
  }
  if (variant && variant->without.IsDefined())
    for (const auto& name : variant->left_out)
      if (!variant->met.count(name))
        throw Error("no element named '" + excerpt(name) + "' in '" + r.file() + "' to leave out",
                    "model.without", variant->file, YamlReader::line(variant->without));
  const bool own_outputs = !(variant && variant->outputs.IsDefined());
  const std::string outputs_file = own_outputs ? r.file() : variant->file;
  const YAML::Node outputs_node = own_outputs ? root["outputs"] : variant->outputs;
  const std::string outputs_path = own_outputs ? "outputs" : "model.outputs";
  if (outputs_node.IsDefined()) {
    if (!outputs_node.IsMap())
      throw Error("expected a mapping", outputs_path, outputs_file, YamlReader::line(outputs_node));
    for (auto it = outputs_node.begin(); it != outputs_node.end(); ++it) {
      const std::string key = it->first.Scalar();
      try {
        if (!it->second.IsDefined() || it->second.IsNull())
          throw Error("missing required text", key);
        if (!it->second.IsScalar()) throw Error("expected a name (text)", key);
        b.add_output(key, it->second.Scalar());
      } catch (const Error& e) {
        throw Error(e.description(), outputs_path + "." + key, outputs_file,
                    YamlReader::line(it->second));
      }
    }
  }
  if (YAML::Node init = root["initial"]; init.IsDefined()) {
    r.check_keys(init, {"positions", "velocities"}, "initial");
    for (const char* part : {"positions", "velocities"}) {
      YAML::Node vals = init[part];
      if (!vals.IsDefined()) continue;
      const std::string path = std::string("initial.") + part;
      r.require_map(vals, path);
      for (auto it = vals.begin(); it != vals.end(); ++it) {
        const std::string key = it->first.Scalar();
        const double x = r.number(it->second, YamlReader::join(path, key));
        try {
          if (std::string(part) == "positions")
            b.set_initial_position(key, x);
          else
            b.set_initial_velocity(key, x);
        } catch (const Error& e) {
          r.fail(it->first, YamlReader::join(path, key), e.description());
        }
      }
    }
  }
  try {
    return b.build();
  } catch (const Error& e) {
    // Build-time checks refer to element names or top-level fields; place them at the
    // element that defines that name when we can find it.
    int line = YamlReader::line(root);
    for (size_t i = 0; i < elements.size(); ++i) {
      for (const char* key : {"name", "coordinate"}) {  // a drum is known by its coordinate
        const YAML::Node nm = elements[i][key];
        if (nm.IsDefined() && nm.IsScalar() && nm.Scalar() == e.field())
          throw Error(e.description(), YamlReader::index("elements", i), r.file(),
                      YamlReader::line(elements[i]));
      }
    }
    if (e.field() == "elements") line = YamlReader::line(elements);
    if (e.field() == "initial" && root["initial"].IsDefined())
      line = YamlReader::line(root["initial"]);
    if (e.field().rfind("outputs.", 0) == 0 && outputs_node.IsMap()) {
      line = YamlReader::line(outputs_node);
      const YAML::Node o = outputs_node[e.field().substr(8)];
      if (o.IsDefined()) line = YamlReader::line(o);
      if (!own_outputs) throw Error(e.description(), "model." + e.field(), outputs_file, line);
    }
    throw e.located(r.file(), line, "");
  }
}

// Where a `model:` reference was made: its file and line.
struct Reference {
  std::string file;
  int line = 0;
};

bool is_model_key(const std::string& k) {
  for (const char* m : {"dimension", "gravity", "elements", "outputs", "initial"})
    if (k == m) return true;
  return false;
}

// Loads the model of the file `path`, following `model:` references (cycle-checked, at most
// limits::kMaxModelChain long). Returns the model, a reader of `path` holding every parameter
// its sections may use (the model's, then the file's own), and the file's root.
LoadedModel load_document(const std::string& path, std::vector<std::string>& chain,
                          const Reference* from, const std::string* given_text = nullptr,
                          const std::map<std::string, double>* factors = nullptr,
                          Variant* variant = nullptr) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string key = fs::weakly_canonical(path, ec).string();
  auto chain_text = [&](const std::string& last) {
    std::string t;
    for (const auto& c : chain) t += fs::path(c).filename().string() + " -> ";
    return t + fs::path(last).filename().string();
  };
  if (from && std::find(chain.begin(), chain.end(), key) != chain.end())
    throw Error("'" + path + "' refers back to a file that refers to it (" + chain_text(key) +
                    "): model references must not form a cycle",
                "model", from->file, from->line);
  if (static_cast<int>(chain.size()) >= limits::kMaxModelChain)
    throw Error("more than " + std::to_string(limits::kMaxModelChain) +
                    " files in a chain of model references",
                "model", from ? from->file : path, from ? from->line : 0);
  std::string text;
  try {
    text = given_text ? *given_text : read_text_file(path);
  } catch (const Error& e) {
    if (!from) throw;
    throw Error("the model file '" + path + "': " + e.description(), "model", from->file,
                from->line);
  }
  YamlReader r(path);
  YAML::Node root = r.parse(text);
  if (!root.IsMap()) r.fail(root, "", "expected a mapping at the top of the model file");
  const YAML::Node m = root["model"];
  // the factors apply to the parameters of the file that defines the model
  const bool is_variant = m.IsMap() && m["file"].IsDefined();
  if (factors && !m.IsScalar() && !is_variant) r.scale_parameters(*factors);
  if (!m.IsDefined()) {
    Model model = read_model(r, root, true, variant);
    std::set<std::string> scaled = r.scaled();
    return {std::move(model), std::move(r), root, std::move(scaled), path};
  }
  for (auto it = root.begin(); it != root.end(); ++it)
    if (is_model_key(it->first.Scalar()))
      r.fail(it->first, it->first.Scalar(),
             "given together with 'model:' (line " + std::to_string(YamlReader::line(m)) +
                 "), which defines the model: put it there");
  // `model: {file: other.yaml, without: [...], outputs: {...}}`: a variant of another file.
  std::optional<Variant> mine;
  if (is_variant) {
    if (variant)
      r.fail(m, "model",
             "a variant (model: {file: ...}) of a file that is itself a variant: refer to the "
             "model file directly");
    r.check_keys(m, {"file", "without", "outputs"}, "model");
    mine = Variant{path, m["without"], m["outputs"], {}, {}};
    if (mine->without.IsDefined())
      for (const auto& name : r.strings(mine->without, "model.without", -1))
        mine->left_out.insert(name);
  }
  if (m.IsScalar() || is_variant) {
    const YAML::Node target = is_variant ? m["file"] : m;
    const std::string other =
        (fs::path(path).parent_path() / r.string(target, is_variant ? "model.file" : "model"))
            .string();
    chain.push_back(key);
    const Reference here{path, YamlReader::line(target)};
    LoadedModel inner =
        load_document(other, chain, &here, nullptr, factors, mine ? &*mine : variant);
    chain.pop_back();
    for (const auto& [name, value] : inner.reader.parameters()) r.set_parameter(name, value);
    if (root["parameters"].IsDefined()) r.read_parameters(root["parameters"], "parameters");
    return {std::move(inner.model), std::move(r), root, std::move(inner.scaled),
            std::move(inner.defined_in)};
  }
  if (!m.IsMap()) r.fail(m, "model", "expected a model file name or a model mapping");
  if (root["parameters"].IsDefined()) r.read_parameters(root["parameters"], "parameters");
  Model model = read_model(r, m, false, variant);
  std::set<std::string> scaled = r.scaled();
  return {std::move(model), std::move(r), root, std::move(scaled), path};
}

}  // namespace

LoadedModel load_model_document(const std::string& path) {
  std::vector<std::string> chain;
  return load_document(path, chain, nullptr);
}

LoadedModel load_model_text(const std::string& text, const std::string& source) {
  std::vector<std::string> chain;
  return load_document(source, chain, nullptr, &text);
}

Model load_model_string(const std::string& yaml, const std::string& source) {
  YamlReader r(source);
  YAML::Node root = r.parse(yaml);
  if (!root.IsMap()) r.fail(root, "", "expected a mapping at the top of the model file");
  if (root["model"].IsDefined())
    r.fail(root["model"], "model", "a model given as text cannot refer to another file");
  return read_model(r, root, true);
}

Model load_model_file(const std::string& path) {
  return load_model_document(path).model;
}

Model load_model_file(const std::string& path, const std::map<std::string, double>& factors,
                      const std::string* text) {
  std::vector<std::string> chain;
  LoadedModel d = load_document(path, chain, nullptr, text, &factors);
  for (const auto& [name, f] : factors)
    if (!d.scaled.count(name))
      throw Error(
          "'" + name + "' is not a parameter of the model (defined in '" + d.defined_in + "')",
          "parameters");
  return std::move(d.model);
}

}  // namespace underact::io
