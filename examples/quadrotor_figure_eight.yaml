# The quadrotor with its slung load (quadrotor_slung_load.yaml) flying a figure-eight from hover
# and back to hover: the load's x on a sine of 1 m at 0.1 Hz, its y on a sine of 0.5 m at 0.2 Hz,
# both blended in from rest over 3 s from t = 1 s and out to rest by t = 21 s with the c8 shape
# (the blend's derivatives 1 .. 8 zero at both ends, so the torques, which take the load's 6th
# derivative, keep the scheme's second order: docs/trajectories.md). Checked against the
# closed form of the inverse dynamics from the flat outputs (docs/closed_forms.md,
# tests/test_slung_load_quadrotor.cpp).
#   underact check examples/quadrotor_figure_eight.yaml
#   underact inverse examples/quadrotor_figure_eight.yaml -o out/figure_eight
name: quadrotor_figure_eight
dimension: 3
parameters: {m_Q: 0.5, m_L: 0.087, a: 0.2}
elements:
  - {kind: point, name: C, coordinates: [xC, yC, zC]}
  - {kind: point, name: X, coordinates: [xX, yX, zX]}
  - {kind: point, name: Y, coordinates: [xY, yY, zY]}
  - {kind: point, name: Z, coordinates: [xZ, yZ, zZ]}
  - {kind: rigid_body_3d, name: Q, points: [C, X, Y, Z], positions: [[0, 0, 0], [a, 0, 0], [0, a, 0], [0, 0, a]],
     mass: m_Q, cg: [0, 0, 0], inertia: [2.32e-3, 2.32e-3, 4.0e-3]}
  - {kind: body_vector, name: e1, body: Q, direction: [1, 0, 0]}
  - {kind: body_force, name: thrust, body: Q, position: [0, 0, 0], direction: [0, 0, 1]}
  - {kind: body_torque, name: M_x, body: Q, axis: [1, 0, 0]}
  - {kind: body_torque, name: M_y, body: Q, axis: [0, 1, 0]}
  - {kind: body_torque, name: M_z, body: Q, axis: [0, 0, 1]}
  - {kind: point, name: L, coordinates: [xL, yL, zL], mass: m_L}
  - {kind: distance, name: link, points: [C, L], length: 1}
outputs: {x_L: L.x, y_L: L.y, z_L: L.z, yaw: e1.y}
initial:
  positions: {xX: a, yY: a, zZ: a, zL: -1}
task:
  outputs:
    x_L: {kind: sine, amplitude: 1.0, frequency: 0.1, t0: 1, t1: 21, blend: 3, shape: c8}
    y_L: {kind: sine, amplitude: 0.5, frequency: 0.2, t0: 1, t1: 21, blend: 3, shape: c8}
    z_L: -1
    yaw: 0
# gains: none, the feedforward alone on the model as plant (as in quadrotor_slung_load.yaml);
# BDF2 at 10 ms: every row vouched for (the largest estimate 1.8 % of M_z's own peak)
controller: {formulation: full, dt: 0.01, discretisation: bdf2, servo_constraints: projected,
             gains: none}
run: {t_end: 23}
limits:                          # assumed: the rotors' thrust and the body torques they give
  thrust: {min: 0, max: 15}      # N
  M_x: 0.5                       # N m
  M_y: 0.5
  M_z: 0.1
