<!-- rail alone on a floor, written by `python -m cell.devices.scenes` from cell.devices.rail.build_rail() (the model is built in code: edit the builder, not this file). -->
<mujoco model="rail scene">
  <compiler angle="radian"/>

  <option timestep="0.005" integrator="implicitfast"/>

  <default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="2" density="0"/>
    </default>
    <default class="collision">
      <geom group="3"/>
    </default>
  </default>

  <worldbody>
    <geom name="floor" size="5 5 0.05" type="plane" rgba="0.8 0.8 0.8 1"/>
    <light pos="0 0 4" type="directional"/>
    <body name="rail">
      <geom name="beam" class="collision" size="1.8 0.15 0.04" pos="1.5 0 0.04" type="box" rgba="0.35 0.36 0.38 1"/>
      <geom class="visual" size="1.8 0.15 0.04" pos="1.5 0 0.04" type="box" rgba="0.35 0.36 0.38 1"/>
      <site name="start" size="0.02" pos="0 0 0.08" group="4" rgba="0.2 0.8 0.2 1"/>
      <site name="end" size="0.02" pos="3 0 0.08" group="4" rgba="0.8 0.2 0.2 1"/>
      <body name="carriage">
        <joint name="track" type="slide" range="0 3" damping="50" axis="1 0 0"/>
        <geom name="carriage" class="collision" size="0.25 0.25 0.185" pos="0 0 0.265" type="box" rgba="0.2 0.35 0.6 1" mass="40"/>
        <geom class="visual" size="0.25 0.25 0.185" pos="0 0 0.265" type="box" rgba="0.2 0.35 0.6 1"/>
        <site name="mount" size="0.01" pos="0 0 0.45" group="4"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general name="track" joint="track" ctrlrange="0 3" ctrllimited="true" forcelimited="true" forcerange="-25000 25000" biastype="affine" gainprm="600000" biasprm="0 -600000 -15000"/>
  </actuator>

  <sensor>
    <jointpos joint="track" name="track_pos"/>
    <jointvel joint="track" name="track_vel"/>
  </sensor>
</mujoco>
