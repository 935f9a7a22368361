// Loading and checking a model against its size (Google Benchmark): the planar ACROBOTER with
// N extra free point masses (the case of docs/reliability.md: `underact check` was quadratic to
// cubic in N before the checks were split into independent blocks). Reported per case: the
// time of io::load_model_string (parse, build, checks at the initial configuration);
// scripts/bench_table.py divides it by the elements: linear cost is a constant time per
// element.
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>
#include <string>

#include "underact/io/model_yaml.hpp"
#include "underact/io/text_file.hpp"

namespace {

std::string model_with_extra_points(int extra) {
  std::string text = underact::io::read_text_file(UNDERACT_EXAMPLES_DIR "/acroboter_planar.yaml");
  std::ostringstream points;
  for (int i = 0; i < extra; ++i)
    points << "  - {kind: point, name: E" << i << ", coordinates: [ex" << i << ", ez" << i
           << "], mass: 1}\n";
  text.insert(text.find("outputs:"), points.str());
  return text;
}

void BM_ModelCheck(benchmark::State& state) {
  const int extra = static_cast<int>(state.range(0));
  const std::string text = model_with_extra_points(extra);
  for (auto _ : state) {
    const underact::Model m = underact::io::load_model_string(text, "bench.yaml");
    benchmark::DoNotOptimize(m.n());
  }
  state.counters["elements"] = 9 + extra;
  state.counters["n"] = 7 + 2 * extra;
}

}  // namespace

BENCHMARK(BM_ModelCheck)
    ->Arg(125)
    ->Arg(250)
    ->Arg(500)
    ->Arg(1000)
    ->Arg(1990)
    ->Unit(benchmark::kMillisecond);
