# The spatial ACROBOTER of acroboter_spatial_section6.yaml flown through waypoints: the SU's
# centre through five points in 12 s on splines of degree 7 (continuous to the 6th derivative,
# at rest at the first and the last point), its height on a ramp as in Section 6. The closed
# form of the spatial double pendulum along the same splines (`reference:`) checks the climber.
#   underact check examples/acroboter_spatial_waypoints.yaml
#   underact simulate examples/acroboter_spatial_waypoints.yaml -o out/spatial_waypoints
name: acroboter_spatial_waypoints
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
    x: {kind: waypoints, times: [0, 3, 6, 9, 12], values: [-0.25, 0.0, 0.25, 0.1, -0.1]}    # m
    y: {kind: waypoints, times: [0, 3, 6, 9, 12], values: [-0.15, 0.1, 0.15, -0.05, 0.0]}   # m
    z: {kind: ramp, value: -1.5, slope: 0.02}                                          # m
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
                         # at rest (design: below; docs/control.md, "LQR on the sampled plant")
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
