<!--
  arm6 alone on its pedestal: the robot file, a floor, lights and a camera.

  The world frame is the robot's base frame (frame 0 of the DH table), so poses read in this scene
  are base-frame poses. The pedestal is a 0.45 m box and the floor lies at z = -0.45 m: the base
  stands 0.45 m above the floor, as it does in the cell (where the floor is at z = 0 instead).
  View with: python -m mujoco.viewer --mjcf models/arm6/scene.xml
-->
<mujoco model="arm6 scene">
  <include file="arm6.xml"/>

  <statistic center="0.3 0 0.3" extent="1.4"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <rgba haze="0.15 0.25 0.35 1"/>
    <global azimuth="150" elevation="-20"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="512"
             height="3072"/>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4"
             rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5"
              reflectance="0.2"/>
    <material name="pedestal" rgba="0.35 0.36 0.38 1"/>
  </asset>

  <worldbody>
    <light pos="0 0 3.0" dir="0 0 -1" directional="true"/>
    <light pos="1.5 -1.5 2.5" dir="-0.5 0.5 -1" diffuse="0.4 0.4 0.4"/>
    <geom name="floor" type="plane" pos="0 0 -0.45" size="0 0 0.05" material="groundplane"/>
    <!-- pedestal 0.40 x 0.40 x 0.45 m, top face at the base (z = 0) -->
    <geom name="pedestal" type="box" pos="0 0 -0.225" size="0.2 0.2 0.225" material="pedestal"/>
    <camera name="overview" pos="2.0 -1.6 1.1" xyaxes="0.625 0.781 0 -0.27 0.216 0.938"/>
  </worldbody>
</mujoco>
