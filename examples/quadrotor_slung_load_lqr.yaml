# The quadrotor with a slung load (quadrotor_slung_load.yaml's model and task) in closed loop
# with LQR gains and no design: section: the gains designed along the whole task (the body
# tilts as the load is carried, and gains of the hover alone lose Newton at t = 1.26 s), each
# input weighed in its own unit by Bryson's rule, 1/u_max^2 from its limit (thrust 15 N, the
# roll and pitch torques 0.5 N m, the yaw torque 0.1 N m), each output by 1/(1 mm)^2
# (docs/control.md, "LQR along the path" and "Weights in each input's own units").
name: quadrotor_slung_load_lqr
model: quadrotor_slung_load.yaml
task:
  outputs:                       # m (yaw: the direction cosine e1 . y)
    x_L: {kind: moves, shape: c6, from: 0, moves: [[1, 4, 3]]}
    y_L: {kind: moves, shape: c6, from: 0, moves: [[3, 6, 3]]}
    z_L: -1
    yaw: 0
controller: {formulation: full, dt: 0.01, discretisation: bdf2, servo_constraints: projected,
             gains: lqr}
run: {t_end: 7}
limits:                          # assumed: the rotors' thrust and the body torques they give
  thrust: {min: 0, max: 15}      # N
  M_x: 0.5                       # N m
  M_y: 0.5
  M_z: 0.1
