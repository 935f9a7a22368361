// Fuzz target: the input CSV reader, against the planar ACROBOTER model's inputs.
#include "fuzz_common.hpp"
#include "underact/core/error.hpp"
#include "underact/io/csv.hpp"
#include "underact/io/model_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const underact::Model model =
      underact::io::load_model_file(UNDERACT_EXAMPLES_DIR "/acroboter_planar.yaml");
  try {
    const auto s = underact::io::read_input_csv_text(fuzz::text(data, size), "fuzz.csv", model);
    (void)s.t.size();
  } catch (const underact::Error&) {
  }
  return 0;
}
