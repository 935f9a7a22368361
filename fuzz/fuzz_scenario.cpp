// Fuzz target: the scenario loaders. The first byte's lowest bit picks the control scenario
// loader (0) or the closed-form one (1); its next bit where the file sits: in a directory that
// does not exist (0), or among the shipped examples (1), so that `model:` references and
// `plant.mujoco.file` reach the shipped models and MuJoCo XML. The rest is the file's text. A
// control scenario is then resolved and taken through its runs' first period (`underact
// check`: the governor's table, the LQR over a family, the controllers, the plant), its run cut
// to 20 periods, within a small budget, which bounds the work any input can ask for.
#include <algorithm>

#include "fuzz_common.hpp"
#include "underact/core/budget.hpp"
#include "underact/core/error.hpp"
#include "underact/io/closed_form_scenario.hpp"
#include "underact/io/control_scenario.hpp"
#include "underact/scenario/control_scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string text = fuzz::text(data + 1, size - 1);
  if (fuzz::names_system_files(text)) return 0;
  const std::string source = (data[0] & 2) ? std::string(UNDERACT_EXAMPLES_DIR) + "/scenario.yaml"
                                           : "/nonexistent-fuzz-dir/scenario.yaml";
  underact::Budget budget;
  budget.rows = 10000;
  budget.values = 1e5;
  // A unit of work is a controller step of the input's model: for the quadrotor with its slung
  // load some 30 us of a release build and 3 ms under this build's sanitizers (its LQR along
  // 50 periods, 2600 units, took 3.1 s, and a seed corpus run on a loaded machine timed out on
  // it). 5e3 units, 20 periods: that seed, the slowest, takes 1.2 s of CPU.
  budget.work = 5e3;
  try {
    if (data[0] % 2 == 0) {
      auto s = underact::io::read_control_scenario_text(text, source);
      // the run cut to 20 periods, so that its first period fits the budget (a governed path
      // is governed to its task's end: the budget bounds its table)
      s.loop.t_end = std::min(s.loop.t_end, s.t_start + 20.0 * s.dt);
      underact::scenario::resolve(s, budget);
      (void)underact::scenario::first_steps(s, budget);
    } else {
      const auto s = underact::io::load_closed_form_scenario_text(text, source);
      (void)s.dt;
    }
  } catch (const underact::Error&) {
  }
  return 0;
}
