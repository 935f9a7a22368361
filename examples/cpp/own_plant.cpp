// A plant of one's own in the library's closed loop: the Section 6 scenario of a scenario file
// run against the library's plant, against DriveGainPlant (own_plant.hpp) with every drive
// exact, and with the cables' winches delivering 90 % of their command, then a sweep of ten
// draws against the last. Nothing of the loop, its start, its noise or its figures is written
// again: the scenario's plant_factory makes the plant of each run.
//
//   underact_example_own_plant examples/acroboter_planar.yaml
#include "own_plant.hpp"

#include <cstdio>
#include <underact/core/error.hpp>
#include <underact/scenario/control_scenario.hpp>

using namespace underact;

namespace {
// the largest |error| of each servo output over the run's last second, in mm
void print(const char* what, const RunSummary& r, const Model& model) {
  std::printf("%-28s %-8s t = %5.2f s, last-second error (mm):", what, name_of(r.status), r.t_end);
  for (int k = 0; k < model.output_count(); ++k)
    std::printf(" %s %.4f", model.output_names()[k].c_str(),
                1e3 * r.output_error_abs_max_last_1s[k]);
  std::printf(", least tension %.3f N\n", r.cable_tension_min);
}

PlantFactory drives(Eigen::VectorXd gains) {
  return [gains](const Model& model, const SimulatorSettings& settings) {
    return std::make_unique<example::DriveGainPlant>(std::make_unique<Simulator>(model, settings),
                                                     gains);
  };
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml\n", argv[0]);
    return 2;
  }
  try {
    scenario::ControlScenario s = scenario::load_control_scenario(argv[1]);
    const Model& model = *s.model;
    print("the library's plant", scenario::run_simulate(s).summary, model);

    s.plant_factory = drives(Eigen::VectorXd::Ones(model.l()));
    print("own plant, drives exact", scenario::run_simulate(s).summary, model);

    Eigen::VectorXd weak = Eigen::VectorXd::Ones(model.l());
    for (int k = 0; k < model.l(); ++k)
      if (model.inputs()[k]->tension_only()) weak[k] = 0.9;
    s.plant_factory = drives(weak);
    print("own plant, winches at 90 %", scenario::run_simulate(s).summary, model);

    s.sweep.runs = 10;
    const Sweep sweep = scenario::sweep(s);
    const std::vector<SweepRun> runs = sweep.run(s.gains, sample_sweep(s.sweep));
    const SweepStatistics st = sweep_statistics(runs);
    std::printf("sweep of %d draws (%s) on the weak winches: %d reach the end\n", st.runs,
                describe_parameter_errors(s.sweep).c_str(), st.succeeded);
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
