// Models: loading from a file or a string, building in code, check and equilibrium.
#include "bindings.hpp"
#include "underact/dynamics/analysis.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/model/builder.hpp"

namespace underact::python {

namespace {

py::dict check(const Model& m) {
  py::dict d;
  d["name"] = m.name();
  d["dimension"] = m.dim();
  d["n"] = m.n();
  d["m"] = m.m();
  d["l"] = m.l();
  d["dof"] = m.dof();
  d["underactuation"] = m.underactuation();
  d["coordinates"] = m.coordinate_names();
  d["constraints"] = m.constraint_names();
  d["inputs"] = m.input_names();
  py::dict outputs;
  for (const auto& o : m.outputs()) outputs[py::str(o.name)] = o.expression;
  d["outputs"] = outputs;
  py::list bodies;
  for (const auto& b : m.bodies()) bodies.append(py::make_tuple(b.name, name_of(b.kind), b.mass));
  d["bodies"] = bodies;
  return d;
}

py::dict equilibrium(const Model& m) {
  const RestAnalysis r = analyse_initial_rest(m);
  py::dict d;
  d["q"] = r.q;
  d["u"] = by_name(r.equilibrium.u, m.input_names());
  d["lambda"] = by_name(r.equilibrium.lambda, m.constraint_names());
  d["residual"] = r.equilibrium.residual;
  d["holds"] = r.equilibrium.holds;
  d["slack_input"] = r.equilibrium.slack_input >= 0
                         ? py::object(py::str(m.input_names()[size_t(r.equilibrium.slack_input)]))
                         : py::object(py::none());
  d["rank"] = r.equilibrium.rank;
  d["unique"] = r.equilibrium.rank == m.l() + m.m();
  d["eigenvalues"] = Eigen::VectorXcd(r.linearisation.eigenvalues);
  d["max_real_part"] = number_or_none(r.linearisation.max_real_part());
  // the largest real part apart from the eigenvalues zero within round-off, and how many are
  d["growth_rate"] = number_or_none(r.linearisation.growth_rate());
  d["round_off_zeros"] = r.linearisation.round_off_zeros();
  return d;
}

}  // namespace

void bind_model(py::module_& m) {
  using M = SharedModel;
  py::class_<M>(m, "Model", "A validated, immutable model in natural coordinates")
      .def_property_readonly("name", [](const M& x) { return x->name(); })
      .def_property_readonly("dim", [](const M& x) { return x->dim(); })
      .def_property_readonly("n", [](const M& x) { return x->n(); })
      .def_property_readonly("m", [](const M& x) { return x->m(); })
      .def_property_readonly("l", [](const M& x) { return x->l(); })
      .def_property_readonly("dof", [](const M& x) { return x->dof(); })
      .def_property_readonly("underactuation", [](const M& x) { return x->underactuation(); })
      .def_property_readonly("coordinates", [](const M& x) { return x->coordinate_names(); })
      .def_property_readonly("constraints", [](const M& x) { return x->constraint_names(); })
      .def_property_readonly("inputs", [](const M& x) { return x->input_names(); })
      .def_property_readonly("outputs", [](const M& x) { return x->output_names(); })
      .def_property_readonly("mass_matrix", [](const M& x) { return x->mass_matrix(); })
      .def_property_readonly("gravity_force", [](const M& x) { return x->gravity_force(); })
      .def_property_readonly("initial_positions", [](const M& x) { return x->initial_positions(); })
      .def_property_readonly("initial_velocities",
                             [](const M& x) { return x->initial_velocities(); })
      .def(
          "phi", [](const M& x, const Eigen::VectorXd& q, double t) { return model_phi(*x, q, t); },
          py::arg("q"), py::arg("t") = 0.0, "constraint violation phi(q, t) (m)")
      .def(
          "h", [](const M& x, const Eigen::VectorXd& q) { return model_h(*x, q); }, py::arg("q"),
          "servo outputs h(q) (m)")
      .def("__repr__", [](const M& x) {
        return "<underact.Model '" + x->name() + "' n=" + std::to_string(x->n()) +
               " m=" + std::to_string(x->m()) + " l=" + std::to_string(x->l()) + ">";
      });

  m.def(
      "load_model", [](const std::string& path) { return share(io::load_model_file(path)); },
      py::arg("path"), "Loads a model file (YAML); raises underact.Error with file, line, field");
  m.def(
      "load_model_text",
      [](const std::string& text, const std::string& source) {
        return share(io::load_model_string(text, source));
      },
      py::arg("text"), py::arg("source") = "<string>", "Loads a model from YAML text");
  m.def(
      "check", [](const M& x) { return check(*x); }, py::arg("model").none(false),
      "n, m, l, degrees of freedom, under-actuation, names and outputs of a model");
  m.def(
      "equilibrium", [](const M& x) { return equilibrium(*x); }, py::arg("model").none(false),
      "Inputs holding the initial configuration at rest, and the open-loop eigenvalues: "
      "max_real_part as computed, growth_rate apart from the round_off_zeros eigenvalues that "
      "are zero within round-off (a free motion's repeated zero)");

  using B = ModelBuilder;
  constexpr auto self = py::return_value_policy::reference;
  py::class_<B>(m, "ModelBuilder", "Builds a model element by element (builder.hpp)")
      .def(py::init<int, std::string>(), py::arg("dim"), py::arg("name") = "model")
      .def(
          "set_gravity", [](B& b, double g) -> B& { return b.set_gravity(g); }, self, py::arg("g"))
      .def(
          "add_point",
          [](B& b, const std::string& name, const std::vector<std::string>& coords,
             double mass) -> B& { return b.add_point(name, coords, mass); },
          self, py::arg("name"), py::arg("coordinates"), py::arg("mass") = 0.0)
      .def(
          "add_anchor",
          [](B& b, const std::string& name, const std::vector<double>& p) -> B& {
            return b.add_anchor(name, spatial_vector(p));
          },
          self, py::arg("name"), py::arg("position"))
      .def(
          "add_carriage",
          [](B& b, const std::string& name, const std::string& coordinate, double mass,
             const std::vector<double>& origin, const std::vector<double>& direction) -> B& {
            return b.add_carriage(name, coordinate, mass, spatial_vector(origin),
                                  spatial_vector(direction));
          },
          self, py::arg("name"), py::arg("coordinate"), py::arg("mass"), py::arg("origin"),
          py::arg("direction"))
      .def(
          "add_rigid_body_2d",
          [](B& b, const std::string& name, const std::string& pi, const std::string& pj,
             double mass, double length, double cg_xi, double cg_eta, double inertia) -> B& {
            RigidBody2DSpec s;
            s.name = name;
            s.point_i = pi;
            s.point_j = pj;
            s.mass = mass;
            s.length = length;
            s.cg_xi = cg_xi;
            s.cg_eta = cg_eta;
            s.inertia = inertia;
            return b.add_rigid_body_2d(s);
          },
          self, py::arg("name"), py::arg("point_i"), py::arg("point_j"), py::arg("mass"),
          py::arg("length"), py::arg("cg_xi") = 0.0, py::arg("cg_eta") = 0.0,
          py::arg("inertia") = 0.0)
      .def(
          "add_distance",
          [](B& b, const std::string& name, const std::string& pi, const std::string& pj,
             double length) -> B& { return b.add_distance(name, pi, pj, length); },
          self, py::arg("name"), py::arg("point_i"), py::arg("point_j"), py::arg("length"))
      .def(
          "add_cable",
          [](B& b, const std::string& name, const std::string& pi, const std::string& pj) -> B& {
            return b.add_cable(name, pi, pj);
          },
          self, py::arg("name"), py::arg("point_i"), py::arg("point_j"))
      .def(
          "add_force",
          [](B& b, const std::string& name, const std::string& coordinate) -> B& {
            return b.add_force(name, coordinate);
          },
          self, py::arg("name"), py::arg("coordinate"))
      .def(
          "add_point_force",
          [](B& b, const std::string& name, const std::string& point,
             const std::vector<double>& direction) -> B& {
            return b.add_point_force(name, point, spatial_vector(direction));
          },
          self, py::arg("name"), py::arg("point"), py::arg("direction"))
      .def(
          "add_output",
          [](B& b, const std::string& name, const std::string& expression) -> B& {
            return b.add_output(name, expression);
          },
          self, py::arg("name"), py::arg("expression"))
      .def(
          "set_initial_position",
          [](B& b, const std::string& c, double v) -> B& { return b.set_initial_position(c, v); },
          self, py::arg("coordinate"), py::arg("position"))
      .def(
          "set_initial_velocity",
          [](B& b, const std::string& c, double v) -> B& { return b.set_initial_velocity(c, v); },
          self, py::arg("coordinate"), py::arg("velocity"))
      .def(
          "build", [](B& b) { return share(b.build()); },
          "Validates and returns the model (the builder is left empty)");
}

}  // namespace underact::python
