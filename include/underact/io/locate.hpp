#pragma once
/// \file io/locate.hpp
/// Placing an error raised after loading at the line of the field it names.

#include <string>

#include "underact/core/error.hpp"

namespace underact::io {

/// An error raised after a file was loaded (building a solver, initialising it, a stability
/// analysis, a check of the command line's limits) names a field such as `controller.dt` but
/// no file: this places it in the YAML file `file`, at the line of the deepest node along that
/// field's path. Errors that already name a file are returned as they are.
Error locate_in_file(const Error& e, const std::string& file);

}  // namespace underact::io
