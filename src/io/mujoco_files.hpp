#pragma once
// Private to the library: every file a MuJoCo model pulls in, checked before MuJoCo's own reader
// opens any of them (control_scenario.cpp).
#include <string>

namespace underact::io {

/// Reads the MuJoCo XML `file` and every file its <include> elements name, recursively, as the
/// tool reads its own files (regular files within the size bound, no NUL byte, no FIFO or
/// device), and checks that every asset file an element names (a mesh, texture, height field,
/// skin: `file`, `fileright` ... attributes), where it exists, is a regular file. A name is looked
/// for where MuJoCo may look: beside the including file, beside the top-level file and in the
/// compiler's meshdir, texturedir and assetdir. Throws underact::Error naming the file and line
/// of the reference. A file that is absent is left to MuJoCo to report.
void check_mujoco_files(const std::string& file);

}  // namespace underact::io
