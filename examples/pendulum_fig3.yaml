# Fig. 3 of the paper (Section 4.2): closed-form climber-unit trajectories of the single and the
# double pendulum model for a sixth-degree rest-to-rest move of the swinging unit in x, with
# y^d = 0, z^d = -1.5 m and h_cc^d = 0.35 m. Run:
#   underact closed-form examples/pendulum_fig3.yaml -o out/pendulum_fig3
# The move itself (0.4 m in 3 s) is our choice: the paper's figure gives no numbers.
name: pendulum_fig3
closed_form:
  m_su: 5.0             # kg, swinging unit (Section 6)
  m_cc: 0.5             # kg, cable connector
  g: 9.81
  time: {start: 0, end: 4, step: 0.01}
  path:
    # sixth-degree rest-to-rest polynomial (docs/closed_forms.md: rest conditions p, p', p''
    # at both ends, the free coefficient fitted to the crosses [s, f])
    x: {kind: rest_to_rest, shape: sixth_degree, t0: 0.5, t1: 3.5, from: 0.0, to: 0.4,
        crosses: [[0, 0], [0.5, 0.5], [1, 1]]}
    y: 0.0
    z: -1.5
    h_cc: 0.35
