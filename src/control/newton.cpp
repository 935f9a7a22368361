#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "sparse_newton.hpp"
#include "underact/core/equilibration.hpp"
#include "underact/core/error.hpp"
#include "underact/core/lu_substitution.hpp"
#include "underact/core/resource_limits.hpp"

namespace underact {

namespace {
// Up to this many unknowns the reused factorisation is also kept as an explicit inverse (N LU
// solves once, then one product per correction), formed once a step has reused it; above,
// the N^3 inversion costs more than the substitutions it saves (docs/performance.md: at the
// planar full formulation's 36 unknowns it made the refresh step's 99th percentile 18 us
// instead of 7, and the median step gained nothing; at 11 the product saves 4 % of the median).
constexpr Eigen::Index kExplicitInverseMax = 16;
// Up to this many unknowns the dense matrix is factorised by PivotedLu (core/pivoted_lu.hpp),
// about three times faster than Eigen's blocked LU at 68 unknowns and half its instructions
// at 11 (docs/performance.md); larger matrices go to Eigen's, whose blocking pays there.
// LinearSolver::Ordered factorises every dense matrix by SparseLu instead.
constexpr Eigen::Index kPivotedLuMax = 128;
// A refresh is spread over at most this many steps (the matrix, then its LU in pieces).
constexpr int kMaxRefreshSpread = 16;
// With a refresh spread over steps, a held matrix that fails the contraction test is still kept
// for the step unless one of the following shows that it will not finish it soon. Two updates in
// a row that do not together shrink by half (the product of their ratios above this): the
// propagator of a matrix a few steps old is far from normal, and one ratio says little (the
// spatial robot's alternate between 0.4 and 0.004, and an update that grows eightfold can be
// followed by one a thousand times smaller), while two together say how fast the error shrinks
// (Hairer and Wanner, Solving ODEs II, section IV.8, judge simplified Newton so).
constexpr double kSpreadTwoUpdates = 0.5;
// ... one update that grows tenfold (a second might leave the region where the residual can be
// evaluated; the spatial robot's grow by up to 8.2 and then shrink);
constexpr double kSpreadGrowth = 10.0;
// ... far from the solution (an update larger than the unknowns themselves), an update made from
// a residual that the update before raised: there the model's nonlinearity, not the matrix's
// age, is what the updates see (a quadrotor's servo problem where its feedforward turns
// unstable, whose steps failed a step earlier with the matrix kept). Nearer, residuals that rise
// for an update are common with a kept matrix (the slung-load quadrotor's: 0.51 matrices a step
// at once with this bound at a tenth, 0.41 at one). (The same bound keeps a spread refresh's
// matrix at the solution where the motion extrapolated to its first step is that far.)
constexpr double kSpreadFar = 1.0;
// ... or more updates than this in the step, those made and those still to come at the
// contraction of the last two (until the estimate's stop): a tight step tolerance (the
// quadrotor layouts' 1e-11, whose steps take up to 17 updates) is then met with a new matrix.
constexpr int kSpreadUpdates = 10;
// The matrices a refresh can be spread for: those PivotedLu factorises that are not kept as
// explicit inverses.
bool spreadable(Eigen::Index N, bool ordered) {
  return N > kExplicitInverseMax && N <= kPivotedLuMax && !ordered;
}
}  // namespace

void NewtonSettings::validate() const {
  if (max_iterations < 1) throw Error("must be >= 1", "max_iterations");
  if (!(tolerance > 0.0)) throw Error("must be positive", "tolerance");
  if (!(step_tolerance > 0.0)) throw Error("must be positive", "step_tolerance");
  if (!(svd_rcond >= 0.0)) throw Error("must not be negative", "svd_rcond");
  if (!(svd_truncation >= 0.0)) throw Error("must not be negative", "svd_truncation");
  if (linear_solver == LinearSolver::Sparse && finite_difference_jacobian)
    throw Error("the sparse linear solver needs the analytic Newton matrix", "linear_solver");
  if (!(reuse_contraction > 0.0 && reuse_contraction < 1.0))
    throw Error("must be in (0, 1)", "reuse_contraction");
  if (refresh_spread < 0 || refresh_spread == 1 || refresh_spread == 2 ||
      refresh_spread > kMaxRefreshSpread)
    throw Error("must be 0 (off) or from 3 to " + std::to_string(kMaxRefreshSpread) + " steps",
                "refresh_spread");
}

void NewtonSystem::jacobian_values(const VecIn&, double*) {
  // only systems that set up the workspace's sparse matrix are ever asked
}

NewtonWorkspace::NewtonWorkspace() = default;
NewtonWorkspace::~NewtonWorkspace() = default;

void NewtonMatrix::resize(int N, bool dense, bool ordered) {
  const int D = dense ? N : 0;
  Js = Eigen::MatrixXd::Zero(D, D);
  rs = cs = Eigen::VectorXd::Zero(N);
  lu_pattern.resize(ordered ? D : 0);
  const int S = spreadable(D, ordered) ? D : 0;
  next_Js = Eigen::MatrixXd::Zero(S, S);
  next_rs = next_cs = z_solved = Eigen::VectorXd::Zero(S);
  next_columns = 0;
  forget();
  use_svd = false;
}

void NewtonWorkspace::resize(int N, bool dense, bool ordered) {
  // about eight dense N x N matrices: J, Js, Jinv, the LU and the SVD's U, V and work copies;
  // the ordered LU's arrays about seven more (its factors' values and rows, its dense copy,
  // PivotedLu's for dense patterns, the held and the LU's own patterns)
  const double bytes = dense ? (ordered ? 15.0 : 8.0) * 8.0 * double(N) * double(N) : 0.0;
  if (bytes > double(limits::kMaxWorkspaceBytes))
    throw Error("the dense Newton workspace of " + std::to_string(N) + " unknowns would take " +
                    std::to_string(long(bytes / double(1 << 20))) +
                    " MiB, more than the limit of " +
                    std::to_string(limits::kMaxWorkspaceBytes >> 20) +
                    " MiB: use formulation: full with linear_solver: sparse",
                "newton.linear_solver");
  const int D = dense ? N : 0;
  J = Jinv = Eigen::MatrixXd::Zero(D, D);
  F = Fs = dz = fp = fm = zt = Eigen::VectorXd::Zero(N);
  pivot_inverse = Eigen::VectorXd::Zero(D);
  const bool pivoted_lu = D > 0 && D <= kPivotedLuMax && !ordered;
  lu = Eigen::PartialPivLU<Eigen::MatrixXd>(pivoted_lu || ordered ? 0 : D);
  pivoted.resize(pivoted_lu ? D : 0);
  next_lu.resize(spreadable(D, ordered) ? D : 0);
  sparse_lu.resize(ordered ? D : 0);
  svd = Eigen::JacobiSVD<Eigen::MatrixXd>(D, D, Eigen::ComputeFullU | Eigen::ComputeFullV);
  factors_current = inverse_current = false;
}

namespace {

// Central-difference Newton matrix (the benchmark baseline): column j from residuals at
// z +- h_j e_j, h_j = 1e-7 max(1, |z_j|). fp, fm, zt are workspace of size N.
void fd_jacobian(const Eigen::VectorXd& z, Eigen::MatrixXd& J, NewtonSystem& sys,
                 Eigen::VectorXd& fp, Eigen::VectorXd& fm, Eigen::VectorXd& zt) {
  zt = z;
  for (Eigen::Index j = 0; j < z.size(); ++j) {
    const double h = 1e-7 * std::max(1.0, std::abs(z[j]));
    zt[j] = z[j] + h;
    sys.residual(zt, fp);
    zt[j] = z[j] - h;
    sys.residual(zt, fm);
    zt[j] = z[j];
    J.col(j) = (fp - fm) / (2.0 * h);
  }
}

// A row-scaled residual this small is at round-off: each scaled row sums terms of up to the
// unknowns' size, and the failures this admits stalled at 1e-16 to 7e-14 (300 eps). 1024 eps
// (2.3e-13) is still 400 times below the default tolerance.
constexpr double kResidualAtRoundOff = 1024.0 * std::numeric_limits<double>::epsilon();

// The dense matrices up to kPivotedLuMax are factorised by PivotedLu, the larger by Eigen's, and
// with LinearSolver::Ordered every one by SparseLu (each sized by resize).
bool uses_pivoted_lu(const NewtonWorkspace& w) {
  return w.pivoted.matrixLU().rows() > 0;
}
bool uses_sparse_lu(const NewtonWorkspace& w) {
  return w.sparse_lu.size() > 0;
}
// The dense LU's storage (of P A Q with SparseLu's column order Q).
LuFactors dense_factors(const NewtonWorkspace& w) {
  if (uses_sparse_lu(w)) return w.sparse_lu.factors();
  return uses_pivoted_lu(w) ? w.pivoted.factors() : factors_of(w.lu);
}
// x = A^-1 b with the dense LU's storage, dividing by the pivots or (reciprocals) multiplying by
// w.pivot_inverse; with SparseLu's column order, through zt.
void dense_solve(NewtonWorkspace& w, bool reciprocals, const Eigen::VectorXd& b,
                 Eigen::VectorXd& x) {
  const bool ordered = uses_sparse_lu(w);
  Eigen::VectorXd& y = ordered ? w.zt : x;
  if (reciprocals)
    lu_solve(dense_factors(w), w.pivot_inverse, b, y);
  else
    lu_solve(dense_factors(w), b, y);
  if (!ordered) return;
  const int* q = w.sparse_lu.columns();
  for (Eigen::Index k = 0; k < x.size(); ++k) x[q[k]] = y[k];
}

// The largest and the smallest magnitude of a dense LU's pivots (their ratio: a lower bound of
// the 2-norm condition number, allocation-free).
std::pair<double, double> pivot_extremes(const LuFactors& f) {
  double pmax = 0.0, pmin = INFINITY;
  for (Eigen::Index j = 0; j < f.N; ++j) {
    const double p = std::abs(f.LU[j * f.N + j]);
    pmax = std::max(pmax, p);
    pmin = std::min(pmin, p);
  }
  return {pmax, pmin};
}

// The factors of the held matrix in the workspace: the sparse LU (pattern analysed once); or the
// dense LU, and then the SVD where the matrix is ill-conditioned or the pivots' reciprocals
// where the simplified Newton will reuse it (with the explicit inverse still to form, for the
// small matrices). Sets held.use_svd and the condition estimate.
bool factor_held(NewtonMatrix& h, NewtonWorkspace& w, const NewtonSettings& s, double& condition) {
  w.factors_current = w.inverse_current = false;
  if (w.sparse) {
    SparseNewton& sp = *w.sparse;
    std::copy(h.sparse_values.data(), h.sparse_values.data() + h.sparse_values.size(),
              sp.Js.valuePtr());
    if (!sp.analysed) {
      sp.lu.analyzePattern(sp.Js);
      sp.analysed = true;
    }
    sp.lu.factorize(sp.Js);
    condition = NAN;  // no estimate from SparseLU
    if (sp.lu.info() != Eigen::Success) return false;
    w.factors_current = true;
    return true;
  }
  const Eigen::Index N = h.Js.rows();
  if (uses_sparse_lu(w)) {
    // an equilibrated matrix's rows each have 1 as their largest magnitude
    if (!w.sparse_lu.compute(h.Js, s.scaling ? 1.0 : 0.0, h.lu_pattern)) return false;
  } else if (uses_pivoted_lu(w)) {
    w.pivoted.compute(h.Js);
  } else {
    w.lu.compute(h.Js);
  }
  // Condition estimate: ratio of the largest to the smallest pivot (a lower bound of the
  // 2-norm condition number, allocation-free).
  const LuFactors f = dense_factors(w);
  const auto [pmax, pmin] = pivot_extremes(f);
  condition = pmin > 0.0 ? pmax / pmin : INFINITY;
  h.use_svd = !(pmin > s.svd_rcond * pmax);
  if (h.use_svd) {
    w.svd.compute(h.Js);
    const auto& sv = w.svd.singularValues();
    if (!(sv[0] > 0.0) || !std::isfinite(sv[0])) return false;
    condition = sv[N - 1] > 0.0 ? sv[0] / sv[N - 1] : INFINITY;
  } else if (s.reuse_jacobian) {
    // The reused LU's substitutions multiply by the pivots' reciprocals, formed once here,
    // instead of dividing by the pivots. (Full Newton solves once per factorisation.)
    lu_reciprocal_pivots(f, w.pivot_inverse);
  }
  w.factors_current = true;
  return true;
}

// Fs = rs .* F in one pass, with the largest |Fs_i| returned and whether every F_i is finite
// (f - f is zero for a finite f and NaN otherwise, so the sum of them is zero exactly when all
// are).
double scale_rows(const Eigen::VectorXd& rs, const Eigen::VectorXd& F, Eigen::VectorXd& Fs,
                  bool& finite) {
  const Eigen::Index N = F.size();
  double largest = 0.0, check = 0.0;
  for (Eigen::Index i = 0; i < N; ++i) {
    const double f = F[i];
    check += f - f;
    Fs[i] = rs[i] * f;
    largest = std::max(largest, std::abs(Fs[i]));
  }
  finite = check == 0.0;
  return largest;
}

// The dense Newton matrix at z into w.J, equilibrated into Js with its scales rs, cs.
void evaluate_dense(const Eigen::VectorXd& z, NewtonSystem& sys, const NewtonSettings& s,
                    NewtonWorkspace& w, Eigen::VectorXd& rs, Eigen::VectorXd& cs,
                    Eigen::MatrixXd& Js) {
  Eigen::MatrixXd& J = w.J;
  if (s.finite_difference_jacobian)
    fd_jacobian(z, J, sys, w.fp, w.fm, w.zt);
  else
    sys.jacobian(z, J);
  if (s.scaling) {
    // rows, then columns, scaled by their largest magnitudes, each entry rounded as
    // (rs_i J_ij) cs_j
    equilibrate(J, rs, cs, Js);
  } else {
    rs.setOnes();
    cs.setOnes();
    Js = J;
  }
}

// The partial LU of a spread refresh again, from its matrix (a restored state).
void refactor_next(const NewtonMatrix& h, NewtonWorkspace& w) {
  if (h.next < 3) return;
  w.next_lu.start(h.next_Js);
  w.next_lu.eliminate(0, h.next_columns);
}

// One piece of a spread refresh, at the end of a step that converged at z: the new matrix
// (piece 1), its equilibration and its LU's first columns (2), then the rest of its LU (3 to
// refresh_spread), pieces 2 on of about equal work; the last one puts the new matrix and its
// factors in the held one's place. A matrix that needs the SVD is not put there: the held
// matrix is refreshed at once instead, at the next step. The factors are those of a refresh's
// LU to the bit, however they are split.
void spread_piece(const Eigen::VectorXd& z, const Eigen::VectorXd* before, NewtonSystem& sys,
                  const NewtonSettings& s, NewtonMatrix& h, NewtonWorkspace& w, NewtonReport& rep) {
  const Eigen::Index N = z.size();
  // pieces 2 to S share the equilibration and the LU alike: the equilibration counted as its
  // four passes over the matrix (the rows' maxima, the scaled copy, the columns' maxima, their
  // scaling), the LU as the held one's work (PivotedLu::work)
  const double equilibration = s.scaling ? 4.0 * double(N) * double(N) : 0.0;
  const double share = (w.pivoted.work() + equilibration) / double(s.refresh_spread - 1);
  rep.spread_piece = h.next;
  if (h.next == 1) {
    // as evaluated (equilibrated by the next piece), where the solution will be at the first
    // step that uses it, refresh_spread steps on: z + S (z - z_before), this step's motion
    // continued; at z itself when that motion is unknown (no converged step before) or takes
    // an unknown by more than its own size (kSpreadFar), where a line says little
    const Eigen::VectorXd* at = &z;
    if (before) {
      const double S = s.refresh_spread;
      double far = 0.0;
      for (Eigen::Index i = 0; i < N; ++i) {
        const double d = S * (z[i] - (*before)[i]);
        w.zt[i] = z[i] + d;
        far = std::max(far, std::abs(d) / std::max(1.0, std::abs(z[i])));
      }
      if (far <= kSpreadFar) at = &w.zt;
    }
    sys.jacobian(*at, h.next_Js);
    h.next = 2;
    return;
  }
  if (h.next == 2) {
    if (s.scaling) {
      equilibrate(h.next_Js, h.next_rs, h.next_cs, w.J);
      h.next_Js.swap(w.J);
    } else {
      h.next_rs.setOnes();
      h.next_cs.setOnes();
    }
    w.next_lu.start(h.next_Js);
    h.next_columns = 0;
    if (share > equilibration)  // the LU's first columns, to the piece's share
      h.next_columns = static_cast<int>(w.next_lu.eliminate_for(0, share - equilibration));
    h.next = 3;
    return;
  }
  if (h.next < s.refresh_spread) {  // pieces 3 to S - 1: the LU to their share
    h.next_columns = static_cast<int>(w.next_lu.eliminate_for(h.next_columns, share));
    ++h.next;
    return;
  }
  w.next_lu.eliminate(h.next_columns, N);
  w.next_lu.finish();
  h.next = 0;
  const LuFactors f = w.next_lu.factors();
  const auto [pmax, pmin] = pivot_extremes(f);
  if (!(pmin > s.svd_rcond * pmax)) {
    h.factored = false;  // ill-conditioned: a refresh at once, with the SVD
    return;
  }
  h.Js.swap(h.next_Js);
  h.rs.swap(h.next_rs);
  h.cs.swap(h.next_cs);
  w.pivoted.swap(w.next_lu);
  lu_reciprocal_pivots(w.pivoted.factors(), w.pivot_inverse);
  rep.condition = pmax / pmin;
  h.scaled = h.factored = true;
  h.reused = h.use_svd = false;
  w.factors_current = true;
  w.inverse_current = false;
}

// A new Newton matrix at z, equilibrated into the held matrix and factorised.
bool factorise(const Eigen::VectorXd& z, NewtonSystem& sys, const NewtonSettings& s,
               NewtonMatrix& h, NewtonWorkspace& w, NewtonReport& rep) {
  Eigen::VectorXd &rs = h.rs, &cs = h.cs;
  const Eigen::Index N = z.size();
  if (w.sparse) {
    // values from sys.jacobian_values, the same equilibration over the stored entries
    SparseNewton& sp = *w.sparse;
    sys.jacobian_values(z, sp.J.valuePtr());
    ++rep.jacobians;
    const double* v = sp.J.valuePtr();
    const int* outer = sp.J.outerIndexPtr();
    const int* inner = sp.J.innerIndexPtr();
    double* vs = h.sparse_values.data();
    if (s.scaling) {
      rs.setZero();
      for (Eigen::Index j = 0; j < N; ++j)
        for (int k = outer[j]; k < outer[j + 1]; ++k)
          rs[inner[k]] = std::max(rs[inner[k]], std::abs(v[k]));
      for (Eigen::Index i = 0; i < N; ++i) rs[i] = rs[i] > 0.0 ? 1.0 / rs[i] : 1.0;
      for (Eigen::Index j = 0; j < N; ++j) {
        double mx = 0.0;
        for (int k = outer[j]; k < outer[j + 1]; ++k)
          mx = std::max(mx, std::abs(rs[inner[k]] * v[k]));
        cs[j] = mx > 0.0 ? 1.0 / mx : 1.0;
        for (int k = outer[j]; k < outer[j + 1]; ++k) vs[k] = rs[inner[k]] * v[k] * cs[j];
      }
    } else {
      rs.setOnes();
      cs.setOnes();
      std::copy(v, v + sp.J.nonZeros(), vs);
    }
  } else {
    evaluate_dense(z, sys, s, w, rs, cs, h.Js);
    ++rep.jacobians;
  }
  h.scaled = true;
  h.factored = h.reused = false;
  h.next = 0;  // a spread refresh under way would bring an older matrix
  if (!factor_held(h, w, s, rep.condition)) return false;
  h.factored = true;
  return true;
}

}  // namespace

// Newton-Raphson on sys(z) = 0 with the held factorisation of the equilibrated Newton matrix.
// Full Newton (reuse_jacobian off) refactorises at every iterate that needs an update; the
// simplified Newton (on) keeps the factorisation across iterations and steps and refreshes it
// when an update contracts by less than reuse_contraction. Everything is preallocated.

Status solve_newton(Eigen::VectorXd& z, NewtonSystem& sys, const NewtonSettings& s,
                    NewtonMatrix& held, NewtonWorkspace& w, NewtonReport& rep) {
  Eigen::VectorXd &F = w.F, &Fs = w.Fs, &dz = w.dz;
  const Eigen::Index N = z.size();
  if (!w.factors_current) {
    // a restored state: the factors of its matrix again (the same matrix, the same factors),
    // and those of a spread refresh's as far as they had come
    refactor_next(held, w);
    double ignored = 0.0;
    if (held.factored && !factor_held(held, w, s, ignored)) held.forget();
  }
  rep.inverses = 0;
  // The explicit inverse of a small held matrix, column by column from its LU: every correction
  // after it is a single product. It is formed when the matrix has shown that it is kept: at the
  // first update with it, in a step after its own, that passes the contraction test, or at the
  // start of the step after one that reused it to its end without such a test (a linear system
  // converges in one update). The updates before substitute with the LU. A matrix that the next
  // step replaces is never inverted: where the motion is fast every step refreshes, and an
  // inverse for each would cost more than its products save. Its forward error is of the LU
  // solve's order (cond * eps), and it only shapes the corrections: convergence is judged on the
  // true residual. A function of the factors alone, formed where `reused` (state) says, so that a
  // restored state forms it at once.
  const bool small =
      s.reuse_jacobian && !w.sparse && !uses_sparse_lu(w) && N <= kExplicitInverseMax;
  auto invert_if_kept = [&](bool kept) {
    if (!kept || !small || !held.factored || held.use_svd || w.inverse_current) return;
    lu_inverse(dense_factors(w), w.Jinv);
    w.inverse_current = true;
    ++rep.inverses;
  };
  invert_if_kept(held.reused);
  rep.jacobians = 0;
  rep.spread_piece = 0;
  rep.round_off_floor = false;
  // a refresh spread over steps where it pays: a matrix PivotedLu factorises, not kept as an
  // inverse, from the analytic Newton matrix
  const bool spread = s.reuse_jacobian && s.refresh_spread >= 3 && !s.finite_difference_jacobian &&
                      uses_pivoted_lu(w) && held.next_Js.rows() == N;
  // the last step's solution, if it converged (kept below for the next step)
  const bool motion = spread && held.solved;
  held.solved = false;
  double ratio_before = INFINITY;     // the last judged update's ratio to the one before
  double residual_before = INFINITY;  // the residual the last update was made from
  rep.used_svd = false;
  double last_step = INFINITY;                    // relative size of the last update
  double step_before = INFINITY;                  // ... and of the one before
  bool fresh_last = false, fresh_before = false;  // ... made with a matrix evaluated there
  double smallest_at_floor = INFINITY;            // the smallest full update made at round-off
  int stalls = 0;                                 // full updates at round-off that did not halve it
  bool from_round_off = false;  // the last update was computed from a residual at round-off
  for (int it = 0;; ++it) {
    sys.residual(z, F);
    rep.iterations = it;
    if (!held.scaled) {
      if (!F.allFinite()) {
        held.forget();
        return Status::NonFinite;
      }
      if (!factorise(z, sys, s, held, w, rep)) return Status::SingularJacobian;
    }
    // The residual is measured with the row scales of the latest Newton matrix.
    bool finite = false;
    rep.residual = scale_rows(held.rs, F, Fs, finite);
    if (!finite) {
      held.forget();
      return Status::NonFinite;
    }
    // Converged when the residual is small AND the last update was: the Newton matrix is badly
    // conditioned (about dt^-6), so a small residual alone leaves errors of cond * residual in
    // the most sensitive unknowns (the climber force); after a full Newton step of relative
    // size d the error is O(d^2), after a simplified one O(theta d), theta < reuse_contraction.
    if (rep.residual <= s.tolerance && last_step <= s.step_tolerance) break;
    // ... or when the error left after a simplified update is: the last two updates made with
    // the same held matrix (the last not from a matrix of its own) contract by theta = d_k /
    // d_{k-1}, and while theta < 1 the updates still to come sum to at most theta / (1 - theta)
    // d_k (a geometric series; Hairer and Wanner, Solving ODEs II, section IV.8). The iteration
    // stops one update early, so z differs by that update, below step_tolerance. At 1 ms the
    // spatial robot's sensitive unknowns carry noise near step_tolerance itself, and waiting for
    // an update below it made a refresh out of noise at most steps. theta is taken at least
    // reuse_contraction c, the contraction the held matrix is kept for: one ratio below it does
    // not show a faster one, as the matrix's error propagator is far from normal (the planar
    // robot's at a step tolerance of 1e-8: a ratio of 0.003, then 0.3), and with the ratio
    // alone such a step stopped on an update of 300 times the tolerance and left 90 times it
    // (docs/performance.md, "The held matrix's error propagator"). So a step stops on the
    // estimate with d_k <= (1 - c) / c step_tolerance (4 times it at c = 0.2) at the most.
    // theta_before: theta d_(k-1).
    const double theta_before = std::max(last_step, s.reuse_contraction * step_before);
    if (rep.residual <= s.tolerance && !fresh_last && step_before < INFINITY &&
        last_step < step_before &&
        theta_before * last_step / (step_before - theta_before) <= s.step_tolerance)
      break;
    // Round-off floor: the last two updates stopped shrinking (ratio >= 0.5, within 100
    // step_tolerance) and are shown to be noise of the ill-conditioned unknowns (cond * eps: the
    // climber forces of large models), which more iterations cannot reduce, in either of two
    // ways. (a) The residual is within tolerance and both updates were full Newton updates, each
    // with a matrix evaluated at its own iterate, so quadratic near the solution. (b) Noise with
    // the held matrix: the last update was computed from a residual at round-off and left it
    // there, so it moved z only along what the residual cannot resolve at working precision
    // (cond * eps near the step tolerance for the spatial robot at 1 ms, where the condition
    // reaches 1e11); (a) proves the same with two new matrices, each a refresh, while here the
    // update's size came from noise and not from the matrix.
    const double floor_step = 100.0 * s.step_tolerance;
    if (last_step <= floor_step && last_step >= 0.5 * step_before &&
        ((rep.residual <= s.tolerance && fresh_last && fresh_before) ||
         (rep.residual <= kResidualAtRoundOff && from_round_off))) {
      rep.round_off_floor = true;
      break;
    }
    // At round-off itself: the scaled residual as small as it can be evaluated, and two full
    // updates there that did not halve the smallest one made there, however large they are. They
    // are noise of the ill-conditioned unknowns (cond * eps exceeds 100 step_tolerance when the
    // matrix's condition passes 1e12, at small steps), which more updates cannot reduce: a step
    // that iterated to max_iterations with residuals of 1e-16 failed for nothing. Accepted, and
    // counted. (Updates that still shrink go on: they refine the sensitive unknowns.)
    if (rep.residual <= kResidualAtRoundOff && fresh_last) {
      // a full update that did not halve the smallest one seen at round-off is a stall
      if (last_step >= 0.5 * smallest_at_floor) ++stalls;
      smallest_at_floor = std::min(smallest_at_floor, last_step);
      if (stalls >= 2) {
        rep.round_off_floor = true;
        break;
      }
    }
    if (it >= s.max_iterations) {
      held.factored = false;  // start the next step from a fresh matrix
      return Status::MaxIterations;
    }
    const bool fresh = !held.factored;  // this update uses a matrix evaluated at z
    if (fresh) {
      if (!factorise(z, sys, s, held, w, rep)) return Status::SingularJacobian;
      scale_rows(held.rs, F, Fs, finite);
    }
    fresh_before = fresh_last;
    fresh_last = fresh;
    double sign = 1.0;  // -1: dz holds the solution of J dz = Fs, the update its negative
    if (w.sparse) {
      dz = w.sparse->lu.solve(Fs);
      sign = -1.0;
    } else if (held.use_svd) {
      // Truncated SVD: drop singular values below svd_truncation * sigma_max.
      const auto& sv = w.svd.singularValues();
      dz.noalias() = w.svd.matrixU().transpose() * Fs;
      for (Eigen::Index i = 0; i < N; ++i)
        dz[i] = sv[i] > s.svd_truncation * sv[0] ? -dz[i] / sv[i] : 0.0;
      Fs.noalias() = w.svd.matrixV() * dz;  // reuse Fs as the scaled step
      dz = Fs;
    } else if (!s.reuse_jacobian) {
      dense_solve(w, false, Fs, dz);
      sign = -1.0;
    } else if (!w.inverse_current) {
      dense_solve(w, true, Fs, dz);
      sign = -1.0;
    } else {
      // dz = -Jinv Fs, summed in the columns' order (plain loops beat GEMV dispatch here)
      inverse_times_negated(w.Jinv, Fs, dz);
    }
    from_round_off = rep.residual <= kResidualAtRoundOff;
    const double previous = last_step;
    step_before = previous;
    last_step = 0.0;
    for (Eigen::Index i = 0; i < N; ++i) {  // unscaled; |dz_i| / max(1, |z_i|): no division by 1
      dz[i] = held.cs[i] * (sign * dz[i]);
      const double a = std::abs(dz[i]), b = std::abs(z[i]);
      last_step = std::max(last_step, b > 1.0 ? a / b : a);
      z[i] += dz[i];
    }
    // Full Newton: a new matrix at the next iterate. Simplified: only if this update shrank by
    // less than the contraction bound (the held matrix is too far from the current one), unless
    // it came from a residual at round-off and is within the floor's bound: its size is noise,
    // not a sign of the matrix (the test above judges it at the next iterate). An update with a
    // new matrix is not judged against one made with the old: their ratio says nothing of
    // either, and the next update, with the new matrix held, judges it.
    const bool noise = from_round_off && last_step <= floor_step;
    const bool judged = it > 0 && !fresh && !noise;  // an update against one with the same matrix
    const double ratio = judged ? last_step / previous : INFINITY;
    if (!s.reuse_jacobian) {
      held.factored = false;
    } else if (judged && ratio > s.reuse_contraction) {
      // The held matrix fails the contraction test. Without a spread refresh it is refreshed at
      // once. With one, the test asks for a spread refresh (if none is under way), and the held
      // matrix is kept unless the rules above (kSpreadTwoUpdates to kSpreadUpdates) say
      // otherwise. The first judged update of a step is judged by the next one.
      if (spread && held.next == 0) held.next = 1;
      const bool two = ratio_before < INFINITY;  // this update and the one before both judged
      // the updates still to come at the last two's contraction theta, until the estimate's
      // stop d <= (1 - theta) / theta step_tolerance
      double to_come = 0.0;
      if (const double theta = two ? std::sqrt(ratio * ratio_before) : 0.0;
          theta > 0.0 && theta < 1.0) {
        const double stop_at = s.step_tolerance * (1.0 - theta) / theta;
        if (last_step > stop_at) to_come = std::log(stop_at / last_step) / std::log(theta);
      }
      const bool keep =
          spread && ratio <= kSpreadGrowth && !(two && ratio * ratio_before > kSpreadTwoUpdates) &&
          !(!fresh_before && rep.residual > residual_before && last_step > kSpreadFar) &&
          double(it + 1) + to_come <= double(kSpreadUpdates);
      if (!keep) held.factored = false;
    } else {
      invert_if_kept(judged && rep.jacobians == 0);  // a matrix of an earlier step passed
    }
    ratio_before = ratio;
    residual_before = rep.residual;
  }
  rep.used_svd = held.factored && held.use_svd;
  if (held.factored && rep.jacobians == 0) held.reused = true;  // reused to the end: kept
  // the next piece of a spread refresh, in a step that kept its matrix
  if (spread && held.next > 0 && held.factored && rep.jacobians == 0)
    spread_piece(z, motion ? &held.z_solved : nullptr, sys, s, held, w, rep);
  if (spread) {
    held.z_solved = z;
    held.solved = true;
  }
  return Status::Ok;
}

}  // namespace underact
