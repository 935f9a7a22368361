# The planar ACROBOTER of acroboter_planar.yaml as a plant whose cables stretch: each cable is a
# steel wire rope paid out by a winch, a drum of its own (the hidden states a rigid controller
# model does not have) driven by a motor that pulls with the commanded tension. The rope's
# tension follows from its stretch: T = k (|d| - offset - r theta) + c d/dt(...), k = EA/L for
# its length L at H0, slack below its rest length. The drums start where the ropes hold the
# static tensions at H0 (the offsets below). Assumed (docs/assumptions.md, "Elastic cables"):
# a 1.5 mm 7x7 steel wire rope, EA = 1e5 N; drums of 20 mm radius and 1e-4 kg m^2; the rope's
# damping 5 % of critical on its drum. Used by acroboter_planar_elastic.yaml.
# q = [x1, x2, z2, x3, z3, x4, z4, th1, th2, th3]; u = [F_L, F1, F2, F3] (N: the tensions
# the winch motors pull with).
name: acroboter_planar_elastic_plant
dimension: 2
gravity: 9.81
parameters:
  m_CU: 1.0             # kg, climber unit (assumed, as acroboter_planar.yaml)
  m_CC: 0.5             # kg, cable connector (paper)
  m_SU: 5.0             # kg, swinging unit (paper)
  L34: 0.5              # m, P3-P4 (assumed)
  EA: 1.0e5             # N, the ropes' axial stiffness (assumed: 1.5 mm steel wire rope)
  J_w: 1.0e-4           # kg m^2, each winch drum (assumed)
  r_w: 0.02             # m, its radius (assumed)
  zeta: 0.05            # the ropes' damping ratio on their drums (assumed)
  g0: 9.81
  L1: 1.0                                   # m, the main rope at H0 (CU to P2)
  L2: sqrt((L34/2)^2 + 0.25)                # m, each secondary rope at H0 (P2 to P3, P4)
  k1: EA/L1                                 # N/m
  k2: EA/L2
  T1: (m_CC + m_SU)*g0                      # N, the static tensions at H0
  T2: m_SU*g0*L2/(2*0.5)
elements:
  - {kind: carriage, name: CU, coordinate: x1, mass: m_CU, origin: [0, 0], direction: [1, 0]}
  - {kind: force, name: F_L, coordinate: x1}
  - {kind: point, name: P2, coordinates: [x2, z2], mass: m_CC}
  - {kind: point, name: P3, coordinates: [x3, z3]}
  - {kind: point, name: P4, coordinates: [x4, z4]}
  - kind: rigid_body_2d
    name: SU
    points: [P3, P4]
    mass: m_SU
    length: L34
    cg: [L34/2, 0]
    inertia: m_SU*L34^2/12
    constraint: L34
  # the winches: a drum each, theta paying the rope out; the motor pulls with the tension F_i
  - {kind: drum, coordinate: th1, inertia: J_w}
  - {kind: drum, coordinate: th2, inertia: J_w}
  - {kind: drum, coordinate: th3, inertia: J_w}
  - {kind: elastic_cable, name: C1, points: [CU, P2], stiffness: k1,
     damping: 2*zeta*sqrt(k1*J_w/r_w^2), drum: th1, radius: r_w, offset: L1 - T1/k1}
  - {kind: elastic_cable, name: C2, points: [P2, P3], stiffness: k2,
     damping: 2*zeta*sqrt(k2*J_w/r_w^2), drum: th2, radius: r_w, offset: L2 - T2/k2}
  - {kind: elastic_cable, name: C3, points: [P2, P4], stiffness: k2,
     damping: 2*zeta*sqrt(k2*J_w/r_w^2), drum: th3, radius: r_w, offset: L2 - T2/k2}
  - {kind: winch, name: F1, drum: th1, radius: r_w}   # N, the main winch's pull
  - {kind: winch, name: F2, drum: th2, radius: r_w}
  - {kind: winch, name: F3, drum: th3, radius: r_w}
outputs:
  x: (x3 + x4)/2
  z: (z3 + z4)/2
  h_cc: z2 - (z3 + z4)/2
  tilt: z3 - z4
initial:                # H0; the drums at 0, where the ropes hold T1, T2
  positions: {x1: 0, x2: 0, z2: -1, x3: -L34/2, z3: -1.5, x4: L34/2, z4: -1.5}
