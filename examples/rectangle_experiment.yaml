# The experiment of Section 7 (Fig. 6): the swinging unit's centre of gravity
# traverses a slanted rectangle, 300 mm x 400 mm projected on the horizontal plane and rising
# 130 mm in z along the 400 mm sides, each edge rest-to-rest. Single pendulum l = 0.82 m,
# m = 2.8 kg, h_cc = 0.5 m. The path is evaluated three times: with the paper's sixth-degree
# segments (C2 at the corners), with C4 segments (degree 9) and with C6 segments (degree 13,
# what the double pendulum needs for a smooth climber). Each is fed open loop to a
# double-pendulum plant whose climber and winches are position controlled (the Cartesian robot
# of the experiment), with feedforward from the single and from the double pendulum model.
#   underact closed-form examples/rectangle_experiment.yaml -o out/rectangle_experiment
# Our choices (docs/assumptions.md): corner placement, 2.5 s per edge with 0.5 s rests, the
# cable connector 0.5 kg, the lowest edge at z = -0.82 m (cable length 0.82 m at rest there).
name: rectangle_experiment
parameters:
  x_a: -0.15            # m: the 300 mm sides run along x
  x_b: 0.15
  y_a: -0.2             # m: the 400 mm sides run along y, rising 130 mm
  y_b: 0.2
  z_a: -0.82
  z_b: -0.82 + 0.13
closed_form:
  m_su: 2.8
  m_cc: 0.5
  g: 9.81
  time: {start: 0, end: 12.5, step: 0.01}
  shapes: [sixth_degree, c4, c6]
  path:
    x: {kind: moves, from: x_a, moves: [[0.5, 3.0, x_b], [6.5, 9.0, x_a]]}
    y: {kind: moves, from: y_a, moves: [[3.5, 6.0, y_b], [9.5, 12.0, y_a]]}
    z: {kind: moves, from: z_a, moves: [[3.5, 6.0, z_b], [9.5, 12.0, z_a]]}
    h_cc: 0.5
  open_loop:
    m_cu: 1.0           # kg, climber of the plant (prescribed motion: conditioning only)
    m_cc: 0.5           # kg, cable connector of the plant (assumed)
    substeps: 10        # RK4 steps per 10 ms
    feedforward: [single, double]
