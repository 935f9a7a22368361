#pragma once
// Shared by the fuzz targets: the input as text, and the rule for what counts as a finding.
// underact::Error is the expected answer to bad input; any other exception escapes the target
// and libFuzzer reports it (an unclear message for the user: a bug), as it does crashes,
// leaks, undefined behaviour and timeouts.
#include <cstddef>
#include <cstdint>
#include <string>

namespace fuzz {

inline std::string text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Inputs that name device or process files (`model: /dev/stdin`) would make a loader read
/// from outside the input; they are skipped (the hostile-input suite covers them).
inline bool names_system_files(const std::string& s) {
  return s.find("dev/") != std::string::npos || s.find("proc/") != std::string::npos ||
         s.find("sys/") != std::string::npos;
}

}  // namespace fuzz
