#include "underact/design/gain_design.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cmath>
#include <limits>

#include "underact/control/stability.hpp"
#include "underact/core/error.hpp"
#include "underact/core/parallel.hpp"
#include "underact/core/window_peak.hpp"
#include "underact/design/lqr.hpp"

namespace underact {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kFailedStep = 1e4;  // (100 mm)^2 / (1 mm)^2

double radius_of(const Eigen::MatrixXd& A) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

void GainDesignSettings::validate() const {
  if (!(spectral_radius > 0.0 && spectral_radius <= 1.0))
    throw Error("must be in (0, 1]", "spectral_radius");
  // a NaN entry is a weight not given (Bryson's rule)
  for (int i = 0; i < output_weights.size(); ++i)
    if (!std::isnan(output_weights[i]) &&
        (!(output_weights[i] >= 0.0) || !std::isfinite(output_weights[i])))
      throw Error("weights must be finite and not negative", "output_weights");
  for (int i = 0; i < input_weights.size(); ++i)
    if (!std::isnan(input_weights[i]) &&
        (!(input_weights[i] > 0.0) || !std::isfinite(input_weights[i])))
      throw Error("weights must be positive and finite", "input_weights");
  if (!(output_tolerance > 0.0) || !std::isfinite(output_tolerance))
    throw Error("must be positive and finite, m", "output_tolerance");
  for (int i = 0; i < input_scale.size(); ++i)
    if (!(input_scale[i] > 0.0) || !std::isfinite(input_scale[i]))
      throw Error("an input's scale must be positive and finite", "input_scale");
  if (!(position_noise >= 0.0) || !std::isfinite(position_noise))
    throw Error("a standard deviation must be finite and not negative", "position_noise");
  if (!(velocity_noise >= 0.0) || !std::isfinite(velocity_noise))
    throw Error("a standard deviation must be finite and not negative", "velocity_noise");
  if (!(noise_weight >= 0.0) || !std::isfinite(noise_weight))
    throw Error("must be finite and not negative", "noise_weight");
  if (delay_samples < 0 || delay_samples > 1) throw Error("must be 0 or 1", "delay_samples");
  if (noise_runs < 0 || noise_runs > 1000) throw Error("must be in [0, 1000]", "noise_runs");
  if (iterations < 1 || iterations > 10000) throw Error("must be in [1, 10000]", "iterations");
  if (!(settle_time >= 0.0) || !std::isfinite(settle_time))
    throw Error("must be finite and not negative", "settle_time");
  if (threads < 0 || threads > 1024) throw Error("must be in [0, 1024]", "threads");
  if (!(rate_time >= 0.0) || !std::isfinite(rate_time))
    throw Error("must be finite and not negative", "rate_time");
  if (!(regularisation > 0.0) || !(regularisation <= 1.0))
    throw Error("must be in (0, 1]", "regularisation");
  if (!(path_spacing > 0.0) || !(path_spacing <= 1e3))
    throw Error("must be in (0, 1000] s", "path_spacing");
  if (!(integral_time >= 0.0) || !(integral_time <= 1e6))
    throw Error("must be in [0, 1e6] s (0: no integral action)", "integral_time");
  for (int i = 0; i < lqr_output_weights.size(); ++i)
    if (!std::isnan(lqr_output_weights[i]) &&
        (!(lqr_output_weights[i] > 0.0) || !std::isfinite(lqr_output_weights[i])))
      throw Error("weights must be positive and finite", "lqr_output_weights");
  for (int i = 0; i < lqr_input_weights.size(); ++i)
    if (!std::isnan(lqr_input_weights[i]) &&
        (!(lqr_input_weights[i] > 0.0) || !std::isfinite(lqr_input_weights[i])))
      throw Error("weights must be positive and finite", "lqr_input_weights");
  if (family_parameters.size() > 8)
    throw Error("at most 8 parameters (3^8 corner plants)", "family.parameters");
  for (const auto& [name, w] : family_parameters)
    if (!(w >= 0.0 && w < 1.0))
      throw Error("a relative error must be in [0, 1) (the plant's value stays positive)",
                  "family.parameters." + name);
  if (family_delays.empty()) throw Error("needs at least one delay", "family.delay_samples");
  for (int d : family_delays)
    if (d < 0 || d > 1) throw Error("each delay must be 0 or 1", "family.delay_samples");
}

namespace {
// `defaults` with the entries of `given` that are given (not NaN) in their place; a `given` of
// another size than the defaults' replaces them whole (the caller's sizes are checked later)
Eigen::VectorXd given_or(const Eigen::VectorXd& given, Eigen::VectorXd defaults) {
  if (given.size() == 0) return defaults;
  if (given.size() != defaults.size()) return given;
  for (Eigen::Index i = 0; i < given.size(); ++i)
    if (!std::isnan(given[i])) defaults[i] = given[i];
  return defaults;
}
}  // namespace

Eigen::VectorXd GainDesignSettings::run_output_weights(int outputs) const {
  return given_or(output_weights,
                  Eigen::VectorXd::Constant(outputs, 1.0 / (output_tolerance * output_tolerance)));
}

Eigen::VectorXd GainDesignSettings::run_input_weights(int inputs) const {
  Eigen::VectorXd bryson = Eigen::VectorXd::Ones(inputs);
  if (input_scale.size() == inputs) bryson = input_scale.array().square().inverse();
  return given_or(input_weights, bryson);
}

LqrWeights GainDesignSettings::lqr_weights(int outputs, int inputs) const {
  LqrWeights w;
  w.outputs = given_or(lqr_output_weights, run_output_weights(outputs));
  w.inputs = given_or(lqr_input_weights, run_input_weights(inputs));
  w.rate_time = rate_time;
  w.regularisation = regularisation;
  w.integral_time = integral_time;
  return w;
}

GainDesign GainDesigner::design_lqr(const std::vector<LqrMember>& family) const {
  const LqrWeights w = s_.lqr_weights(model_.output_count(), model_.l());
  GainDesign d;
  lqr_design(loop_, model_.output_matrix(), w, s_.spectral_radius, family, d.A, d.B, d.K_I,
             &d.family);
  for (const LqrMember& m : family) d.family_labels.push_back(m.label);
  d.gains = gains_of(d.A, d.B, d.K_I);
  d.figures = figures(d.A, d.B, true, d.K_I);
  d.evaluations = 1;
  return d;
}

bool lyapunov_sum(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q, Eigen::MatrixXd& X) {
  // X = Q + A Q A^T + A^2 Q A^2T + ...: after k doublings the first 2^k terms.
  X = Q;
  Eigen::MatrixXd Ak = A;
  for (int k = 0; k < 64; ++k) {
    X += Ak * X * Ak.transpose();
    Ak = Ak * Ak;
    const double a = Ak.cwiseAbs().maxCoeff();
    if (!std::isfinite(a) || a > 1e100) return false;
    if (a < 1e-16) return X.allFinite();
  }
  return false;
}

struct GainDesigner::RunFigures {
  std::string failure;
  Eigen::VectorXd error_peak, u_min, u_max, u_peak, du_sq;
  int steps = 0;
};

GainDesigner::GainDesigner(const ClosedLoopProblem& problem, const Task& rest, const VecIn& q_h0,
                           GainSchedule schedule, const Gains& initial_gains,
                           const GainDesignSettings& settings,
                           std::vector<std::shared_ptr<const Model>> noisy_plants)
    : p_(problem),
      model_(*p_.model),
      rest_(rest),
      s_(settings),
      schedule_(schedule),
      noisy_plants_(std::move(noisy_plants)) {
  const double dt = p_.dt, t0 = p_.t_start;
  s_.validate();
  threads_ = thread_count(s_.threads);
  if (!noisy_plants_.empty() && static_cast<int>(noisy_plants_.size()) != s_.noise_runs)
    throw Error("needs one plant per noisy run", "noise_runs");
  const int n = model_.n(), l = model_.l(), no = model_.output_count();
  H0_.resize(n, l);
  model_.input_matrix(q_h0, H0_);
  H0pinv_ = H0_.completeOrthogonalDecomposition().pseudoInverse();
  {
    Simulator sim(model_, p_.plant);
    auto c = p_.make_controller(rest_, initial_gains);
    loop_ = linearise_sampled_loop(*c, sim, dt, t0);
  }
  Wy_ = s_.run_output_weights(no);
  Wu_ = s_.run_input_weights(l);
  if (Wy_.size() != no) throw Error("needs one weight per servo output", "output_weights");
  if (Wu_.size() != l) throw Error("needs one weight per input", "input_weights");
  // The task's feedforward (measured = desired: no gain changes it), the inputs' reference.
  const Gains zero = zero_gains(model_);
  auto ff = p_.make_controller(p_.task, zero);
  ff->initialise(t0);
  const long K = std::lround((p_.loop.t_end - t0) / dt);
  feedforward_.push_back(ff->u());
  for (long k = 0; k < K; ++k) {
    if (ff->step(ff->q_desired(), ff->v_desired()) != Status::Ok) break;
    feedforward_.push_back(ff->u());
  }
}

double GainDesigner::run_cost(const Gains& g, unsigned seed, RunFigures* f) const {
  const int l = model_.l(), no = model_.output_count();
  auto c = p_.make_controller(p_.task, g);
  const Model& pm = seed == 0 || noisy_plants_.empty() ? model_ : *noisy_plants_[seed - 1];
  const std::unique_ptr<Plant> plant = p_.make_plant(pm);
  const double t0 = p_.t_start;
  start_closed_loop(
      *c, *plant, t0,
      seed == 0 ? p_.initial_offset : Eigen::VectorXd::Zero(p_.initial_offset.size()).eval());
  ClosedLoopSettings L = p_.loop;
  if (seed != 0) {
    L.position_noise = s_.position_noise;
    L.velocity_noise = s_.velocity_noise;
    L.delay_samples = s_.delay_samples;
    L.seed = seed;
  } else {
    L.position_noise = L.velocity_noise = 0.0;
    L.delay_samples = 0;
  }
  WindowPeak settled(no);  // the error after the settling time (absent if the run ends first)
  if (f) {
    f->u_min = Eigen::VectorXd::Constant(l, kInf);
    f->u_max = f->u_peak = Eigen::VectorXd::Constant(l, -kInf);
    f->du_sq = Eigen::VectorXd::Zero(l);
    f->steps = 0;
  }
  double J = 0.0;
  size_t k = 0;
  Eigen::VectorXd e(no), du(l);
  const ClosedLoopOutcome out =
      run_closed_loop(*c, *plant, p_.task, p_.dt, L, [&](const ClosedLoopSample& x) {
        e = x.h - x.p;
        du = x.u - feedforward_[std::min(k, feedforward_.size() - 1)];
        J += e.dot(Wy_.cwiseProduct(e)) + du.dot(Wu_.cwiseProduct(du));
        ++k;
        if (f) {
          if (x.t >= t0 + s_.settle_time - 1e-9) settled.observe(e);
          f->u_min = f->u_min.cwiseMin(x.u);
          f->u_max = f->u_max.cwiseMax(x.u);
          f->u_peak = f->u_peak.cwiseMax(x.u.cwiseAbs());
          f->du_sq += du.cwiseAbs2();
          ++f->steps;
        }
      });
  if (f) f->error_peak = settled.value();
  if (out.status != Status::Ok) {
    // finite, so that the design can start from gains that fail on some plant and move away:
    // each step the run did not reach costs kFailedStep (an error of 10 cm held for a step)
    if (f) f->failure = out.reason;
    const double K = static_cast<double>(std::max(feedforward_.size(), k + 1));
    return (J + kFailedStep * (K - static_cast<double>(k))) / K;
  }
  return k ? J / static_cast<double>(k) : 0.0;
}

std::pair<Eigen::MatrixXd, Eigen::MatrixXd> GainDesigner::structure_of(const Gains& g) const {
  // scheduled gains carry their structure; fixed ones are mapped back through H0
  Eigen::MatrixXd A = H0pinv_ * g.K_P, B = H0pinv_ * g.K_D;
  if (g.scheduled()) {
    A += g.A;
    B += g.B;
  }
  return {A, B};
}

Gains GainDesigner::gains_of(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                             const Eigen::MatrixXd& K_I) const {
  Gains g = schedule_ == GainSchedule::Desired
                ? gains_of_structure(model_, A, B, schedule_, model_.initial_positions())
                : fixed_gains(H0_ * A, H0_ * B);
  g.K_I = K_I;
  return g;
}

SampledLoop GainDesigner::with(const Gains& g) const {
  SampledLoop L = loop_;
  auto c = p_.make_controller(rest_, g);
  relinearise_controller(L, *c, p_.t_start);
  return L;
}

double GainDesigner::spectral_radius(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                     const Eigen::MatrixXd& K_I) const {
  try {
    return radius_of(with(gains_of(A, B, K_I)).map(0));
  } catch (const Error&) {
    return kInf;  // the controller step fails for these gains
  }
}

double GainDesigner::cost(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double* rho_out,
                          bool parallel) const {
  ++evaluations_;
  const double rho = spectral_radius(A, B);
  if (rho_out) *rho_out = rho;
  if (!(rho < 1.0)) return kInf;
  const Gains g = gains_of(A, B);
  const int R = s_.noise_weight > 0.0 ? s_.noise_runs : 0;
  std::vector<double> J(static_cast<size_t>(R + 1));
  parallel_for(R + 1, parallel ? threads_ : 1, [&](int i) {
    J[static_cast<size_t>(i)] = run_cost(g, static_cast<unsigned>(i), nullptr);
  });
  double noise = 0.0;
  for (int i = 1; i <= R; ++i) noise += J[static_cast<size_t>(i)] / R;
  return J[0] + s_.noise_weight * noise;
}

GainFigures GainDesigner::figures(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, bool margins,
                                  const Eigen::MatrixXd& K_I) const {
  GainFigures f;
  const int l = model_.l();
  const Gains g = gains_of(A, B, K_I);
  SampledLoop L;
  try {
    L = with(g);
  } catch (const Error& e) {
    f.spectral_radius = kInf;
    f.run_failure = e.what();
    return f;
  }
  const Eigen::MatrixXd Phi = L.map(0);
  const StabilityResult st = stability_of(L, model_);
  f.spectral_radius = st.spectral_radius;
  f.decay_rate = -std::log(f.spectral_radius) / p_.dt;
  f.dominant_mode = describe_mode(st.dominant_mode);
  // the noise gain at rest: the state's covariance under measurement noise, then the inputs'
  if (f.spectral_radius < 1.0) {
    Eigen::VectorXd nd(2 * L.n);
    nd << Eigen::VectorXd::Constant(L.n, s_.position_noise * s_.position_noise),
        Eigen::VectorXd::Constant(L.n, s_.velocity_noise * s_.velocity_noise);
    const Eigen::MatrixXd G = L.noise_input(0), Cn = L.input_of_noise(), Cu = L.input_of_state(0);
    Eigen::MatrixXd S;
    if (lyapunov_sum(Phi, G * nd.asDiagonal() * G.transpose(), S))
      f.input_noise_std = (Cu * S * Cu.transpose() + Cn * nd.asDiagonal() * Cn.transpose())
                              .diagonal()
                              .cwiseMax(0.0)
                              .cwiseSqrt();
  }
  // the runs
  const int R = s_.noise_runs;
  std::vector<RunFigures> rf(static_cast<size_t>(R + 1));
  std::vector<double> J(static_cast<size_t>(R + 1));
  parallel_for(R + 1, threads_, [&](int i) {
    J[static_cast<size_t>(i)] = run_cost(g, static_cast<unsigned>(i), &rf[static_cast<size_t>(i)]);
  });
  f.run_cost = J[0];
  f.output_error_peak = rf[0].error_peak;
  f.input_min = rf[0].u_min;
  f.input_max = rf[0].u_max;
  f.run_failure = rf[0].failure;
  f.noise_cost = 0.0;
  f.noisy_input_peak = Eigen::VectorXd::Zero(l);
  Eigen::VectorXd sq = Eigen::VectorXd::Zero(l);
  int steps = 0;
  for (int i = 1; i <= R; ++i) {
    const RunFigures& r = rf[static_cast<size_t>(i)];
    f.noise_cost += J[static_cast<size_t>(i)] / R;
    f.noisy_input_peak = f.noisy_input_peak.cwiseMax(r.u_peak);
    sq += r.du_sq;
    steps += r.steps;
    if (f.run_failure.empty() && !r.failure.empty())
      f.run_failure = "noisy run " + std::to_string(i) + ": " + r.failure;
  }
  f.noisy_input_rms = steps ? Eigen::VectorXd((sq / steps).cwiseSqrt()) : Eigen::VectorXd::Zero(l);
  if (!margins || !(f.spectral_radius < 1.0)) return f;
  auto stable = [&](double kappa) {
    return spectral_radius(kappa * A, kappa * B, kappa * K_I) < 1.0;
  };
  // upper: doubling until unstable (at most 64x), then bisection; lower: bisection in [0, 1]
  double hi = 1.0;
  while (hi < 64.0 && stable(2.0 * hi)) hi *= 2.0;
  if (hi >= 64.0) {
    f.gain_margin_high = 64.0;
  } else {
    double a = hi, b = 2.0 * hi;
    for (int i = 0; i < 12; ++i) (stable(0.5 * (a + b)) ? a : b) = 0.5 * (a + b);
    f.gain_margin_high = a;
  }
  if (stable(0.0)) {
    f.gain_margin_low = 0.0;
  } else {
    double a = 0.0, b = 1.0;
    for (int i = 0; i < 12; ++i) (stable(0.5 * (a + b)) ? b : a) = 0.5 * (a + b);
    f.gain_margin_low = b;
  }
  f.delay_margin = 0;
  for (int k = 1; k <= 5 && radius_of(L.map(k)) < 1.0; ++k) f.delay_margin = k;
  return f;
}

GainDesign GainDesigner::design(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& B0,
                                const std::function<void(int, double, double)>& progress) const {
  const Eigen::Index l = A0.rows(), n = A0.cols(), P = 2 * l * n;
  // scaled unknowns: each entry relative to its size at the start (or to a twentieth of its
  // matrix's largest entry, for entries near zero)
  Eigen::VectorXd th0(P);
  th0 << Eigen::Map<const Eigen::VectorXd>(A0.data(), l * n),
      Eigen::Map<const Eigen::VectorXd>(B0.data(), l * n);
  const double sa = std::max(A0.cwiseAbs().maxCoeff(), 1.0),
               sb = std::max(B0.cwiseAbs().maxCoeff(), 0.1);
  Eigen::VectorXd scale(P);
  for (Eigen::Index i = 0; i < P; ++i)
    scale[i] = std::max(std::abs(th0[i]), 0.05 * (i < l * n ? sa : sb));
  auto unpack = [&](const Eigen::VectorXd& y, Eigen::MatrixXd& A, Eigen::MatrixXd& B) {
    const Eigen::VectorXd th = y.cwiseProduct(scale);
    A = Eigen::Map<const Eigen::MatrixXd>(th.data(), l, n);
    B = Eigen::Map<const Eigen::MatrixXd>(th.data() + l * n, l, n);
  };
  // The radius bound as an exact penalty beyond a margin below it (so that the optimum lands
  // under the bound), scaled by the start's cost: (rho - rho_max + 5e-4)_+ / 1e-3 squared.
  double J0 = 0.0;
  auto penalised = [&](double J, double r) {
    const double ex = std::max(0.0, r - (s_.spectral_radius - 5e-4)) / 1e-3;
    return J + 10.0 * J0 * ex * ex;
  };
  auto f = [&](const Eigen::VectorXd& y, double* rho, bool parallel) {
    Eigen::MatrixXd A, B;
    unpack(y, A, B);
    double r = 0.0;
    const double J = cost(A, B, &r, parallel);
    if (rho) *rho = r;
    return penalised(J, r);
  };
  Eigen::VectorXd y = th0.cwiseQuotient(scale);
  double rho = 0.0;
  {
    Eigen::MatrixXd A, B;
    unpack(y, A, B);
    J0 = cost(A, B, &rho, true);
  }
  if (!std::isfinite(J0)) {
    // A start that does not stabilise the loop (zero gains on a pendulum: radius 1): first the
    // radius alone, by compass rounds on the linearisation at rest (no runs; the step doubled
    // after a success, halved after a failure) until it is below 0.999 and the bound.
    const double goal = std::min(0.999, s_.spectral_radius);
    auto radius = [&](const Eigen::VectorXd& yy) {
      Eigen::MatrixXd A, B;
      unpack(yy, A, B);
      ++evaluations_;
      return spectral_radius(A, B);
    };
    double r = rho, step = 0.5;  // the radius of y, from the cost just evaluated
    for (int round = 0; round < 500 && !(r < goal) && step >= 1e-4; ++round) {
      std::vector<double> rc(static_cast<size_t>(2 * P));
      parallel_for(static_cast<int>(2 * P), threads_, [&](int k) {
        Eigen::VectorXd yc = y;
        yc[k / 2] += (k % 2 ? -step : step);
        rc[static_cast<size_t>(k)] = radius(yc);
      });
      const auto best = std::min_element(rc.begin(), rc.end()) - rc.begin();
      if (rc[static_cast<size_t>(best)] < r) {
        y[best / 2] += (best % 2 ? -step : step);
        r = rc[static_cast<size_t>(best)];
        step = std::min(2.0 * step, 8.0);
        if (progress) progress(-1, kInf, r);
      } else {
        step *= 0.5;
      }
    }
    Eigen::MatrixXd A, B;
    unpack(y, A, B);
    J0 = cost(A, B, &rho, true);
    if (!std::isfinite(J0))
      throw Error(
          "the starting gains' loop is unstable at rest and no nearby gains stabilise it "
          "(spectral radius " +
              std::to_string(r) + " at best): start from stabilising gains",
          "gains");
  }
  double fy = penalised(J0, rho);
  // the gradient by forward differences (relative step 1e-4), its components in parallel
  auto gradient = [&](const Eigen::VectorXd& yy, double fyy) {
    Eigen::VectorXd g(P);
    parallel_for(static_cast<int>(P), threads_, [&](int i) {
      Eigen::VectorXd yp = yy;
      const double h = 1e-4 * std::max(1.0, std::abs(yy[i]));
      yp[i] += h;
      const double fp = f(yp, nullptr, false);
      g[i] = std::isfinite(fp) ? (fp - fyy) / h : 1e6 * std::max(1.0, std::abs(fyy)) / h;
    });
    return g;
  };
  // A compass search round (the cost is not smooth where two modes share the largest modulus,
  // as it is at a minimised radius; there quasi-Newton steps stall): y +- sigma e_i for every
  // unknown, the best taken if it decreases the cost. Returns whether it did.
  double sigma = 0.05;
  auto compass = [&]() {
    while (sigma >= 1e-3) {
      std::vector<double> fc(static_cast<size_t>(2 * P)), rc(fc.size());
      parallel_for(static_cast<int>(2 * P), threads_, [&](int k) {
        Eigen::VectorXd yc = y;
        yc[k / 2] += (k % 2 ? -sigma : sigma);
        fc[static_cast<size_t>(k)] = f(yc, &rc[static_cast<size_t>(k)], false);
      });
      const auto best = std::min_element(fc.begin(), fc.end()) - fc.begin();
      if (fc[static_cast<size_t>(best)] < fy) {
        y[best / 2] += (best % 2 ? -sigma : sigma);
        fy = fc[static_cast<size_t>(best)];
        rho = rc[static_cast<size_t>(best)];
        return true;
      }
      sigma *= 0.5;
    }
    return false;
  };
  // BFGS with a backtracking (Armijo) line search, steps bounded to 0.5 in the scaled unknowns;
  // a compass round when it stalls, then BFGS afresh
  Eigen::MatrixXd Hinv = Eigen::MatrixXd::Identity(P, P);
  Eigen::VectorXd g = gradient(y, fy);
  for (int it = 0; it < s_.iterations; ++it) {
    Eigen::VectorXd dir = -Hinv * g;
    if (dir.dot(g) >= 0.0) {  // not a descent direction: restart from steepest descent
      Hinv.setIdentity();
      dir = -g;
    }
    double alpha = std::min(1.0, 0.5 / std::max(1e-12, dir.cwiseAbs().maxCoeff()));
    double f_new = kInf, rho_new = rho;
    Eigen::VectorXd y_new;
    for (int ls = 0; ls < 30; ++ls) {
      y_new = y + alpha * dir;
      f_new = f(y_new, &rho_new, true);
      if (f_new <= fy + 1e-4 * alpha * g.dot(dir)) break;
      alpha *= 0.5;
    }
    if (!(f_new < fy)) {  // no decrease along the search direction
      if (!compass()) break;
      Hinv.setIdentity();
      g = gradient(y, fy);
      if (progress) progress(it, fy, rho);
      continue;
    }
    const Eigen::VectorXd g_new = gradient(y_new, f_new);
    const Eigen::VectorXd s = y_new - y, q = g_new - g;
    const double sq = s.dot(q);
    if (sq > 1e-12 * s.norm() * q.norm()) {
      const Eigen::VectorXd Hq = Hinv * q;
      Hinv += ((sq + q.dot(Hq)) / (sq * sq)) * (s * s.transpose()) -
              (Hq * s.transpose() + s * Hq.transpose()) / sq;
    }
    const double rel = (fy - f_new) / std::max(std::abs(fy), 1e-300);
    y = y_new;
    fy = f_new;
    g = g_new;
    rho = rho_new;
    if (progress) progress(it, fy, rho);
    if (rel < 1e-6) {
      if (!compass()) break;
      Hinv.setIdentity();
      g = gradient(y, fy);
    }
  }
  GainDesign out;
  unpack(y, out.A, out.B);
  out.gains = gains_of(out.A, out.B);
  out.figures = figures(out.A, out.B, true);
  out.evaluations = evaluations_;
  return out;
}

}  // namespace underact

