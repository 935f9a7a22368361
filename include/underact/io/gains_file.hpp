#pragma once
/// \file io/gains_file.hpp
/// Gains files (what `underact design-gains -o` writes and `controller.gains: {file: ...}`
/// reads): K_P and K_D, n x n, and the structure A, B (l x n) they were made of.

#include <string>

#include "underact/control/gains.hpp"

namespace underact::io {

/// Reads K_P and K_D, n x n (A, B and figures are allowed and not read); with
/// GainSchedule::Desired, A and B (l x n) instead, the gains scheduled; and the integral gain
/// K_I (l x outputs) where the file has one. Throws underact::Error naming the file, line and
/// field.
Gains load_gains_file(const std::string& path, int n, int l = 0,
                      GainSchedule schedule = GainSchedule::Fixed, int outputs = 0);

/// The text of a gains file: `comment` (lines, each written after "# "), then K_P, K_D, A and B
/// with 10 significant digits, and K_I with integral action.
std::string gains_file_text(const Gains& gains, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const std::string& comment);

}  // namespace underact::io
