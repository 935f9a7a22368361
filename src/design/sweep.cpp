#include "underact/design/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <random>
#include <sstream>

#include "underact/core/error.hpp"
#include "underact/core/parallel.hpp"

namespace underact {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The q-quantile of v (0 <= q <= 1) by linear interpolation between order statistics.
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(at));
  const size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (at - static_cast<double>(i)) * (v[j] - v[i]);
}

}  // namespace

void SweepSettings::validate() const {
  if (runs < 1 || runs > 1000000) throw Error("must be in [1, 1000000]", "sweep.runs");
  for (const auto& [name, w] : parameters)
    if (!(w >= 0.0 && w < 1.0))
      throw Error("a relative error must be in [0, 1) (the plant's value stays positive)",
                  "sweep.parameters." + name);
  if (!(position_noise >= 0.0) || !(velocity_noise >= 0.0) || !std::isfinite(position_noise) ||
      !std::isfinite(velocity_noise))
    throw Error("a standard deviation must be finite and not negative", "sweep.noise");
  if (delays.empty()) throw Error("needs at least one delay", "sweep.delay_samples");
  for (int d : delays)
    if (d < 0 || d > 1) throw Error("each delay must be 0 or 1", "sweep.delay_samples");
  if (!(settle_time >= 0.0) || !std::isfinite(settle_time))
    throw Error("must be finite and not negative", "sweep.settle_time");
  if (threads < 0 || threads > 1024) throw Error("must be in [0, 1024]", "sweep.threads");
}

std::string describe_parameter_errors(const SweepSettings& s) {
  std::string t;
  for (const auto& [name, w] : s.parameters) {
    std::ostringstream o;
    o.precision(3);
    o << 100.0 * w;
    t += (t.empty() ? "" : ", ") + name + " +-" + o.str() + " %";
  }
  return t.empty() ? "none" : t;
}

std::vector<SweepSample> sample_sweep(const SweepSettings& s) {
  s.validate();
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<size_t> pick(0, s.delays.size() - 1);
  std::uniform_int_distribution<unsigned> seed(1, 0x7fffffffu);
  std::vector<SweepSample> out(static_cast<size_t>(s.runs));
  for (SweepSample& x : out) {
    for (const auto& p : s.parameters) x.factors.push_back(1.0 + p.second * unit(rng));
    x.noise_seed = seed(rng);
    x.delay = s.delays[pick(rng)];
  }
  return out;
}

Sweep::Sweep(PlantFactory plant_of, ControllerFactory make_controller,
             const SimulatorSettings& plant, const Task& task, double dt, double t0,
             const ClosedLoopSettings& run, const VecIn& initial_offset,
             const SweepSettings& settings)
    : plant_of_(std::move(plant_of)),
      make_(std::move(make_controller)),
      plant_(plant),
      task_(task),
      dt_(dt),
      t0_(t0),
      run_(run),
      offset_(initial_offset),
      s_(settings) {
  s_.validate();
}

SweepRun Sweep::one(const Gains& gains, const SweepSample& x) const {
  SweepRun r;
  const std::shared_ptr<const Model> model = plant_of_(x.factors);
  auto c = make_(task_, gains);
  Simulator plant(*model, plant_);
  start_closed_loop(*c, plant, t0_, offset_);
  ClosedLoopSettings L = run_;
  L.position_noise = s_.position_noise;
  L.velocity_noise = s_.velocity_noise;
  L.seed = x.noise_seed;
  L.delay_samples = x.delay;
  const int no = model->output_count(), l = model->l();
  r.output_error_peak = Eigen::VectorXd::Zero(no);
  r.input_peak = Eigen::VectorXd::Zero(l);
  r.tension_min = kInf;
  std::vector<int> tension;
  for (int k = 0; k < l; ++k)
    if (model->inputs()[k]->tension_only()) tension.push_back(k);
  const ClosedLoopOutcome out =
      run_closed_loop(*c, plant, task_, dt_, L, [&](const ClosedLoopSample& s) {
        if (s.t >= t0_ + s_.settle_time - 1e-9)
          r.output_error_peak = r.output_error_peak.cwiseMax((s.h - s.p).cwiseAbs());
        r.input_peak = r.input_peak.cwiseMax(s.u.cwiseAbs());
        for (int k : tension) r.tension_min = std::min(r.tension_min, s.u[k]);
      });
  r.status = out.status;
  r.t = out.t;
  r.reason = out.reason;
  return r;
}

std::vector<SweepRun> Sweep::run(const Gains& gains, const std::vector<SweepSample>& samples,
                                 const std::function<void(int)>& progress) const {
  std::vector<SweepRun> out(samples.size());
  std::mutex m;
  int done = 0;
  parallel_for(static_cast<int>(samples.size()), thread_count(s_.threads), [&](int i) {
    SweepRun r;
    try {
      r = one(gains, samples[static_cast<size_t>(i)]);
    } catch (const Error& e) {  // a step that throws (a plant that cannot be integrated)
      r.status = Status::Diverged;
      r.reason = e.what();
    }
    out[static_cast<size_t>(i)] = std::move(r);
    const std::lock_guard<std::mutex> lock(m);
    ++done;
    if (progress) progress(done);
  });
  return out;
}

SweepStatistics sweep_statistics(const std::vector<SweepRun>& runs) {
  SweepStatistics st;
  st.runs = static_cast<int>(runs.size());
  std::vector<const SweepRun*> ok;
  for (const SweepRun& r : runs)
    if (r.status == Status::Ok) ok.push_back(&r);
  st.succeeded = static_cast<int>(ok.size());
  if (ok.empty()) return st;
  auto quantiles = [&](auto get) {
    std::vector<double> v;
    for (const SweepRun* r : ok) v.push_back(get(*r));
    return SweepStatistics::Quantiles{quantile(v, 0.5), quantile(v, 0.95), quantile(v, 1.0)};
  };
  for (Eigen::Index k = 0; k < ok.front()->output_error_peak.size(); ++k)
    st.output_error_peak.push_back(
        quantiles([k](const SweepRun& r) { return r.output_error_peak[k]; }));
  for (Eigen::Index k = 0; k < ok.front()->input_peak.size(); ++k)
    st.input_peak.push_back(quantiles([k](const SweepRun& r) { return r.input_peak[k]; }));
  std::vector<double> t;
  for (const SweepRun* r : ok) t.push_back(r->tension_min);
  st.tension_min = {quantile(t, 0.5), quantile(t, 0.05), quantile(t, 0.0)};
  return st;
}

}  // namespace underact
