# The spatial rectangle of acroboter_spatial_rectangle.yaml at 3 x its speed (each edge a C6
# rest-to-rest move of 2.5/3 s, rests of 0.5/3 s), with the inputs' bounds: too fast for the
# robot. `underact feasibility` says where and by how much the feedforward leaves them, and the
# fastest uniform time scaling that keeps them (docs/control.md, "Feasibility before the run").
#   underact feasibility examples/acroboter_spatial_rectangle_fast.yaml -o out/feasibility_rect
# The swinging unit's CG traverses the slanted rectangle, 300 mm x 400 mm on the horizontal plane
# and rising 130 mm along the 400 mm sides. The climber's end effector E is prescribed by
# the spatial double pendulum's closed form of that path (the paper's Cartesian robot); the
# fans (F_xi, F_eta, M_zeta) correct what that feedforward misses. The paper's open-loop
# experiment strayed from the path by up to 60 mm. Fan limits (assumed): 2 N, 2 N, 0.5 N m.
name: acroboter_spatial_rectangle_fast
model: acroboter_spatial.yaml           # all 10 inputs; outputs: the fans set
parameters:
  x_a: -0.15            # m: the 300 mm sides run along x
  x_b: 0.15
  y_a: -0.2             # m: the 400 mm sides run along y, rising 130 mm
  y_b: 0.2
  z_a: -1.5             # m: the lowest edge (the SU's CG at rest, h_cc = 0.5)
  z_b: -1.5 + 0.13
  speed: 3              # the task played 3 x as fast as acroboter_spatial_rectangle.yaml
task:
  outputs:
    x: &x {kind: moves, shape: c6, from: x_a, moves: [[0.5/speed, 3/speed, x_b], [6.5/speed, 9/speed, x_a]]}
    y: &y {kind: moves, shape: c6, from: y_a, moves: [[3.5/speed, 6/speed, y_b], [9.5/speed, 12/speed, y_a]]}
    z: &z {kind: moves, shape: c6, from: z_a, moves: [[3.5/speed, 6/speed, z_b], [9.5/speed, 12/speed, z_a]]}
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
  governor: true        # the path slowed where the limits need it (docs/control.md)
  gains: lqr            # designed from the model when read (design: below)
plant:
  integrator: rk4
  substeps: 10
run:
  t_end: 12.5/speed
  divergence_limit: 0.5
limits:                 # the inputs' bounds (assumed), checked at every step and by `feasibility`
  F_xi: 2               # N: |F_xi| <= 2, the ducted fans
  F_eta: 2              # N
  M_zeta: 0.5           # N m
  cables: {min: 5}      # N: every cable's least tension
stability:
  outputs: {x: x_a, y: y_a, z: z_a, n_x: 0, n_y: 0, yaw: 0, h_cc: 0.5, xJ: -0.4, xE: x_a, yE: y_a}
design:
  spectral_radius: 0.99
  lqr:
    output_weights: {x: 1.0e7, y: 1.0e7}   # 1/m^2: x, y as 1/(0.3 mm)^2, so that the CG keeps
                                           # within 1 mm of its path at this speed
