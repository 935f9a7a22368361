#pragma once
/// \file core/sparse_lu.hpp
/// A sparse LU for the mid-sized Newton matrices held in dense storage (the spatial robot's 68
/// unknowns, about 500 nonzeros of 4624): P A Q = L U with a fill-reducing column order Q and
/// threshold partial pivoting, its pattern found symbolically (Gilbert and Peierls'
/// left-looking elimination: each column's reach in the graph of L by a depth-first search),
/// and the same structure used again for the next matrix whose pattern and pivots are the same
/// (a refactorisation: no search). The factors are also written into dense storage, for
/// core/lu_substitution.hpp's blocked substitutions. No allocation after resize.
///
/// The factors are a function of the matrix and of a pattern the caller keeps with it (the
/// Newton matrix's, in the controller's state), not of the matrices factorised before:
/// - The pattern holds every entry of magnitude above kDropped times its row's largest in the
///   matrices factorised with it (it grows where a new one appears, and never shrinks), and A is
///   factorised on it: its entries outside are set to zero. Those are the round-off left where
///   terms of the Newton matrix cancel exactly (1e-15 to 1e-20 of their row in the spatial
///   robot's matrices, the smallest others 1e-9); a pattern that only grows stops changing
///   where small entries come and go (the quadrotor's, which range down to 1e-24).
/// - Q is the greedy minimum-degree order of the columns of the pattern's A^T A, ties to the
///   lowest column.
/// - The pattern also keeps the pivot rows of the last factorisation on it, and each column
///   keeps its pivot while that stays acceptable: at least kThreshold times the magnitude of the
///   column's largest candidate. From the first column where it is not, the pivots are the
///   largest candidates (threshold partial pivoting with the last pivots preferred, so that they
///   stay put from one matrix to the next). A refactorisation is that rule on the stored
///   structure, and a search forced along the pattern's pivots gives its result to the bit.
/// docs/performance.md ("A sparse LU for the refresh") has the derivation and measurements.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "underact/core/lu_substitution.hpp"
#include "underact/core/pivoted_lu.hpp"

namespace underact {

class SparseLu {
 public:
  /// An entry is dropped at or below this fraction of its row's largest magnitude: 64 eps.
  static constexpr double kDropped = 64.0 * 2.220446049250313e-16;
  /// Threshold partial pivoting's bound (a pivot at least half its column's largest candidate:
  /// each elimination grows an entry by at most 1 + 1 / kThreshold = 3).
  static constexpr double kThreshold = 0.5;

  /// A pattern whose column order bounds the factors' entries (the Cholesky factor of its
  /// A^T A) above this fraction of N^2 is marked dense, and its matrices are eliminated by
  /// PivotedLu in the columns' own order, their factors A's alone (only their pivots checked for
  /// being finite). Measured in a warm loop: the quadrotor with its slung load (78 unknowns,
  /// bound 0.25 to 0.29 N^2, factors of 2,100 entries) took 16 us sparse against PivotedLu's 15,
  /// the spatial robot (0.20 to 0.25 N^2) 4.4 to 5.7 against 9.2.
  static constexpr double kDenseFill = 0.25;

  /// Storage for N x N matrices.
  void resize(Eigen::Index N);
  Eigen::Index size() const { return N_; }
  /// The entries factorised, by column (rows in order), sized for N x N.
  struct Pattern {
    std::vector<int> start;  ///< N + 1: column j's rows are rows[start[j] .. start[j + 1])
    std::vector<int> rows;   ///< capacity N^2
    long extensions = 0;     ///< how often compute extended it
    /// Too dense to pay (kDenseFill): its matrices are eliminated densely, not scanned again.
    bool dense = false;
    /// The pivot rows of the last factorisation on it (N), kept while they stay acceptable.
    std::vector<int> pivots;
    bool pivoted = false;
    void resize(Eigen::Index N);
    bool operator==(const Pattern& other) const;
  };

