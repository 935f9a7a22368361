# A quadrotor carrying a load on a rigid link (Sreenath, Lee & Kumar 2013's system), its body on
# four points at its centre and on its axes, the load carried from the origin 3 m along x and then
# 3 m along y. A model of the class beyond the ACROBOTER: the outputs are the
# load's position and the body's yaw; thrust and three body torques drive it (under-actuated by 2).
name: quadrotor_slung_load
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
  outputs:                       # m (yaw: the direction cosine e1 . y)
    x_L: {kind: moves, shape: c6, from: 0, moves: [[1, 4, 3]]}
    y_L: {kind: moves, shape: c6, from: 0, moves: [[3, 6, 3]]}
    z_L: -1
    yaw: 0
# gains: none, the feedforward alone on the model as plant (in closed loop with LQR gains:
# quadrotor_slung_load_lqr.yaml)
# BDF2: the body torques need the load's 6th derivative, and with backward Euler their error
# estimate is 33 % of their own peak at 10 ms and 12 % at 1 ms (not vouched for); with BDF2
# 8 % at 10 ms, 5 % at 2 ms (docs/control.md, "Error estimate")
controller: {formulation: full, dt: 0.01, discretisation: bdf2, servo_constraints: projected,
             gains: none}
run: {t_end: 7}
limits:                          # assumed: the rotors' thrust and the body torques they give
  thrust: {min: 0, max: 15}      # N
  M_x: 0.5                       # N m
  M_y: 0.5
  M_z: 0.1
