// scene.json and view.html of a run (replay_page.hpp).
#include "replay_page.hpp"

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "underact/io/text_file.hpp"
#include "underact/model/sketch.hpp"

namespace fs = std::filesystem;

namespace cli {

namespace {

// The script of the page: the bundle of web/ built with this tree, else the installed one.
std::string bundle_path() {
  for (const char* p : {UNDERACT_VIEW_BUNDLE, UNDERACT_INSTALLED_VIEW_BUNDLE})
    if (fs::exists(p)) return p;
  return {};
}

// Text that goes inside a <script> element, which the HTML parser ends at "</script" (and
// treats differently after "<!--"): every '<' written as the JSON escape \u003c, which JSON
// reads as '<' and the page's CSV reader turns back (web/src/data.js).
std::string script_safe(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

std::string html_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

}  // namespace

std::string write_scene(const std::string& dir, const underact::Model& model,
                        const std::vector<underact::InputLimit>& limits,
                        const std::string& source) {
  underact::Record r = underact::scene_record(model);
  r.text("source", source);
  for (const auto& l : limits) {
    underact::Record& x = r.append("limits");
    x.text("input", model.input_names()[size_t(l.input)]);
    x.number("lower", l.lower);  // an unbounded side is null
    x.number("upper", l.upper);
  }
  nlohmann::json j;
  add_record(j, r);
  const std::string text = j.dump() + "\n";
  underact::io::write_text_file((fs::path(dir) / "scene.json").string(), text);
  return text;
}

namespace {

// view.html from the scene's text (and its model's name, the page's title) and DIR/timeseries.csv.
bool write_page(const fs::path& d, const std::string& scene, const std::string& model_name) {
  const std::string csv =
      underact::io::read_text_file((d / "timeseries.csv").string(), std::size_t{512} << 20);
  const std::string bundle = bundle_path();
  if (bundle.empty()) {
    std::cerr
        << "underact: note: no replay page: its script (" << UNDERACT_VIEW_BUNDLE
        << ") is not built; scripts/install_deps.sh installs the Node.js packages it is built "
           "from, then build again\n";
    return false;
  }
  const std::string script = underact::io::read_text_file(bundle, std::size_t{64} << 20);
  for (const char* bad : {"</script", "<!--"})
    if (script.find(bad) != std::string::npos)
      throw underact::Error("the page's script " + bundle + " holds '" + bad +
                            "' and cannot be inlined");
  std::string page;
  page.reserve(scene.size() + csv.size() + script.size() + 1024);
  page += "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>";
  page += html_text("underact replay: " + model_name);
  page += "</title>\n</head>\n<body>\n<script type=\"application/json\" id=\"underact-scene\">";
  page += script_safe(scene);
  page += "</script>\n<script type=\"text/csv\" id=\"underact-csv\">\n";
  page += script_safe(csv);
  page += "</script>\n<script>\n";
  page += script;
  page += "</script>\n</body>\n</html>\n";
  const std::string path = (d / "view.html").string();
  underact::io::write_text_file(path, page);
  std::cout << "wrote " << path << " (" << (page.size() + 512) / 1024 << " KiB)\n";
  return true;
}

}  // namespace

bool write_replay_page(const std::string& dir) {
  const fs::path d(dir);
  const std::string scene = underact::io::read_text_file((d / "scene.json").string());
  std::string model_name;
  try {
    model_name = nlohmann::json::parse(scene).value("model", std::string());
  } catch (const nlohmann::json::exception&) {
    throw underact::Error((d / "scene.json").string() + ": not a scene description (invalid JSON)");
  }
  return write_page(d, scene, model_name);
}

void write_replay_files(const std::string& dir, const underact::Model& model,
                        const std::vector<underact::InputLimit>& limits,
                        const std::string& source) {
  try {
    // the scene as written, not read back
    write_page(fs::path(dir), write_scene(dir, model, limits, source), model.name());
  } catch (const std::exception& e) {
    std::cerr << "underact: note: no replay page: " << e.what()
              << "; the CSV results are complete\n";
  }
}

}  // namespace cli
