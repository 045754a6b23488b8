<!-- Operator: a 1.75 m, 75 kg person of capsules, moved along scenario waypoints by stiff servos.
     Dimensions: README.md (DIN 33402-2 / ISO 7250-1 50th-percentile adult male, rounded).
     Root body `operator`: origin on the floor between the feet, +x = facing direction.
     Joints: slide x, slide y (driven), slide z (free: gravity puts the weight on the feet, so a
     floor mat reads it), hinge yaw (driven). Each driven joint has a position servo (`x`, `y`,
     `yaw`) and a velocity servo (`x_vel`, `y_vel`, `yaw_vel`): force = kp (q* - q) + kv (qd* - qd),
     so the body tracks a walking path without lag. Feet are frictionless (condim 1) so the servos
     do not fight floor friction. -->
<mujoco model="operator">
  <compiler angle="radian"/>

  <default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="2" density="0" rgba="0.2 0.45 0.8 1"/>
    </default>
    <default class="collision">
      <!-- priority 1: these frictionless contact parameters win over the floor's -->
      <geom group="3" condim="1" priority="1"/>
    </default>
  </default>

  <worldbody>
    <body name="operator">
      <!-- 75 kg; CoM at 0.56 of stature (Winter 2009, Biomechanics and Motor Control of Human
           Movement, table 4.1); whole-body moments of inertia standing, arms at the sides, about
           the CoM: about 12 kg m^2 about the horizontal axes, 2 kg m^2 about the vertical one
           (only the yaw value matters: the body does not tilt). -->
      <inertial pos="0 0 0.98" mass="75" diaginertia="12.0 11.0 2.0"/>
      <joint name="x" type="slide" axis="1 0 0" damping="0"/>
      <joint name="y" type="slide" axis="0 1 0" damping="0"/>
      <joint name="z" type="slide" axis="0 0 1" range="-0.05 0.5" limited="true"/>
      <joint name="yaw" type="hinge" axis="0 0 1"/>

      <!-- feet: foot length 0.265 m, breadth 0.09 m, ankle height 0.08 m -->
      <geom name="foot_l" class="collision" type="capsule" size="0.045" fromto="-0.05 0.10 0.045 0.125 0.10 0.045"/>
      <geom name="foot_r" class="collision" type="capsule" size="0.045" fromto="-0.05 -0.10 0.045 0.125 -0.10 0.045"/>
      <!-- shanks (ankle 0.08 m to knee 0.50 m) and thighs (knee to hip 0.90 m) -->
      <geom name="shank_l" class="collision" type="capsule" size="0.055" fromto="0 0.10 0.14 0 0.10 0.50"/>
      <geom name="shank_r" class="collision" type="capsule" size="0.055" fromto="0 -0.10 0.14 0 -0.10 0.50"/>
      <geom name="thigh_l" class="collision" type="capsule" size="0.08" fromto="0 0.095 0.52 0 0.09 0.90"/>
      <geom name="thigh_r" class="collision" type="capsule" size="0.08" fromto="0 -0.095 0.52 0 -0.09 0.90"/>
      <!-- trunk 0.90 m to 1.45 m (shoulder height), chest depth 0.26 m, hip breadth 0.36 m -->
      <geom name="pelvis" class="collision" type="capsule" size="0.13" fromto="0 -0.05 0.97 0 0.05 0.97"/>
      <geom name="trunk" class="collision" type="capsule" size="0.14" fromto="0 0 1.05 0 0 1.30"/>
      <!-- shoulders: biacromial breadth 0.40 m at 1.45 m -->
      <geom name="shoulders" class="collision" type="capsule" size="0.06" fromto="0 -0.17 1.42 0 0.17 1.42"/>
      <!-- neck and head: head breadth 0.155 m, length 0.195 m, top of head at 1.75 m -->
      <geom name="neck" class="collision" type="capsule" size="0.05" fromto="0 0 1.46 0 0 1.56"/>
      <geom name="head" class="collision" type="sphere" size="0.095" pos="0.01 0 1.655"/>
      <!-- arms hanging: shoulder-elbow 0.34 m, elbow-fingertip 0.44 m, fingertips at 0.66 m -->
      <geom name="upper_arm_l" class="collision" type="capsule" size="0.045" fromto="0 0.21 1.40 0 0.23 1.07"/>
      <geom name="upper_arm_r" class="collision" type="capsule" size="0.045" fromto="0 -0.21 1.40 0 -0.23 1.07"/>
      <geom name="forearm_l" class="collision" type="capsule" size="0.04" fromto="0 0.23 1.07 0.02 0.24 0.70"/>
      <geom name="forearm_r" class="collision" type="capsule" size="0.04" fromto="0 -0.23 1.07 0.02 -0.24 0.70"/>

      <geom class="visual" type="capsule" size="0.045" fromto="-0.05 0.10 0.045 0.125 0.10 0.045" rgba="0.15 0.15 0.15 1"/>
      <geom class="visual" type="capsule" size="0.045" fromto="-0.05 -0.10 0.045 0.125 -0.10 0.045" rgba="0.15 0.15 0.15 1"/>
      <geom class="visual" type="capsule" size="0.055" fromto="0 0.10 0.14 0 0.10 0.50"/>
      <geom class="visual" type="capsule" size="0.055" fromto="0 -0.10 0.14 0 -0.10 0.50"/>
      <geom class="visual" type="capsule" size="0.08" fromto="0 0.095 0.52 0 0.09 0.90"/>
      <geom class="visual" type="capsule" size="0.08" fromto="0 -0.095 0.52 0 -0.09 0.90"/>
      <geom class="visual" type="capsule" size="0.13" fromto="0 -0.05 0.97 0 0.05 0.97"/>
      <geom class="visual" type="capsule" size="0.14" fromto="0 0 1.05 0 0 1.30" rgba="1 0.55 0.1 1"/>
      <geom class="visual" type="capsule" size="0.06" fromto="0 -0.17 1.42 0 0.17 1.42" rgba="1 0.55 0.1 1"/>
      <geom class="visual" type="capsule" size="0.05" fromto="0 0 1.46 0 0 1.56" rgba="0.9 0.75 0.6 1"/>
      <geom class="visual" type="sphere" size="0.095" pos="0.01 0 1.655" rgba="0.9 0.75 0.6 1"/>
      <geom class="visual" type="capsule" size="0.045" fromto="0 0.21 1.40 0 0.23 1.07" rgba="1 0.55 0.1 1"/>
      <geom class="visual" type="capsule" size="0.045" fromto="0 -0.21 1.40 0 -0.23 1.07" rgba="1 0.55 0.1 1"/>
      <geom class="visual" type="capsule" size="0.04" fromto="0 0.23 1.07 0.02 0.24 0.70" rgba="0.9 0.75 0.6 1"/>
      <geom class="visual" type="capsule" size="0.04" fromto="0 -0.23 1.07 0.02 -0.24 0.70" rgba="0.9 0.75 0.6 1"/>

      <site name="head_top" pos="0 0 1.75" size="0.01"/>
      <site name="pelvis" pos="0 0 0.97" size="0.01"/>
    </body>
  </worldbody>

  <!-- Servo gains for m = 75 kg and omega = 40 rad/s, critically damped:
       kp = m omega^2 = 120000 N/m, kv = 2 m omega = 6000 N s/m; yaw for I_zz = 2 kg m^2:
       kp = 3200 N m/rad, kv = 160 N m s/rad. omega dt = 0.2 at a 5 ms step. -->
  <actuator>
    <position name="x" joint="x" kp="120000" ctrllimited="false"/>
    <position name="y" joint="y" kp="120000" ctrllimited="false"/>
    <position name="yaw" joint="yaw" kp="3200" ctrllimited="false"/>
    <velocity name="x_vel" joint="x" kv="6000" ctrllimited="false"/>
    <velocity name="y_vel" joint="y" kv="6000" ctrllimited="false"/>
    <velocity name="yaw_vel" joint="yaw" kv="160" ctrllimited="false"/>
  </actuator>

  <sensor>
    <framepos name="position" objtype="site" objname="pelvis"/>
  </sensor>
</mujoco>
