<!-- floor_mat alone on a floor, written by `python -m cell.devices.scenes` from cell.devices.floor_mat.build_floor_mat() (the model is built in code: edit the builder, not this file). -->
<mujoco model="floor_mat scene">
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
    <body name="floor_mat">
      <body name="plate" pos="0 0 0.001">
        <joint name="mat" type="slide" range="-0.001 0.001" damping="50" limited="true"/>
        <geom name="plate" class="collision" size="0.6 0.4 0.006" pos="0 0 0.006" type="box" rgba="0.95 0.85 0.1 1" mass="13.824"/>
        <geom name="plate_visual" class="visual" size="0.6 0.4 0.006" pos="0 0 0.006" type="box" rgba="0.95 0.85 0.1 1"/>
        <site name="mat" size="0.6 0.4 0.006" pos="0 0 0.012" type="box" group="2" rgba="1 0.3 0 0.2"/>
      </body>
    </body>
  </worldbody>

  <sensor>
    <touch site="mat" name="mat"/>
  </sensor>
</mujoco>
