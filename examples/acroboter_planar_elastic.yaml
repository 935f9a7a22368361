# The robust planar controller of acroboter_planar_robust.yaml (a rigid model: its cables are
# tension inputs) on a plant whose cables stretch: steel wire ropes paid out by winches with
# inertia, the motors pulling with the commanded tensions (acroboter_planar_elastic_plant.yaml;
# the drums are states the controller does not know of). Its sweep is the robust scenario's on
# that plant:
#   underact sweep examples/acroboter_planar_elastic.yaml
# The gains are designed on the controller's rigid model (the design knows no other plant when
# the plant has states of its own); docs/control.md, "Elastic cables".
name: acroboter_planar_elastic
model: acroboter_planar.yaml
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
  model: acroboter_planar_elastic_plant.yaml   # the ropes stretch, the winches have inertia
  integrator: rk4
  substeps: 10                   # RK4 steps per sampling period (1 ms: the ropes' modes on their
                                 # drums, 680 .. 1210 rad/s, at 0.7 .. 1.2 of RK4's step)
  alpha: 10                      # 1/s, Baumgarte (51)
  beta: 10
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
sweep:                           # `underact sweep`: the plant's parameters off the model's
  runs: 500
  parameters: {m_SU: 0.2, m_CC: 0.5, L34: 0.05}  # relative errors, uniform in +-20 %, ...
  noise: {position: 1.0e-4, velocity: 1.0e-3}    # m, m/s (std of the measurement noise)
  delay_samples: [0, 1]
