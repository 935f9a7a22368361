#pragma once
/// \file model/linear_expr.hpp
/// Parser for expressions linear in q, used for servo outputs h(q) = A_h q + b_h, e.g.
/// `0.5*(x3 + x4)`, `z2 - (z3 + z4)/2`, `P3.z - P4.z`.

#include <Eigen/Core>
#include <functional>
#include <string>

namespace underact {

/// c . q + constant over n coordinates.
struct LinearForm {
  Eigen::VectorXd coefficients;
  double constant = 0.0;
};

/// Looks up a name (a coordinate, or a point component such as `P3.x`); returns false if it
/// is unknown.
using NameResolver = std::function<bool(const std::string& name, LinearForm& out)>;

/// Parses `text` (numbers, names, + - * / and parentheses). Products and quotients must keep
/// the result linear: one factor of a product, and every divisor, must be a constant.
/// Throws underact::Error naming the offending token and its column.
LinearForm parse_linear_expression(const std::string& text, int n, const NameResolver& resolve);

}  // namespace underact
