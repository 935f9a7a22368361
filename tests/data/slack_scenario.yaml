# The Section 6 model and controller with a task that drops the swinging unit ever faster:
# z'' = -24 t m/s^2 reaches -g at t = 0.41 s, where its cables would have to push.
name: slack_scenario
model: ../../examples/acroboter_planar.yaml
task:
  outputs:
    x: 0
    z: {kind: polynomial, coefficients: [-1.5, 0, 0, -4]}
    h_cc: 0.5
    tilt: 0
  controlled: {z2: z + h_cc, x3: x - L34/2, z3: z + tilt/2, z4: z - tilt/2}
controller:
  dt: 0.01
  gains:
    P: [0.25, 10, 10, 10]
    D: [0.2, 1, 0.3, 0.3]
    K_tilde:
      - [120, -30, 0, 5, 0, 5, 0]
      - [0, 0, 20, 0, 0, 0, 0]
      - [0, 0, 0, 0, 10, 0, 0]
      - [0, 0, 0, 0, 0, 0, 10]
plant:
  initial_offset: {x3: 0.01, x4: 0.01}
run:
  t_end: 2
