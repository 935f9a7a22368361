# The inverted cart-pole with the cart's position as its output: the textbook non-minimum-phase
# output (docs/control.md, "Internal dynamics of the servo outputs"). With the cart held the bob
# falls off its unstable rest, L theta'' = g theta: the internal dynamics are +-sqrt(g/L) =
# +-4.43 1/s, and the causal inverse diverges. `inverse` and `simulate` use the bounded inverse
# (docs/control.md, "The bounded inverse"): the pendulum leans into the move before the cart
# starts (pre-actuation) and rights itself after it stops; the closed loop follows it with LQR
# gains designed at the upright rest.
#   underact check examples/cart_pole_cart_output.yaml      # non-minimum phase, +-4.43 1/s
#   underact inverse examples/cart_pole_cart_output.yaml -o out/cart_pole_cart_output
#   underact simulate examples/cart_pole_cart_output.yaml -o out/cart_pole_cart_output
name: cart_pole_cart_output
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
  x_cart: x_c           # m, the cart's position
initial:
  positions: {x_c: 0, x_b: 0, z_b: L}   # the bob above the cart
task:
  outputs:
    x_cart: {kind: rest_to_rest, t0: 1.0, t1: 3.0, from: 0, to: 0.5, shape: c6}   # m
controller:
  formulation: full
  dt: 0.01
  servo_constraints: full_extension
  gains: lqr            # designed on the sampled plant at the upright rest
plant:
  integrator: rk4
  substeps: 10
run:
  t_end: 4.0
