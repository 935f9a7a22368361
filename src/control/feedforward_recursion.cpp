#include "underact/control/feedforward_recursion.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "underact/control/sampled_loop.hpp"
#include "underact/control/stability.hpp"
#include "underact/core/error.hpp"

namespace underact {

const RecursionPoint* FeedforwardRecursion::worst() const {
  const RecursionPoint* w = nullptr;
  for (const RecursionPoint& p : points)
    if (!w || !(p.radius <= w->radius)) w = &p;
  return w;
}

double FeedforwardRecursion::amplification() const {
  double log_gain = 0.0;
  for (const RecursionPoint& p : points) {
    if (!(p.radius == p.radius)) return INFINITY;
    if (p.radius > 1.0) log_gain += every * std::log(p.radius);
  }
  return std::exp(log_gain);
}

namespace {

// The coordinates of the memory's position entries: all n (full formulation) or the
// uncontrolled ones (partitioned), in the order of a memory block's first half.
std::vector<std::string> memory_coordinates(const InverseDynamicsSolver& c) {
  const Model& model = c.model();
  const int half = c.memory_block() / 2;
  if (half == model.n()) return model.coordinate_names();
  std::vector<std::string> names;
  for (int i : c.task().uncontrolled(model.n())) names.push_back(model.coordinate_names()[i]);
  return names;
}

}  // namespace

FeedforwardRecursion analyse_feedforward_recursion(InverseDynamicsSolver& ff, double t0,
                                                   double t_end, int every,
                                                   const std::function<void(double)>& progress) {
  if (every < 1) throw Error("must be at least 1", "every");
  FeedforwardRecursion out;
  out.every = every;
  ff.initialise(t0);
  const std::vector<std::string> names = memory_coordinates(ff);
  for (const int i : ff.prescribed())
    out.prescribed.push_back(ff.model().coordinate_names()[static_cast<size_t>(i)]);
  const long steps = std::lround((t_end - t0) / ff.dt());
  Eigen::MatrixXd Cq, Cv, Cm;
  for (long k = 0; k < steps; ++k) {
    const Eigen::VectorXd q = ff.q_desired(), v = ff.v_desired();
    if (const Status s = ff.step(q, v); s != Status::Ok) {
      out.status = s;
      out.reason = describe_failure(ff, s);
      break;
    }
    if (k % every != 0) continue;
    controller_linearisation(ff, Cq, Cv, Cm);
    const int mem = static_cast<int>(Cm.cols());
    if (mem == 0) continue;
    Eigen::EigenSolver<Eigen::MatrixXd> es(Cm.bottomRows(mem));
    Eigen::Index dom = 0;
    es.eigenvalues().cwiseAbs().maxCoeff(&dom);
    RecursionPoint p;
    p.t = ff.t();
    p.radius = std::abs(es.eigenvalues()[dom]);
    // the dominant mode's positions in the newest memory block
    const Eigen::VectorXcd shape =
        es.eigenvectors().col(dom).head(static_cast<Eigen::Index>(names.size()));
    p.mode = describe_mode(mode_components(shape, names));
    p.split_condition = ff.split_condition();
    out.points.push_back(p);
    if (progress) progress(p.t);
  }
  return out;
}

}  // namespace underact
