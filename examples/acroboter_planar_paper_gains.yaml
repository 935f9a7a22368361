# The Section 6 scenario with the gains printed in the paper: K_P = P H0 Ktilde,
# K_D = D H0 Ktilde with P = 0.25 N/m, D = 0.02 N s/m for every input. With force-controlled
# cables the tilt of the swinging unit is open-loop unstable (about +7.4 1/s, docs/assumptions.md)
# and these gains do not overcome it: the run diverges, and `underact stability` shows the
# unstable mode. Same model, task and plant as acroboter_planar.yaml.
name: acroboter_planar_paper_gains
model: acroboter_planar.yaml
task:
  outputs:
    x: {kind: atan_step, amplitude: 0.25, rate: 2.5, centre: 6}
    z: {kind: ramp, value: -1.5, slope: 0.02}
    h_cc: 0.5
    tilt: 0
  controlled:
    z2: z + h_cc
    x3: x - L34/2
    z3: z + tilt/2
    z4: z - tilt/2
    x4: x + L34/2
controller:
  formulation: partitioned
  dt: 0.01
  gains:
    configuration: initial
    P: 0.25                      # N/m, the paper's scalar
    D: 0.02                      # N s/m
    K_tilde:
      - [120, -30, 0, 5, 0, 5, 0]
      - [0, 0, 20, 0, 0, 0, 0]
      - [0, 0, 0, 0, 10, 0, 0]
      - [0, 0, 0, 0, 0, 0, 10]
plant:
  integrator: rk4
  substeps: 10
  initial_offset: {x3: 0.01, x4: 0.01}
run:
  t_end: 12
  divergence_limit: 0.5
reference:
  closed_form: {climber: x1, x: x, z: z, h_cc: h_cc, m_su: m_SU, m_cc: m_CC}
stability:
  outputs: {x: 0, z: -1.5, h_cc: 0.5, tilt: 0}
