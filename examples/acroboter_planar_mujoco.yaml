# The robust Section 6 scenario of acroboter_planar_robust.yaml driving an independent MuJoCo
# model of the planar ACROBOTER (examples/mujoco/acroboter_planar.xml) instead of the library's
# plant: each point of the model is a MuJoCo site, each input an actuator, and the bodies'
# masses come from the plant model, so that the sweep's corners reach MuJoCo too
# (docs/control.md, "MuJoCo as a plant"). Needs a build with libmujoco-dev.
#   underact simulate examples/acroboter_planar_mujoco.yaml
#   underact sweep examples/acroboter_planar_mujoco.yaml
# q = [x1, x2, z2, x3, z3, x4, z4], z up, ceiling rail at z = 0; u = [F_L, F1, F2, F3].
# SI units throughout (m, kg, s, N).
name: acroboter_planar_mujoco
dimension: 2            # planar: point components x and z
gravity: 9.81           # m/s^2, along -z
parameters:
  m_CU: 1.0             # kg, climber unit (assumed: the paper gives no value)
  m_CC: 0.5             # kg, cable connector, point mass (paper)
  m_SU: 5.0             # kg, swinging unit (paper)
  L34: 0.5              # m, distance of the cable outlet points P3-P4 (assumed)
elements:
  # Climber unit: linear drive on the rail, its cable outlet is the point CU = (x1, 0).
  - {kind: carriage, name: CU, coordinate: x1, mass: m_CU, origin: [0, 0], direction: [1, 0]}
  - {kind: force, name: F_L, coordinate: x1}             # linear drive force, N
  - {kind: point, name: P2, coordinates: [x2, z2], mass: m_CC}   # cable connector
  - {kind: point, name: P3, coordinates: [x3, z3]}       # outlet points of the secondary cables
  - {kind: point, name: P4, coordinates: [x4, z4]}
  # Swinging unit: rigid body through P3, P4; CG at the midpoint, inertia m L^2/12 (assumed).
  # Adds the geometric constraint (48) named L34.
  - kind: rigid_body_2d
    name: SU
    points: [P3, P4]
    mass: m_SU
    length: L34
    cg: [L34/2, 0]
    inertia: m_SU*L34^2/12
    constraint: L34
  - {kind: cable, name: F1, points: [CU, P2]}   # main cable tension, N
  - {kind: cable, name: F2, points: [P2, P3]}   # secondary cable tensions, N
  - {kind: cable, name: F3, points: [P2, P4]}
outputs:                # servo outputs h(q), (49)
  x: (x3 + x4)/2        # midpoint of P3-P4, horizontal
  z: (z3 + z4)/2        # midpoint of P3-P4, vertical
  h_cc: z2 - (z3 + z4)/2   # elevation of the cable connector above the swinging unit
  tilt: z3 - z4
initial:                # H0, the paper's characteristic equilibrium configuration
  positions: {x1: 0, x2: 0, z2: -1, x3: -L34/2, z3: -1.5, x4: L34/2, z4: -1.5}

# ---- the Section 6 scenario: task, computed-torque controller, plant (docs/assumptions.md) ----
task:
  outputs:              # p(t), (50)
    x: {kind: atan_step, amplitude: 0.25, rate: 2.5, centre: 6}   # m
    z: {kind: ramp, value: -1.5, slope: 0.02}                     # m
    h_cc: 0.5                                                     # m
    tilt: 0
  controlled:           # q_c from the servo constraints and (48), Section 6
    z2: z + h_cc
    x3: x - L34/2
    z3: z + tilt/2
    z4: z - tilt/2
    x4: x + L34/2       # (48) with tilt 0: the SU fixed whole, none of it differenced
controller:
  formulation: partitioned       # the paper's (40)-(45)
  dt: 0.01                       # s, sampling period
  gain_schedule: desired         # u = w + A (q^d - q) + B (q'^d - q') + K_I iota (docs/control.md)
  gains: lqr                     # A, B and K_I from the LQR of the sampled plant (the design section)
  integral_limit: 0.05           # m s: each integrated error bounded (anti-windup): K_I iota <= 71 N
  newton: {max_iterations: 20, tolerance: 1.0e-10}
plant:
  mujoco:
    file: mujoco/acroboter_planar.xml
    points: {CU: CU, P2: P2, P3: P3, P4: P4}        # underact point: MuJoCo site
    inputs: {F_L: F_L, F1: F1, F2: F2, F3: F3}      # underact input: MuJoCo actuator
    bodies: {CU: [CU], CC: [P2], SU: [P3, P4]}      # MuJoCo body: the points carrying its mass
  substeps: 10                   # MuJoCo RK4 steps per sampling period (the XML's integrator)
  initial_offset: {x3: 0.01, x4: 0.01}   # the swinging unit starts 1 cm off in x
run:
  t_start: 0
  t_end: 12
  divergence_limit: 0.5          # m: stop once max |q - q^d| exceeds it
reference:                       # closed-form climber trajectories for Fig. 5a
  closed_form: {climber: x1, x: x, z: z, h_cc: h_cc, m_su: m_SU, m_cc: m_CC}
stability:
  outputs: {x: 0, z: -1.5, h_cc: 0.5, tilt: 0}   # linearise about the rest at H0
design:                          # the robust LQR (docs/control.md, "Integral action", "Robust LQR")
  spectral_radius: 0.99          # every mode at rest inside 0.99 (decay >= 1.0 1/s), on every plant below
  robust: true                   # one gain for the family's plants, not the model's alone
  family:                        # every corner: m_SU x {0.8, 1, 1.2}, m_CC x {0.5, 1, 1.5}, L34 x {0.95, 1, 1.05}
    parameters: {m_SU: 0.2, m_CC: 0.5, L34: 0.05}
    delay_samples: [0, 1]        # each plant with and without a one-sample input delay: 54 loops
  lqr:
    output_weights: {x: 1.0e9, z: 1.0e8}   # 1/m^2: x as 1/(0.032 mm)^2, z 1/(0.1 mm)^2, h_cc, tilt 1/(1 mm)^2
    input_weights: {F_L: 500, F1: 100, F2: 100, F3: 100}   # 1/N^2: stiff cables, a softer drive
    integral_time: 1.0           # s: integrated errors weighted W_y / (1 s)^2: integral action
sweep:                           # `underact sweep`: the nine corners, each with both delays
  corners: true                  # every parameter at 1 - w, 1, 1 + w: 3^2 plants x 2 delays
  parameters: {m_SU: 0.2, m_CC: 0.5}             # m_SU x {0.8, 1, 1.2}, m_CC x {0.5, 1, 1.5}
  noise: {position: 1.0e-4, velocity: 1.0e-3}    # m, m/s (std of the measurement noise)
  delay_samples: [0, 1]
