<!--
  gripper_double scene: the double gripper on a test stand with the flange axis horizontal
  (flange z = world +x), gripper `a` pointing down with tcp_a at the centre of a 0.05 m / 0.2 kg
  part on a table (top at z = 0.40); gripper `b` points up. Turning the flange 180 degrees about
  its axis would bring `b` down. Close with ctrl `gA/a_fingers` -> 0; lift with the stand's
  slide joint (position actuator `lift`, m above the start). A jointed stand, not a mocap body: a mocap body has no velocity, so friction
  at the pads would not drag the part. Attached with prefix "gA/" as the cell attaches it.
  5 ms step, implicitfast.
-->
<mujoco model="gripper_double scene">
  <option timestep="0.005" integrator="implicitfast"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="60" elevation="-20"/>
  </visual>

  <asset>
    <model name="gripper_double" file="gripper_double.xml"/>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4"
             rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5"
              reflectance="0.2"/>
  </asset>

  <actuator>
    <position name="lift" joint="lift" kp="20000" kv="500" ctrlrange="-0.1 0.5"/>
  </actuator>

  <worldbody>
    <light pos="0 0 2" dir="0 0 -1" directional="true"/>
    <geom name="floor" size="0 0 0.05" type="plane" material="groundplane"/>
    <geom name="table" type="box" size="0.2 0.2 0.02" pos="0 0 0.38" rgba="0.5 0.4 0.3 1"/>
    <body name="part" pos="0 0 0.425">
      <freejoint name="part"/>
      <geom name="part" type="box" size="0.025 0.025 0.025" mass="0.2" rgba="0.8 0.8 0.2 1"/>
    </body>
    <!-- flange rotated +90 deg about y (flange x = world -z): tcp_a = mount + (0.09, 0, -0.16) -->
    <body name="mount" pos="-0.09 0 0.585" quat="0.70710678 0 0.70710678 0">
      <joint name="lift" type="slide" axis="-1 0 0"/>
      <geom name="mount" type="cylinder" size="0.03 0.02" pos="0 0 -0.02" mass="1"
            contype="0" conaffinity="0" rgba="0.4 0.4 0.4 1"/>
      <attach model="gripper_double" body="gripper" prefix="gA/"/>
    </body>
  </worldbody>

  <keyframe>
    <!-- fingers open (ctrl = aperture, m); with ctrl 0 the gripper closes on the part at once -->
    <key name="open" ctrl="0 0.09 0.09"/>
  </keyframe>
</mujoco>
