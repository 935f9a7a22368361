#include "underact/core/sparse_lu.hpp"

#include <algorithm>
#include <climits>
#include <cmath>

#include "simd_clones.hpp"  // the pattern's scan also in an AVX2 version

namespace underact {

void SparseLu::resize(Eigen::Index N) {
  N_ = static_cast<int>(N);
  W_ = (N_ + 63) / 64;
  const size_t NN = size_t(N_) * size_t(N_), NW = size_t(N_) * size_t(W_);
  counts_of_.assign(N_, 0);
  structured_ = false;
  own_.resize(N_);
  scratch_.resize(N_);
  ordered_ = dense_elimination_ = false;
  pivoted_.resize(N_);
  row_max_.assign(N_, 0.0);
  Ap_.assign(N_ + 1, 0);
  Ai_.assign(NN, 0);
  q_.assign(N_, 0);
  Lp_.assign(N_ + 1, 0);
  Up_.assign(N_ + 1, 0);
  Li_.assign(NN, 0);
  Ui_.assign(NN, 0);
  Lx_.assign(NN, 0.0);
  Ux_.assign(NN, 0.0);
  diag_ = Eigen::VectorXd::Zero(N_);
  pinv_.assign(N_, -1);
  prow_.assign(N_, 0);
  dense_ = Eigen::MatrixXd::Zero(N_, N_);
  x_.assign(N_, 0.0);
  stack_.assign(N_, 0);
  head_.assign(N_, 0);
  topo_.assign(N_, 0);
  rows_.assign(N_, 0);
  step_mark_.assign(N_, 0);
  row_mark_.assign(N_, 0);
  adj_.assign(NW, 0);
  colsets_.assign(NW, 0);
  alive_.assign(W_, 0);
  counts_ = {};
}

// Each column's count of the entries kept (above kDropped of their row's largest, or not
// finite), after the rows' largest magnitudes unless they are given: passes down the columns
// without a branch per entry and with the accumulators per row or column, so that the loops
// vectorise (in both versions of UNDERACT_SIMD_CLONES).
UNDERACT_SIMD_CLONES void SparseLu::scan(const double* a, double row_largest) {
  const int N = N_;
  double* m = row_max_.data();
  if (row_largest > 0.0) {
    std::fill(m, m + N, kDropped * row_largest);
  } else {
    std::fill(m, m + N, 0.0);
    for (int j = 0; j < N; ++j) {
      const double* c = a + size_t(j) * N;
      for (int i = 0; i < N; ++i) {
        const double v = std::abs(c[i]);
        m[i] = m[i] < v ? v : m[i];
      }
    }
    for (int i = 0; i < N; ++i) m[i] = m[i] < INFINITY ? kDropped * m[i] : 0.0;  // inf kept
  }
  for (int j = 0; j < N; ++j) {
    const double* c = a + size_t(j) * N;
    long n = 0;
    for (int i = 0; i < N; ++i) n += !(std::abs(c[i]) <= m[i]);
    counts_of_[j] = static_cast<int>(n);
  }
}

// Whether every entry kept lies in the pattern p: as many of each column's kept entries
// among p's as in the whole column.
bool SparseLu::covers(const double* a, const Pattern& p) const {
  if (p.start[N_] == 0) return false;  // a pattern never extended
  const int N = N_;
  for (int j = 0; j < N; ++j) {
    const double* c = a + size_t(j) * N;
    int inside = 0;
    for (int q = p.start[j]; q < p.start[j + 1]; ++q) {
      const int r = p.rows[q];
      inside += !(std::abs(c[r]) <= row_max_[r]);
    }
    if (inside != counts_of_[j]) return false;
  }
  return true;
}

// p joined with the entries kept, each column's rows in order (through row_mark_, which is
// zero between factorisations).
void SparseLu::extend(const double* a, Pattern& p) {
  const int N = N_;
  Pattern& old = scratch_;  // not Ap_, Ai_: they are the stored structure's
  std::copy(p.start.begin(), p.start.end(), old.start.begin());
  std::copy(p.rows.begin(), p.rows.begin() + p.start[N], old.rows.begin());
  int nz = 0;
  for (int j = 0; j < N; ++j) {
    const double* c = a + size_t(j) * N;
    for (int q = old.start[j]; q < old.start[j + 1]; ++q) row_mark_[old.rows[q]] = 1;
    p.start[j] = nz;
    for (int i = 0; i < N; ++i)
      if (row_mark_[i] || !(std::abs(c[i]) <= row_max_[i])) {
        p.rows[nz++] = i;
        row_mark_[i] = 0;
      }
  }
  p.start[N] = nz;
  ++p.extensions;
  p.pivoted = false;  // its pivots were another pattern's
}

void SparseLu::Pattern::resize(Eigen::Index N) {
  start.assign(N + 1, 0);
  rows.assign(size_t(N) * size_t(N), 0);
  pivots.assign(N, 0);
  extensions = 0;
  dense = pivoted = false;
}

bool SparseLu::Pattern::operator==(const Pattern& o) const {
  if (dense != o.dense || start != o.start) return false;
  const int n = start.empty() ? 0 : start.back();
  return std::equal(rows.begin(), rows.begin() + n, o.rows.begin());
}

// Greedy minimum degree on the graph of A^T A (columns adjacent where they share a row): the
// column of fewest uneliminated neighbours next, its neighbours then joined into a clique (the
// fill of eliminating it), ties to the lowest column. The order is written to `order`, and its
// bound on the factors' entries (the Cholesky factor's) returned.
long SparseLu::min_degree(int* order) {
  const int N = N_, W = W_;
  std::fill(adj_.begin(), adj_.end(), 0);
  for (int j = 0; j < N; ++j) {
    uint64_t* aj = adj_.data() + size_t(j) * W;
    aj[j / 64] |= uint64_t(1) << (j & 63);
    for (int p = Ap_[j]; p < Ap_[j + 1]; ++p) {
      const uint64_t* r = colsets_.data() + size_t(Ai_[p]) * W;
      for (int w = 0; w < W; ++w) aj[w] |= r[w];
    }
  }
  std::fill(alive_.begin(), alive_.end(), 0);
  for (int j = 0; j < N; ++j) alive_[j / 64] |= uint64_t(1) << (j & 63);
  long bound = 0;
  for (int k = 0; k < N; ++k) {
    int best = -1, degree = INT_MAX;
    for (int w = 0; w < W; ++w)
      for (uint64_t word = alive_[w]; word; word &= word - 1) {
        const int j = 64 * w + __builtin_ctzll(word);
        const uint64_t* aj = adj_.data() + size_t(j) * W;
        int d = 0;
        for (int v = 0; v < W; ++v) d += __builtin_popcountll(aj[v] & alive_[v]);
        if (d < degree) {
          degree = d;
          best = j;
        }
      }
    order[k] = best;
    bound += degree;
    alive_[best / 64] &= ~(uint64_t(1) << (best & 63));
    const uint64_t* ab = adj_.data() + size_t(best) * W;
    for (int w = 0; w < W; ++w)
      for (uint64_t word = ab[w] & alive_[w]; word; word &= word - 1) {
        uint64_t* aj = adj_.data() + size_t(64 * w + __builtin_ctzll(word)) * W;
        for (int v = 0; v < W; ++v) aj[v] |= ab[v];
      }
  }
  return bound;
}

// The column order, from the columns of each row.
void SparseLu::order() {
  const int N = N_, W = W_;
  std::fill(colsets_.begin(), colsets_.end(), 0);  // per row: the columns having it
  for (int j = 0; j < N; ++j)
    for (int p = Ap_[j]; p < Ap_[j + 1]; ++p)
      colsets_[size_t(Ai_[p]) * W + j / 64] |= uint64_t(1) << (j & 63);
  fill_bound_ = min_degree(q_.data());
  ++counts_.orderings;
}

// The pivot rule on the candidates rows[0..n), n > 0: the largest magnitude, the lowest row among
// equal ones; the lowest candidate if none compares (NaNs).
int SparseLu::pivot_row(const int* rows, int n) const {
  int best = -1, lowest = INT_MAX;
  double big = -1.0;
  for (int i = 0; i < n; ++i) {
    const int r = rows[i];
    const double v = std::abs(x_[r]);
    lowest = std::min(lowest, r);
    if (v > big || (v == big && r < best)) {
      big = v;
      best = r;
    }
  }
  return best >= 0 ? best : lowest;
}

// Whether row r keeps its place as the pivot among the candidates r and rows[0..n): at least
// kThreshold times their largest magnitude (a zero column keeps it; a NaN does not).
bool SparseLu::acceptable(int r, const int* rows, int n) const {
  double big = std::abs(x_[r]);
  for (int i = 0; i < n; ++i) big = std::max(big, std::abs(x_[rows[i]]));
  return std::abs(x_[r]) >= kThreshold * big;
}

// Column k's pivot on row r and its column of L from the candidates rows[0..n) other than r
// (appended at ln), leaving x_ zero on them. A zero pivot leaves L's column zero.
void SparseLu::finish_column(int k, int r, const int* rows, int n, int& ln) {
  const double d = x_[r];
  diag_[k] = d;
  pinv_[r] = k;
  prow_[k] = r;
  x_[r] = 0.0;
  for (int i = 0; i < n; ++i) {
    const int s = rows[i];
    if (s == r) continue;
    Li_[ln] = s;
    Lx_[ln] = d != 0.0 ? x_[s] / d : 0.0;
    x_[s] = 0.0;
    ++ln;
  }
}

// The stored structure again: each column's reach in its stored (topological) order, and its
// pivot checked. False at the first column whose stored pivot is no longer acceptable.
bool SparseLu::refactor(const double* a, int& k) {
  const int N = N_;
  for (k = 0; k < N; ++k) {
    const int c = q_[k];
    const double* ac = a + size_t(c) * N;
    for (int p = Ap_[c]; p < Ap_[c + 1]; ++p) x_[Ai_[p]] = ac[Ai_[p]];
    for (int p = Up_[k]; p < Up_[k + 1]; ++p) {
      const int r = prow_[Ui_[p]];
      const double u = x_[r];
      x_[r] = 0.0;
      Ux_[p] = u;
      if (u == 0.0) continue;
      for (int l = Lp_[Ui_[p]]; l < Lp_[Ui_[p] + 1]; ++l) x_[Li_[l]] -= Lx_[l] * u;
    }
    const int* rows = Li_.data() + Lp_[k];
    const int n = Lp_[k + 1] - Lp_[k];
    if (!acceptable(prow_[k], rows, n)) {
      x_[prow_[k]] = 0.0;
      for (int i = 0; i < n; ++i) x_[rows[i]] = 0.0;
      return false;
    }
    const double d = x_[prow_[k]];
    diag_[k] = d;
    x_[prow_[k]] = 0.0;
    for (int l = Lp_[k]; l < Lp_[k + 1]; ++l) {
      Lx_[l] = d != 0.0 ? x_[Li_[l]] / d : 0.0;
      x_[Li_[l]] = 0.0;
    }
  }
  return true;
}

// Gilbert-Peierls from column k0 on, the columns before it kept: for each column, the steps its
// entries reach through L's columns (a depth-first search; their reverse postorder is an order
// in which each step's multiplier is final before it is used), the eliminations in that order,
// and the pivot among the rows not yet a pivot's: forced[k] while it is acceptable (a pivot
// sequence given), and from the first column where it is not, by the rule.
void SparseLu::search(const double* a, int k0, const int* forced) {
  const int N = N_;
  if (structured_)  // the rows of the steps to be found again have none
    for (int k = k0; k < N; ++k) pinv_[prow_[k]] = -1;
  if (k0 == 0) std::fill(pinv_.begin(), pinv_.end(), -1);
  int ln = Lp_[k0], un = Up_[k0];
  for (int k = k0; k < N; ++k) {
    Lp_[k] = ln;
    Up_[k] = un;
    const int c = q_[k];
    const double* ac = a + size_t(c) * N;
    int n = 0;  // candidates in rows_
    int top = N;
    for (int p = Ap_[c]; p < Ap_[c + 1]; ++p) {
      const int r = Ai_[p];
      x_[r] = ac[r];
      const int s = pinv_[r];
      if (s < 0) {
        if (!row_mark_[r]) {
          row_mark_[r] = 1;
          rows_[n++] = r;
        }
        continue;
      }
      if (step_mark_[s]) continue;
      int sp = 0;
      stack_[0] = s;
      head_[0] = Lp_[s];
      step_mark_[s] = 1;
      while (sp >= 0) {
        const int t = stack_[sp];
        const int end = Lp_[t + 1];
        int h = head_[sp];
        int child = -1;
        while (h < end && child < 0) {
          const int s2 = pinv_[Li_[h++]];
          if (s2 >= 0 && !step_mark_[s2]) child = s2;
        }
        head_[sp] = h;
        if (child >= 0) {
          step_mark_[child] = 1;
          ++sp;
          stack_[sp] = child;
          head_[sp] = Lp_[child];
        } else {  // every step t reaches is done: t is finished
          topo_[--top] = t;
          --sp;
        }
      }
    }
    for (int i = top; i < N; ++i) {
      const int s = topo_[i];
      step_mark_[s] = 0;
      const int r = prow_[s];
      const double u = x_[r];
      x_[r] = 0.0;
      Ui_[un] = s;
      Ux_[un] = u;
      ++un;
      for (int l = Lp_[s]; l < Lp_[s + 1]; ++l) {
        const int r2 = Li_[l];
        if (pinv_[r2] < 0 && !row_mark_[r2]) {
          row_mark_[r2] = 1;
          rows_[n++] = r2;
        }
        if (u != 0.0) x_[r2] -= Lx_[l] * u;
      }
    }
    int r = -1;
    if (forced) {
      const int f = forced[k];  // a candidate (or, without any, a row without a step) that holds
      const bool ok = n == 0 ? pinv_[f] < 0 : row_mark_[f] && acceptable(f, rows_.data(), n);
      if (ok)
        r = f;
      else
        forced = nullptr;
    }
    if (r < 0 && n > 0) r = pivot_row(rows_.data(), n);
    if (r < 0) {  // no candidate at all: a zero pivot on the lowest row without a step
      r = 0;
      while (pinv_[r] >= 0) ++r;
    }
    for (int i = 0; i < n; ++i) row_mark_[rows_[i]] = 0;
    finish_column(k, r, rows_.data(), n, ln);
  }
  Lp_[N] = ln;
  Up_[N] = un;
  structured_ = true;
  ++counts_.searches;
}

// The factors into the dense storage (afresh where the structure moved, else over the same
// places), and whether they are finite: a kept entry of A that is not (NaN is kept) leaves its
// mark in a pivot or an entry of L or U, since every entry a column's search reaches is stored.
// v - v is zero for a finite v and NaN otherwise.
bool SparseLu::write_dense(bool moved) {
  const int N = N_;
  double* D = dense_.data();
  if (moved) dense_.setZero();
  double check = 0.0;
  for (int k = 0; k < N; ++k) {
    double* col = D + size_t(k) * N;
    col[k] = diag_[k];
    check += diag_[k] - diag_[k];
    for (int p = Up_[k]; p < Up_[k + 1]; ++p) {
      col[Ui_[p]] = Ux_[p];
      check += Ux_[p] - Ux_[p];
    }
    for (int l = Lp_[k]; l < Lp_[k + 1]; ++l) {
      col[pinv_[Li_[l]]] = Lx_[l];
      check += Lx_[l] - Lx_[l];
    }
  }
  return check == 0.0;
}

bool SparseLu::compute(const Eigen::MatrixXd& A, double row_largest, Pattern& p) {
  if (p.dense) return eliminate_densely(A);
  const double* a = A.data();
  scan(a, row_largest);
  if (!covers(a, p)) extend(a, p);
  bool moved = true;  // the structure moved: the dense storage is written afresh
  // Ap_, Ai_ hold the pattern that q_ was ordered for (p.dense returned above)
  const bool new_pattern = !ordered_ || !std::equal(p.start.begin(), p.start.end(), Ap_.begin()) ||
                           !std::equal(p.rows.begin(), p.rows.begin() + p.start[N_], Ai_.begin());
  if (new_pattern) {
    std::copy(p.start.begin(), p.start.end(), Ap_.begin());
    std::copy(p.rows.begin(), p.rows.begin() + p.start[N_], Ai_.begin());
    order();
    ordered_ = true;
    structured_ = false;
    if (fill_bound_ > kDenseFill * N_ * N_) {
      p.dense = true;  // for good: the pattern is not scanned again
      ordered_ = false;
      return eliminate_densely(A);
    }
  }
  dense_elimination_ = false;
  const int* pivots = p.pivoted ? p.pivots.data() : nullptr;
  int k = 0;
  if (!new_pattern && structured_ && pivots && std::equal(prow_.begin(), prow_.end(), pivots)) {
    if (refactor(a, k)) {  // the structure stored is the pattern's and its pivots'
      moved = false;
      ++counts_.refactorisations;
    } else {
      search(a, k, nullptr);
    }
  } else {
    structured_ = false;
    search(a, 0, pivots);
  }
  std::copy(prow_.begin(), prow_.end(), p.pivots.begin());
  p.pivoted = true;
  return write_dense(moved);
}

// PivotedLu's factors of A itself, in the columns' own order; its pivots checked.
bool SparseLu::eliminate_densely(const Eigen::MatrixXd& A) {
  for (int k = 0; k < N_; ++k) q_[k] = k;  // (order() may have written it since)
  dense_elimination_ = true;
  ++counts_.dense;
  pivoted_.compute(A);
  diag_ = pivoted_.matrixLU().diagonal();
  return diag_.allFinite();
}

bool SparseLu::compute(const Eigen::MatrixXd& A, double row_largest) {
  own_.dense = own_.pivoted = false;
  std::fill(own_.start.begin(), own_.start.end(), 0);
  return compute(A, row_largest, own_);
}

}  // namespace underact
