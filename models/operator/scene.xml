<!-- The operator alone on a floor. -->
<mujoco model="operator scene">
  <include file="operator.xml"/>
  <option timestep="0.005" integrator="implicitfast"/>
  <visual><global offwidth="640" offheight="480"/></visual>
  <worldbody>
    <light pos="0 0 4" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="5 5 0.05" rgba="0.8 0.8 0.8 1"/>
  </worldbody>
  <keyframe>
    <key name="home" qpos="0 0 0 0"/>
  </keyframe>
</mujoco>
