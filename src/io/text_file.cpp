#include "underact/io/text_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace underact::io {

std::string system_reason(const char* what) {
  return std::string(what) + " (" + (errno ? std::strerror(errno) : "unknown reason") + ")";
}

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error("is a directory, not a file", "", path, 0);
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(system_reason("cannot open file"), "", path, 0);
  std::string text;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    text.append(buf, static_cast<size_t>(in.gcount()));
    if (text.size() > max_bytes)
      throw Error("larger than the limit of " + std::to_string(max_bytes >> 20) +
                      " MiB for this kind of file",
                  "", path, 0);
  }
  if (in.bad()) throw Error(system_reason("read error"), "", path, 0);
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(nul), '\n');
    throw Error("not a text file (a NUL byte)", "", path, static_cast<int>(line));
  }
  return text;
}

void write_text_file(const std::string& path, const std::string& text) {
  errno = 0;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw OutputError(system_reason("cannot write file"), "", path, 0);
  out << text;
  out.flush();
  if (!out) throw OutputError(system_reason("could not write the whole file"), "", path, 0);
  out.close();
  if (out.fail()) throw OutputError(system_reason("could not close the file"), "", path, 0);
}

void make_output_directory(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw OutputError("exists and is not a directory: results need a directory", "", dir, 0);
  fs::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create the directory (" + ec.message() + ")", "", dir, 0);
}

}  // namespace underact::io
