#include "model_checks.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <numeric>

#include "underact/core/error.hpp"

namespace underact {
namespace {

struct DisjointSets {
  explicit DisjointSets(int n) : parent(static_cast<size_t>(n)) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void join(int a, int b) { parent[find(a)] = find(b); }
  std::vector<int> parent;
};

// The names of up to three entries of `v` largest in magnitude, "a, b and c".
std::string largest(const Eigen::VectorXd& v, const std::vector<std::string>& names) {
  std::vector<int> order(static_cast<size_t>(v.size()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return std::abs(v[a]) > std::abs(v[b]); });
  const double top = std::abs(v[order[0]]);
  std::vector<std::string> pick;
  for (int i : order)
    if (pick.size() < 3 && std::abs(v[i]) > 1e-6 * top) pick.push_back(names[i]);
  std::string s;
  for (size_t i = 0; i < pick.size(); ++i)
    s += (i == 0 ? "" : i + 1 == pick.size() ? " and " : ", ") + ("'" + pick[i] + "'");
  return s;
}

}  // namespace

void check_initial_configuration(const Model& model, const std::vector<std::string>& owner,
                                 const std::vector<std::string>& body) {
  const int n = model.n(), m = model.m();
  const Eigen::MatrixXd& M = model.mass_matrix();
  Eigen::MatrixXd Phi_q(m, n);
  model.constraint_jacobian(model.initial_positions(), 0.0, Phi_q);

  // Blocks: coordinates coupled by an entry of M or by a row of Phi_q.
  DisjointSets sets(n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < j; ++i)
      if (M(i, j) != 0.0 || M(j, i) != 0.0) sets.join(i, j);
  std::vector<int> row_first(static_cast<size_t>(m), -1);  // a coordinate of each row
  for (int r = 0; r < m; ++r)
    for (int j = 0; j < n; ++j)
      if (Phi_q(r, j) != 0.0) {
        if (row_first[r] < 0)
          row_first[r] = j;
        else
          sets.join(row_first[r], j);
      }
  std::vector<std::vector<int>> cols(static_cast<size_t>(n)), rows(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) cols[sets.find(j)].push_back(j);
  for (int r = 0; r < m; ++r) {
    if (row_first[r] < 0) {
      // named by its element (the reader places that at the element's line)
      int e = 0;
      while (e + 1 < static_cast<int>(model.constraints().size()) &&
             model.constraint_row(e + 1) <= r)
        ++e;
      throw Error("constraint '" + model.constraint_names()[r] +
                      "' does not depend on any coordinate at the initial configuration (its row "
                      "of Phi_q is zero: it constrains nothing)",
                  model.constraints()[static_cast<size_t>(e)]->name());
    }
    rows[sets.find(row_first[r])].push_back(r);
  }
  // an input whose column of H is zero acts on nothing (a joint torque whose reaction link is its
  // own link, a force between two fixed points): the controller could not use it
  const int l = model.l();
  Eigen::VectorXd Hk(n);
  for (int k = 0; k < l; ++k) {
    model.input_forces(model.initial_positions(), Eigen::VectorXd::Unit(l, k), Hk);
    if (!(Hk.cwiseAbs().maxCoeff() > 1e-12))
      throw Error("input '" + model.input_names()[static_cast<size_t>(k)] +
                      "' acts on no coordinate at the initial configuration (its column of H is "
                      "zero: a torque reacting on its own link, or a force between fixed points)",
                  model.inputs()[static_cast<size_t>(k)]->name());
  }

  Eigen::VectorXd free_motion = Eigen::VectorXd::Zero(n);  // weight of each in a kernel
  for (int b = 0; b < n; ++b) {
    const auto& C = cols[b];
    const auto& R = rows[b];
    if (C.empty()) continue;
    const int k = static_cast<int>(C.size()), mr = static_cast<int>(R.size());
    Eigen::MatrixXd P(mr, k), K = Eigen::MatrixXd::Zero(k + mr, k + mr);
    for (int a = 0; a < mr; ++a)
      for (int c = 0; c < k; ++c) P(a, c) = Phi_q(R[a], C[c]);
    for (int a = 0; a < k; ++a)
      for (int c = 0; c < k; ++c) K(a, c) = M(C[a], C[c]);
    K.topRightCorner(k, mr) = P.transpose();
    K.bottomLeftCorner(mr, k) = P;
    if (mr > 0) {
      Eigen::FullPivLU<Eigen::MatrixXd> lu(P.transpose());  // kernel: a combination of rows
      if (lu.rank() < mr) {
        std::vector<std::string> names;
        for (int r : R) names.push_back(model.constraint_names()[r]);
        // named by the last constraint of the dependent ones: the one that adds nothing
        const Eigen::VectorXd weight = lu.kernel().cwiseAbs().rowwise().sum();
        int last = 0;
        for (int a = 0; a < mr; ++a)
          if (weight[a] > 1e-12 * weight.maxCoeff() && R[a] >= R[last]) last = a;
        throw Error("the constraints " + largest(weight, names) +
                        " are dependent at the initial configuration (rank of Phi_q " +
                        std::to_string(lu.rank()) + " < " + std::to_string(mr) + ")",
                    model.constraint_names()[R[last]]);
      }
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
    if (lu.rank() < k + mr) {
      // every coordinate that some inertia-free motion moves
      const Eigen::VectorXd v = lu.kernel().topRows(k).cwiseAbs().rowwise().sum();
      if (v.maxCoeff() > 0.0)
        for (int c = 0; c < k; ++c) free_motion[C[c]] = v[c] / v.maxCoeff();
    }
  }
  if (n > 0 && free_motion.maxCoeff() > 0.0) {
    Eigen::Index top = 0;
    free_motion.maxCoeff(&top);
    const std::string motion =
        "the constrained mass matrix is singular at the initial configuration: a motion of " +
        largest(free_motion, model.coordinate_names()) +
        " that the constraints allow carries no inertia";
    const std::string& b = body[static_cast<size_t>(top)];
    if (!b.empty())
      throw Error(motion + " (the body '" + b +
                      "' moves with it: does it need a moment of inertia about its centre of "
                      "mass?)",
                  b);
    throw Error(motion + " (a massless point not tied to a body?)", owner[top]);
  }
}

}  // namespace underact
