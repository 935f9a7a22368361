# Two carts and a spring, the force on the first, the output a point beyond the second cart:
# y = 2 x2 - x1 (docs/closed_forms.md, "Two masses with a non-minimum-phase output"). Holding y
# leaves the second cart the internal dynamics x2'' = (k/m2) (x2 - y + L0): a saddle with the
# eigenvalues +-sqrt(k/m2) = +-10 1/s, so the causal inverse diverges. Its bounded inverse is
# the convolution x2 = (w/2) int exp(-w |t - s|) (y(s) - L0) ds, derived in closed form and
# compared at 10, 5, 2 and 1 ms (tests/test_bounded_inverse.cpp):
#   underact check examples/two_mass_nonminimum_phase.yaml     # non-minimum phase, +-10 1/s
#   underact inverse examples/two_mass_nonminimum_phase.yaml -o out/two_mass
name: two_mass_nonminimum_phase
dimension: 2
parameters:
  m1: 1.0         # kg
  m2: 1.0         # kg
  k: 100.0        # N/m
  L0: 0.5         # m, the spring's rest length
elements:
  - {kind: carriage, name: M1, coordinate: x1, mass: m1, origin: [0, 0], direction: [1, 0]}
  - {kind: carriage, name: M2, coordinate: x2, mass: m2, origin: [0, 0], direction: [1, 0]}
  - {kind: spring, name: k12, points: [M1, M2], stiffness: k, rest_length: L0}
  - {kind: force, name: F, coordinate: x1}          # N, the only input
outputs:
  y: 2 * x2 - x1  # m: a point as far beyond the second cart as the first is behind it
initial:
  positions: {x1: 0, x2: 0.5}
task:
  outputs:
    y: {kind: rest_to_rest, t0: 1.0, t1: 2.0, from: 1.0, to: 1.5, shape: c6}   # m
controller:
  formulation: full
  dt: 0.01
  gains: lqr
plant:
  integrator: rk4
  substeps: 10
run:
  t_end: 3
