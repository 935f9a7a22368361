#pragma once
// The replay page of a run (docs/replay.md): scene.json, the model as a picture, written with
// the run; view.html, one self-contained file that draws the run's rows in 3-D, from the run
// folder's scene.json and timeseries.csv and the page's bundled script.
#include <string>
#include <vector>

#include "underact/control/actuator_limits.hpp"
#include "underact/model/model.hpp"

namespace cli {

/// DIR/scene.json: the model's sketch and point maps, each bounded input's limits, and the file
/// the model came from; returns the text written.
std::string write_scene(const std::string& dir, const underact::Model& model,
                        const std::vector<underact::InputLimit>& limits, const std::string& source);

/// DIR/view.html from DIR/scene.json and DIR/timeseries.csv. Without the page's script (not
/// built: no Node.js packages) a note says so and nothing is written: false. A missing or
/// unreadable run file throws underact::Error naming it.
bool write_replay_page(const std::string& dir);

/// After a run: scene.json and view.html, a failure to write either a note on stderr (the run's
/// CSV and summary are written already, and stand).
void write_replay_files(const std::string& dir, const underact::Model& model,
                        const std::vector<underact::InputLimit>& limits, const std::string& source);

}  // namespace cli
