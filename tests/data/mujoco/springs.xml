<!-- A planar double pendulum (point masses 1 kg and 0.5 kg on massless links of 0.5 m and
     0.4 m) with torsion springs at both hinges and a spring tendon from a fixed site to the second
     mass, in MuJoCo's minimal coordinates: the springs' stiffness, damping and references are
     left at zero here and come from the underact model (plant.mujoco.forces). The hinges turn
     about -y, as underact's planar joints turn from x towards z. Used by tests/test_mujoco.cpp. -->
<mujoco model="springs">
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <worldbody>
    <site name="O2" pos="0.5 0 0"/>
    <body name="L1">
      <joint name="j1" type="hinge" axis="0 -1 0"/>
      <inertial pos="0 0 -0.5" mass="1" diaginertia="1e-12 1e-12 1e-12"/>
      <site name="P1" pos="0 0 -0.5"/>
      <body name="L2" pos="0 0 -0.5">
        <joint name="j2" type="hinge" axis="0 -1 0"/>
        <inertial pos="0 0 -0.4" mass="0.5" diaginertia="1e-12 1e-12 1e-12"/>
        <site name="P2" pos="0 0 -0.4"/>
      </body>
    </body>
  </worldbody>
  <tendon>
    <spatial name="s"><site site="O2"/><site site="P2"/></spatial>
  </tendon>
  <actuator>
    <motor name="tau1" joint="j1" gear="1" ctrllimited="false"/>
  </actuator>
</mujoco>
