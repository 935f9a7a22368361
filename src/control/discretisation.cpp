#include "underact/control/discretisation.hpp"

namespace underact {

Discretisation Discretisation::of(DiscretisationKind kind) {
  // BDF-k: sum_{j=1..k} (1/j) nabla^j x_{n+1} = h x'_{n+1}, divided by its leading coefficient
  // alpha_0 = sum 1/j: beta = 1/alpha_0 (Hairer & Wanner, Solving ODEs II, Section III.1).
  Discretisation d;
  d.kind = kind;
  switch (kind) {
    case DiscretisationKind::BackwardEuler:
      d.steps = 1;
      d.beta = 1.0;
      d.a = {1.0, 0.0, 0.0};
      break;
    case DiscretisationKind::Bdf2:  // (3/2) x+ - 2 x0 + (1/2) x-1 = h x'+
      d.steps = 2;
      d.beta = 2.0 / 3.0;
      d.a = {4.0 / 3.0, -1.0 / 3.0, 0.0};
      break;
    case DiscretisationKind::Bdf3:  // (11/6) x+ - 3 x0 + (3/2) x-1 - (1/3) x-2 = h x'+
      d.steps = 3;
      d.beta = 6.0 / 11.0;
      d.a = {18.0 / 11.0, -9.0 / 11.0, 2.0 / 11.0};
      break;
  }
  return d;
}

void Discretisation::history(const VecIn& memory, int block, int offset, VecOut out) const {
  // Backward Euler: out = 1.0 * the newest block, exactly the previous value.
  out = a[0] * memory.segment(offset, out.size());
  for (int j = 1; j < steps; ++j) out += a[j] * memory.segment(j * block + offset, out.size());
}

void Discretisation::push(VecOut memory, const VecIn& newest) const {
  const Eigen::Index block = newest.size();
  for (int j = steps - 1; j > 0; --j)
    memory.segment(j * block, block) = memory.segment((j - 1) * block, block);
  memory.head(block) = newest;
}

void Discretisation::start(const std::vector<Eigen::VectorXd>& Q, int centre, double h,
                           VecOut memory) const {
  const Eigen::Index half = memory.size() / (2 * steps), block = 2 * half;
  for (int i = 0; i < steps; ++i) {
    const Eigen::VectorXd& x = Q[centre - i];
    Eigen::VectorXd v = x;
    for (int j = 1; j <= steps; ++j) v -= a[j - 1] * Q[centre - i - j];
    memory.segment(i * block, half) = x;
    memory.segment(i * block + half, half) = v / (beta * h);
  }
}

}  // namespace underact