  /// P A Q = L U of the N x N matrix A (column-major) on the pattern p, extended first by the
  /// entries of A above their drop bound that it lacks. A column without a nonzero candidate
  /// gets a zero pivot and a zero column of L, as PivotedLu's. False if the factors are not
  /// finite (an entry of A is not, or they overflowed). `row_largest` > 0 says that every row's
  /// largest magnitude is that (an equilibrated matrix: 1), which saves a pass to find them.
  bool compute(const Eigen::MatrixXd& A, double row_largest, Pattern& p);
  /// The same on a pattern of A's own entries above their drop bound (a function of A alone).
  bool compute(const Eigen::MatrixXd& A, double row_largest = 0.0);
  /// The factors in dense storage: L unit lower and U upper of P A Q, P as in LuFactors.
  LuFactors factors() const {
    return dense_elimination_ ? pivoted_.factors() : LuFactors{dense_.data(), pinv_.data(), N_};
  }
  /// Q: the column of A at each position (x = Q y is x[columns()[k]] = y[k]).
  const int* columns() const { return q_.data(); }
  /// U's pivots (N).
  const Eigen::VectorXd& pivots() const { return diag_; }
  /// The nonzeros of L (below the diagonal) and of U (above it), as stored.
  int lower_entries() const { return Lp_[N_]; }
  long fill_bound() const { return fill_bound_; }
  int upper_entries() const { return Up_[N_]; }

  /// How often compute took each way since resize: a new column order (a new pattern), the
  /// search from some column on (new pivots), and the refactorisations all the way.
  struct Counts {
    long orderings = 0, searches = 0, refactorisations = 0;
    long dense = 0;  ///< dense eliminations (kDenseFill)
  };
  const Counts& counts() const { return counts_; }

 private:
  void scan(const double* a, double row_largest);        // the drop bounds, the kept per column
  bool covers(const double* a, const Pattern& p) const;  // every kept entry is in p
  void extend(const double* a, Pattern& p);              // p joined with the kept entries
  void order();                                          // q_ from them
  long min_degree(int* order);                           // its fill bound
  bool refactor(const double* a, int& k);  // false at the first column k whose pivot moves
  void search(const double* a, int k0, const int* forced);  // Gilbert-Peierls from column k0
  int pivot_row(const int* rows, int n) const;
  bool acceptable(int r, const int* rows, int n) const;
  void finish_column(int k, int r, const int* rows, int n, int& ln);
  bool write_dense(bool moved);  // false if a factor is not finite
  bool eliminate_densely(const Eigen::MatrixXd& A);

  int N_ = 0, W_ = 0;        // W_: 64-bit words per set of columns (the order's bit sets)
  bool structured_ = false;  // a structure is stored, for the pattern in Ap_, Ai_
  Pattern own_, scratch_;
  bool ordered_ = false;            // q_ is the order of the pattern in Ap_, Ai_
  bool dense_elimination_ = false;  // ... which is eliminated densely (kDenseFill)
  PivotedLu pivoted_;
  std::vector<double> row_max_;  // the rows' drop bounds
  std::vector<int> counts_of_;   // each column's count of kept entries
  std::vector<int> Ap_, Ai_;     // A's kept entries by column (their rows)
  std::vector<int> q_;
  long fill_bound_ = 0;  // the entries of the Cholesky factor of the pattern's A^T A in order q_
  std::vector<int> Lp_, Li_, Up_, Ui_;  // L by step (rows of A), U by step (its steps, in order)
  std::vector<double> Lx_, Ux_;
  Eigen::VectorXd diag_;
  std::vector<int> pinv_, prow_;  // row -> its step (-1 while none), step -> its row
  Eigen::MatrixXd dense_;
  // the search's and the order's workspace
  std::vector<double> x_;
  std::vector<int> stack_, head_, topo_, rows_;
  std::vector<char> step_mark_, row_mark_;
  std::vector<uint64_t> adj_, colsets_, alive_;
  Counts counts_;
};

}  // namespace underact
