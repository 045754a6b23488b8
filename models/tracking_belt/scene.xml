<!-- tracking_belt alone on a floor, written by `python -m cell.devices.scenes` from cell.devices.tracking_belt.build_tracking_belt() (the model is built in code: edit the builder, not this file). -->
<mujoco model="tracking_belt scene">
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
    <body name="tracking_belt">
      <geom name="belt" class="collision" size="1.5 0.11 0.01" pos="1.2 0 0.49" type="box" priority="1" friction="0.8" surfacevel="0.06"/>
      <geom class="visual" size="1.5 0.11 0.01" pos="1.2 0 0.49" type="box" rgba="0.12 0.12 0.12 1"/>
      <geom name="guide_l" class="collision" size="1.5 0.005 0.015" pos="1.2 0.105 0.515" type="box" priority="1" friction="0.15"/>
      <geom class="visual" size="1.5 0.005 0.015" pos="1.2 0.105 0.515" type="box" rgba="0.9 0.9 0.9 1"/>
      <geom name="side_l" class="collision" size="1.5 0.01 0.04" pos="1.2 0.115 0.44" type="box"/>
      <geom class="visual" size="1.5 0.01 0.04" pos="1.2 0.115 0.44" type="box" rgba="0.35 0.45 0.55 1"/>
      <geom name="guide_r" class="collision" size="1.5 0.005 0.015" pos="1.2 -0.105 0.515" type="box" priority="1" friction="0.15"/>
      <geom class="visual" size="1.5 0.005 0.015" pos="1.2 -0.105 0.515" type="box" rgba="0.9 0.9 0.9 1"/>
      <geom name="side_r" class="collision" size="1.5 0.01 0.04" pos="1.2 -0.115 0.44" type="box"/>
      <geom class="visual" size="1.5 0.01 0.04" pos="1.2 -0.115 0.44" type="box" rgba="0.35 0.45 0.55 1"/>
      <geom class="collision" size="0.02 0.02 0.2" pos="-0.25 0.09 0.2" type="box"/>
      <geom class="visual" size="0.02 0.02 0.2" pos="-0.25 0.09 0.2" type="box" rgba="0.35 0.45 0.55 1"/>
      <geom class="collision" size="0.02 0.02 0.2" pos="-0.25 -0.09 0.2" type="box"/>
      <geom class="visual" size="0.02 0.02 0.2" pos="-0.25 -0.09 0.2" type="box" rgba="0.35 0.45 0.55 1"/>
      <geom class="collision" size="0.02 0.02 0.2" pos="1.2 0.09 0.2" type="box"/>
      <geom class="visual" size="0.02 0.02 0.2" pos="1.2 0.09 0.2" type="box" rgba="0.35 0.45 0.55 1"/>
      <geom class="collision" size="0.02 0.02 0.2" pos="1.2 -0.09 0.2" type="box"/>
      <geom class="visual" size="0.02 0.02 0.2" pos="1.2 -0.09 0.2" type="box" rgba="0.35 0.45 0.55 1"/>
      <geom class="collision" size="0.02 0.02 0.2" pos="2.65 0.09 0.2" type="box"/>
      <geom class="visual" size="0.02 0.02 0.2" pos="2.65 0.09 0.2" type="box" rgba="0.35 0.45 0.55 1"/>
      <geom class="collision" size="0.02 0.02 0.2" pos="2.65 -0.09 0.2" type="box"/>
      <geom class="visual" size="0.02 0.02 0.2" pos="2.65 -0.09 0.2" type="box" rgba="0.35 0.45 0.55 1"/>
      <geom name="sync_emitter" class="collision" size="0.01 0.01 0.03" pos="0.3 0.14 0.52" type="box"/>
      <geom class="visual" size="0.01 0.01 0.03" pos="0.3 0.14 0.52" type="box" rgba="0.1 0.1 0.8 1"/>
      <geom name="sync_reflector" class="collision" size="0.01 0.01 0.03" pos="0.3 -0.14 0.52" type="box"/>
      <geom class="visual" size="0.01 0.01 0.03" pos="0.3 -0.14 0.52" type="box" rgba="0.8 0.1 0.1 1"/>
      <site name="sync_eye" pos="0.3 0 0.5" group="4" rgba="1 0 0 1"/>
      <site name="load" size="0.01" pos="0 0 0.5" group="4"/>
      <site name="unload" size="0.01" pos="2.4 0 0.5" group="4"/>
    </body>
  </worldbody>
</mujoco>
