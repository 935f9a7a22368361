# a path that drops ever faster: z'' = -24 t m/s^2 passes -g at t = 0.409 s (grid point 0.5 s)
name: slack
closed_form:
  time: {start: 0, end: 1, step: 0.1}
  path:
    z: {kind: polynomial, coefficients: [-1.5, 0, 0, -4], t0: 0}
    h_cc: 0.5
