// Fuzz target: the Python module's calls that take arrays (python/src/calls.hpp, the code the
// bindings wrap), on the planar and the spatial ACROBOTER, with arrays of any length and any
// value. The first byte picks the scenario (even: planar, odd: the spatial rectangle), the
// second the call; the rest is read as the arrays' lengths and entries: near the model's initial
// state (to reach the Newton iterations and the integrators) or any bit pattern (NaN, infinities,
// 1e300, subnormals). underact::Error is the expected answer; a crash, a leak, undefined
// behaviour, a hang or another exception is a finding.
#include <climits>
#include <cstring>
#include <optional>

#include "../python/src/calls.hpp"
#include "fuzz_common.hpp"
#include "underact/core/error.hpp"

namespace {

using underact::python::Controller;
using underact::python::Plant;
using underact::python::ScenarioPtr;

// Reads the fuzzer's bytes as lengths and numbers; zeros once they run out.
class Reader {
 public:
  Reader(const uint8_t* data, size_t size) : p_(data), end_(data + size) {}
  uint8_t byte() { return p_ < end_ ? *p_++ : 0; }
  // a length around `n`: mostly n itself, else anything from 0 to n + 3
  Eigen::Index length(Eigen::Index n) {
    const uint8_t b = byte();
    return b < 192 ? n : static_cast<Eigen::Index>(b % (n + 4));
  }
  double number(double base) {
    const uint8_t kind = byte();
    if (kind < 16) {  // any bit pattern
      uint64_t bits = 0;
      for (int i = 0; i < 8; ++i) bits = (bits << 8) | byte();
      double v;
      std::memcpy(&v, &bits, sizeof v);
      return v;
    }
    const int8_t offset = static_cast<int8_t>(byte());
    return base + (kind < 128 ? 1e-6 : 1e-2) * offset;  // near base, small or large
  }
  Eigen::VectorXd vector(const Eigen::VectorXd& base) {
    Eigen::VectorXd v(length(base.size()));
    for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = number(i < base.size() ? base[i] : 0.0);
    return v;
  }

 private:
  const uint8_t* p_;
  const uint8_t* end_;
};

struct NullSink final : underact::RowSink {
  void begin(const std::vector<std::string>&) override {}
  void row(const std::vector<double>&, underact::Status) override {}
};

// The scenario with the LQR of its start rest: the arrays' entry points are the target, and the
// design along the path (tested elsewhere) takes longer than a unit's time under this build.
ScenarioPtr load(const char* file) {
  underact::io::ControlScenario s =
      underact::io::read_control_scenario(std::string(UNDERACT_EXAMPLES_DIR) + "/" + file);
  s.design.along_path = false;
  underact::scenario::resolve(s);
  return std::make_shared<underact::scenario::ControlScenario>(std::move(s));
}

const ScenarioPtr& scenario(bool spatial) {
  static const ScenarioPtr planar = load("acroboter_planar.yaml");
  static const ScenarioPtr space = load("acroboter_spatial_rectangle.yaml");
  return spatial ? space : planar;
}

Eigen::VectorXd held_inputs(const underact::Model& model) {
  return Eigen::VectorXd::Constant(model.l(), 20.0);  // cables taut, the rest pushed a little
}

void call(Reader& in, const ScenarioPtr& s) {
  const underact::Model& model = *s->model;
  const Eigen::VectorXd q0 = model.initial_positions(), v0 = model.initial_velocities();
  switch (in.byte() % 7) {
    case 0:
      (void)underact::python::model_phi(model, in.vector(q0), in.number(0.0));
      break;
    case 1:
      (void)underact::python::model_h(model, in.vector(q0));
      break;
    case 2: {  // a controller stepped with measurements near (or far from) its desired state
      Controller c = underact::python::make_controller(s, in.byte() % 2 == 0);
      underact::python::controller_initialise(c, in.number(0.0));
      for (int k = 0; k < 1 + in.byte() % 4; ++k)
        (void)underact::python::controller_step(c, in.vector(c.solver->q_desired()),
                                                in.vector(c.solver->v_desired()));
      break;
    }
    case 3: {  // a plant reset and advanced by steps and to times of any size
      Plant p = underact::python::make_plant({s->plant_model}, s->plant);
      underact::python::plant_reset(p, in.vector(q0), in.vector(v0), in.number(0.0),
                                    in.byte() % 2 == 0);
      for (int k = 0; k < 1 + in.byte() % 4; ++k) {
        if (in.byte() % 2 == 0)
          (void)underact::python::plant_advance(p, in.vector(held_inputs(model)), in.number(0.01));
        else
          (void)underact::python::plant_advance_to(p, in.vector(held_inputs(model)),
                                                   in.number(p.plant->t() + 0.01));
      }
      break;
    }
    case 4: {  // the closed loop's start, the plant moved by an offset
      Controller c = underact::python::make_controller(s, false);
      Plant p = underact::python::make_plant({s->plant_model}, s->plant);
      underact::python::start(c, p, in.number(0.0), in.vector(Eigen::VectorXd::Zero(model.n())));
      (void)underact::python::controller_step(c, p.plant->q(), p.plant->v());
      break;
    }
    case 5: {  // an open-loop run of a few samples
      std::vector<double> t(static_cast<size_t>(in.byte() % 6));
      for (size_t k = 0; k < t.size(); ++k) t[k] = in.number(0.01 * static_cast<double>(k));
      const Eigen::Index rows = in.length(static_cast<Eigen::Index>(t.size()));
      const Eigen::Index cols = in.length(model.l());
      Eigen::MatrixXd u(rows, cols);
      for (Eigen::Index i = 0; i < rows; ++i)
        for (Eigen::Index j = 0; j < cols; ++j) u(i, j) = in.number(20.0);
      std::optional<Eigen::VectorXd> q, v;
      if (in.byte() % 2) q = in.vector(q0);
      if (in.byte() % 2) v = in.vector(v0);
      NullSink rows_out;
      (void)underact::python::simulate_open_run(model, t, u, q, v, s->plant, rows_out,
                                                underact::Budget{});
      break;
    }
    default: {  // the plant's settings as Python passes them
      const char* names[] = {"rk4", "dopri45", "euler", ""};
      // substeps: small ones (the cost of an advance grows with them: 10 000 RK4 substeps of the
      // spatial robot take seconds under the sanitizers, by design) and those beside the limits
      const int edges[] = {0, -1, 10001, INT_MIN, INT_MAX, 1};
      const uint8_t sb = in.byte();
      const int substeps = sb < 200 ? 1 + sb % 20 : edges[sb % 6];
      auto settings =
          underact::python::plant_settings(names[in.byte() % 4], substeps, in.number(10.0),
                                           in.number(10.0), in.number(1e-9), in.number(1e-12));
      // the adaptive integrator's step budget, small for the same reason: stiff gains or
      // tolerances near round-off spend all of it (the default's 1e5 steps of the spatial robot
      // take minutes under the sanitizers)
      settings.max_steps = 2000;
      Plant p = underact::python::make_plant({s->plant_model}, settings);
      (void)underact::python::plant_advance(p, in.vector(held_inputs(model)), 0.01);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Reader in(data, size);
  const ScenarioPtr& s = scenario(in.byte() % 2 == 1);
  try {
    call(in, s);
  } catch (const underact::Error&) {
  }
  return 0;
}
