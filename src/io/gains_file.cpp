#include "underact/io/gains_file.hpp"

#include <sstream>

#include "underact/io/text_file.hpp"
#include "yaml_reader.hpp"

namespace underact::io {

Gains load_gains_file(const std::string& path, int n, int l, GainSchedule schedule, int outputs) {
  const std::string text = read_text_file(path);
  YamlReader gr(path);
  const YAML::Node root = gr.parse(text);
  if (!root.IsMap()) gr.fail(root, "", "expected a mapping with K_P and K_D");
  gr.check_keys(root, {"K_P", "K_D", "A", "B", "K_I", "figures"}, "");
  Gains g;
  if (root["K_I"].IsDefined()) {
    if (outputs <= 0) gr.fail(root["K_I"], "K_I", "integral gains need the model's servo outputs");
    g.K_I = gr.matrix(root["K_I"], "K_I", l, outputs);
  }
  if (schedule == GainSchedule::Desired) {
    // scheduled: the structure itself, K_P = H(q^d) A, K_D = H(q^d) B at every step
    g.K_P = g.K_D = Eigen::MatrixXd::Zero(n, n);
    g.A = gr.matrix(gr.require(root, "A", ""), "A", l, n);
    g.B = gr.matrix(gr.require(root, "B", ""), "B", l, n);
    return g;
  }
  g.K_P = gr.matrix(gr.require(root, "K_P", ""), "K_P", n, n);
  g.K_D = gr.matrix(gr.require(root, "K_D", ""), "K_D", n, n);
  return g;
}

namespace {

std::string matrix_yaml(const Eigen::MatrixXd& M) {
  std::ostringstream o;
  o.precision(10);
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    o << "  - [";
    for (Eigen::Index j = 0; j < M.cols(); ++j) o << (j ? ", " : "") << M(i, j);
    o << "]\n";
  }
  return o.str();
}

}  // namespace

std::string gains_file_text(const Gains& g, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const std::string& comment) {
  std::ostringstream y;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) y << "# " << line << "\n";
  y << "K_P:\n"
    << matrix_yaml(g.K_P) << "K_D:\n"
    << matrix_yaml(g.K_D) << "A:\n"
    << matrix_yaml(A) << "B:\n"
    << matrix_yaml(B);
  if (g.integral()) y << "K_I:\n" << matrix_yaml(g.K_I);
  return y.str();
}

}  // namespace underact::io
