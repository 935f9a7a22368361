#include "underact/model/model.hpp"

#include "underact/core/status.hpp"

namespace underact {

Model::Model() = default;
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;
Model::~Model() = default;

int Model::coordinate_index(const std::string& name) const {
  for (int i = 0; i < n(); ++i)
    if (coordinates_[i] == name) return i;
  return -1;
}

std::vector<std::string> Model::output_names() const {
  std::vector<std::string> v;
  for (const auto& o : outputs_) v.push_back(o.name);
  return v;
}

int Model::input_index(const std::string& name) const {
  for (int i = 0; i < l(); ++i)
    if (input_names_[i] == name) return i;
  return -1;
}

const PointMap* Model::point(const std::string& name) const {
  for (const auto& p : points_)
    if (p.name == name) return &p;
  return nullptr;
}

double Model::energy(const VecIn& q, const VecIn& v) const {
  double e = 0.5 * v.dot(M_ * v) - Qg_.dot(q);
  for (const auto& f : forces_) e += f->potential(q);
  return e;
}

double Model::nonconservative_power(const VecIn& q, const VecIn& v) const {
  double p = 0.0;
  for (const auto& f : forces_) p += f->nonconservative_power(q, v);
  return p;
}

std::vector<std::string> Model::force_names() const {
  std::vector<std::string> v;
  for (const auto& f : forces_) v.push_back(f->name());
  return v;
}

bool Model::has_velocity_forces() const {
  for (const auto& f : forces_)
    if (f->velocity_dependent()) return true;
  return false;
}

void Model::add_passive_force_pattern(const VecIn& q, MatOut Kq, MatOut Kv) const {
  for (const auto& e : forces_) e->add_pattern(q, Kq, Kv);
}

void Model::passive_forces(const VecIn& q, const VecIn& v, VecOut out) const {
  out.setZero();
  add_passive_forces(q, v, out);
}

void Model::add_passive_forces(const VecIn& q, const VecIn& v, VecOut f) const {
  for (const auto& e : forces_) e->add_force(q, v, f);
}

void Model::passive_force_derivatives(const VecIn& q, const VecIn& v, MatOut Kq, MatOut Kv) const {
  Kq.setZero();
  Kv.setZero();
  for (const auto& e : forces_) e->add_derivatives(q, v, Kq, Kv);
}

void Model::phi(const VecIn& q, double t, VecOut out) const {
  for (size_t e = 0; e < constraints_.size(); ++e)
    constraints_[e]->phi(q, t, out.segment(constraint_rows_[e], constraints_[e]->rows()));
}

void Model::constraint_jacobian(const VecIn& q, double t, MatOut out) const {
  out.setZero();
  for (size_t e = 0; e < constraints_.size(); ++e)
    constraints_[e]->add_jacobian(q, t,
                                  out.middleRows(constraint_rows_[e], constraints_[e]->rows()));
}

void Model::constraint_jacobian_times(const VecIn& q, double t, const VecIn& v, VecOut out) const {
  for (size_t e = 0; e < constraints_.size(); ++e)
    constraints_[e]->jacobian_times(q, t, v,
                                    out.segment(constraint_rows_[e], constraints_[e]->rows()));
}

void Model::constraint_residual_terms(const VecIn& q, double t, const VecIn& v, const VecIn& a,
                                      const VecIn& lambda, VecOut phi_out, VecOut jv, VecOut ja,
                                      VecOut gamma_out, VecOut f) const {
  f.setZero();
  for (size_t e = 0; e < constraints_.size(); ++e) {
    const int r = constraint_rows_[e];
    const ConstraintTerms rows{phi_out.data() + r, jv.data() + r, ja.data() + r,
                               gamma_out.data() + r};
    constraints_[e]->residual_terms(q, t, v, a, lambda.data() + r, rows, f);
  }
}

void Model::constraint_forces(const VecIn& q, double t, const VecIn& lambda, VecOut out) const {
  out.setZero();
  for (size_t e = 0; e < constraints_.size(); ++e)
    constraints_[e]->add_jacobian_transpose_times(
        q, t, lambda.segment(constraint_rows_[e], constraints_[e]->rows()), out);
}

void Model::phi_t(const VecIn& q, double t, VecOut out) const {
  // zero but for the rheonomic elements (the element's own phi_t would write the zeros)
  out.setZero();
  for (size_t e = 0; e < constraints_.size(); ++e)
    if (constraints_[e]->rheonomic())
      constraints_[e]->phi_t(q, t, out.segment(constraint_rows_[e], constraints_[e]->rows()));
}

void Model::gamma(const VecIn& q, const VecIn& v, double t, VecOut out) const {
  for (size_t e = 0; e < constraints_.size(); ++e)
    constraints_[e]->gamma(q, v, t, out.segment(constraint_rows_[e], constraints_[e]->rows()));
}

void Model::dPhiT_lambda_dq(const VecIn& q, double t, const VecIn& lambda, MatOut out) const {
  out.setZero();
  for (size_t e = 0; e < constraints_.size(); ++e)
    constraints_[e]->add_dPhiT_lambda_dq(
        q, t, lambda.segment(constraint_rows_[e], constraints_[e]->rows()), out);
}

void Model::input_matrix(const VecIn& q, MatOut out) const {
  for (int k = 0; k < l(); ++k) inputs_[k]->column(q, out.col(k));
}

void Model::input_forces(const VecIn& q, const VecIn& u, VecOut out) const {
  out.setZero();
  for (int k = 0; k < l(); ++k) inputs_[k]->add_column_times(q, u[k], out);
}

void Model::dHu_dq(const VecIn& q, const VecIn& u, MatOut out) const {
  out.setZero();
  for (int k = 0; k < l(); ++k) inputs_[k]->add_dHu_dq(q, u[k], out);
}

int Model::slack_input(const VecIn& u) const {
  for (int k = 0; k < l(); ++k)
    if (inputs_[k]->tension_only() && !(u[k] > 0.0)) return k;
  return -1;
}

void Model::output_values(const VecIn& q, VecOut out) const {
  out.noalias() = A_h_ * q;  // product alone: "A q + b" in one expression needs a temporary
  out += b_h_;
}

}  // namespace underact
