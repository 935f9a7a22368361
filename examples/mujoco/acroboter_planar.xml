<!-- The planar ACROBOTER of examples/acroboter_planar.yaml as an independent MuJoCo model, in
     MuJoCo's minimal coordinates: the climber on its rail (a slide), the cable connector (two
     slides in the x-z plane), the swinging unit a rigid bar (two slides and a hinge about y,
     its CG at the middle of P3-P4). The cables are spatial tendons between sites, each driven
     by a motor of gear -1: a positive command is a tension that pulls the sites together. SI
     units; the masses are those of the YAML file's nominal parameters (a scenario's
     plant.mujoco.bodies sets them from its plant model). Used by
     examples/acroboter_planar_mujoco.yaml. -->
<mujoco model="acroboter_planar">
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <worldbody>
    <body name="CU">
      <joint name="x1" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="1.0" diaginertia="1e-6 1e-6 1e-6"/>
      <site name="CU"/>
    </body>
    <body name="CC">
      <joint name="x2" type="slide" axis="1 0 0"/>
      <joint name="z2" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="0.5" diaginertia="1e-6 1e-6 1e-6"/>
      <site name="P2"/>
    </body>
    <body name="SU">
      <joint name="su_x" type="slide" axis="1 0 0"/>
      <joint name="su_z" type="slide" axis="0 0 1"/>
      <joint name="su_pitch" type="hinge" axis="0 1 0"/>
      <!-- m_SU = 5 kg, I = m_SU L34^2 / 12 about y, L34 = 0.5 m -->
      <inertial pos="0 0 0" mass="5.0" diaginertia="1e-6 0.10416666666666667 0.10416666666666667"/>
      <site name="P3" pos="-0.25 0 0"/>
      <site name="P4" pos="0.25 0 0"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="F1"><site site="CU"/><site site="P2"/></spatial>
    <spatial name="F2"><site site="P2"/><site site="P3"/></spatial>
    <spatial name="F3"><site site="P2"/><site site="P4"/></spatial>
  </tendon>
  <actuator>
    <motor name="F_L" joint="x1" gear="1" ctrllimited="false"/>
    <motor name="F1" tendon="F1" gear="-1" ctrllimited="false"/>
    <motor name="F2" tendon="F2" gear="-1" ctrllimited="false"/>
    <motor name="F3" tendon="F3" gear="-1" ctrllimited="false"/>
  </actuator>
</mujoco>
