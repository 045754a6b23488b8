<!-- nozzle alone on a floor, written by `python -m cell.devices.scenes` from cell.devices.nozzle.build_nozzle() (the model is built in code: edit the builder, not this file). -->
<mujoco model="nozzle scene">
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
    <body name="nozzle" gravcomp="1">
      <geom name="gun" class="collision" size="0.035 0.05" pos="0 0 0.05" type="cylinder" rgba="0.3 0.3 0.35 1" mass="1.08"/>
      <geom class="visual" size="0.035 0.05" pos="0 0 0.05" type="cylinder" rgba="0.3 0.3 0.35 1"/>
      <geom name="tip" class="collision" size="0.006 0.03" pos="0 0 0.13" type="cylinder" rgba="0.8 0.8 0.82 1" mass="0.12"/>
      <geom class="visual" size="0.006 0.03" pos="0 0 0.13" type="cylinder" rgba="0.8 0.8 0.82 1"/>
      <site name="tcp" size="0.004" pos="0 0 0.164" rgba="1 0.2 0.2 1"/>
    </body>
  </worldbody>
</mujoco>
