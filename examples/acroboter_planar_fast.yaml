# The planar Section 6 scenario of acroboter_planar.yaml with its transition 3 x faster (the atan
# step's rate 7.5 1/s instead of 2.5), and the inputs' bounds: too fast for the robot as written.
# `underact feasibility` says where and by how much the feedforward leaves them, and the fastest
# uniform time scaling that keeps them (docs/control.md, "Feasibility before the run"); the
# governor (controller.governor) slows the path where it must and no more (docs/control.md,
# "A governed path"), and the run reports the time it lost.
#   underact feasibility examples/acroboter_planar_fast.yaml -o out/feasibility_planar
#   underact simulate examples/acroboter_planar_fast.yaml -o out/planar_fast
# q = [x1, x2, z2, x3, z3, x4, z4], z up, ceiling rail at z = 0; u = [F_L, F1, F2, F3].
# SI units throughout (m, kg, s, N).
name: acroboter_planar_fast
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
    x: {kind: atan_step, amplitude: 0.25, rate: 7.5, centre: 6}   # m: 3 x the paper's rate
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
  formulation: partitioned       # the paper's (40)-(45); or full
  dt: 0.01                       # s, sampling period
  gains: lqr                     # designed when read (design: below): the default gains leave
                                 # the SU 3 mm off the path at this speed
  newton: {max_iterations: 20, tolerance: 1.0e-10}
  governor: true                 # the path slowed where the limits need it (rate down to 1/16)
plant:
  integrator: rk4
  substeps: 10                   # RK4 steps per sampling period
  alpha: 10                      # 1/s, Baumgarte (51)
  beta: 10
  initial_offset: {x3: 0.01, x4: 0.01}   # the swinging unit starts 1 cm off in x
run:
  t_start: 0
  t_end: 12
  divergence_limit: 0.5          # m: stop once max |q - q^d| exceeds it
limits:                          # the inputs' bounds (assumed), checked at every step and by `feasibility`
  F_L: 20                        # N: |F_L| <= 20, the climber's linear drive
  cables: {min: 5, max: 200}     # N: every cable between its least tension and 200 N
stability:
  outputs: {x: 0, z: -1.5, h_cc: 0.5, tilt: 0}   # linearise about the rest at H0
design:                          # `underact design-gains` (docs/control.md, "LQR on the sampled plant")
  spectral_radius: 0.99          # every mode at rest inside 0.99 (decay >= 1.0 1/s)
  lqr:                           # the LQR's weights: its targets (radius, tracking, noise)
    output_weights: {x: 1.0e8}   # 1/m^2: x as 1/(0.1 mm)^2, the other outputs 1/(1 mm)^2
    input_weights: {F_L: 100, F1: 1.0e5, F2: 1.0e5, F3: 1.0e5}   # 1/N^2: soft cable gains
sweep:                           # `underact sweep`: the plant's parameters off the model's
  runs: 500
  parameters: {m_SU: 0.2, m_CC: 0.5, L34: 0.05}  # relative errors, uniform in +-20 %, ...
  noise: {position: 1.0e-4, velocity: 1.0e-3}    # m, m/s (std of the measurement noise)
  delay_samples: [0, 1]
