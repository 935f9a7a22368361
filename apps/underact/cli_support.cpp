#include "cli_support.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <thread>

#include "underact/core/error.hpp"
#include "underact/core/resource_limits.hpp"
#include "underact/core/time_grid.hpp"
#include "underact/io/locate.hpp"
#include "underact/io/text_file.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace cli {

underact::Budget& budget() {
  static underact::Budget b;
  return b;
}

long checked_steps(double t0, double t1, double dt, const std::string& end_field,
                   const std::string& step_field) {
  // the rows first: a step too small for the span is most often a budget matter
  const double rows = (t1 - t0) / dt + 1.0;
  if (std::isfinite(t0) && std::isfinite(t1) && dt > 0.0 && t1 > t0 &&
      rows > double(budget().rows)) {
    const std::string& field = dt < 1e-4 ? step_field : end_field;
    char b[160];
    std::snprintf(b, sizeof b,
                  "the run would write %.3g rows (%.6g s at %.3g s); the budget allows %ld rows a "
                  "table",
                  rows, t1 - t0, dt, budget().rows);
    throw underact::BudgetExceeded(b, field);
  }
  return underact::grid_steps(t0, t1, dt, end_field, step_field);
}

void rethrow_located(const std::string& file) {
  try {
    throw;
  } catch (const underact::io::OutputError&) {
    throw;
  } catch (const underact::BudgetExceeded& e) {
    throw underact::BudgetExceeded(underact::io::locate_in_file(e, file));
  } catch (const underact::Error& e) {
    throw underact::io::locate_in_file(e, file);
  }
}

void add_record(nlohmann::json& j, const underact::Record& r) {
  using nlohmann::json;
  using Kind = underact::Record::Kind;
  auto number = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  auto numbers = [&](const std::vector<double>& v) {
    json a = json::array();
    for (double x : v) a.push_back(number(x));
    return a;
  };
  for (const underact::Record::Entry& e : r.entries()) {
    json& x = j[e.name];
    switch (e.kind) {
      case Kind::Number:
        x = number(e.value);
        break;
      case Kind::Integer:
        x = e.count;
        break;
      case Kind::Flag:
        x = e.flag;
        break;
      case Kind::Text:
        x = e.text;
        break;
      case Kind::Numbers:
        x = numbers(e.values);
        break;
      case Kind::Integers:
        x = e.counts;
        break;
      case Kind::Texts:
        x = e.texts;
        break;
      case Kind::Rows:
        x = json::array();
        for (const auto& row : e.rows) x.push_back(numbers(row));
        break;
      case Kind::Nested:
        x = json::object();
        add_record(x, e.records.front());
        break;
      case Kind::List:
        x = json::array();
        for (const auto& rec : e.records) {
          json item = json::object();
          add_record(item, rec);
          x.push_back(item);
        }
        break;
    }
  }
}

void write_json(const std::string& path, const nlohmann::json& j) {
  underact::io::write_text_file(path, j.dump(2) + "\n");
  std::cout << "wrote " << path << "\n";
}

namespace {
// The last n lines of text, each indented, or a line saying there were none.
std::string last_lines(const std::string& text, int n) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) lines.push_back(l);
  if (lines.empty()) return "  (nothing on stderr)\n";
  std::string out;
  for (size_t k = lines.size() > size_t(n) ? lines.size() - size_t(n) : 0; k < lines.size(); ++k)
    out += "  " + lines[k] + "\n";
  return out;
}
}  // namespace

bool run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  if (const char* e = std::getenv("UNDERACT_NO_PLOTS"); e && std::string(e) == "1") return false;
  // UNDERACT_SCRIPTS_DIR: a folder of one's own plotting scripts, by the same names
  const char* own = std::getenv("UNDERACT_SCRIPTS_DIR");
  fs::path p = fs::path(own && *own ? own : UNDERACT_SCRIPTS_DIR) / script;
  if (!fs::exists(p) && !(own && *own)) p = fs::path(UNDERACT_INSTALLED_SCRIPTS_DIR) / script;
  const std::string py = "/usr/bin/python3";
  if (!fs::exists(py) || !fs::exists(p)) {
    std::cerr << "underact: note: plots skipped (" << py << " or " << p << " not found)\n";
    return false;
  }
  // argv for execve: the interpreter, the script, the arguments as they are
  std::vector<std::string> argv_s{py, p.string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cout.flush();
  // the script's stderr goes to a scratch file: on a failure its last lines are the cause
  char err_path[] = "/tmp/underact-plot-XXXXXX";
  const int err_fd = mkstemp(err_path);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (err_fd >= 0) posix_spawn_file_actions_adddup2(&actions, err_fd, 2);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, py.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  auto script_errors = [&] {
    std::string text;
    if (err_fd >= 0) {
      close(err_fd);
      try {
        text = underact::io::read_text_file(err_path, std::size_t{1} << 20);
      } catch (const underact::Error&) {
      }
      unlink(err_path);
    }
    return text;
  };
  if (spawned != 0) {
    script_errors();
    std::cerr << "underact: note: plots skipped (could not start " << py << ")\n";
    return false;
  }
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(kPlotTimeoutSeconds);
  int status = 0;
  for (;;) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) {
      script_errors();
      return false;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      script_errors();
      std::cerr << "underact: note: plotting took longer than " << kPlotTimeoutSeconds
                << " s and was stopped; the CSV results are complete\n";
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const std::string errors = script_errors();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::cerr << "underact: note: plotting failed: " << script << " "
              << (WIFEXITED(status) ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                    : "was killed by signal " + std::to_string(WTERMSIG(status)))
              << ", saying:\n"
              << last_lines(errors, 6) << "the CSV results are complete\n";
    return false;
  }
  if (!errors.empty()) std::cerr << errors;  // its warnings, as it wrote them
  return true;
}

double parse_number(const std::string& text, const std::string& option) {
  const char* b = text.c_str();
  char* e = nullptr;
  errno = 0;
  const double v = std::strtod(b, &e);
  if (e == b || *e != '\0' || errno == ERANGE || !std::isfinite(v))
    throw underact::Error("not a finite number: '" + underact::excerpt(text) + "'", option);
  return v;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string bounds_text(const underact::InputLimit& l) {
  std::ostringstream o;
  o.precision(6);
  if (std::isinf(l.upper))
    o << ">= " << l.lower;
  else if (std::isinf(l.lower))
    o << "<= " << l.upper;
  else
    o << "[" << l.lower << ", " << l.upper << "]";
  return o.str();
}

}  // namespace cli
