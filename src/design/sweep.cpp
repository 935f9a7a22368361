#include "underact/design/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <sstream>

#include "underact/control/actuator_limits.hpp"
#include "underact/core/error.hpp"
#include "underact/core/parallel.hpp"
#include "underact/core/window_peak.hpp"

namespace underact {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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

int SweepSettings::corner_runs() const {
  long count = static_cast<long>(delays.size());
  for (size_t k = 0; k < parameters.size() && count <= 1000000; ++k) count *= 3;
  return static_cast<int>(std::min(count, 1000001L));
}

void SweepSettings::validate() const {
  if (runs < 1 || runs > 1000000) throw Error("must be in [1, 1000000]", "runs");
  if (corners && runs != corner_runs())
    throw Error("with corners the runs are every corner with every delay (" +
                    std::to_string(corner_runs()) + ")",
                "runs");
  for (const auto& [name, w] : parameters)
    if (!(w >= 0.0 && w < 1.0))
      throw Error("a relative error must be in [0, 1) (the plant's value stays positive)",
                  "parameters." + name);
  if (!(position_noise >= 0.0) || !std::isfinite(position_noise))
    throw Error("a standard deviation must be finite and not negative", "position_noise");
  if (!(velocity_noise >= 0.0) || !std::isfinite(velocity_noise))
    throw Error("a standard deviation must be finite and not negative", "velocity_noise");
  if (delays.empty()) throw Error("needs at least one delay", "delays");
  for (int d : delays)
    if (d < 0 || d > 1) throw Error("each delay must be 0 or 1", "delays");
  if (!(settle_time >= 0.0) || !std::isfinite(settle_time))
    throw Error("must be finite and not negative", "settle_time");
  if (threads < 0 || threads > 1024) throw Error("must be in [0, 1024]", "threads");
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
  if (s.corners) {
    const size_t D = s.delays.size();
    for (size_t i = 0; i < out.size(); ++i) {
      SweepSample& x = out[i];
      size_t plant = i / D;
      for (const auto& p : s.parameters) {
        x.factors.push_back(1.0 + p.second * (static_cast<double>(plant % 3) - 1.0));
        plant /= 3;
      }
      x.noise_seed = seed(rng);
      x.delay = s.delays[i % D];
    }
    return out;
  }
  for (SweepSample& x : out) {
    for (const auto& p : s.parameters) x.factors.push_back(1.0 + p.second * unit(rng));
    x.noise_seed = seed(rng);
    x.delay = s.delays[pick(rng)];
  }
  return out;
}

Sweep::Sweep(const ClosedLoopProblem& problem, ParametricModel plants,
             const SweepSettings& settings)
    : p_(problem), plants_(std::move(plants)), s_(settings) {
  s_.validate();
  for (const auto& [name, w] : s_.parameters) plants_.nominal(name);  // a parameter of the plant
}

std::shared_ptr<const Model> Sweep::plant_of(const SweepSample& x) const {
  if (s_.parameters.empty()) return p_.plant_model;
  std::vector<std::pair<std::string, double>> f;
  for (size_t i = 0; i < s_.parameters.size(); ++i)
    f.emplace_back(s_.parameters[i].first, x.factors[i]);
  return std::make_shared<Model>(plants_.scaled(f));
}

SweepRun Sweep::one(const Gains& gains, const SweepSample& x) const {
  SweepRun r;
  const std::shared_ptr<const Model> model = plant_of(x);
  auto c = p_.make_controller(p_.task, gains);
  const std::unique_ptr<Plant> plant = p_.make_plant(*model);
  const double t0 = p_.t_start;
  start_closed_loop(*c, *plant, t0, p_.initial_offset);
  ClosedLoopSettings L = p_.loop;
  L.position_noise = s_.position_noise;
  L.velocity_noise = s_.velocity_noise;
  L.seed = x.noise_seed;
  L.delay_samples = x.delay;
  const int no = model->output_count(), l = model->l();
  WindowPeak settled(no);  // the error after the settling time (absent if the run ends first)
  r.input_peak = Eigen::VectorXd::Zero(l);
  r.tension_min = kInf;
  std::vector<int> tension;
  for (int k = 0; k < l; ++k)
    if (model->inputs()[k]->tension_only()) tension.push_back(k);
  InputLimitMonitor limits(p_.input_limits);
  const ClosedLoopOutcome out =
      run_closed_loop(*c, *plant, p_.task, p_.dt, L, [&](const ClosedLoopSample& s) {
        if (s.t >= t0 + s_.settle_time - 1e-9) settled.observe(s.h - s.p);
        r.input_peak = r.input_peak.cwiseMax(s.u.cwiseAbs());
        for (int k : tension) r.tension_min = std::min(r.tension_min, s.u[k]);
        limits.observe(s.t, s.u);
      });
  for (const InputLimitReport& b : limits.reports()) {
    r.limit_steps_over += b.steps_over;
    if (!(b.least_margin >= r.limit_least_margin)) r.limit_least_margin = b.least_margin;
  }
  r.output_error_peak = settled.value();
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
  for (const SweepRun& r : runs) st.outside_limits += r.limit_steps_over > 0;
  if (ok.empty()) return st;
  auto quantiles = [&](auto get) {  // over the runs where the figure is defined, else absent
    std::vector<double> v;
    for (const SweepRun* r : ok)
      if (const double x = get(*r); !std::isnan(x)) v.push_back(x);
    if (v.empty()) return SweepStatistics::Quantiles{kNaN, kNaN, kNaN};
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

std::vector<std::string> sweep_table_columns(const SweepSettings& settings, const Model& m) {
  std::vector<std::string> h{"run"};
  for (const auto& p : settings.parameters) h.push_back("factor:" + p.first);
  h.insert(h.end(), {"noise_seed", "delay_samples", "ok", "t"});
  for (const auto& name : m.output_names()) h.push_back("error_peak:" + name);
  for (const auto& u : m.input_names()) h.push_back("input_peak:" + u);
  h.insert(h.end(), {"tension_min", "limit_steps_over", "limit_least_margin"});
  return h;
}

void sweep_table(const SweepSettings& settings, const std::vector<SweepSample>& samples,
                 const std::vector<SweepRun>& runs, const Model& m, RowSink& rows) {
  rows.begin(sweep_table_columns(settings, m));
  std::vector<double> row;
  for (size_t i = 0; i < runs.size(); ++i) {
    const SweepRun& r = runs[i];
    row.assign(1, double(i));
    for (double f : samples[i].factors) row.push_back(f);
    row.insert(row.end(), {double(samples[i].noise_seed), double(samples[i].delay),
                           r.status == Status::Ok ? 1.0 : 0.0, r.t});
    // a run that threw before its first step has no figures: NaN in their columns
    auto figures = [&](const Eigen::VectorXd& v, int count) {
      for (Eigen::Index k = 0; k < count; ++k) row.push_back(k < v.size() ? v[k] : std::nan(""));
    };
    figures(r.output_error_peak, m.output_count());
    figures(r.input_peak, m.l());
    row.push_back(std::isfinite(r.tension_min) ? r.tension_min : std::nan(""));
    row.insert(row.end(), {double(r.limit_steps_over), r.limit_least_margin});
    rows.row(row, r.status);
  }
}

Record sweep_record(const SweepStatistics& st, const std::vector<SweepRun>& runs, const Model& m) {
  Record x;
  x.integer("succeeded", st.succeeded);
  x.number("success_rate", double(st.succeeded) / st.runs);
  auto quantiles = [](Record& r, const SweepStatistics::Quantiles& q, const char* a,
                      const char* b) {
    r.number("median", q.median).number(a, q.p95).number(b, q.max);
  };
  const std::vector<std::string> outs = m.output_names();
  for (size_t k = 0; k < st.output_error_peak.size(); ++k)
    quantiles(x.nested("output_error_peak").nested(outs[k]), st.output_error_peak[k], "p95", "max");
  for (size_t k = 0; k < st.input_peak.size(); ++k)
    quantiles(x.nested("input_peak").nested(m.input_names()[k]), st.input_peak[k], "p95", "max");
  if (st.succeeded) quantiles(x.nested("tension_min"), st.tension_min, "p5", "min");
  Record& failures = x.nested("failures");
  std::map<std::string, long> count;
  for (const auto& r : runs)
    if (r.status != Status::Ok) ++count[name_of(r.status)];
  for (const auto& [name, c] : count) failures.integer(name, c);
  if (std::any_of(runs.begin(), runs.end(),
                  [](const SweepRun& r) { return !std::isnan(r.limit_least_margin); }))
    x.integer("runs_outside_limits", st.outside_limits);
  return x;
}

}  // namespace underact
