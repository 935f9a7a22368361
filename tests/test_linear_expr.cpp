#include <gtest/gtest.h>

#include "underact/error.hpp"
#include "underact/linear_expr.hpp"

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
