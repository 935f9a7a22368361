# The mass-spring chain, the classic benchmark of servo constraints (Seifried & Blajer 2013;
# Altmann & Betsch): three masses on a horizontal line joined by springs, one force on the
# first, the third's position prescribed. The output is flat: the force follows from the path's
# derivatives up to the sixth, F = 3 m x3'' + 4 m e x3'''' + m e^2 x3^(6), e = m / k
# (docs/closed_forms.md, "The mass-spring chain"); tests/test_benchmarks.cpp compares the
# feedforward with it.
#   q = [x1, x2, x3] (m), u = [F] (N), outputs [x3]
name: mass_spring_chain
dimension: 2
parameters:
  m: 1.0          # kg, each mass
  k: 100.0        # N/m, each spring
  L0: 0.5         # m, the springs' rest length
elements:
  - {kind: carriage, name: M1, coordinate: x1, mass: m, origin: [0, 0], direction: [1, 0]}
  - {kind: carriage, name: M2, coordinate: x2, mass: m, origin: [0, 0], direction: [1, 0]}
  - {kind: carriage, name: M3, coordinate: x3, mass: m, origin: [0, 0], direction: [1, 0]}
  - {kind: spring, name: k12, points: [M1, M2], stiffness: k, rest_length: L0}
  - {kind: spring, name: k23, points: [M2, M3], stiffness: k, rest_length: L0}
  - {kind: force, name: F, coordinate: x1}          # N, the only input
outputs:
  x3: x3
initial:
  positions: {x1: 0, x2: 0.5, x3: 1.0}
task:
  outputs:
    x3: {kind: moves, shape: c6, from: 1.0, moves: [[1, 3, 2.0]]}   # m: 1 m in 2 s, rest to rest
controller:
  formulation: full
  servo_constraints: projected   # no coordinate chosen to difference (docs/control.md)
  dt: 0.01
  gains: lqr
plant:
  integrator: rk4
  substeps: 10
  initial_offset: {x3: 0.001}
run:
  t_end: 5
