# The cart-pole, hanging: a cart of 1 kg on a rail, a bob of 0.2 kg on a massless rod of 0.5 m,
# one force on the cart; the task moves the bob 0.3 m in 2 s (c6, rest to rest). A new user's
# first model (docs/control.md, "Servo outputs the method can serve"):
#   underact check examples/cart_pole_hanging.yaml              # served at 10 ms
#   underact check examples/cart_pole_hanging.yaml --dt 0.002 --discretisation bdf2   # not
#   underact inverse examples/cart_pole_hanging.yaml -o out/cart_pole
# With only the bob's horizontal position prescribed its height is second order in the rod's
# tilt: the servo problem is singular at rest, and the discrete one is served only while the
# step is long against tilt * sqrt(L/g) (here 10 ms with backward Euler; BDF2 at 2 ms is not).
# The cart's position (output x_c) is served at every period: the pendulum then swings on its own.
name: cart_pole_hanging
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
  positions: {x_c: 0, x_b: 0, z_b: -L}
task:
  outputs:
    x_bob: {kind: rest_to_rest, t0: 0.5, t1: 2.5, from: 0, to: 0.3, shape: c6}
controller:
  formulation: full
  dt: 0.01
  servo_constraints: full_extension
  gains: none           # the feedforward; `inverse` computes it
plant:
  integrator: rk4
  substeps: 10
run:
  t_end: 3.0
