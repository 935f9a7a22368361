# The Section 7 experiment in space (docs/assumptions.md), the fans output set: the swinging
# unit's CG traverses the slanted rectangle, 300 mm x 400 mm on the horizontal plane and rising
# 130 mm along the 400 mm sides, each edge a C6 rest-to-rest move (2.5 s, 0.5 s rests; the
# timing of examples/rectangle_experiment.yaml). The climber's end effector E is prescribed by
# the spatial double pendulum's closed form of that path (the paper's Cartesian robot); the
# fans (F_xi, F_eta, M_zeta) correct what that feedforward misses. The paper's open-loop
# experiment strayed from the path by up to 60 mm. Fan limits (assumed): 2 N, 2 N, 0.5 N m.
name: acroboter_spatial_rectangle
model: acroboter_spatial.yaml           # all 10 inputs; outputs: the fans set
parameters:
  x_a: -0.15            # m: the 300 mm sides run along x
  x_b: 0.15
  y_a: -0.2             # m: the 400 mm sides run along y, rising 130 mm
  y_b: 0.2
  z_a: -1.5             # m: the lowest edge (the SU's CG at rest, h_cc = 0.5)
  z_b: -1.5 + 0.13
task:
  outputs:
    x: &x {kind: moves, shape: c6, from: x_a, moves: [[0.5, 3.0, x_b], [6.5, 9.0, x_a]]}
    y: &y {kind: moves, shape: c6, from: y_a, moves: [[3.5, 6.0, y_b], [9.5, 12.0, y_a]]}
    z: &z {kind: moves, shape: c6, from: z_a, moves: [[3.5, 6.0, z_b], [9.5, 12.0, z_a]]}
    n_x: 0
    n_y: 0
    yaw: 0
    h_cc: 0.5
    xJ: -0.4
    xE: {kind: double_pendulum_climber, component: x, x: *x, y: *y, z: *z, h_cc: 0.5,
         m_su: m_SU, m_cc: m_CC}
    yE: {kind: double_pendulum_climber, component: y, x: *x, y: *y, z: *z, h_cc: 0.5,
         m_su: m_SU, m_cc: m_CC}
controller:
  formulation: full
  dt: 0.01
  servo_constraints: full_extension   # phi's derivatives too: nothing the outputs fix is differenced
  gain_schedule: desired  # K_P = H(q^d) A, K_D = H(q^d) B: the gains turn with the links
  gains: lqr            # designed from the model when read (design: below)
plant:
  integrator: rk4
  substeps: 10
run:
  t_end: 12.5
  divergence_limit: 0.5
  input_limits: {F_xi: 2, F_eta: 2, M_zeta: 0.5}   # N, N, N m: reported at every step
  # the fans are near zero along this task (peaks 6-9 mN, 1.7e-6 N m) and what they show is
  # mostly the scheme's error: their error estimate is judged against their range instead of
  # their own peaks (docs/control.md, "Error estimate")
  error_scale: {F_xi: 2, F_eta: 2, M_zeta: 0.5}
stability:
  outputs: {x: x_a, y: y_a, z: z_a, n_x: 0, n_y: 0, yaw: 0, h_cc: 0.5, xJ: -0.4, xE: x_a, yE: y_a}
design:
  spectral_radius: 0.99
