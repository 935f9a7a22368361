// underact closed-form: the pendulum closed forms along a scenario's path, CSV + summary +
// plots, and optionally the open-loop runs of a position-controlled double-pendulum plant.
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "underact/io/closed_form_scenario.hpp"
#include "underact/io/csv.hpp"
#include "underact/io/locate.hpp"
#include "underact/io/text_file.hpp"
#include "underact/scenario/closed_form_study.hpp"

namespace fs = std::filesystem;
using namespace underact;

namespace {

// Each table to <dir>/<name>.csv, said on stdout when written.
class CsvTables final : public scenario::StudyTables {
 public:
  explicit CsvTables(std::string dir) : dir_(std::move(dir)) {}
  RowSink* open(const std::string& name, bool status_column) override {
    auto& sink = sinks_[name];
    sink = std::make_unique<io::CsvRowSink>((fs::path(dir_) / (name + ".csv")).string(),
                                            status_column);
    return sink.get();
  }
  void closed(const std::string& name, const Record& figures) override {
    std::cout << "wrote " << sinks_.at(name)->path();
    if (const Record::Entry* d = figures.find("deviation_max_m"))
      std::cout << " (max deviation " << d->value << " m)";  // 6 digits
    std::cout << "\n";
  }

 private:
  std::string dir_;
  std::map<std::string, std::unique_ptr<io::CsvRowSink>> sinks_;
};

}  // namespace

int cmd_closed_form(const std::string& file, const std::string& out_dir) {
  const io::ClosedFormScenario s = io::load_closed_form_scenario(file);
  try {
    cli::checked_steps(s.t_start, s.t_end, s.dt, "closed_form.time.end", "closed_form.time.step");
  } catch (const Error& e) {
    throw io::locate_in_file(e, file);
  }
  io::make_output_directory(out_dir);
  CsvTables tables(out_dir);
  const scenario::ClosedFormStudy study = [&] {
    try {
      return scenario::run_closed_form_study(s, tables, cli::budget());
    } catch (...) {
      cli::rethrow_located(file);
    }
  }();
  nlohmann::json summary;
  cli::add_record(summary, study.summary);
  cli::write_json((fs::path(out_dir) / "summary.json").string(), summary);
  cli::run_plot_script("plot_closed_form.py", {out_dir});
  if (!study.ok()) {
    std::cerr << "underact: run stopped: " << study.reason << "\n";
    return int(cli::kRunFailed);
  }
  return int(cli::kOk);
}
