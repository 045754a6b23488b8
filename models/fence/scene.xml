<!-- fence alone on a floor, written by `python -m cell.devices.scenes` from cell.devices.fence.build_fence() (the model is built in code: edit the builder, not this file). -->
<mujoco model="fence scene">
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
    <body name="fence">
      <geom name="post0" class="collision" size="0.03 0.03 1" pos="-2 -2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom class="visual" size="0.03 0.03 1" pos="-2 -2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom name="post1" class="collision" size="0.03 0.03 1" pos="-1.24 -2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom class="visual" size="0.03 0.03 1" pos="-1.24 -2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom name="post2" class="collision" size="0.03 0.03 1" pos="-0.48 -2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom class="visual" size="0.03 0.03 1" pos="-0.48 -2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom name="panel_front_left0" class="collision" size="0.35 0.01 0.925" pos="-1.62 -2 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom class="visual" size="0.35 0.01 0.925" pos="-1.62 -2 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom name="panel_front_left1" class="collision" size="0.35 0.01 0.925" pos="-0.86 -2 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom class="visual" size="0.35 0.01 0.925" pos="-0.86 -2 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom name="post3" class="collision" size="0.03 0.03 1" pos="0.48 -2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom class="visual" size="0.03 0.03 1" pos="0.48 -2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom name="post4" class="collision" size="0.03 0.03 1" pos="1.24 -2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom class="visual" size="0.03 0.03 1" pos="1.24 -2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom name="post5" class="collision" size="0.03 0.03 1" pos="2 -2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom class="visual" size="0.03 0.03 1" pos="2 -2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom name="panel_front_right0" class="collision" size="0.35 0.01 0.925" pos="0.86 -2 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom class="visual" size="0.35 0.01 0.925" pos="0.86 -2 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom name="panel_front_right1" class="collision" size="0.35 0.01 0.925" pos="1.62 -2 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom class="visual" size="0.35 0.01 0.925" pos="1.62 -2 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom name="post6" class="collision" size="0.03 0.03 1" pos="2 -0.667 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom class="visual" size="0.03 0.03 1" pos="2 -0.667 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom name="post7" class="collision" size="0.03 0.03 1" pos="2 0.667 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom class="visual" size="0.03 0.03 1" pos="2 0.667 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom name="post8" class="collision" size="0.03 0.03 1" pos="2 2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom class="visual" size="0.03 0.03 1" pos="2 2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom name="panel_right0" class="collision" size="0.01 0.6365 0.925" pos="2 -1.3335 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom class="visual" size="0.01 0.6365 0.925" pos="2 -1.3335 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom name="panel_right1" class="collision" size="0.01 0.637 0.925" pos="2 0 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom class="visual" size="0.01 0.637 0.925" pos="2 0 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom name="panel_right2" class="collision" size="0.01 0.6365 0.925" pos="2 1.3335 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom class="visual" size="0.01 0.6365 0.925" pos="2 1.3335 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom name="post9" class="collision" size="0.03 0.03 1" pos="-2 2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom class="visual" size="0.03 0.03 1" pos="-2 2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom name="post10" class="collision" size="0.03 0.03 1" pos="-0.667 2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom class="visual" size="0.03 0.03 1" pos="-0.667 2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom name="post11" class="collision" size="0.03 0.03 1" pos="0.667 2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom class="visual" size="0.03 0.03 1" pos="0.667 2 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom name="panel_back0" class="collision" size="0.6365 0.01 0.925" pos="-1.3335 2 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom class="visual" size="0.6365 0.01 0.925" pos="-1.3335 2 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom name="panel_back1" class="collision" size="0.637 0.01 0.925" pos="0 2 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom class="visual" size="0.637 0.01 0.925" pos="0 2 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom name="panel_back2" class="collision" size="0.6365 0.01 0.925" pos="1.3335 2 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom class="visual" size="0.6365 0.01 0.925" pos="1.3335 2 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom name="post12" class="collision" size="0.03 0.03 1" pos="-2 -0.667 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom class="visual" size="0.03 0.03 1" pos="-2 -0.667 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom name="post13" class="collision" size="0.03 0.03 1" pos="-2 0.667 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom class="visual" size="0.03 0.03 1" pos="-2 0.667 1" type="box" rgba="0.95 0.8 0.1 1"/>
      <geom name="panel_left0" class="collision" size="0.01 0.6365 0.925" pos="-2 -1.3335 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom class="visual" size="0.01 0.6365 0.925" pos="-2 -1.3335 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom name="panel_left1" class="collision" size="0.01 0.637 0.925" pos="-2 0 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom class="visual" size="0.01 0.637 0.925" pos="-2 0 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom name="panel_left2" class="collision" size="0.01 0.6365 0.925" pos="-2 1.3335 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom class="visual" size="0.01 0.6365 0.925" pos="-2 1.3335 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      <geom name="estop" class="visual" size="0.02 0.01" pos="0.48 -2.04 1.1" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.9 0.05 0.05 1"/>
      <site name="estop" size="0.01" pos="0.48 -2.05 1.1"/>
      <body name="gate" pos="-0.45 -2 0">
        <joint name="gate" range="0 1.5708" damping="80" axis="0 0 -1" limited="true"/>
        <geom name="gate" class="collision" size="0.44 0.01 0.925" pos="0.45 0 1.075" type="box" rgba="0.95 0.8 0.1 1" mass="15"/>
        <geom class="visual" size="0.44 0.01 0.925" pos="0.45 0 1.075" type="box" rgba="0.95 0.8 0.1 0.35"/>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="fence" body2="gate"/>
  </contact>

  <actuator>
    <general name="gate" joint="gate" ctrlrange="0 1.5708" ctrllimited="true" input="pos" biastype="affine" gainprm="400" biasprm="0 -400"/>
  </actuator>

  <sensor>
    <jointpos joint="gate" name="gate_pos"/>
  </sensor>
</mujoco>
