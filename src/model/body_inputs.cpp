#include "underact/model/body_inputs.hpp"

namespace underact {
namespace {

// K(a, b) += c * dir_a . dir_b for the terms a of `rows` and b of `cols`: c A_rows^T A_cols.
void add_cross_gram(const PointMap& rows, const PointMap& cols, double c, MatOut K) {
  for (const auto& ta : rows.terms)
    for (const auto& tb : cols.terms) K(ta.index, tb.index) += c * ta.direction.dot(tb.direction);
}

}  // namespace

// ---- BodyForceInput --------------------------------------------------------------------------

BodyForceInput::BodyForceInput(std::string name, const PointMap& point, const PointMap& direction)
    : name_(std::move(name)), point_(point), direction_(direction) {}

void BodyForceInput::column(const VecIn& q, VecOut col) const {
  col.setZero();
  point_.add_transpose_times(direction_.position(q), col);
}

void BodyForceInput::add_column_times(const VecIn& q, double u, VecOut f) const {
  point_.add_transpose_times(u * direction_.position(q), f);
}

void BodyForceInput::add_dHu_dq(const VecIn&, double u, MatOut K) const {
  add_cross_gram(point_, direction_, u, K);
}

// ---- BodyTorqueInput -------------------------------------------------------------------------

BodyTorqueInput::BodyTorqueInput(std::string name, const PointMap& e1, const PointMap& e2)
    : name_(std::move(name)), e1_(e1), e2_(e2) {}

void BodyTorqueInput::column(const VecIn& q, VecOut col) const {
  col.setZero();
  add_column_times(q, 1.0, col);
}

void BodyTorqueInput::add_column_times(const VecIn& q, double u, VecOut f) const {
  e1_.add_transpose_times((0.5 * u) * e2_.position(q), f);
  e2_.add_transpose_times((-0.5 * u) * e1_.position(q), f);
}

void BodyTorqueInput::add_dHu_dq(const VecIn&, double u, MatOut K) const {
  add_cross_gram(e1_, e2_, 0.5 * u, K);
  add_cross_gram(e2_, e1_, -0.5 * u, K);
}

// ---- JointTorqueInput ------------------------------------------------------------------------

JointTorqueInput::JointTorqueInput(std::string name, const PointMap& link, const PointMap* reaction,
                                   const SpatialMatrix& cross, const SpatialMatrix& projector)
    : name_(std::move(name)), cross_(cross), projector_(projector) {
  links_.push_back({1.0, link});
  if (reaction) links_.push_back({-1.0, *reaction});
}

void JointTorqueInput::column(const VecIn& q, VecOut col) const {
  col.setZero();
  add_column_times(q, 1.0, col);
}

namespace {
// y = A x for the dim x dim matrix A, each entry summed from the first column on, as Eigen's
// coefficient-based product of these small matrices sums it
void small_product(const SpatialMatrix& A, const SpatialVector& x, double* y) {
  const Eigen::Index dim = x.size();
  for (Eigen::Index i = 0; i < dim; ++i) {
    double v = A(i, 0) * x[0];
    for (Eigen::Index k = 1; k < dim; ++k) v += A(i, k) * x[k];
    y[i] = v;
  }
}
}  // namespace

void JointTorqueInput::add_column_times(const VecIn& q, double u, VecOut f) const {
  // g = K d / (d^T P d) by plain loops over the dimension (the step's residual calls this for
  // every joint torque): the values of the matrix expressions to the bit
  for (const auto& link : links_) {
    const SpatialVector d = link.d.position(q);
    const Eigen::Index dim = d.size();
    double Pd[3], Kd[3];
    small_product(projector_, d, Pd);
    small_product(cross_, d, Kd);
    double s = d[0] * Pd[0];
    for (Eigen::Index k = 1; k < dim; ++k) s += d[k] * Pd[k];
    const double c = link.sign * u / s;
    SpatialVector g(dim);
    for (Eigen::Index k = 0; k < dim; ++k) g[k] = c * Kd[k];
    link.d.add_transpose_times(g, f);
  }
}

// d g / d d = K / s - 2 (K d)(P d)^T / s^2 for g = K d / s, s = d^T P d (P symmetric, P^2 = P),
// so d(A^T g(A q) u)/dq = u A^T (dg/dd) A.
void JointTorqueInput::add_dHu_dq(const VecIn& q, double u, MatOut K) const {
  for (const auto& link : links_) {
    const SpatialVector d = link.d.position(q);
    const SpatialVector Pd = projector_ * d;
    const double s = d.dot(Pd);
    const SpatialVector Kd = cross_ * d;
    const double c = link.sign * u;
    for (const auto& ta : link.d.terms) {
      const SpatialVector row = cross_.transpose() * ta.direction;  // K^T dir_a
      const double a_Kd = ta.direction.dot(Kd);
      for (const auto& tb : link.d.terms)
        K(ta.index, tb.index) +=
            c * (row.dot(tb.direction) / s - 2.0 * a_Kd * Pd.dot(tb.direction) / (s * s));
    }
  }
}

// ---- LinkForceInput --------------------------------------------------------------------------

// The force u pushes p_j away from p_i: the generalized force u (dL/dq)^T, a cable's with the
// opposite sign.
LinkForceInput::LinkForceInput(std::string name, const PointMap& pi, const PointMap& pj)
    : name_(std::move(name)), line_(pi, pj) {}

void LinkForceInput::column(const VecIn& q, VecOut col) const {
  col.setZero();
  line_.add_direction(q, 1.0, col);
}

void LinkForceInput::add_column_times(const VecIn& q, double u, VecOut f) const {
  line_.add_along(q, u, f);
}

void LinkForceInput::add_dHu_dq(const VecIn& q, double u, MatOut K) const {
  line_.add_hessian(q, u, K);
}

}  // namespace underact
