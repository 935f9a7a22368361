# The cart-pole, inverted: the model of cart_pole_hanging.yaml with the bob above the cart
# (docs/control.md, "Servo outputs the method can serve"). No single output is served for every
# motion: the cart's position leaves the falling pendulum as the internal dynamics (unstable),
# and the bob's horizontal position is singular at rest, served only while the step is long
# against tilt * sqrt(L/g). This task keeps the tilt small (the bob moves 5 cm in 4 s), and the
# method serves it at 10 ms (both schemes) and at 5 ms (backward Euler):
#   underact check examples/cart_pole_inverted.yaml                    # served
#   underact check examples/cart_pole_inverted.yaml --dt 0.001         # UNSTABLE, exit 1
#   underact inverse examples/cart_pole_inverted.yaml -o out/cart_pole_inverted
# The hanging file's task (0.3 m in 2 s) is served inverted at no period.
name: cart_pole_inverted
dimension: 2
gravity: 9.81
parameters:
  m_c: 1.0              # kg, cart
  m_b: 0.2              # kg, bob
  L: 0.5                # m, rod
elements:
  - {kind: carriage, name: cart, coordinate: x_c, mass: m_c, origin: [0, 0], direction: [1, 0]}
  - {kind: force, name: F, coordinate: x_c}                   # N, on the cart
  - {kind: point, name: bob, coordinates: [x_b, z_b], mass: m_b}
  - {kind: distance, name: rod, points: [cart, bob], length: L}
outputs:
  x_bob: x_b            # m, the bob's horizontal position
initial:
  positions: {x_c: 0, x_b: 0, z_b: L}   # the bob above the cart
task:
  outputs:
    x_bob: {kind: rest_to_rest, t0: 0.5, t1: 4.5, from: 0, to: 0.05, shape: c6}
controller:
  formulation: full
  dt: 0.01
  servo_constraints: full_extension
  gains: none           # the feedforward; `inverse` computes it
plant:
  integrator: rk4
  substeps: 10
run:
  t_end: 5.0
