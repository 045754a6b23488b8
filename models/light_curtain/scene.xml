<!-- light_curtain alone on a floor, written by `python -m cell.devices.scenes` from cell.devices.light_curtain.build_light_curtain() (the model is built in code: edit the builder, not this file). -->
<mujoco model="light_curtain scene">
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
    <body name="light_curtain">
      <geom name="emitter" class="collision" size="0.015 0.015 0.815" pos="0 -0.015 0.815" type="box" rgba="0.95 0.75 0.1 1"/>
      <geom name="emitter_visual" class="visual" size="0.015 0.015 0.815" pos="0 -0.015 0.815" type="box" rgba="0.95 0.75 0.1 1"/>
      <site name="beam0" size="0.004" pos="0 0 0.1" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam1" size="0.004" pos="0 0 0.13" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam2" size="0.004" pos="0 0 0.16" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam3" size="0.004" pos="0 0 0.19" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam4" size="0.004" pos="0 0 0.22" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam5" size="0.004" pos="0 0 0.25" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam6" size="0.004" pos="0 0 0.28" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam7" size="0.004" pos="0 0 0.31" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam8" size="0.004" pos="0 0 0.34" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam9" size="0.004" pos="0 0 0.37" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam10" size="0.004" pos="0 0 0.4" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam11" size="0.004" pos="0 0 0.43" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam12" size="0.004" pos="0 0 0.46" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam13" size="0.004" pos="0 0 0.49" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam14" size="0.004" pos="0 0 0.52" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam15" size="0.004" pos="0 0 0.55" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam16" size="0.004" pos="0 0 0.58" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam17" size="0.004" pos="0 0 0.61" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam18" size="0.004" pos="0 0 0.64" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam19" size="0.004" pos="0 0 0.67" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam20" size="0.004" pos="0 0 0.7" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam21" size="0.004" pos="0 0 0.73" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam22" size="0.004" pos="0 0 0.76" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam23" size="0.004" pos="0 0 0.79" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam24" size="0.004" pos="0 0 0.82" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam25" size="0.004" pos="0 0 0.85" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam26" size="0.004" pos="0 0 0.88" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam27" size="0.004" pos="0 0 0.91" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam28" size="0.004" pos="0 0 0.94" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam29" size="0.004" pos="0 0 0.97" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam30" size="0.004" pos="0 0 1" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam31" size="0.004" pos="0 0 1.03" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam32" size="0.004" pos="0 0 1.06" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam33" size="0.004" pos="0 0 1.09" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam34" size="0.004" pos="0 0 1.12" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam35" size="0.004" pos="0 0 1.15" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam36" size="0.004" pos="0 0 1.18" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam37" size="0.004" pos="0 0 1.21" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam38" size="0.004" pos="0 0 1.24" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam39" size="0.004" pos="0 0 1.27" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam40" size="0.004" pos="0 0 1.3" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam41" size="0.004" pos="0 0 1.33" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam42" size="0.004" pos="0 0 1.36" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam43" size="0.004" pos="0 0 1.39" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam44" size="0.004" pos="0 0 1.42" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam45" size="0.004" pos="0 0 1.45" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam46" size="0.004" pos="0 0 1.48" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam47" size="0.004" pos="0 0 1.51" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam48" size="0.004" pos="0 0 1.54" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam49" size="0.004" pos="0 0 1.57" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <site name="beam50" size="0.004" pos="0 0 1.6" quat="0.707107 -0.707107 0 0" group="2" rgba="1 0.1 0.1 0.5"/>
      <body name="receiver" pos="0 1 0">
        <geom name="receiver" class="collision" size="0.015 0.015 0.815" pos="0 0.015 0.815" type="box" rgba="0.95 0.75 0.1 1"/>
        <geom name="receiver_visual" class="visual" size="0.015 0.015 0.815" pos="0 0.015 0.815" type="box" rgba="0.95 0.75 0.1 1"/>
      </body>
    </body>
  </worldbody>

  <sensor>
    <rangefinder site="beam0" name="beam0"/>
    <rangefinder site="beam1" name="beam1"/>
    <rangefinder site="beam2" name="beam2"/>
    <rangefinder site="beam3" name="beam3"/>
    <rangefinder site="beam4" name="beam4"/>
    <rangefinder site="beam5" name="beam5"/>
    <rangefinder site="beam6" name="beam6"/>
    <rangefinder site="beam7" name="beam7"/>
    <rangefinder site="beam8" name="beam8"/>
    <rangefinder site="beam9" name="beam9"/>
    <rangefinder site="beam10" name="beam10"/>
    <rangefinder site="beam11" name="beam11"/>
    <rangefinder site="beam12" name="beam12"/>
    <rangefinder site="beam13" name="beam13"/>
    <rangefinder site="beam14" name="beam14"/>
    <rangefinder site="beam15" name="beam15"/>
    <rangefinder site="beam16" name="beam16"/>
    <rangefinder site="beam17" name="beam17"/>
    <rangefinder site="beam18" name="beam18"/>
    <rangefinder site="beam19" name="beam19"/>
    <rangefinder site="beam20" name="beam20"/>
    <rangefinder site="beam21" name="beam21"/>
    <rangefinder site="beam22" name="beam22"/>
    <rangefinder site="beam23" name="beam23"/>
    <rangefinder site="beam24" name="beam24"/>
    <rangefinder site="beam25" name="beam25"/>
    <rangefinder site="beam26" name="beam26"/>
    <rangefinder site="beam27" name="beam27"/>
    <rangefinder site="beam28" name="beam28"/>
    <rangefinder site="beam29" name="beam29"/>
    <rangefinder site="beam30" name="beam30"/>
    <rangefinder site="beam31" name="beam31"/>
    <rangefinder site="beam32" name="beam32"/>
    <rangefinder site="beam33" name="beam33"/>
    <rangefinder site="beam34" name="beam34"/>
    <rangefinder site="beam35" name="beam35"/>
    <rangefinder site="beam36" name="beam36"/>
    <rangefinder site="beam37" name="beam37"/>
    <rangefinder site="beam38" name="beam38"/>
    <rangefinder site="beam39" name="beam39"/>
    <rangefinder site="beam40" name="beam40"/>
    <rangefinder site="beam41" name="beam41"/>
    <rangefinder site="beam42" name="beam42"/>
    <rangefinder site="beam43" name="beam43"/>
    <rangefinder site="beam44" name="beam44"/>
    <rangefinder site="beam45" name="beam45"/>
    <rangefinder site="beam46" name="beam46"/>
    <rangefinder site="beam47" name="beam47"/>
    <rangefinder site="beam48" name="beam48"/>
    <rangefinder site="beam49" name="beam49"/>
    <rangefinder site="beam50" name="beam50"/>
  </sensor>
</mujoco>
