// Fuzz target: the model loader (YAML text -> validated Model).
#include "fuzz_common.hpp"
#include "underact/core/error.hpp"
#include "underact/io/model_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const underact::Model m = underact::io::load_model_string(fuzz::text(data, size), "fuzz.yaml");
    (void)m.n();
  } catch (const underact::Error&) {
  }
  return 0;
}
