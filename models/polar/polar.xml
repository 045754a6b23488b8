<!-- polar: written by `python -m cell.build.dh_model` from dh.toml (the one source of its numbers; do not edit by hand). See README.md. -->
<mujoco model="polar">
  <compiler angle="radian"/>

  <option integrator="implicitfast"/>

  <size nkey="1"/>

  <default>
    <default class="polar">
      <joint actuatorgravcomp="true"/>
      <site group="4"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="collision">
        <geom group="3" rgba="0.5 0.5 0.9 0.4" density="0"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="polar_paint" rgba="0.15 0.45 0.75 1"/>
    <material name="polar_grey" rgba="0.25 0.25 0.27 1"/>
    <material name="polar_steel" rgba="0.7 0.71 0.73 1"/>
  </asset>

  <worldbody>
    <body name="polar" childclass="polar">
      <geom name="base_visual" class="visual" size="0.18 0.05" pos="0 0 0.05" quat="0 1 0 0" type="cylinder" material="polar_grey"/>
      <geom name="base_collision" class="collision" size="0.18 0.05" pos="0 0 0.05" quat="0 1 0 0" type="cylinder"/>
      <body name="link1" gravcomp="1">
        <inertial pos="0 0 0.35" quat="0.707107 -0.707107 0 0" mass="20" diaginertia="1.139 0.144 1.139"/>
        <joint name="joint1" range="-2.96706 2.96706" actuatorfrcrange="-400 400" armature="0.4" damping="4"/>
        <geom name="turret_visual" class="visual" size="0.12 0.275" pos="0 0 0.375" quat="0 1 0 0" type="cylinder" material="polar_paint"/>
        <geom name="turret_collision" class="collision" size="0.12 0.275" pos="0 0 0.375" quat="0 1 0 0" type="cylinder"/>
        <geom name="fork_visual" class="visual" size="0.05 0.13" pos="0 0 0.75" quat="0.707107 0.707107 0 0" type="cylinder" material="polar_grey"/>
        <geom name="fork_collision" class="collision" size="0.05 0.13" pos="0 0 0.75" quat="0.707107 0.707107 0 0" type="cylinder"/>
        <body name="link2" pos="0 0 0.75" quat="0.707107 -0.707107 0 0" gravcomp="1">
          <inertial pos="0.1 0 0" quat="0.5 0.5 0.5 0.5" mass="10" diaginertia="0.06 0.06 0.03"/>
          <joint name="joint2" range="-0.785398 1.0472" actuatorfrcrange="-400 400" armature="0.4" damping="4"/>
          <geom name="hub_visual" class="visual" size="0.09 0.08" quat="0 1 0 0" type="cylinder" material="polar_paint"/>
          <geom name="hub_collision" class="collision" size="0.09 0.08" quat="0 1 0 0" type="cylinder"/>
          <geom name="arm_sleeve_visual" class="visual" size="0.055 0.0425" pos="0.0425 0 0" quat="0.707107 0 -0.707107 0" type="capsule" material="polar_paint"/>
          <geom name="arm_sleeve_collision" class="collision" size="0.055 0.0425" pos="0.0425 0 0" quat="0.707107 0 -0.707107 0" type="capsule"/>
          <body name="link3" quat="0.5 0.5 0.5 0.5" gravcomp="1">
            <inertial pos="0 0 -0.4" mass="5" diaginertia="0.27 0.27 0.004"/>
            <joint name="joint3" type="slide" range="0.25 1.05" actuatorfrcrange="-600 600" armature="10" damping="50"/>
            <geom name="arm_visual" class="visual" size="0.04 0.395" pos="0 0 -0.455" quat="0 1 0 0" type="capsule" material="polar_steel"/>
            <geom name="arm_collision" class="collision" size="0.04 0.395" pos="0 0 -0.455" quat="0 1 0 0" type="capsule"/>
            <body name="link4" gravcomp="1">
              <inertial pos="0 0 0" quat="0.707107 -0.707107 0 0" mass="2" diaginertia="0.004 0.004 0.004"/>
              <joint name="joint4" range="-3.14159 3.14159" actuatorfrcrange="-30 30" armature="0.05" damping="0.5"/>
              <geom name="wrist_roll_visual" class="visual" size="0.05 0.02" pos="0 0 -0.02" quat="0 1 0 0" type="cylinder" material="polar_grey"/>
              <geom name="wrist_roll_collision" class="collision" size="0.05 0.02" pos="0 0 -0.02" quat="0 1 0 0" type="cylinder"/>
              <body name="link5" quat="0.707107 -0.707107 0 0" gravcomp="1">
                <inertial pos="0 0 0" quat="0.707107 0.707107 0 0" mass="1.5" diaginertia="0.003 0.003 0.002"/>
                <joint name="joint5" range="-2.0944 2.0944" actuatorfrcrange="-30 30" armature="0.05" damping="0.5"/>
                <geom name="wrist_bend_visual" class="visual" size="0.045 0.05" quat="0 1 0 0" type="cylinder" material="polar_paint"/>
                <geom name="wrist_bend_collision" class="collision" size="0.045 0.05" quat="0 1 0 0" type="cylinder"/>
                <body name="link6" quat="0.707107 0.707107 0 0" gravcomp="1">
                  <inertial pos="0 0 0.08" mass="0.3" diaginertia="0.00016 0.00016 0.00024"/>
                  <joint name="joint6" range="-6.28319 6.28319" actuatorfrcrange="-15 15" armature="0.02" damping="0.5"/>
                  <geom name="flange_visual" class="visual" size="0.04 0.03" pos="0 0 0.07" quat="0 1 0 0" type="cylinder" material="polar_steel"/>
                  <geom name="flange_collision" class="collision" size="0.04 0.03" pos="0 0 0.07" quat="0 1 0 0" type="cylinder"/>
                  <site name="flange" size="0.01" pos="0 0 0.1" rgba="1 0.2 0.2 1"/>
                  <site name="tcp" size="0.01" pos="0 0 0.1" rgba="0.2 1 0.2 1"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="polar" body2="link1"/>
    <exclude body1="link1" body2="link3"/>
    <exclude body1="link3" body2="link5"/>
    <exclude body1="link4" body2="link6"/>
  </contact>

  <actuator>
    <general name="act1" joint="joint1" ctrlrange="-2.96706 2.96706" forcerange="-400 400" input="pos" biastype="affine" gainprm="72000" biasprm="0 -72000 -1004"/>
    <general name="act2" joint="joint2" ctrlrange="-0.785398 1.0472" forcerange="-400 400" input="pos" biastype="affine" gainprm="75000" biasprm="0 -75000 -1046"/>
    <general name="act3" joint="joint3" ctrlrange="0.25 1.05" forcerange="-600 600" input="pos" biastype="affine" gainprm="200000" biasprm="0 -200000 -2750"/>
    <general name="act4" joint="joint4" ctrlrange="-3.14159 3.14159" forcerange="-30 30" input="pos" biastype="affine" gainprm="800" biasprm="0 -800 -10.7"/>
    <general name="act5" joint="joint5" ctrlrange="-2.0944 2.0944" forcerange="-30 30" input="pos" biastype="affine" gainprm="800" biasprm="0 -800 -10.7"/>
    <general name="act6" joint="joint6" ctrlrange="-6.28319 6.28319" forcerange="-15 15" input="pos" biastype="affine" gainprm="300" biasprm="0 -300 -3.7"/>
  </actuator>

  <sensor>
    <jointpos joint="joint1" name="joint1_pos"/>
    <jointvel joint="joint1" name="joint1_vel"/>
    <jointactuatorfrc joint="joint1" name="joint1_torque"/>
    <jointpos joint="joint2" name="joint2_pos"/>
    <jointvel joint="joint2" name="joint2_vel"/>
    <jointactuatorfrc joint="joint2" name="joint2_torque"/>
    <jointpos joint="joint3" name="joint3_pos"/>
    <jointvel joint="joint3" name="joint3_vel"/>
    <jointactuatorfrc joint="joint3" name="joint3_torque"/>
    <jointpos joint="joint4" name="joint4_pos"/>
    <jointvel joint="joint4" name="joint4_vel"/>
    <jointactuatorfrc joint="joint4" name="joint4_torque"/>
    <jointpos joint="joint5" name="joint5_pos"/>
    <jointvel joint="joint5" name="joint5_vel"/>
    <jointactuatorfrc joint="joint5" name="joint5_torque"/>
    <jointpos joint="joint6" name="joint6_pos"/>
    <jointvel joint="joint6" name="joint6_vel"/>
    <jointactuatorfrc joint="joint6" name="joint6_torque"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="0 0 0.35 0 1.5708 0" ctrl="0 0 0.35 0 1.5708 0"/>
  </keyframe>
</mujoco>
