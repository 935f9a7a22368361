# Bad input: the sparse linear solver asked of the partitioned formulation (it needs full).
name: sparse_partitioned
model: ../../../examples/acroboter_planar.yaml
task:
  outputs: {x: 0, z: -1.5, h_cc: 0.5, tilt: 0}
  controlled: {z2: z + h_cc, x3: x - L34/2, z3: z + tilt/2, z4: z - tilt/2}
controller:
  formulation: partitioned
  dt: 0.01
  gains: {configuration: initial, P: 1, D: 0.1,
          K_tilde: [[120, -30, 0, 5, 0, 5, 0], [0, 0, 20, 0, 0, 0, 0],
                    [0, 0, 0, 0, 10, 0, 0], [0, 0, 0, 0, 0, 0, 10]]}
  newton: {linear_solver: sparse}
