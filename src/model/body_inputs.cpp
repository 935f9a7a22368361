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
  // the expressions' operations on plain arrays
  const Eigen::Index dim = e1_.offset.size();
  double a[3], b[3];
  e2_.position(q.data(), a);
  e1_.position(q.data(), b);
  for (Eigen::Index k = 0; k < dim; ++k) {
    a[k] *= 0.5 * u;
    b[k] *= -0.5 * u;
  }
  e1_.add_transpose_times(a, f.data());
  e2_.add_transpose_times(b, f.data());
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
// y = A x for the D x D matrix A, each entry summed from the first column on, as Eigen's
// coefficient-based product of these small matrices sums it
template <int D>
void small_product(const SpatialMatrix& A, const double* x, double* y) {
  const double* a = A.data();  // column-major
  const Eigen::Index ld = A.rows();
  for (int i = 0; i < D; ++i) {
    double v = a[i] * x[0];
    for (int k = 1; k < D; ++k) v += a[i + k * ld] * x[k];
    y[i] = v;
  }
}

// g = c K d / (d^T P d) for one link, the dimension D fixed so that the loops unroll
template <int D>
void add_joint_torque(const PointMap& link, const SpatialMatrix& cross,
                      const SpatialMatrix& projector, double c, const double* q, double* f) {
  double d[3], Pd[3], Kd[3], g[3];
  link.position(q, d);
  small_product<D>(projector, d, Pd);
  small_product<D>(cross, d, Kd);
  double s = d[0] * Pd[0];
  for (int k = 1; k < D; ++k) s += d[k] * Pd[k];
  const double cs = c / s;
  for (int k = 0; k < D; ++k) g[k] = cs * Kd[k];
  link.add_transpose_times(g, f);
}
}  // namespace

void JointTorqueInput::add_column_times(const VecIn& q, double u, VecOut f) const {
  // by plain loops over the dimension (the step's residual calls this for every joint
  // torque): the values of the matrix expressions to the bit
  for (const auto& link : links_) {
    const double c = link.sign * u;
    if (link.d.offset.size() == 3)  // models are planar or spatial (the builder checks)
      add_joint_torque<3>(link.d, cross_, projector_, c, q.data(), f.data());
    else
      add_joint_torque<2>(link.d, cross_, projector_, c, q.data(), f.data());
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
