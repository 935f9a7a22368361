#pragma once
/// \file io/text_file.hpp
/// Bounded, checked reading and writing of whole text files.

#include <cstddef>
#include <string>

#include "underact/core/error.hpp"
#include "underact/core/resource_limits.hpp"

namespace underact::io {

/// Results could not be written (a full disk, a missing directory, no permission): an
/// underact::Error of its own kind, so that a tool can tell it from bad input.
class OutputError : public Error {
 public:
  using Error::Error;
};

/// Reads a whole text file of at most `max_bytes`. Throws underact::Error naming the file when it
/// cannot be opened (with the system's reason), is not a regular file (a directory, a FIFO, a
/// device such as `/dev/zero`: it is opened without blocking and never read), is larger than
/// `max_bytes` or holds a NUL byte.
std::string read_text_file(const std::string& path, std::size_t max_bytes = limits::kMaxFileBytes);

/// Throws OutputError when `path` is a FIFO (named pipe): opening it to write would wait for a
/// reader forever. Other paths pass (a device such as /dev/full fails when written).
void refuse_pipe(const std::string& path);
/// What `path` is when it exists and is not a regular file ("a FIFO (named pipe)", "a
/// directory" ...), or nullptr (a regular file, or nothing there).
const char* not_regular_file(const std::string& path);

/// Writes `text` to `path`, replacing it. Throws OutputError naming the file and the system's
/// reason when it cannot be written completely (a full disk, /dev/full, a directory, no
/// permission).
void write_text_file(const std::string& path, const std::string& text);

/// Creates the directory `dir` (and its parents) for results; throws OutputError when it cannot,
/// or when `dir` exists and is not a directory.
void make_output_directory(const std::string& dir);

/// `what` with the reason of the last failed system call (errno), e.g. "cannot write file (No
/// space left on device)".
std::string system_reason(const char* what);

}  // namespace underact::io
