#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "commands.hpp"

namespace fs = std::filesystem;

bool run_plot_script(const std::string& script, const std::string& args) {
  // Plots are drawn by matplotlib from the CSV files already written; a missing interpreter
  // or library costs the pictures, never the results. UNDERACT_NO_PLOTS=1 skips them.
  if (const char* e = std::getenv("UNDERACT_NO_PLOTS"); e && std::string(e) == "1") return false;
  fs::path p = fs::path(UNDERACT_SCRIPTS_DIR) / script;
  if (!fs::exists(p)) p = fs::path(UNDERACT_INSTALLED_SCRIPTS_DIR) / script;
  const char* py = "/usr/bin/python3";
  if (!fs::exists(py) || !fs::exists(p)) {
    std::cerr << "underact: note: plots skipped (" << py << " or " << p << " not found)\n";
    return false;
  }
  const std::string cmd = std::string(py) + " \"" + p.string() + "\" " + args;
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "underact: note: plotting failed (is python3-matplotlib installed?); the CSV "
                 "results are complete\n";
    return false;
  }
  return true;
}
