// underact view: the replay page of a run folder written before (replay_page.hpp).
#include <filesystem>

#include "cli_support.hpp"
#include "commands.hpp"
#include "replay_page.hpp"
#include "underact/io/model_yaml.hpp"

namespace fs = std::filesystem;

int cmd_view(const std::string& dir, const std::string& model_file) {
  using underact::Error;
  if (!fs::is_directory(dir))
    throw Error("not a run folder (the output directory of simulate, inverse or simulate-open): '" +
                    dir + "'",
                "RUN_DIR");
  if (!fs::exists(fs::path(dir) / "timeseries.csv"))
    throw Error("'" + dir + "' holds no timeseries.csv", "RUN_DIR");
  if (!model_file.empty()) {
    const underact::Model model = underact::io::load_model_file(model_file);
    cli::write_scene(dir, model, {}, model_file);
  } else if (!fs::exists(fs::path(dir) / "scene.json")) {
    throw Error("'" + dir +
                    "' holds no scene.json (written by runs of this version): give the run's "
                    "model or scenario file with --model",
                "RUN_DIR");
  }
  return cli::write_replay_page(dir) ? int(cli::kOk) : int(cli::kInternal);
}
