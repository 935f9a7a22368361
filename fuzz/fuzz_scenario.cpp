// Fuzz target: the scenario loaders. The first byte picks the control scenario loader (even) or
// the closed-form one (odd); the rest is the file's text. `model:` references resolve inside a
// directory that does not exist.
#include "fuzz_common.hpp"
#include "underact/core/error.hpp"
#include "underact/io/closed_form_scenario.hpp"
#include "underact/io/control_scenario.hpp"
#include "underact/scenario/control_scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string text = fuzz::text(data + 1, size - 1);
  if (fuzz::names_system_files(text)) return 0;
  const std::string source = "/nonexistent-fuzz-dir/scenario.yaml";
  try {
    if (data[0] % 2 == 0) {
      // read, then resolved (gains: lqr designed) unless the design is the robust LQR over a
      // family or the path is governed: their work at load, a fraction of a second in a
      // release build, is tens of seconds under the sanitizers and bounded by its own caps
      // (the family: at most 162 loops and 400 steps, FamilyLqr tests and the hostile case
      // family_bound_unreachable; the governor's table: limits::kMaxGovernorSteps, the hostile
      // case governor_table_beyond_its_limit)
      auto s = underact::io::read_control_scenario_text(text, source);
      if (!s.design.robust && !s.governor.enabled) underact::scenario::resolve(s);
      (void)s.dt;
    } else {
      const auto s = underact::io::load_closed_form_scenario_text(text, source);
      (void)s.dt;
    }
  } catch (const underact::Error&) {
  }
  return 0;
}
