#include <gtest/gtest.h>

#include "underact/core/error.hpp"
#include "underact/model/builder.hpp"
#include "underact/model/linear_expr.hpp"

using namespace underact;

namespace {
LinearForm parse(const std::string& s) {
  // coordinates a, b, c -> indices 0, 1, 2; the point component P.z = 2 a - 1
  NameResolver r = [](const std::string& name, LinearForm& f) {
    f.coefficients = Eigen::VectorXd::Zero(3);
    f.constant = 0.0;
    if (name == "a")
      f.coefficients[0] = 1;
    else if (name == "b")
      f.coefficients[1] = 1;
    else if (name == "c")
      f.coefficients[2] = 1;
    else if (name == "P.z") {
      f.coefficients[0] = 2;
      f.constant = -1;
    } else
      return false;
    return true;
  };
  return parse_linear_expression(s, 3, r);
}
}  // namespace

TEST(LinearExpression, MidpointsDifferencesAndConstants) {
  auto f = parse("0.5*(a + b)");
  EXPECT_EQ(f.coefficients, Eigen::Vector3d(0.5, 0.5, 0));
  f = parse("c - (a + b)/2");
  EXPECT_EQ(f.coefficients, Eigen::Vector3d(-0.5, -0.5, 1));
  f = parse("-2*P.z + 3 - a*4");
  EXPECT_EQ(f.coefficients, Eigen::Vector3d(-8, 0, 0));
  EXPECT_DOUBLE_EQ(f.constant, 5.0);
  f = parse("1e-1 * b");
  EXPECT_DOUBLE_EQ(f.coefficients[1], 0.1);
}

TEST(LinearExpression, RejectsNonlinearAndMalformedText) {
  EXPECT_THROW(parse("a*b"), Error);
  EXPECT_THROW(parse("a/b"), Error);
  EXPECT_THROW(parse("a/0"), Error);
  EXPECT_THROW(parse("(a + b"), Error);
  EXPECT_THROW(parse("a +"), Error);
  EXPECT_THROW(parse("a b"), Error);
  try {
    parse("a + q7");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown name 'q7'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("column 5"), std::string::npos) << e.what();
  }
}

TEST(LinearExpr, ModelOutputsCarryTheirConstants) {
  // h(q) = A_h q + b_h with b_h from numbers in the expression and from points with an offset
  // (a carriage's rail origin): the shipped models' outputs have b_h = 0, so this is where a
  // dropped constant shows.
  ModelBuilder b(2, "offsets");
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1> origin(2), dir(2);
  origin << 0.3, -0.2;
  dir << 1.0, 0.0;
  b.add_carriage("C", "s", 1.0, origin, dir);
  b.add_point("P", {"x", "z"}, 1.0);
  b.add_output("a", "x + 2").add_output("b", "C.z - P.z / 2").add_output("c", "3*(s - 0.1)");
  const Model m = b.build();
  Eigen::VectorXd q(3), h(3);
  q << 0.5, 1.0, -4.0;  // s, x, z
  m.output_values(q, h);
  EXPECT_DOUBLE_EQ(h[0], 3.0);
  EXPECT_DOUBLE_EQ(h[1], -0.2 + 2.0);
  EXPECT_DOUBLE_EQ(h[2], 3.0 * (0.5 - 0.1));
}
