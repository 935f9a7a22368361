# The spatial Section 6 scenario of acroboter_spatial_section6.yaml with integral action: the
# LQR of the sampled plant augmented with the servo outputs' integrated errors (docs/control.md,
# "Integral action"), so that a swinging unit heavier or lighter than the model does not sag.
#   underact sweep examples/acroboter_spatial_section6_robust.yaml
# Section 6 in space (docs/assumptions.md), the paper-style output set: the spatial ACROBOTER
# of acroboter_spatial.yaml without the fan forces (8 inputs: tau1, tau2, F3, T0..T3, M_zeta),
# servo outputs the SU's CG, its tilt (n_x, n_y), its yaw (e1 . y), h_cc and the elbow's xJ.
# The climber's end effector E is not prescribed: the inverse dynamics computes it (as x1 in
# Section 6), and `reference:` compares it with the spatial double pendulum's closed form.
name: acroboter_spatial_section6_robust
model:
  file: acroboter_spatial.yaml
  without: [F_xi, F_eta]
  outputs:
    x: SU.cg.x            # m
    y: SU.cg.y
    z: SU.cg.z
    n_x: n.x              # the plate normal's horizontal components (tilt)
    n_y: n.y
    yaw: e1.y             # yaw measure
    h_cc: zC - SU.cg.z    # m, the connector above the CG
    xJ: xJ                # m, the elbow: resolves the RRT's redundancy
task:
  outputs:
    x: {kind: atan_step, amplitude: 0.25, rate: 2.5, centre: 6}   # m, as in the paper
    y: {kind: atan_step, amplitude: 0.15, rate: 2.5, centre: 6}   # m
    z: {kind: ramp, value: -1.5, slope: 0.02}                     # m
    n_x: 0
    n_y: 0
    yaw: 0
    h_cc: 0.5
    xJ: -0.4
controller:
  formulation: full      # the SU's points are not affine in the outputs (its orientation)
  dt: 0.01
  servo_constraints: full_extension   # phi's derivatives too: nothing the outputs fix is differenced
  gain_schedule: desired # K_P = H(q^d) A, K_D = H(q^d) B: the gains turn with the links
  gains: lqr             # designed from the model when read: the LQR of the sampled plant
                         # at rest with integral action (design: below; docs/control.md)
  integral_limit: 0.05   # m s: each integrated error bounded (anti-windup)
plant:
  integrator: rk4
  substeps: 10
  initial_offset: {x1: 0.01, x2: 0.01, x3: 0.01, x4: 0.01}   # the SU starts 1 cm off in x
run:
  t_end: 12
  divergence_limit: 0.5
reference:
  closed_form: {climber: [xE, yE], x: x, y: y, z: z, h_cc: h_cc, m_su: 5.0, m_cc: 0.5}
stability:
  outputs: {x: 0, y: 0, z: -1.5, n_x: 0, n_y: 0, yaw: 0, h_cc: 0.5, xJ: -0.4}
design:
  spectral_radius: 0.99  # every mode of the loop at rest decays at least 1 %/step (1.0 1/s)
  lqr:
    integral_time: 1.0   # s: the outputs' integrated errors weighted W_y / (1 s)^2
    input_weights: {tau1: 10, tau2: 10, F3: 10, T0: 10, T1: 10, T2: 10, T3: 10, M_zeta: 10}
                         # 1/N^2 (1/(N m)^2): softer than the default 1, so that a one-sample
                         # input delay keeps the cables taut (with 1 they slacken within 1.5 s)
sweep:                   # `underact sweep`: the swinging unit's mass off the model's
  runs: 100
  parameters: {m_SU: 0.2}                      # uniform in +-20 %
  noise: {position: 1.0e-4, velocity: 1.0e-3}  # m, m/s
  delay_samples: [0, 1]
