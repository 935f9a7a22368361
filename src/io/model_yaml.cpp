#include "underact/io/model_yaml.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "element_readers.hpp"
#include "model_document.hpp"
#include "trajectory_yaml.hpp"
#include "underact/core/resource_limits.hpp"
#include "underact/io/text_file.hpp"
#include "underact/model/builder.hpp"

namespace underact::io {
namespace {

// The keys of a model mapping, and those a scenario file adds beside them.
#define UNDERACT_MODEL_KEYS                                                                      \
  "name", "dimension", "gravity", "parameters", "elements", "outputs", "initial", "description", \
      "units"
#define UNDERACT_SCENARIO_KEYS \
  "task", "controller", "plant", "run", "reference", "stability", "design", "sweep", "limits"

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
      b.set_gravity(spatial_vector(r.numbers(g, "gravity", dim)));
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
      // a drum is known by its coordinate, a rigid body's constraint by its own name
      for (const char* key : {"name", "coordinate", "constraint"}) {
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

// The files a model was read from, parsed once: its rebuilds with other parameters walk these
// trees again instead of reading and parsing the files.
using ParsedFiles = std::map<std::string, YAML::Node>;

// Loads the model of the file `path`, following `model:` references (cycle-checked, at most
// limits::kMaxModelChain long). Returns the model, a reader of `path` holding every parameter
// its sections may use (the model's, then the file's own), and the file's root. `values` set
// parameters of the file that defines the model; `files` holds (or receives) the parsed files.
LoadedModel load_document(const std::string& path, std::vector<std::string>& chain,
                          const Reference* from, ParsedFiles& files,
                          const std::string* given_text = nullptr,
                          const std::map<std::string, double>* values = nullptr,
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
  YamlReader r(path);
  YAML::Node root;
  if (const auto parsed = files.find(key); parsed != files.end()) {
    root = parsed->second;
  } else {
    std::string text;
    try {
      text = given_text ? *given_text : read_text_file(path);
    } catch (const Error& e) {
      if (!from) throw;
      throw Error("the model file '" + path + "': " + e.description(), "model", from->file,
                  from->line);
    }
    root = r.parse(text);
    files.emplace(key, root);
  }
  if (!root.IsMap()) r.fail(root, "", "expected a mapping at the top of the model file");
  const YAML::Node m = root["model"];
  // the values apply to the parameters of the file that defines the model
  const bool is_variant = m.IsMap() && m["file"].IsDefined();
  if (values && !m.IsScalar() && !is_variant) r.override_parameters(*values);
  auto defined_here = [&](Model model) {
    LoadedModel d{std::move(model), std::move(r), root, path, {}, {}, {}};
    d.parameters = d.reader.own_parameters();
    d.overridden = d.reader.overridden();
    return d;
  };
  if (!m.IsDefined()) return defined_here(read_model(r, root, true, variant));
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
        load_document(other, chain, &here, files, nullptr, values, mine ? &*mine : variant);
    chain.pop_back();
    for (const auto& [name, value] : inner.reader.parameters()) r.set_parameter(name, value);
    if (root["parameters"].IsDefined()) r.read_parameters(root["parameters"], "parameters");
    inner.reader = std::move(r);
    inner.root.reset(root);  // rebinds: assigning would overwrite the parsed file held in `files`
    return inner;
  }
  if (!m.IsMap()) r.fail(m, "model", "expected a model file name or a model mapping");
  if (root["parameters"].IsDefined()) r.read_parameters(root["parameters"], "parameters");
  return defined_here(read_model(r, m, false, variant));
}

// The model of `path` with its parameters as a ParametricModel over the parsed files.
LoadedModel load_with_family(const std::string& path, const std::string* text) {
  auto files = std::make_shared<ParsedFiles>();
  std::vector<std::string> chain;
  LoadedModel d = load_document(path, chain, nullptr, *files, text);
  const std::string defined_in = d.defined_in;
  d.family = ParametricModel(
      d.parameters, [files, path, defined_in](const std::map<std::string, double>& values) {
        std::vector<std::string> rebuild;
        LoadedModel again = load_document(path, rebuild, nullptr, *files, nullptr, &values);
        for (const auto& [name, v] : values)
          if (!again.overridden.count(name))
            throw Error(
                "'" + name + "' is not a parameter of the model (defined in '" + defined_in + "')",
                "parameters." + name);
        return std::move(again.model);
      });
  return d;
}

}  // namespace

LoadedModel load_model_document(const std::string& path) {
  return load_with_family(path, nullptr);
}

LoadedModel load_model_text(const std::string& text, const std::string& source) {
  return load_with_family(source, &text);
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

ParametricModel load_model_family(const std::string& path) {
  return load_model_document(path).family;
}

}  // namespace underact::io
