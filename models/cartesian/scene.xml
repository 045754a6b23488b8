<!--
  cartesian alone on the floor: the robot file, a floor, lights and a camera.

  cartesian.xml is written from dh.toml by `python -m cell.build.dh_model`; the world frame is the
  robot's mounting frame (its root body `cartesian`), so poses read in this scene are in that frame.
  View with: python -m mujoco.viewer --mjcf models/cartesian/scene.xml
-->
<mujoco model="cartesian scene">
  <include file="cartesian.xml"/>

  <statistic center="0 0 1.0" extent="3.0"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="150" elevation="-20" offwidth="640" offheight="480"/>
  </visual>

  <asset>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4"
             rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5"
              reflectance="0.2"/>
  </asset>

  <worldbody>
    <light pos="0 0 4.0" dir="0 0 -1" directional="true"/>
    <light pos="1.5 -1.5 3.0" dir="-0.5 0.5 -1" diffuse="0.4 0.4 0.4"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="groundplane"/>
  </worldbody>
</mujoco>
