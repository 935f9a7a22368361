# an unknown trajectory kind
name: bad_trajectory
closed_form:
  time: {start: 0, end: 1}
  path:
    x:
      kind: spline
    z: -1.5
    h_cc: 0.5