namespace underact {

Record gain_figures_record(const GainFigures& f, const Model& m) {
  Record r;
  r.number("spectral_radius", f.spectral_radius);
  r.number("decay_rate", f.decay_rate);
  r.text("dominant_mode", f.dominant_mode);
  r.numbers("gain_margin", {f.gain_margin_low, f.gain_margin_high});
  r.integer("delay_margin", f.delay_margin);
  r.number("run_cost", f.run_cost);
  r.number("noise_cost", f.noise_cost);
  r.text("run_failure", f.run_failure);
  const std::vector<std::string> outputs = m.output_names();
  const auto& inputs = m.input_names();
  // the run figures exist where the runs ran (a gain whose loop fails at rest has none)
  auto per = [&](const char* name, const Eigen::VectorXd& v,
                 const std::vector<std::string>& names) {
    if (v.size() == static_cast<Eigen::Index>(names.size())) r.per_name(name, v, names);
  };
  per("output_error_peak", f.output_error_peak, outputs);
  if (f.input_min.size() == m.l()) {
    Record& range = r.nested("input_range");
    for (int k = 0; k < m.l(); ++k) range.numbers(inputs[k], {f.input_min[k], f.input_max[k]});
  }
  per("noisy_input_peak", f.noisy_input_peak, inputs);
  per("noisy_input_rms", f.noisy_input_rms, inputs);
  per("rest_input_noise_std", f.input_noise_std, inputs);
  return r;
}

}  // namespace underact
