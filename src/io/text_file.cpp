#include "underact/io/text_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace underact::io {

std::string system_reason(const char* what) {
  return std::string(what) + " (" + (errno ? std::strerror(errno) : "unknown reason") + ")";
}

namespace {

// What a file that is not a regular one is, for the message.
const char* file_type(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// A path that holds a NUL byte names another file to the system (it ends there): refused, the
// byte shown as \0.
void refuse_nul(const std::string& path) {
  if (path.find('\0') == std::string::npos) return;
  std::string shown;
  for (char c : path) shown += c == '\0' ? std::string("\\0") : std::string(1, c);
  throw Error("the file name holds a NUL byte (the system would read another file)", "", shown, 0);
}

// Closes a descriptor when it goes.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
  // Opened without blocking: a FIFO where a file is expected would otherwise wait forever for
  // a writer. Only a regular file is read.
  refuse_nul(path);
  errno = 0;
  const Descriptor f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (f.fd < 0) {
    if (errno == EISDIR) throw Error("is a directory, not a file", "", path, 0);
    throw Error(system_reason("cannot open file"), "", path, 0);
  }
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) throw Error(system_reason("cannot read file"), "", path, 0);
  if (S_ISDIR(st.st_mode)) throw Error("is a directory, not a file", "", path, 0);
  if (!S_ISREG(st.st_mode))
    throw Error(std::string("is ") + file_type(st.st_mode) +
                    ", not a regular file: underact reads models, scenarios and series from files",
                "", path, 0);
  if (static_cast<unsigned long long>(st.st_size) > max_bytes)
    throw Error("larger than the limit of " + std::to_string(max_bytes >> 20) +
                    " MiB for this kind of file",
                "", path, 0);
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const ssize_t got = ::read(f.fd, buf, sizeof buf);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw Error(system_reason("read error"), "", path, 0);
    }
    if (got == 0) break;
    text.append(buf, static_cast<size_t>(got));
    if (text.size() > max_bytes)  // a file that grew while it was read
      throw Error("larger than the limit of " + std::to_string(max_bytes >> 20) +
                      " MiB for this kind of file",
                  "", path, 0);
  }
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(nul), '\n');
    throw Error("not a text file (a NUL byte)", "", path, static_cast<int>(line));
  }
  return text;
}

const char* not_regular_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return nullptr;
  return file_type(st.st_mode);
}

void refuse_pipe(const std::string& path) {
  refuse_nul(path);
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISFIFO(st.st_mode))
    throw OutputError("is a FIFO (named pipe), not a file to write results to", "", path, 0);
}

void write_text_file(const std::string& path, const std::string& text) {
  refuse_pipe(path);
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
