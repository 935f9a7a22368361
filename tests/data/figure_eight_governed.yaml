# The figure-eight (examples/quadrotor_figure_eight.yaml) with the thrust bounded at 6.2 N: its
# peak, 6.13 N, is above the bound less the governor's margin, so the governed path slows the
# sine-based task where the bound needs it (docs/control.md, "A governed path").
name: figure_eight_governed
model:
  file: ../../examples/quadrotor_slung_load.yaml
task:
  outputs:
    x_L: {kind: sine, amplitude: 1.0, frequency: 0.1, t0: 1, t1: 21, blend: 3, shape: c8}
    y_L: {kind: sine, amplitude: 0.5, frequency: 0.2, t0: 1, t1: 21, blend: 3, shape: c8}
    z_L: -1
    yaw: 0
controller: {formulation: full, dt: 0.01, discretisation: bdf2, gains: none, governor: true}
run: {t_end: 23}
limits:
  thrust: {min: 0, max: 6.2}    # N
