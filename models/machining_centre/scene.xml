<!--
  machining_centre scene: the machine alone on a floor with one 0.05 m / 0.2 kg part on the seat.
  Drive it with the actuators `door` (0 closed .. 0.40 open, m), `clamp` (0 open .. 0.032, m)
  and `spindle` (rad/s). 5 ms step, implicitfast (../../shared notes).
-->
<mujoco model="machining_centre scene">
  <include file="machining_centre.xml"/>

  <option timestep="0.005" integrator="implicitfast"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="30" elevation="-20"/>
  </visual>

  <asset>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4"
             rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5"
              reflectance="0.2"/>
  </asset>

  <worldbody>
    <light pos="0.5 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" size="0 0 0.05" type="plane" material="groundplane"/>
    <!-- demonstration part: 0.05 m cube, 0.2 kg, resting on the seat -->
    <body name="part" pos="0 0 0.875">
      <freejoint name="part"/>
      <geom name="part" type="box" size="0.025 0.025 0.025" mass="0.2" rgba="0.8 0.8 0.2 1"/>
    </body>
  </worldbody>
</mujoco>
