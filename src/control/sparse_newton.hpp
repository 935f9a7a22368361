#pragma once
// Private: the sparse Newton matrix of the full formulation (LinearSolver::Sparse).
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <vector>

#include "underact/control/newton.hpp"

namespace underact {

// The sparse Newton matrix: pattern fixed at construction, values gathered from the model's
// dense derivative blocks through `entries` (value = constant + ca *a + cb *b), one entry per
// stored nonzero in CSC order.
struct SparseNewton {
  struct Entry {
    double constant = 0.0;
    const double* a = nullptr;
    double ca = 0.0;
    const double* b = nullptr;
    double cb = 0.0;
  };
  Eigen::SparseMatrix<double> J, Js;  // Newton matrix and its equilibrated copy (same pattern)
  std::vector<Entry> entries;
  Eigen::SparseMatrix<double> M, KP, KD;  // constant matrices of the residual, sparse
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  bool analysed = false;
};

}  // namespace underact
