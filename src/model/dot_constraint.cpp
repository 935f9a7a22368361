// phi = a(q) . b(q) - c for affine vectors a, b (docs/model.md, "Joints and constraints").
#include "underact/model/dot_constraint.hpp"

namespace underact {
namespace {

double dot3(const double* x, const double* y) {
  return x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
}

// x = the map at q, or its linear part times v (3 components, zero beyond the map's dimension)
void value(const PointMap& m, const VecIn& q, double* x) {
  x[0] = x[1] = x[2] = 0.0;
  m.position(q.data(), x);
}
void rate(const PointMap& m, const VecIn& v, double* x) {
  x[0] = x[1] = x[2] = 0.0;
  for (const PointTerm& t : m.terms)
    for (Eigen::Index k = 0; k < t.direction.size(); ++k) x[k] += t.direction[k] * v[t.index];
}
double along(const SpatialVector& dir, const double* x) {
  double s = 0.0;
  for (Eigen::Index k = 0; k < dir.size(); ++k) s += dir[k] * x[k];
  return s;
}

}  // namespace

DotConstraint::DotConstraint(std::string name, std::vector<DotRow> rows)
    : name_(std::move(name)), rows_(std::move(rows)) {
  dim_ = rows_.empty() ? 0 : static_cast<int>(rows_.front().a.offset.size());
}

void DotConstraint::phi(const VecIn& q, double, VecOut out) const {
  for (size_t r = 0; r < rows_.size(); ++r) {
    double a[3], b[3];
    value(rows_[r].a, q, a);
    value(rows_[r].b, q, b);
    out[static_cast<Eigen::Index>(r)] = dot3(a, b) - rows_[r].value;
  }
}

void DotConstraint::add_jacobian(const VecIn& q, double, MatOut J) const {
  for (size_t r = 0; r < rows_.size(); ++r) {
    const DotRow& row = rows_[r];
    double a[3], b[3];
    value(row.a, q, a);
    value(row.b, q, b);
    const auto i = static_cast<Eigen::Index>(r);
    for (const PointTerm& t : row.a.terms) J(i, t.index) += along(t.direction, b);
    for (const PointTerm& t : row.b.terms) J(i, t.index) += along(t.direction, a);
  }
}

void DotConstraint::add_jacobian_transpose_times(const VecIn& q, double, const VecIn& lambda,
                                                 VecOut f) const {
  for (size_t r = 0; r < rows_.size(); ++r) {
    const DotRow& row = rows_[r];
    double a[3], b[3];
    value(row.a, q, a);
    value(row.b, q, b);
    const double l = lambda[static_cast<Eigen::Index>(r)];
    for (const PointTerm& t : row.a.terms) f[t.index] += l * along(t.direction, b);
    for (const PointTerm& t : row.b.terms) f[t.index] += l * along(t.direction, a);
  }
}

void DotConstraint::jacobian_times(const VecIn& q, double, const VecIn& v, VecOut out) const {
  for (size_t r = 0; r < rows_.size(); ++r) {
    double a[3], b[3], va[3], vb[3];
    value(rows_[r].a, q, a);
    value(rows_[r].b, q, b);
    rate(rows_[r].a, v, va);
    rate(rows_[r].b, v, vb);
    out[static_cast<Eigen::Index>(r)] = dot3(va, b) + dot3(a, vb);
  }
}

void DotConstraint::gamma(const VecIn&, const VecIn& v, double, VecOut out) const {
  for (size_t r = 0; r < rows_.size(); ++r) {
    double va[3], vb[3];
    rate(rows_[r].a, v, va);
    rate(rows_[r].b, v, vb);
    out[static_cast<Eigen::Index>(r)] = 2.0 * dot3(va, vb);
  }
}

bool DotConstraint::add_rate_derivatives(const VecIn&, double, const VecIn& v, const VecIn& a,
                                         MatOut Vq, MatOut Aq, MatOut Gv) const {
  // d/dq [(B v) . a(q) + (A v) . b(q)] = (B v)^T A + (A v)^T B, and gamma = 2 (A v) . (B v)
  for (size_t r = 0; r < rows_.size(); ++r) {
    const DotRow& row = rows_[r];
    const auto i = static_cast<Eigen::Index>(r);
    double va[3], vb[3], aa[3], ab[3];
    rate(row.a, v, va);
    rate(row.b, v, vb);
    rate(row.a, a, aa);
    rate(row.b, a, ab);
    for (const PointTerm& t : row.a.terms) {
      const double x = along(t.direction, vb);
      Vq(i, t.index) += x;
      Gv(i, t.index) += 2.0 * x;
      Aq(i, t.index) += along(t.direction, ab);
    }
    for (const PointTerm& t : row.b.terms) {
      const double x = along(t.direction, va);
      Vq(i, t.index) += x;
      Gv(i, t.index) += 2.0 * x;
      Aq(i, t.index) += along(t.direction, aa);
    }
  }
  return true;
}

void DotConstraint::add_dPhiT_lambda_dq(const VecIn&, double, const VecIn& lambda, MatOut K) const {
  for (size_t r = 0; r < rows_.size(); ++r) {
    const DotRow& row = rows_[r];
    const double l = lambda[static_cast<Eigen::Index>(r)];
    if (l == 0.0) continue;
    for (const PointTerm& ta : row.a.terms)
      for (const PointTerm& tb : row.b.terms) {
        const double x = l * ta.direction.dot(tb.direction);
        K(ta.index, tb.index) += x;
        K(tb.index, ta.index) += x;
      }
  }
}

}  // namespace underact
