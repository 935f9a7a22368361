#pragma once
/// \file control/newton.hpp
/// The Newton-Raphson engine of the controller steps: it knows residuals and Newton matrices,
/// no formulation and no discretisation. Row and unknown scaling, an SVD fallback, a reused
/// (simplified-Newton) factorisation, a dense or a sparse LU, and a bounded number of
/// iterations; solve_newton() never allocates with the dense solver.

#include <Eigen/LU>
#include <Eigen/SVD>
#include <memory>

#include "underact/core/pivoted_lu.hpp"
#include "underact/core/sparse_lu.hpp"
#include "underact/core/status.hpp"
#include "underact/core/types.hpp"

namespace underact {

/// Linear algebra of the Newton steps.
enum class LinearSolver {
  Dense,  ///< partial-pivoting LU (SVD fallback); allocation-free
  /// Eigen's SparseLU (COLAMD ordering) on the full formulation's Newton matrix, whose pattern
  /// is fixed when the solver is built: for large models. No SVD fallback and no condition
  /// estimate; Eigen's factorisation and solve allocate.
  Sparse,
  /// The dense Newton matrix factorised by a sparse LU with a fill-reducing column order
  /// (core/sparse_lu.hpp), its structure reused from one refresh to the next: for sparse
  /// matrices of some 70 to 130 unknowns, whose refresh it shortens (the tower crane's by a
  /// quarter). Allocation-free, with the dense solver's SVD fallback and condition estimate.
  Ordered
};
template <>
struct NameTable<LinearSolver> {
  static constexpr std::pair<LinearSolver, const char*> entries[] = {
      {LinearSolver::Dense, "dense"},
      {LinearSolver::Sparse, "sparse"},
      {LinearSolver::Ordered, "ordered"}};
};

/// Newton-Raphson settings (validate() throws underact::Error).
struct NewtonSettings {
  int max_iterations = 20;   ///< bound on iterations per step (worst-case time)
  double tolerance = 1e-10;  ///< on the row-scaled residual's max norm
  /// ... and on the error left in z, max |dz_i| / max(1, |z_i|): the last update, or after two
  /// updates with the same held matrix the estimate theta / (1 - theta) times the last, theta
  /// their ratio but at least reuse_contraction (the updates still to come). At least one update
  /// per step. An estimate, not a bound: the ACROBOTER's planar steps leave up to 2.4 times it
  /// (docs/control.md, "Convergence").
  double step_tolerance = 1e-6;
  /// Switch to the SVD when the scaled matrix's reciprocal condition estimate falls below this.
  double svd_rcond = 1e-14;
  /// SVD truncation: singular values below svd_truncation * sigma_max are dropped.
  double svd_truncation = 1e-13;
  bool scaling = true;  ///< row and unknown scaling (equilibration) before solving
  /// Newton matrix from central finite differences of the residual (step 1e-7 max(1, |z_j|))
  /// instead of the analytic (45): the baseline for benchmarks, 2N residual evaluations.
  bool finite_difference_jacobian = false;
  /// Simplified Newton: keep the factorised Newton matrix across iterations and steps, and
  /// evaluate and factorise a new one only when an update shrinks by less than
  /// reuse_contraction times the one before (off: full Newton, a new matrix every iteration).
  bool reuse_jacobian = true;
  double reuse_contraction = 0.2;  ///< in (0, 1)
  /// A held matrix that fails the contraction test is replaced by a refresh spread over this
  /// many steps, at their ends: the new matrix (where the solution will be when it is first
  /// used), then its equilibration and its LU in refresh_spread - 1 pieces of about equal work;
  /// the iteration goes on with the held matrix meanwhile,
  /// and refreshes at once only where it will not finish the step soon (docs/control.md, "The
  /// refresh spread over steps"). 0: at once, as every refresh of a small matrix (up to 16
  /// unknowns), of the sparse and ordered solvers and of the finite-difference matrix.
  int refresh_spread = 4;
  LinearSolver linear_solver = LinearSolver::Dense;
  void validate() const;
};

/// What the last Newton solve did.
struct NewtonReport {
  int iterations = 0;  ///< Newton iterations (updates) of the last step
  int jacobians = 0;   ///< Newton matrices evaluated and factorised in the last step
  /// Explicit inverses of the held matrix formed in the last step (up to 16 unknowns: once a
  /// step after the matrix's own has shown that it is kept, NewtonMatrix::reused)
  int inverses = 0;
  /// The piece of a spread refresh done at the end of the last step: 0 none, 1 the new matrix,
  /// 2 its equilibration and its LU's first columns, 3 to refresh_spread the rest of its LU (the
  /// last one puts it in the held matrix's place).
  int spread_piece = 0;
  double residual = 0.0;   ///< final row-scaled residual max norm
  double condition = 0.0;  ///< 1/rcond estimate of the (scaled) Newton matrix
  bool used_svd = false;   ///< the SVD fallback was used in the last step
  /// The last step stopped at the round-off floor: residual within tolerance, updates no
  /// longer shrinking and within 100 step_tolerance (noise of ill-conditioned unknowns).
  bool round_off_floor = false;
};

/// A square system F(z) = 0 with its Newton matrix.
class NewtonSystem {
 public:
  virtual ~NewtonSystem() = default;
  virtual void residual(const VecIn& z, VecOut F) = 0;
  /// The Newton matrix at z, a function of z alone within a step (not of the last residual's
  /// point: a spread refresh evaluates it at a point of its own).
  virtual void jacobian(const VecIn& z, MatOut J) = 0;
  /// The Newton matrix's values at z in the CSC order of the pattern held by the workspace's
  /// sparse matrix (LinearSolver::Sparse only).
  virtual void jacobian_values(const VecIn& z, double* values);
};

struct SparseNewton;  // the sparse Newton matrix, its LU and assembly map (src/control)

/// The Newton matrix that the simplified Newton keeps across iterations and steps, as data: its
/// row and column scales and the equilibrated matrix itself. Part of a controller's state
/// (a copy of it continues bit for bit), while its factors are workspace, computed again from it
/// where they are missing (NewtonWorkspace::factors_current).
struct NewtonMatrix {
  bool scaled = false;    ///< rs, cs hold the scales of an evaluated Newton matrix
  bool factored = false;  ///< Js is the matrix to reuse (its factors in the workspace)
  bool use_svd = false;   ///< ... and it is factorised by the SVD (ill-conditioned)
  /// ... and it is kept: an update with it in a later step than its own passed the contraction
  /// test, or a later step reused it to its end. A small matrix is then also kept as its
  /// explicit inverse (NewtonWorkspace::Jinv).
  bool reused = false;
  Eigen::VectorXd rs, cs;         ///< row and column scales
  Eigen::MatrixXd Js;             ///< the equilibrated matrix (dense solver)
  Eigen::VectorXd sparse_values;  ///< its values in the pattern's order (sparse solver)
  /// The entries SparseLu factorises (LinearSolver::Ordered): every entry above its drop bound
  /// in the matrices held so far, with the last pivots. Its factors are a function of Js and
  /// this.
  SparseLu::Pattern lu_pattern;
  /// A refresh spread over steps (NewtonSettings::refresh_spread): 0 none; 1 asked for; 2 the
  /// new matrix is next_Js, as evaluated; p >= 3 next_Js is it equilibrated (its scales
  /// next_rs, next_cs) and its LU's first next_columns columns are eliminated, by p - 2
  /// pieces. Its partial factors are workspace, a function of next_Js and next_columns
  /// (NewtonWorkspace::next_lu).
  int next = 0;
  int next_columns = 0;
  Eigen::VectorXd next_rs, next_cs;
  Eigen::MatrixXd next_Js;
  /// The last step's solution, when that step converged (`solved`; kept where a refresh can be
  /// spread): a spread refresh evaluates its matrix where this step's motion, continued, takes
  /// the solution by the step that first uses the matrix.
  Eigen::VectorXd z_solved;
  bool solved = false;
  /// Sizes it for N unknowns (the dense matrix only if `dense`, its pattern if `ordered`) and
  /// forgets any matrix.
  void resize(int N, bool dense, bool ordered = false);
  /// Forgets the matrix: the next solve evaluates a new one.
  void forget() {
    scaled = factored = reused = solved = false;
    next = 0;
  }
};

/// Scratch of the Newton-Raphson iteration and the factors of the held matrix (sized once,
/// reused every step).
struct NewtonWorkspace {
  NewtonWorkspace();
  ~NewtonWorkspace();
  Eigen::MatrixXd J;  ///< the Newton matrix as evaluated
  /// The inverse of a small held matrix from its LU (up to 16 unknowns): every correction is then
  /// one product. It is formed once the matrix is kept (NewtonMatrix::reused); the updates before
  /// substitute with the LU.
  Eigen::MatrixXd Jinv;
  bool inverse_current = false;  ///< Jinv is the inverse of the held matrix's factors
  /// The reciprocals of the held LU's pivots, so that every substitution multiplies by them
  /// instead of dividing.
  Eigen::VectorXd pivot_inverse;
  Eigen::VectorXd F, Fs, dz, fp, fm, zt;  ///< residuals, step, FD scratch
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  /// The LU of the dense matrices up to 128 unknowns, in place of `lu` (larger ones).
  PivotedLu pivoted;
  /// The partial LU of a spread refresh's matrix (NewtonMatrix::next), current with `pivoted`'s
  /// factors (factors_current).
  PivotedLu next_lu;
  /// The LU of every dense matrix with LinearSolver::Ordered, in place of both.
  SparseLu sparse_lu;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd;
  /// lu, Jinv and svd (or the sparse LU) are the factors of the held NewtonMatrix; false after
  /// a state was restored, when they are computed again from it.
  bool factors_current = false;
  std::unique_ptr<SparseNewton> sparse;  ///< set for LinearSolver::Sparse
  /// Sizes everything for N unknowns (the dense matrices only if `dense`; `ordered`:
  /// LinearSolver::Ordered). Throws underact::Error when the dense matrices would exceed
  /// limits::kMaxWorkspaceBytes.
  void resize(int N, bool dense, bool ordered = false);
};

/// Newton-Raphson on sys(z) = 0 from z, with the Newton matrix held in `held` (kept across calls
/// when settings.reuse_jacobian) and factorised in `w`. Returns Ok, MaxIterations,
/// SingularJacobian or NonFinite.
Status solve_newton(Eigen::VectorXd& z, NewtonSystem& sys, const NewtonSettings& settings,
                    NewtonMatrix& held, NewtonWorkspace& w, NewtonReport& report);

}  // namespace underact
