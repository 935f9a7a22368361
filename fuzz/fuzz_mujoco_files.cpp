// Fuzz target: the check of every file a MuJoCo model pulls in (src/io/mujoco_files.cpp), run
// before MuJoCo's own reader opens any. The input is the top-level XML and, after a line
// "--part--", the text of `part.xml` beside it (what an <include file="part.xml"/> reads); both
// are written to a directory of this process's own. The check scans the XML for <include>, the
// compiler's directories and every asset's file attributes, and reads the files named.
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "fuzz_common.hpp"
#include "io/mujoco_files.hpp"
#include "underact/core/error.hpp"

namespace {
const std::string& work_dir() {
  static const std::string dir = [] {
    char name[] = "/tmp/underact_fuzz_mujoco_XXXXXX";
    const char* made = mkdtemp(name);
    if (!made) std::abort();
    return std::string(made);
  }();
  return dir;
}

void write(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = fuzz::text(data, size);
  if (fuzz::names_system_files(text)) return 0;
  const std::string marker = "\n--part--\n";
  const size_t at = text.find(marker);
  const std::string top = work_dir() + "/model.xml", part = work_dir() + "/part.xml";
  write(top, text.substr(0, at));
  write(part, at == std::string::npos ? std::string() : text.substr(at + marker.size()));
  try {
    underact::io::check_mujoco_files(top);
  } catch (const underact::Error&) {
  }
  return 0;
}
