// underact closed-form: the pendulum closed forms along a scenario's path, CSV + summary +
// plots, and optionally the open-loop runs of a position-controlled double-pendulum plant.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "underact/studies/closed_form_table.hpp"
#include "underact/io/closed_form_scenario.hpp"
#include "underact/io/csv.hpp"
#include "underact/io/locate.hpp"
#include "underact/io/text_file.hpp"
#include "underact/studies/pendulum.hpp"

namespace fs = std::filesystem;
using namespace underact;

namespace {

struct RunOutcome {
  bool ok = true;
  std::string reason;
};

// The closed-form table of one path variant (closed_form_table.hpp) to `csv`; its figures
// into `v`.
RunOutcome write_closed_form_table(const io::ClosedFormScenario& s, const PathTrajectories& path,
                                   const std::string& csv, nlohmann::json& v) {
  io::CsvRowSink rows(csv, false);  // the table has no status column
  const ClosedFormTable r =
      closed_form_table(path, {s.m_su, s.m_cc, s.g, s.t_start, s.t_end, s.dt}, &rows);
  if (!r.ok) return {false, r.reason};
  v["single_vs_double_x_cu_abs_max"] = r.single_vs_double_x_cu_abs_max;
  v["single_vs_double_y_cu_abs_max"] = r.single_vs_double_y_cu_abs_max;
  v["single_F_c_min"] = r.single_F_c_min;
  v["double_F_c1_min"] = r.double_F_c1_min;
  v["double_F_c2_min"] = r.double_F_c2_min;
  v["corners"] = r.corners;
  v["path_continuity_at_corners"] = r.path_continuity_at_corners < 0
                                        ? nlohmann::json(nullptr)
                                        : nlohmann::json(r.path_continuity_at_corners);
  v["single_climber_acceleration_jump_max"] = r.single_climber_acceleration_jump_max;
  v["double_climber_velocity_jump_max"] = r.double_climber_velocity_jump_max;
  v["double_climber_acceleration_jump_max"] = r.double_climber_acceleration_jump_max;
  return {};
}

// Open-loop run of the position-controlled double pendulum plant fed by one closed form.
RunOutcome open_loop_run(const io::ClosedFormScenario& s, const PathTrajectories& path,
                         PendulumModel model, const std::string& csv, nlohmann::json& v) {
  io::CsvRowSink rows(csv, false);
  const DrivenPendulumRun r =
      driven_pendulum_run(path, model, {s.m_su, s.m_cc, s.g, s.t_start, s.t_end, s.dt},
                          {s.plant_m_cu, s.plant_m_cc, s.substeps}, &rows);
  v["deviation_max_m"] = r.deviation_max;
  v["deviation_end_m"] = r.deviation_end;
  v["cable_tension_min_N"] = r.cable_tension_min;
  if (!r.ok) v["status"] = r.reason;
  return {r.ok, r.reason};
}

}  // namespace

int cmd_closed_form(const std::string& scenario, const std::string& out_dir) {
  const io::ClosedFormScenario s = io::load_closed_form_scenario(scenario);
  try {
    cli::checked_steps(s.t_start, s.t_end, s.dt, "closed_form.time.end", "closed_form.time.step");
  } catch (const Error& e) {
    throw io::locate_in_file(e, scenario);
  }
  io::make_output_directory(out_dir);
  nlohmann::json summary;
  summary["scenario"] = s.name;
  summary["m_su"] = s.m_su;
  summary["m_cc"] = s.m_cc;
  std::string status = "ok";
  for (size_t i = 0; i < s.shapes.size(); ++i) {
    const std::string tag = s.shapes[i].empty() ? "" : "_" + s.shapes[i];
    const std::string key = s.shapes[i].empty() ? "path" : s.shapes[i];
    nlohmann::json v;
    const std::string csv = (fs::path(out_dir) / ("closed_form" + tag + ".csv")).string();
    RunOutcome r = write_closed_form_table(s, s.paths[i], csv, v);
    std::cout << "wrote " << csv << "\n";
    if (!r.ok) {
      status = r.reason;
      summary[key] = v;
      break;
    }
    if (s.open_loop) {
      for (PendulumModel m : s.feedforward) {
        const std::string ff = name_of(m);
        const std::string ocsv =
            (fs::path(out_dir) / ("open_loop" + tag + "_" + ff + ".csv")).string();
        nlohmann::json o;
        RunOutcome ro = open_loop_run(s, s.paths[i], m, ocsv, o);
        v["open_loop_feedforward_" + ff] = o;
        std::cout << "wrote " << ocsv << " (max deviation " << o["deviation_max_m"].get<double>()
                  << " m)\n";  // 6 digits
        if (!ro.ok) status = ro.reason;
      }
    }
    summary[key] = v;
  }
  summary["status"] = status;
  cli::write_json((fs::path(out_dir) / "summary.json").string(), summary);
  cli::run_plot_script("plot_closed_form.py", {out_dir});
  if (status != "ok") {
    std::cerr << "underact: run stopped: " << status << "\n";
    return int(cli::kRunFailed);
  }
  return int(cli::kOk);
}
