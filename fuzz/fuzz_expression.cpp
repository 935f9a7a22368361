// Fuzz target: the two expression parsers. The first byte picks the number evaluator of the
// YAML reader (even: parameters m, L and pi) or the linear output parser (odd: coordinates
// x, z and point components P.x, P.z); the rest is the expression.
#include <yaml-cpp/yaml.h>

#include "fuzz_common.hpp"
#include "io/yaml_reader.hpp"
#include "underact/core/error.hpp"
#include "underact/model/linear_expr.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string expr = fuzz::text(data + 1, size - 1);
  try {
    if (data[0] % 2 == 0) {
      underact::io::YamlReader r("fuzz.yaml");
      r.set_parameter("m", 5.0);
      r.set_parameter("L", 0.5);
      (void)r.number(YAML::Node(expr), "x");
    } else {
      const underact::NameResolver resolve = [](const std::string& name, underact::LinearForm& f) {
        f.coefficients = Eigen::VectorXd::Zero(2);
        f.constant = 0.0;
        if (name == "x" || name == "P.x")
          f.coefficients[0] = 1.0;
        else if (name == "z" || name == "P.z")
          f.coefficients[1] = 1.0;
        else
          return false;
        return true;
      };
      (void)underact::parse_linear_expression(expr, 2, resolve);
    }
  } catch (const underact::Error&) {
  }
  return 0;
}
