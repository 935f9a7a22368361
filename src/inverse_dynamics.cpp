#include "underact/inverse_dynamics.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/QR>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <cmath>
#include <cstdio>
#include <random>

#include "consistent_start.hpp"
#include "underact/error.hpp"
#include "underact/limits.hpp"

namespace underact {

void NewtonSettings::validate() const {
  if (max_iterations < 1) throw Error("must be >= 1", "controller.newton.max_iterations");
  if (!(tolerance > 0.0)) throw Error("must be positive", "controller.newton.tolerance");
  if (!(step_tolerance > 0.0)) throw Error("must be positive", "controller.newton.step_tolerance");
  if (!(svd_rcond >= 0.0) || !(svd_truncation >= 0.0))
    throw Error("must not be negative", "controller.newton.svd");
  if (linear_solver == LinearSolver::Sparse && finite_difference_jacobian)
    throw Error("the sparse linear solver needs the analytic Newton matrix",
                "controller.newton.linear_solver");
  if (!(reuse_contraction > 0.0 && reuse_contraction < 1.0))
    throw Error("must be in (0, 1)", "controller.newton.reuse_contraction");
}

Gains gains_from_ktilde(const Model& model, const VecIn& q0, const Eigen::VectorXd& P,
                        const Eigen::VectorXd& D, const Eigen::MatrixXd& Kt) {
  const int n = model.n(), l = model.l();
  if (Kt.rows() != l || Kt.cols() != n)
    throw Error("Ktilde must be l x n = " + std::to_string(l) + " x " + std::to_string(n),
                "controller.gains.K_tilde");
  auto diag = [&](const Eigen::VectorXd& v, const char* f) {
    if (v.size() == 1) return Eigen::VectorXd(Eigen::VectorXd::Constant(l, v[0]));
    if (v.size() != l) throw Error("needs 1 or l = " + std::to_string(l) + " entries", f);
    return v;
  };
  Eigen::MatrixXd H0(n, l);
  model.input_matrix(q0, H0);
  Gains g;
  g.K_P = H0 * diag(P, "controller.gains.P").asDiagonal() * Kt;
  g.K_D = H0 * diag(D, "controller.gains.D").asDiagonal() * Kt;
  return g;
}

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

NewtonWorkspace::NewtonWorkspace() = default;
NewtonWorkspace::~NewtonWorkspace() = default;

void NewtonWorkspace::resize(int N, bool dense) {
  // about eight dense N x N matrices: J, Js, Jinv, the LU and the SVD's U, V and work copies
  const double bytes = dense ? 8.0 * 8.0 * double(N) * double(N) : 0.0;
  if (bytes > double(limits::kMaxWorkspaceBytes))
    throw Error("the dense Newton workspace of " + std::to_string(N) + " unknowns would take " +
                    std::to_string(long(bytes / double(1 << 20))) +
                    " MiB, more than the limit of " +
                    std::to_string(limits::kMaxWorkspaceBytes >> 20) +
                    " MiB: use formulation: full with linear_solver: sparse",
                "controller.newton.linear_solver");
  const int D = dense ? N : 0;
  J = Js = Jinv = Eigen::MatrixXd::Zero(D, D);
  F = Fs = dz = rs = cs = fp = fm = zt = Eigen::VectorXd::Zero(N);
  lu = Eigen::PartialPivLU<Eigen::MatrixXd>(D);
  svd = Eigen::JacobiSVD<Eigen::MatrixXd>(D, D, Eigen::ComputeFullU | Eigen::ComputeFullV);
  scaled = factored = use_svd = false;
}

namespace {

// Central-difference Newton matrix (the benchmark baseline): column j from residuals at
// z +- h_j e_j, h_j = 1e-7 max(1, |z_j|). fp, fm, zt are workspace of size N.
template <class Res>
void fd_jacobian(const Eigen::VectorXd& z, Eigen::MatrixXd& J, Res&& res, Eigen::VectorXd& fp,
                 Eigen::VectorXd& fm, Eigen::VectorXd& zt) {
  zt = z;
  for (Eigen::Index j = 0; j < z.size(); ++j) {
    const double h = 1e-7 * std::max(1.0, std::abs(z[j]));
    zt[j] = z[j] + h;
    res(zt, fp);
    zt[j] = z[j] - h;
    res(zt, fm);
    zt[j] = z[j];
    J.col(j) = (fp - fm) / (2.0 * h);
  }
}

// Up to this many unknowns the reused factorisation is kept as an explicit inverse (N LU
// solves once, then one product per correction); above, the N^3 inversion would cost more than
// the substitutions it saves.
constexpr Eigen::Index kExplicitInverseMax = 64;

// x = A^-1 b from PA = LU by plain substitution loops: at these sizes Eigen's blocked
// triangular solves spend more on dispatch than on arithmetic. x and b must not alias.
void lu_solve(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu, const Eigen::VectorXd& b,
              Eigen::VectorXd& x) {
  const double* LU = lu.matrixLU().data();  // column-major, N x N
  const int* perm = lu.permutationP().indices().data();
  const Eigen::Index N = b.size();
  double* xp = x.data();
  for (Eigen::Index i = 0; i < N; ++i) xp[perm[i]] = b[i];  // x = P b
  for (Eigen::Index j = 0; j < N; ++j) {                    // L (unit diagonal), by columns
    const double xj = xp[j];
    const double* col = LU + j * N;
    for (Eigen::Index i = j + 1; i < N; ++i) xp[i] -= col[i] * xj;
  }
  for (Eigen::Index j = N - 1; j >= 0; --j) {  // U, by columns
    const double* col = LU + j * N;
    xp[j] /= col[j];
    const double xj = xp[j];
    for (Eigen::Index i = 0; i < j; ++i) xp[i] -= col[i] * xj;
  }
}

// Sparse counterpart of factorise(): values from jacv(z, values), the same equilibration over
// the stored entries, SparseLU (pattern analysed once).
template <class JacValues>
bool factorise_sparse(const Eigen::VectorXd& z, JacValues&& jacv, const NewtonSettings& s,
                      NewtonWorkspace& w, InverseDynamicsReport& rep) {
  SparseNewton& sp = *w.sparse;
  Eigen::VectorXd &rs = w.rs, &cs = w.cs;
  jacv(z, sp.J.valuePtr());
  ++rep.jacobians;
  const Eigen::Index N = z.size();
  const double* v = sp.J.valuePtr();
  const int* outer = sp.J.outerIndexPtr();
  const int* inner = sp.J.innerIndexPtr();
  double* vs = sp.Js.valuePtr();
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
  w.scaled = true;
  w.factored = false;
  w.use_svd = false;
  if (!sp.analysed) {
    sp.lu.analyzePattern(sp.Js);
    sp.analysed = true;
  }
  sp.lu.factorize(sp.Js);
  rep.condition = NAN;  // no estimate from SparseLU
  if (sp.lu.info() != Eigen::Success) return false;
  w.factored = true;
  return true;
}

template <class Res, class Jac, class JacValues>
bool factorise(const Eigen::VectorXd& z, Res&& res, Jac&& jac, JacValues&& jacv,
               const NewtonSettings& s, NewtonWorkspace& w, InverseDynamicsReport& rep) {
  if (w.sparse) return factorise_sparse(z, jacv, s, w, rep);
  Eigen::MatrixXd &J = w.J, &Js = w.Js;
  Eigen::VectorXd &rs = w.rs, &cs = w.cs;
  const Eigen::Index N = z.size();
  if (s.finite_difference_jacobian)
    fd_jacobian(z, J, res, w.fp, w.fm, w.zt);
  else
    jac(z, J);
  ++rep.jacobians;
  if (s.scaling) {
    for (Eigen::Index i = 0; i < N; ++i) {
      const double mx = J.row(i).cwiseAbs().maxCoeff();
      rs[i] = mx > 0.0 ? 1.0 / mx : 1.0;
    }
    Js = rs.asDiagonal() * J;
    for (Eigen::Index j = 0; j < N; ++j) {
      const double mx = Js.col(j).cwiseAbs().maxCoeff();
      cs[j] = mx > 0.0 ? 1.0 / mx : 1.0;
    }
    Js = Js * cs.asDiagonal();
  } else {
    rs.setOnes();
    cs.setOnes();
    Js = J;
  }
  w.scaled = true;
  w.factored = false;
  w.lu.compute(Js);
  // Condition estimate: ratio of the largest to the smallest pivot (a lower bound of the
  // 2-norm condition number, allocation-free).
  const auto piv = w.lu.matrixLU().diagonal().cwiseAbs();
  const double pmax = piv.maxCoeff(), pmin = piv.minCoeff();
  rep.condition = pmin > 0.0 ? pmax / pmin : INFINITY;
  w.use_svd = !(pmin > s.svd_rcond * pmax);
  if (w.use_svd) {
    w.svd.compute(Js);
    const auto& sv = w.svd.singularValues();
    if (!(sv[0] > 0.0) || !std::isfinite(sv[0])) return false;
    rep.condition = sv[N - 1] > 0.0 ? sv[0] / sv[N - 1] : INFINITY;
  } else if (s.reuse_jacobian && N <= kExplicitInverseMax) {
    // The explicit inverse, column by column from the LU: the simplified Newton reuses the
    // factorisation for many corrections, each then a single product. Its forward error is of
    // the LU solve's order (cond * eps), and it only shapes the corrections: convergence is
    // judged on the true residual. (Full Newton solves once per factorisation: LU solve.)
    for (Eigen::Index j = 0; j < N; ++j) {
      w.fp.setZero();
      w.fp[j] = 1.0;
      lu_solve(w.lu, w.fp, w.fm);
      w.Jinv.col(j) = w.fm;
    }
  }
  w.factored = true;
  return true;
}

// Newton-Raphson on res(z) = 0 with the held factorisation of the equilibrated Newton matrix.
// Full Newton (reuse_jacobian off) refactorises at every iterate that needs an update; the
// simplified Newton (on) keeps the factorisation across iterations and steps and refreshes it
// when an update contracts by less than reuse_contraction. Everything is preallocated.
template <class Res, class Jac, class JacValues>
Status newton(Eigen::VectorXd& z, Res&& res, Jac&& jac, JacValues&& jacv, const NewtonSettings& s,
              NewtonWorkspace& w, InverseDynamicsReport& rep) {
  Eigen::VectorXd &F = w.F, &Fs = w.Fs, &dz = w.dz;
  const Eigen::Index N = z.size();
  rep.jacobians = 0;
  rep.round_off_floor = false;
  rep.used_svd = false;
  double last_step = INFINITY;                    // relative size of the last update
  double step_before = INFINITY;                  // ... and of the one before
  bool fresh_last = false, fresh_before = false;  // ... made with a matrix evaluated there
  for (int it = 0;; ++it) {
    res(z, F);
    rep.iterations = it;
    if (!F.allFinite()) {
      w.factored = w.scaled = false;
      return Status::NonFinite;
    }
    if (!w.scaled && !factorise(z, res, jac, jacv, s, w, rep)) return Status::SingularJacobian;
    // The residual is measured with the row scales of the latest Newton matrix.
    Fs = w.rs.cwiseProduct(F);
    rep.residual = Fs.cwiseAbs().maxCoeff();
    // Converged when the residual is small AND the last update was: the Newton matrix is badly
    // conditioned (about dt^-6), so a small residual alone leaves errors of cond * residual in
    // the most sensitive unknowns (the climber force); after a full Newton step of relative
    // size d the error is O(d^2), after a simplified one O(theta d), theta < reuse_contraction.
    if (rep.residual <= s.tolerance && last_step <= s.step_tolerance) break;
    // Round-off floor: the residual is within tolerance, but two successive full Newton updates
    // (each with a matrix evaluated at its own iterate, so quadratic near the solution) have
    // stopped shrinking. What is left is noise of the ill-conditioned unknowns (cond * eps:
    // the climber forces of large models), which more iterations cannot reduce.
    if (rep.residual <= s.tolerance && fresh_last && fresh_before &&
        last_step <= 100.0 * s.step_tolerance && last_step >= 0.5 * step_before) {
      rep.round_off_floor = true;
      break;
    }
    if (it >= s.max_iterations) {
      w.factored = false;  // start the next step from a fresh matrix
      return Status::MaxIterations;
    }
    const bool fresh = !w.factored;  // this update uses a matrix evaluated at z
    if (fresh) {
      if (!factorise(z, res, jac, jacv, s, w, rep)) return Status::SingularJacobian;
      Fs = w.rs.cwiseProduct(F);
    }
    fresh_before = fresh_last;
    fresh_last = fresh;
    if (w.sparse) {
      dz = w.sparse->lu.solve(Fs);
      dz = -dz;
    } else if (w.use_svd) {
      // Truncated SVD: drop singular values below svd_truncation * sigma_max.
      const auto& sv = w.svd.singularValues();
      dz.noalias() = w.svd.matrixU().transpose() * Fs;
      for (Eigen::Index i = 0; i < N; ++i)
        dz[i] = sv[i] > s.svd_truncation * sv[0] ? -dz[i] / sv[i] : 0.0;
      Fs.noalias() = w.svd.matrixV() * dz;  // reuse Fs as the scaled step
      dz = Fs;
    } else if (!s.reuse_jacobian || N > kExplicitInverseMax) {
      lu_solve(w.lu, Fs, dz);
      dz = -dz;
    } else {
      // dz = -Jinv Fs, by columns (coefficient loops beat GEMV dispatch at these sizes)
      dz.setZero();
      const double* Ji = w.Jinv.data();
      for (Eigen::Index j = 0; j < N; ++j) {
        const double f = -Fs[j];
        const double* col = Ji + j * N;
        for (Eigen::Index i = 0; i < N; ++i) dz[i] += col[i] * f;
      }
    }
    dz = w.cs.cwiseProduct(dz);
    const double previous = last_step;
    step_before = previous;
    last_step = 0.0;
    for (Eigen::Index i = 0; i < N; ++i)
      last_step = std::max(last_step, std::abs(dz[i]) / std::max(1.0, std::abs(z[i])));
    z += dz;
    // Full Newton: a new matrix at the next iterate. Simplified: only if this update shrank by
    // less than the contraction bound (the held matrix is too far from the current one).
    if (!s.reuse_jacobian || (it > 0 && last_step > s.reuse_contraction * previous))
      w.factored = false;
  }
  rep.used_svd = w.factored && w.use_svd;
  return Status::Ok;
}

void check_tensions(const Model& model, const Eigen::VectorXd& u, InverseDynamicsReport& rep) {
  if (const int k = model.slack_input(u); k >= 0) {
    rep.status = Status::SlackCable;
    rep.slack_input = k;
  }
}

}  // namespace

// ===== shared =================================================================================

InverseDynamicsSolver::InverseDynamicsSolver(const Model& model, const Task& task,
                                             const Gains& gains, double dt,
                                             const NewtonSettings& settings)
    : model_(model), task_(task), gains_(gains), h_(dt), settings_(settings) {
  settings_.validate();
  if (!(dt > 0.0) || !std::isfinite(dt)) throw Error("must be positive", "controller.dt");
  n_ = model.n();
  m_ = model.m();
  l_ = model.l();
  if (gains.K_P.rows() != n_ || gains.K_P.cols() != n_ || gains.K_D.rows() != n_ ||
      gains.K_D.cols() != n_)
    throw Error("gain matrices must be n x n", "controller.gains");
  qm_ = vm_ = qd_ = vd_ = Eigen::VectorXd::Zero(n_);
  u_ = Eigen::VectorXd::Zero(l_);
  lambda_ = Eigen::VectorXd::Zero(m_);
  h_check_ = p_check_ = Eigen::VectorXd::Zero(model.output_count());
}

bool InverseDynamicsSolver::begin_step(const VecIn& q_measured, const VecIn& v_measured) {
  report_.slack_input = -1;
  report_.unmet_output = -1;
  if (!q_measured.allFinite() || !v_measured.allFinite()) {
    report_.status = Status::NonFinite;
    return false;
  }
  qm_ = q_measured;
  vm_ = v_measured;
  t_ += h_;
  return true;
}

int InverseDynamicsSolver::unmet_output() {
  // h(q^d) - p(t) against 1e-6 max(1, |p|): a consistent q_c map meets the outputs to the
  // Newton tolerance (~1e-10 m); a wrong one misses by the size of a motion.
  model_.outputs(qd_, h_check_);
  for (int k = 0; k < p_check_.size(); ++k)
    if (!(std::abs(h_check_[k] - p_check_[k]) <= 1e-6 * std::max(1.0, std::abs(p_check_[k]))))
      return k;
  return -1;
}

std::string describe_failure(const InverseDynamicsSolver& c, Status status) {
  char at[64];
  std::snprintf(at, sizeof at, " at t = %.6g s", c.t());
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  const InverseDynamicsReport& r = c.report();
  if (status == Status::SlackCable && r.slack_input >= 0)
    return "cable '" + c.model().input_names()[r.slack_input] + "' would need tension " +
           num(c.u()[r.slack_input]) + " N <= 0" + at + ": cables only pull";
  if (status == Status::OutputMismatch && r.unmet_output >= 0)
    return "the controlled coordinates (task.controlled) do not meet servo output '" +
           c.model().outputs()[r.unmet_output].name + "'" + at +
           ": q_c must solve the servo constraints with phi = 0";
  return std::string("controller step failed (") + to_string(status) + ", residual " +
         num(r.residual) + " after " + std::to_string(r.iterations) + " iterations)" + at;
}

void InverseDynamicsSolver::set_newton_settings(const NewtonSettings& settings) {
  settings.validate();
  if (settings.linear_solver != settings_.linear_solver)
    throw Error("the linear solver is fixed when the solver is built",
                "controller.newton.linear_solver");
  settings_ = settings;
  ws_.scaled = ws_.factored = false;
}

void InverseDynamicsSolver::jacobian_values(const VecIn&, double*) {
  // only formulations that set up ws_.sparse are ever asked
}

Eigen::MatrixXd InverseDynamicsSolver::sparse_jacobian_dense(const VecIn& z) {
  if (!ws_.sparse)
    throw Error("the solver was not built with the sparse linear solver",
                "controller.newton.linear_solver");
  jacobian_values(z, ws_.sparse->J.valuePtr());
  return Eigen::MatrixXd(ws_.sparse->J);
}

void InverseDynamicsSolver::extrapolate() {
  if (!have_last_) {  // first step since initialise() or set_memory()
    z_last_ = z_;
    have_last_ = true;
    return;
  }
  z_tmp_ = z_;
  z_ *= 2.0;
  z_ -= z_last_;
  z_last_ = z_tmp_;
}

Status InverseDynamicsSolver::solve() {
  auto res = [this](const Eigen::VectorXd& z, Eigen::VectorXd& F) { residual(z, F); };
  auto jac = [this](const Eigen::VectorXd& z, Eigen::MatrixXd& J) { jacobian(z, J); };
  auto jacv = [this](const Eigen::VectorXd& z, double* values) { jacobian_values(z, values); };
  report_.status = newton(z_, res, jac, jacv, settings_, ws_, report_);
  if (report_.status != Status::Ok) have_last_ = false;  // no extrapolation from a failed z
  return report_.status;
}

// ===== partitioned ==============================================================================

PartitionedInverseDynamics::PartitionedInverseDynamics(const Model& model, const Task& task,
                                                       const Gains& gains, double dt,
                                                       const NewtonSettings& settings)
    : InverseDynamicsSolver(model, task, gains, dt, settings) {
  task.validate(model, true);
  if (settings.linear_solver == LinearSolver::Sparse)
    throw Error(
        "the sparse linear solver works on the full formulation's Newton matrix (the "
        "partitioned one is dense through M^-1): use formulation: full",
        "controller.newton.linear_solver");
  nc_ = static_cast<int>(task.controlled.size());
  nu_ = n_ - nc_;
  N_ = 2 * nu_ + nc_ + m_;
  ic_ = task.controlled;
  iu_ = task.uncontrolled(n_);
  Eigen::FullPivLU<Eigen::MatrixXd> mlu(model.mass_matrix());
  if (!mlu.isInvertible())
    throw Error(
        "the partitioned formulation needs an invertible mass matrix (use the full "
        "formulation)",
        "controller.formulation");
  const Eigen::MatrixXd Minv = mlu.inverse();
  // Exact zeros of M^-1 follow from M's block structure (one block per body); entries at
  // round-off level of the largest are treated as zero too.
  const double minv_max = Minv.cwiseAbs().maxCoeff();
  for (int j = 0; j < n_; ++j)
    for (int i = 0; i < n_; ++i)
      if (std::abs(Minv(i, j)) > 1e-14 * minv_max) minv_nz_.push_back({i, j, Minv(i, j)});
  qu_prev_ = yu_prev_ = Eigen::VectorXd::Zero(nu_);
  z_ = Eigen::VectorXd::Zero(N_);
  qc_ = yc_ = ac_ = Eigen::VectorXd::Zero(nc_);
  Phi_q_ = Eigen::MatrixXd::Zero(m_, n_);
  H_ = Eigen::MatrixXd::Zero(n_, l_);
  K1_ = K2_ = Eigen::MatrixXd::Zero(n_, n_);
  G_ = AG_ = Eigen::MatrixXd::Zero(n_, nu_);
  R_ = AR_ = tmp_n_ = Eigen::VectorXd::Zero(n_);
  phi_ = tmp_m_ = Eigen::VectorXd::Zero(m_);
  ws_.resize(N_, true);
  z_last_ = z_tmp_ = Eigen::VectorXd::Zero(N_);
  MH_ = Eigen::MatrixXd::Zero(n_, l_);
  MPt_ = Pt_ = Eigen::MatrixXd::Zero(n_, m_);
  MKD_ = Minv * gains.K_D;
  KPu_ = KDu_ = Eigen::MatrixXd::Zero(n_, nu_);
  for (int j = 0; j < nu_; ++j) {
    KPu_.col(j) = gains.K_P.col(iu_[j]);
    KDu_.col(j) = gains.K_D.col(iu_[j]);
  }
  c_step_ = Eigen::VectorXd::Zero(n_);
}

void PartitionedInverseDynamics::minv_times(const Eigen::MatrixXd& in, Eigen::MatrixXd& out) const {
  out.setZero();
  for (Eigen::Index c = 0; c < in.cols(); ++c) {
    const double* x = in.col(c).data();
    double* y = out.col(c).data();
    for (const auto& e : minv_nz_) y[e.row] += e.value * x[e.col];
  }
}

void PartitionedInverseDynamics::minv_times(const Eigen::VectorXd& in, Eigen::VectorXd& out) const {
  out.setZero();
  for (const auto& e : minv_nz_) out[e.row] += e.value * in[e.col];
}

void PartitionedInverseDynamics::refresh_step_constants() {
  // -K_P (q^d - q) = K_P (q - S_c q_c^d) - K_P S_u q_u^d, likewise for K_D
  c_step_ = model_.gravity_force();
  tmp_n_ = qm_;
  for (int i = 0; i < nc_; ++i) tmp_n_[ic_[i]] -= qc_[i];
  c_step_.noalias() += gains_.K_P.lazyProduct(tmp_n_);
  tmp_n_ = vm_;
  for (int i = 0; i < nc_; ++i) tmp_n_[ic_[i]] -= yc_[i];
  c_step_.noalias() += gains_.K_D.lazyProduct(tmp_n_);
}

void PartitionedInverseDynamics::assemble(const VecIn& z) {
  for (int i = 0; i < nc_; ++i) {
    qd_[ic_[i]] = qc_[i];
    vd_[ic_[i]] = yc_[i];
  }
  for (int j = 0; j < nu_; ++j) {
    qd_[iu_[j]] = z[j];
    vd_[iu_[j]] = z[nu_ + j];
  }
  u_ = z.segment(2 * nu_, l_);
  lambda_ = z.segment(2 * nu_ + l_, m_);
}

void PartitionedInverseDynamics::residual(const VecIn& z, VecOut F) {
  assemble(z);
  const double t = t_;
  model_.phi(qd_, t, phi_);
  // R = -Phi_q^T lambda + Q_g + H u - K_P (q^d - q) - K_D (y^d - q')    (41), (42)
  // matrix-free force products; coefficient-based products at these sizes (no GEMV dispatch)
  R_ = c_step_;
  model_.constraint_forces(qd_, t, lambda_, tmp_n_);
  R_ -= tmp_n_;
  model_.input_forces(qd_, u_, tmp_n_);
  R_ += tmp_n_;
  R_.noalias() -= KPu_.lazyProduct(z.head(nu_));
  R_.noalias() -= KDu_.lazyProduct(z.segment(nu_, nu_));
  minv_times(R_, AR_);
  for (int j = 0; j < nu_; ++j) {
    F[j] = z[j] - qu_prev_[j] - h_ * z[nu_ + j];               // (40)
    F[nu_ + j] = z[nu_ + j] - yu_prev_[j] - h_ * AR_[iu_[j]];  // (41)
  }
  for (int i = 0; i < nc_; ++i) F[2 * nu_ + i] = ac_[i] - AR_[ic_[i]];  // (42), S_c
  F.segment(2 * nu_ + nc_, m_) = phi_;                                  // (43)
}

void PartitionedInverseDynamics::jacobian(const VecIn& z, MatOut J) {
  assemble(z);
  const double t = t_;
  model_.constraint_jacobian(qd_, t, Phi_q_);
  model_.input_matrix(qd_, H_);
  model_.dPhiT_lambda_dq(qd_, t, lambda_, K1_);
  model_.dHu_dq(qd_, u_, K2_);
  // G = (d(Phi_q^T lambda - H u)/dq + K_P) S_u: (45) needs only the uncontrolled columns
  for (int k = 0; k < nu_; ++k)
    G_.col(k) = K1_.col(iu_[k]) - K2_.col(iu_[k]) + gains_.K_P.col(iu_[k]);
  minv_times(G_, AG_);
  minv_times(H_, MH_);
  Pt_ = Phi_q_.transpose();
  minv_times(Pt_, MPt_);
  J.setZero();
  const int cu = 2 * nu_, cl = 2 * nu_ + l_;
  for (int j = 0; j < nu_; ++j) {
    J(j, j) = 1.0;
    J(j, nu_ + j) = -h_;
    const int r = nu_ + j, a = iu_[j];
    for (int k = 0; k < nu_; ++k) {
      J(r, k) = h_ * AG_(a, k);
      J(r, nu_ + k) = (j == k ? 1.0 : 0.0) + h_ * MKD_(a, iu_[k]);
    }
    for (int c = 0; c < l_; ++c) J(r, cu + c) = -h_ * MH_(a, c);
    for (int c = 0; c < m_; ++c) J(r, cl + c) = h_ * MPt_(a, c);
  }
  for (int i = 0; i < nc_; ++i) {
    const int r = 2 * nu_ + i, a = ic_[i];
    for (int k = 0; k < nu_; ++k) {
      J(r, k) = AG_(a, k);
      J(r, nu_ + k) = MKD_(a, iu_[k]);
    }
    for (int c = 0; c < l_; ++c) J(r, cu + c) = -MH_(a, c);
    for (int c = 0; c < m_; ++c) J(r, cl + c) = MPt_(a, c);
  }
  for (int r = 0; r < m_; ++r)
    for (int k = 0; k < nu_; ++k) J(2 * nu_ + nc_ + r, k) = Phi_q_(r, iu_[k]);
}

void PartitionedInverseDynamics::initialise(double t0) {
  // Quasi-static start (consistent_start.hpp): M a + Phi_q^T lambda - Q_g - H u = 0 and phi = 0
  // determine w = (q_u, u, lambda), n + m equations in n_u + l + m = n + m unknowns, for given
  // accelerations a; q_c from the task.
  auto config = [&](double t, const Eigen::VectorXd& w) {
    Eigen::VectorXd q(n_), qc(nc_);
    task_.controlled_coordinates(t, 0, qc);
    for (int i = 0; i < nc_; ++i) q[ic_[i]] = qc[i];
    for (int j = 0; j < nu_; ++j) q[iu_[j]] = w[j];
    return q;
  };
  // The uncontrolled columns of Phi_q, which the least-change corrections act on.
  auto uncontrolled = [&](const Eigen::MatrixXd& Pq) {
    Eigen::MatrixXd Au(m_, nu_);
    for (int j = 0; j < nu_; ++j) Au.col(j) = Pq.col(iu_[j]);
    return Au;
  };
  detail::StartProblem problem;
  problem.positions = config;
  problem.consistent = [&](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v_est,
                           const Eigen::VectorXd& a_est) {
    Eigen::VectorXd yc(nc_), ac(nc_), v = v_est, a = a_est, pt(m_), gam(m_);
    task_.controlled_coordinates(t, 1, yc);
    task_.controlled_coordinates(t, 2, ac);
    Eigen::MatrixXd Pq(m_, n_);
    model_.constraint_jacobian(q, t, Pq);
    model_.phi_t(q, t, pt);
    const Eigen::MatrixXd Au = uncontrolled(Pq);
    for (int i = 0; i < nc_; ++i) v[ic_[i]] = yc[i];
    const Eigen::VectorXd dv = detail::min_norm_correction(Au, -pt - Pq * v);
    for (int j = 0; j < nu_; ++j) v[iu_[j]] += dv[j];
    model_.gamma(q, v, t, gam);
    for (int i = 0; i < nc_; ++i) a[ic_[i]] = ac[i];
    const Eigen::VectorXd da = detail::min_norm_correction(Au, -gam - Pq * a);
    for (int j = 0; j < nu_; ++j) a[iu_[j]] += da[j];
    return a;
  };
  problem.solve = [&](double t, const Eigen::VectorXd& w, const Eigen::VectorXd& acc) {
    const Eigen::VectorXd Ma = model_.mass_matrix() * acc;
    return detail::solve_start_system(
        w,
        [&](const Eigen::VectorXd& ww, Eigen::VectorXd& F, Eigen::MatrixXd& J) {
          const Eigen::VectorXd q = config(t, ww);
          const Eigen::VectorXd u = ww.segment(nu_, l_), lam = ww.segment(nu_ + l_, m_);
          Eigen::MatrixXd Pq(m_, n_), H(n_, l_), K1(n_, n_), K2(n_, n_);
          Eigen::VectorXd ph(m_);
          model_.constraint_jacobian(q, t, Pq);
          model_.input_matrix(q, H);
          model_.phi(q, t, ph);
          model_.dPhiT_lambda_dq(q, t, lam, K1);
          model_.dHu_dq(q, u, K2);
          F.resize(n_ + m_);
          F.head(n_) = Ma + Pq.transpose() * lam - model_.gravity_force() - H * u;
          F.tail(m_) = ph;
          J = Eigen::MatrixXd::Zero(n_ + m_, nu_ + l_ + m_);
          const Eigen::MatrixXd K = K1 - K2;
          for (int j = 0; j < nu_; ++j) {
            J.block(0, j, n_, 1) = K.col(iu_[j]);
            J.block(n_, j, m_, 1) = Pq.col(iu_[j]);
          }
          J.block(0, nu_, n_, l_) = -H;
          J.block(0, nu_ + l_, n_, m_) = Pq.transpose();
        },
        "partitioned");
  };
  Eigen::VectorXd guess = Eigen::VectorXd::Zero(nu_ + l_ + m_);
  for (int j = 0; j < nu_; ++j) guess[j] = model_.initial_positions()[iu_[j]];
  const auto W = detail::start_stencil(problem, t0, h_, guess);
  const Eigen::VectorXd& w0 = W[2];
  // Velocities as backward Euler would have left them had the previous step been quasi-static
  // too: y_u = (q_u(t0) - q_u(t0 - h)) / h. Any other value makes the second differences of
  // the next steps (the climber's acceleration) spike: a 2 mm/s mismatch gives tens of N.
  const Eigen::VectorXd yu = (w0.head(nu_) - W[1].head(nu_)) / h_;
  t_ = t0;
  task_.controlled_state(t0, qc_, yc_, ac_, &p_check_);
  refresh_step_constants();
  z_.segment(0, nu_) = w0.head(nu_);
  z_.segment(nu_, nu_) = yu;
  z_.segment(2 * nu_, l_) = w0.segment(nu_, l_);
  z_.segment(2 * nu_ + l_, m_) = w0.segment(nu_ + l_, m_);
  qu_prev_ = w0.head(nu_);
  yu_prev_ = yu;
  assemble(z_);
  report_ = InverseDynamicsReport{};
  ws_.scaled = ws_.factored = false;  // a new run starts from a fresh Newton matrix
  have_last_ = false;
  if (const int k = unmet_output(); k >= 0)
    throw Error("the controlled coordinates do not meet servo output '" + model_.outputs()[k].name +
                    "' at t = " + std::to_string(t0) +
                    " s: h(q^d) - p = " + std::to_string(h_check_[k] - p_check_[k]) +
                    " (q_c must solve the servo constraints together with phi = 0)",
                "task.controlled");
  check_tensions(model_, u_, report_);
}

Status PartitionedInverseDynamics::step(const VecIn& q_measured, const VecIn& v_measured) {
  if (!begin_step(q_measured, v_measured)) return report_.status;
  task_.controlled_state(t_, qc_, yc_, ac_, &p_check_);
  refresh_step_constants();
  // warm start: the last two solutions extrapolated, positions from them by (40)
  extrapolate();
  z_.head(nu_) = qu_prev_ + h_ * z_.segment(nu_, nu_);
  solve();
  assemble(z_);
  if (report_.status == Status::Ok) {
    if ((report_.unmet_output = unmet_output()) >= 0) {
      report_.status = Status::OutputMismatch;
      have_last_ = false;
      return report_.status;
    }
    check_tensions(model_, u_, report_);
    qu_prev_ = z_.head(nu_);
    yu_prev_ = z_.segment(nu_, nu_);
  }
  return report_.status;
}

void PartitionedInverseDynamics::input_derivatives(MatOut F_q, MatOut F_v, MatOut F_mem) const {
  // R depends on the measurement through K_P q + K_D q' (refresh_step_constants): the rows (41)
  // carry -h M^-1 of it on the uncontrolled coordinates, the rows (42) -M^-1 on the controlled;
  // the memory enters (40) and (41) with -I.
  Eigen::MatrixXd MK(n_, n_), K = gains_.K_P;
  F_q.setZero();
  F_v.setZero();
  F_mem.setZero();
  for (int pass = 0; pass < 2; ++pass) {
    minv_times(K, MK);
    MatOut F = pass == 0 ? F_q : F_v;
    for (int j = 0; j < nu_; ++j) F.row(nu_ + j) = -h_ * MK.row(iu_[j]);
    for (int i = 0; i < nc_; ++i) F.row(2 * nu_ + i) = -MK.row(ic_[i]);
    K = gains_.K_D;
  }
  for (int j = 0; j < 2 * nu_; ++j) F_mem(j, j) = -1.0;
}

Eigen::VectorXd PartitionedInverseDynamics::memory() const {
  Eigen::VectorXd m(2 * nu_);
  m << qu_prev_, yu_prev_;
  return m;
}

void PartitionedInverseDynamics::set_memory(double t, const VecIn& memory, const VecIn& z) {
  t_ = t;
  ws_.scaled = ws_.factored = false;
  have_last_ = false;
  qu_prev_ = memory.head(nu_);
  yu_prev_ = memory.tail(nu_);
  z_ = z;
}

// ===== full ===================================================================================

FullInverseDynamics::FullInverseDynamics(const Model& model, const Task& task, const Gains& gains,
                                         double dt, const NewtonSettings& settings)
    : InverseDynamicsSolver(model, task, gains, dt, settings) {
  task.validate(model, false);
  N_ = 2 * n_ + l_ + m_;
  q_prev_ = y_prev_ = tmp_n_ = Eigen::VectorXd::Zero(n_);
  z_ = Eigen::VectorXd::Zero(N_);
  p_ = hq_ = Eigen::VectorXd::Zero(l_);
  phi_ = Eigen::VectorXd::Zero(m_);
  Phi_q_ = Eigen::MatrixXd::Zero(m_, n_);
  H_ = Eigen::MatrixXd::Zero(n_, l_);
  K1_ = K2_ = Eigen::MatrixXd::Zero(n_, n_);
  ws_.resize(N_, settings.linear_solver == LinearSolver::Dense);
  z_last_ = z_tmp_ = Eigen::VectorXd::Zero(N_);
  if (settings.linear_solver == LinearSolver::Sparse) build_sparse_pattern();
}

void FullInverseDynamics::build_sparse_pattern() {
  // Structural nonzeros of the configuration-dependent blocks, from the union over a few
  // random configurations near the initial one with random multipliers and inputs (an entry
  // that vanishes at all of them is zero generically; the exact rest configuration is avoided,
  // where e.g. a vertical cable's projector has exact zeros).
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(m_, n_), H = Eigen::MatrixXd::Zero(n_, l_),
                  K = Eigen::MatrixXd::Zero(n_, n_);
  {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    Eigen::MatrixXd Pq(m_, n_), Hq(n_, l_), K1(n_, n_), K2(n_, n_);
    Eigen::VectorXd q(n_), lam(m_), u(l_);
    for (int probe = 0; probe < 3; ++probe) {
      for (int i = 0; i < n_; ++i) q[i] = model_.initial_positions()[i] + 0.05 * U(rng);
      for (int i = 0; i < m_; ++i) lam[i] = 1.0 + U(rng);
      for (int i = 0; i < l_; ++i) u[i] = 1.0 + U(rng);
      model_.constraint_jacobian(q, 0.0, Pq);
      model_.input_matrix(q, Hq);
      model_.dPhiT_lambda_dq(q, 0.0, lam, K1);
      model_.dHu_dq(q, u, K2);
      P += Pq.cwiseAbs();
      H += Hq.cwiseAbs();
      K += K1.cwiseAbs() + K2.cwiseAbs();
    }
  }
  const Eigen::MatrixXd& M = model_.mass_matrix();
  const Eigen::MatrixXd& A = model_.output_matrix();
  using Entry = SparseNewton::Entry;
  std::vector<Entry> entries;
  std::vector<Eigen::Triplet<double>> trip;
  auto add = [&](int r, int c, const Entry& e) {
    entries.push_back(e);
    trip.emplace_back(r, c, static_cast<double>(entries.size()));  // 1-based entry id
  };
  for (int i = 0; i < n_; ++i) {
    add(i, i, {1.0});       // dF1/dq = I
    add(i, n_ + i, {-h_});  // dF1/dy = -h I
  }
  for (int i = 0; i < n_; ++i) {
    const int r = n_ + i;
    for (int j = 0; j < n_; ++j) {  // d(Phi_q^T lambda - H u)/dq + K_P
      if (K(i, j) != 0.0 || gains_.K_P(i, j) != 0.0)
        add(r, j, {gains_.K_P(i, j), K1_.data() + i + j * n_, 1.0, K2_.data() + i + j * n_, -1.0});
      const double c = M(i, j) / h_ + gains_.K_D(i, j);  // M / h + K_D
      if (c != 0.0) add(r, n_ + j, {c});
    }
    for (int c = 0; c < l_; ++c)
      if (H(i, c) != 0.0) add(r, 2 * n_ + c, {0.0, H_.data() + i + c * n_, -1.0});
    for (int c = 0; c < m_; ++c)
      if (P(c, i) != 0.0) add(r, 2 * n_ + l_ + c, {0.0, Phi_q_.data() + c + i * m_, 1.0});
  }
  for (int r = 0; r < m_; ++r)
    for (int j = 0; j < n_; ++j)
      if (P(r, j) != 0.0) add(2 * n_ + r, j, {0.0, Phi_q_.data() + r + j * m_, 1.0});
  for (int r = 0; r < l_; ++r)
    for (int j = 0; j < n_; ++j)
      if (A(r, j) != 0.0) add(2 * n_ + m_ + r, j, {A(r, j)});
  auto sp = std::make_unique<SparseNewton>();
  sp->J.resize(N_, N_);
  sp->J.setFromTriplets(trip.begin(), trip.end());  // positions unique: no sums
  sp->J.makeCompressed();
  sp->entries.resize(entries.size());
  for (Eigen::Index k = 0; k < sp->J.nonZeros(); ++k)
    sp->entries[k] = entries[static_cast<size_t>(sp->J.valuePtr()[k]) - 1];
  sp->Js = sp->J;
  sp->M = model_.mass_matrix().sparseView();
  sp->KP = gains_.K_P.sparseView();
  sp->KD = gains_.K_D.sparseView();
  ws_.sparse = std::move(sp);
}

void FullInverseDynamics::derivative_blocks(const VecIn& z) {
  qd_ = z.segment(0, n_);
  u_ = z.segment(2 * n_, l_);
  lambda_ = z.segment(2 * n_ + l_, m_);
  model_.constraint_jacobian(qd_, t_, Phi_q_);
  model_.input_matrix(qd_, H_);
  model_.dPhiT_lambda_dq(qd_, t_, lambda_, K1_);
  model_.dHu_dq(qd_, u_, K2_);
}

void FullInverseDynamics::jacobian_values(const VecIn& z, double* values) {
  derivative_blocks(z);
  const auto& entries = ws_.sparse->entries;
  for (size_t k = 0; k < entries.size(); ++k) {
    const auto& e = entries[k];
    double v = e.constant;
    if (e.a) v += e.ca * *e.a;
    if (e.b) v += e.cb * *e.b;
    values[k] = v;
  }
}

void FullInverseDynamics::residual(const VecIn& z, VecOut F) {
  const auto q = z.segment(0, n_), y = z.segment(n_, n_);
  const auto u = z.segment(2 * n_, l_), lam = z.segment(2 * n_ + l_, m_);
  qd_ = q;
  u_ = u;
  lambda_ = lam;
  model_.phi(qd_, t_, phi_);
  model_.outputs(qd_, hq_);
  F.segment(0, n_) = q - q_prev_ - h_ * y;
  auto G2 = F.segment(n_, n_);
  const SparseNewton* sp = ws_.sparse.get();  // sparse products for large models
  tmp_n_ = (y - y_prev_) / h_;
  if (sp)
    G2.noalias() = sp->M * tmp_n_;
  else
    G2.noalias() = model_.mass_matrix().lazyProduct(tmp_n_);
  model_.constraint_forces(qd_, t_, lambda_, tmp_n_);
  G2 += tmp_n_;
  G2 -= model_.gravity_force();
  model_.input_forces(qd_, u_, tmp_n_);
  G2 -= tmp_n_;
  tmp_n_ = q - qm_;
  if (sp)
    G2.noalias() += sp->KP * tmp_n_;
  else
    G2.noalias() += gains_.K_P.lazyProduct(tmp_n_);
  tmp_n_ = y - vm_;
  if (sp)
    G2.noalias() += sp->KD * tmp_n_;
  else
    G2.noalias() += gains_.K_D.lazyProduct(tmp_n_);
  F.segment(2 * n_, m_) = phi_;
  F.segment(2 * n_ + m_, l_) = hq_ - p_;
}

void FullInverseDynamics::jacobian(const VecIn& z, MatOut J) {
  derivative_blocks(z);
  J.setZero();
  J.block(0, 0, n_, n_).setIdentity();
  J.block(0, n_, n_, n_).diagonal().setConstant(-h_);
  J.block(n_, 0, n_, n_) = K1_ - K2_ + gains_.K_P;
  J.block(n_, n_, n_, n_) = model_.mass_matrix() / h_ + gains_.K_D;
  J.block(n_, 2 * n_, n_, l_) = -H_;
  J.block(n_, 2 * n_ + l_, n_, m_) = Phi_q_.transpose();
  J.block(2 * n_, 0, m_, n_) = Phi_q_;
  J.block(2 * n_ + m_, 0, l_, n_) = model_.output_matrix();
}

void FullInverseDynamics::initialise(double t0) {
  // Quasi-static start (consistent_start.hpp): w = (q, u, lambda) from the equations of motion
  // with the accelerations given, phi = 0 and h(q) = p(t); n + m + l equations and unknowns.
  detail::StartProblem problem;
  problem.positions = [&](double, const Eigen::VectorXd& w) { return Eigen::VectorXd(w.head(n_)); };
  problem.consistent = [&](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v_est,
                           const Eigen::VectorXd& a_est) {
    // the least change of the estimates with [Phi_q; A_h] v = [-phi_t; p'] and
    // [Phi_q; A_h] a = [-gamma; p'']
    Eigen::MatrixXd Pq(m_, n_), A(m_ + l_, n_);
    Eigen::VectorXd pt(m_), pd(l_), pdd(l_), gam(m_), rhs(m_ + l_);
    model_.constraint_jacobian(q, t, Pq);
    model_.phi_t(q, t, pt);
    task_.desired_outputs(t, 1, pd);
    task_.desired_outputs(t, 2, pdd);
    A << Pq, model_.output_matrix();
    rhs << -pt, pd;
    const Eigen::VectorXd v = v_est + detail::min_norm_correction(A, rhs - A * v_est);
    model_.gamma(q, v, t, gam);
    rhs << -gam, pdd;
    return Eigen::VectorXd(a_est + detail::min_norm_correction(A, rhs - A * a_est));
  };
  problem.solve = [&](double t, const Eigen::VectorXd& w, const Eigen::VectorXd& acc) {
    Eigen::VectorXd p(l_);
    task_.desired_outputs(t, 0, p);
    const Eigen::VectorXd Ma = model_.mass_matrix() * acc;
    return detail::solve_start_system(
        w,
        [&](const Eigen::VectorXd& ww, Eigen::VectorXd& F, Eigen::MatrixXd& J) {
          const Eigen::VectorXd q = ww.head(n_), u = ww.segment(n_, l_), lam = ww.tail(m_);
          Eigen::MatrixXd Pq(m_, n_), H(n_, l_), K1(n_, n_), K2(n_, n_);
          Eigen::VectorXd ph(m_), hq(l_);
          model_.constraint_jacobian(q, t, Pq);
          model_.input_matrix(q, H);
          model_.phi(q, t, ph);
          model_.outputs(q, hq);
          model_.dPhiT_lambda_dq(q, t, lam, K1);
          model_.dHu_dq(q, u, K2);
          F.resize(n_ + m_ + l_);
          F.head(n_) = Ma + Pq.transpose() * lam - model_.gravity_force() - H * u;
          F.segment(n_, m_) = ph;
          F.tail(l_) = hq - p;
          J = Eigen::MatrixXd::Zero(n_ + m_ + l_, n_ + l_ + m_);
          J.block(0, 0, n_, n_) = K1 - K2;
          J.block(0, n_, n_, l_) = -H;
          J.block(0, n_ + l_, n_, m_) = Pq.transpose();
          J.block(n_, 0, m_, n_) = Pq;
          J.block(n_ + m_, 0, l_, n_) = model_.output_matrix();
        },
        "full");
  };
  Eigen::VectorXd guess = Eigen::VectorXd::Zero(n_ + l_ + m_);
  guess.head(n_) = model_.initial_positions();
  const auto W = detail::start_stencil(problem, t0, h_, guess);
  const Eigen::VectorXd& w = W[2];
  // velocities as backward Euler would have left them (see the partitioned formulation)
  const Eigen::VectorXd q = w.head(n_), y = (q - W[1].head(n_)) / h_;
  t_ = t0;
  task_.desired_outputs(t0, 0, p_);
  z_ << q, y, w.segment(n_, l_), w.tail(m_);
  q_prev_ = q;
  y_prev_ = y;
  qd_ = q;
  vd_ = y;
  u_ = w.segment(n_, l_);
  lambda_ = w.tail(m_);
  report_ = InverseDynamicsReport{};
  ws_.scaled = ws_.factored = false;  // a new run starts from a fresh Newton matrix
  have_last_ = false;
  check_tensions(model_, u_, report_);
}

Status FullInverseDynamics::step(const VecIn& q_measured, const VecIn& v_measured) {
  if (!begin_step(q_measured, v_measured)) return report_.status;
  task_.desired_outputs(t_, 0, p_);
  extrapolate();
  z_.head(n_) = q_prev_ + h_ * z_.segment(n_, n_);
  solve();
  qd_ = z_.head(n_);
  vd_ = z_.segment(n_, n_);
  u_ = z_.segment(2 * n_, l_);
  lambda_ = z_.segment(2 * n_ + l_, m_);
  if (report_.status == Status::Ok) {
    check_tensions(model_, u_, report_);
    q_prev_ = qd_;
    y_prev_ = vd_;
  }
  return report_.status;
}

void FullInverseDynamics::input_derivatives(MatOut F_q, MatOut F_v, MatOut F_mem) const {
  // q - q_prev - h y = 0 and M (y - y_prev)/h + ... + K_P (q - q_m) + K_D (y - v_m) = 0
  F_q.setZero();
  F_v.setZero();
  F_mem.setZero();
  F_q.middleRows(n_, n_) = -gains_.K_P;
  F_v.middleRows(n_, n_) = -gains_.K_D;
  F_mem.topLeftCorner(n_, n_).diagonal().setConstant(-1.0);
  F_mem.block(n_, n_, n_, n_) = -model_.mass_matrix() / h_;
}

Eigen::VectorXd FullInverseDynamics::memory() const {
  Eigen::VectorXd m(2 * n_);
  m << q_prev_, y_prev_;
  return m;
}

void FullInverseDynamics::set_memory(double t, const VecIn& memory, const VecIn& z) {
  t_ = t;
  ws_.scaled = ws_.factored = false;
  have_last_ = false;
  q_prev_ = memory.head(n_);
  y_prev_ = memory.tail(n_);
  z_ = z;
}

}  // namespace underact
