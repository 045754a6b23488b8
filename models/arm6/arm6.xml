<!--
  arm6: a 6-revolute-joint industrial arm of the small 6 kg-payload class (anthropomorphic arm with
  shoulder and elbow offsets, spherical wrist), for the workcell simulator.

  Kinematics: the standard Denavit-Hartenberg table in dh.toml is the single source. Body i carries
  joint<i> about its local z at its origin; body i+1 sits in body i at
      Rz(offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i)      (A_i of the table at theta_i = 0),
  so the joint angle qpos[i] is the DH variable theta_i and the `flange` site is frame 6 of the
  table. The pos/quat numbers below are that product written to full double precision
  (quaternions wxyz; sqrt(1/2) = 0.70710678118654752). tests/test_arm6_model.py checks the site
  pose against cell.kinematics.arm6_robot().fk(q) to 1e-9.

  Frame 0 (body `arm6`) is the bottom of the base flange, z up, x forward (the direction the arm
  points at q = 0). The base is bolted to its parent: no free joint.

  Masses, inertias, armature, damping and servo gains are chosen, not measured: see README.md.
  Units: m, kg, s, rad, N m.
-->
<mujoco model="arm6">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast"/>

  <default>
    <default class="arm6">
      <joint axis="0 0 1" actuatorgravcomp="true"/>
      <site group="4" rgba="1 0.2 0.2 1" size="0.01"/>
      <default class="axis_main">
        <!-- axes 1-3: reflected rotor inertia and viscous friction (README "Joint dynamics") -->
        <joint armature="0.4" damping="4"/>
      </default>
      <default class="axis_wrist">
        <joint armature="0.05" damping="0.5"/>
      </default>
      <default class="visual">
        <geom group="2" contype="0" conaffinity="0" density="0" material="arm6_orange"/>
      </default>
      <default class="collision">
        <geom group="3" type="capsule" density="0" rgba="0.5 0.5 0.9 0.4"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="arm6_orange" rgba="0.93 0.45 0.09 1" specular="0.3" shininess="0.4"/>
    <material name="arm6_grey" rgba="0.25 0.25 0.27 1" specular="0.2"/>
    <material name="arm6_steel" rgba="0.70 0.71 0.73 1" specular="0.6" shininess="0.8"/>
  </asset>

  <worldbody>
    <body name="arm6" childclass="arm6">
      <!-- fixed base: 15 kg, solid cylinder r 0.12 m, h 0.18 m -->
      <inertial pos="0 0 0.09" mass="15" diaginertia="0.0945 0.0945 0.108"/>
      <geom name="base_visual" class="visual" type="cylinder" pos="0 0 0.09" size="0.12 0.09"
            material="arm6_grey"/>
      <geom name="base_collision" class="collision" type="cylinder" pos="0 0 0.09"
            size="0.12 0.09"/>

      <body name="link1" gravcomp="1">
        <!-- turret with the shoulder housing: 14 kg, cylinder r 0.11 m, h 0.25 m about z -->
        <inertial pos="0.02 0 0.31" mass="14" diaginertia="0.1153 0.1153 0.0847"/>
        <joint name="joint1" class="axis_main" range="-2.9670597283903604 2.9670597283903604"
               actuatorfrcrange="-300 300"/>
        <geom name="link1_turret" class="visual" type="cylinder" pos="0 0 0.265" size="0.1 0.085"/>
        <geom name="link1_shoulder" class="visual" type="cylinder" pos="0.05 0 0.4"
              quat="0.70710678118654752 -0.70710678118654752 0 0" size="0.09 0.085"/>
        <geom name="link1_turret_collision" class="collision" fromto="0 0 0.2 0 0 0.33"
              size="0.1"/>
        <geom name="link1_shoulder_collision" class="collision"
              fromto="0.05 -0.07 0.4 0.05 0.07 0.4"
              size="0.09"/>

        <!-- A_1: Rz(0) Tz(0.400) Tx(0.050) Rx(-90 deg) -->
        <body name="link2" pos="0.05 0 0.4" quat="0.70710678118654752 -0.70710678118654752 0 0"
              gravcomp="1">
          <!-- upper arm: 11 kg, cylinder r 0.07 m, l 0.55 m along local -y -->
          <inertial pos="0 -0.2 0.1" mass="11" diaginertia="0.2908 0.02695 0.2908"/>
          <joint name="joint2" class="axis_main" range="-1.9198621771937625 1.9198621771937625"
                 actuatorfrcrange="-300 300"/>
          <geom name="link2_arm" class="visual" type="capsule" fromto="0 -0.03 0.11 0 -0.42 0.11"
                size="0.06"/>
          <geom name="link2_shoulder_cap" class="visual" type="cylinder" pos="0 0 0.11"
                size="0.08 0.03" material="arm6_grey"/>
          <geom name="link2_elbow_cap" class="visual" type="cylinder" pos="0 -0.45 0.11"
                size="0.07 0.03" material="arm6_grey"/>
          <geom name="link2_collision" class="collision" fromto="0 -0.03 0.11 0 -0.42 0.11"
                size="0.07"/>

          <!-- A_2: Rz(-90 deg) Tz(0) Tx(0.450) Rx(0) -->
          <body name="link3" pos="0 -0.45 0" quat="0.70710678118654752 0 0 -0.70710678118654752"
                gravcomp="1">
            <!-- elbow housing with the wrist motors: 7 kg, cylinder r 0.08 m, l 0.25 m along y -->
            <inertial pos="0.03 -0.02 0" mass="7" diaginertia="0.04766 0.0224 0.04766"/>
            <joint name="joint3" class="axis_main" armature="0.2"
                   range="-1.9198621771937625 2.705260340591211"
                   actuatorfrcrange="-150 150"/>
            <geom name="link3_elbow" class="visual" type="cylinder" pos="0 0 0.03"
                  size="0.075 0.08"/>
            <geom name="link3_motors" class="visual" type="capsule"
                  fromto="0.04 -0.12 0 0.04 0.07 0" size="0.07" material="arm6_grey"/>
            <geom name="link3_elbow_collision" class="collision" fromto="0 0 -0.05 0 0 0.12"
                  size="0.075"/>
            <geom name="link3_motors_collision" class="collision" fromto="0.04 -0.12 0 0.04 0.07 0"
                  size="0.075"/>

            <!-- A_3: Rz(0) Tz(0) Tx(0.040) Rx(-90 deg) -->
            <body name="link4" pos="0.04 0 0" quat="0.70710678118654752 -0.70710678118654752 0 0"
                  gravcomp="1">
              <!-- forearm tube: 4 kg, cylinder r 0.05 m, l 0.30 m along z -->
              <inertial pos="0 0 0.22" mass="4" diaginertia="0.0325 0.0325 0.005"/>
              <joint name="joint4" class="axis_wrist" range="-3.141592653589793 3.141592653589793"
                     actuatorfrcrange="-30 30"/>
              <geom name="link4_forearm" class="visual" type="capsule" fromto="0 0 0.08 0 0 0.35"
                    size="0.05"/>
              <geom name="link4_collision" class="collision" fromto="0 0 0.08 0 0 0.35"
                    size="0.055"/>

              <!-- A_4: Rz(0) Tz(0.420) Tx(0) Rx(90 deg) -->
              <body name="link5" pos="0 0 0.42" quat="0.70710678118654752 0.70710678118654752 0 0"
                    gravcomp="1">
                <!-- wrist housing: 1.5 kg, cylinder r 0.05 m, l 0.11 m along z -->
                <inertial pos="0 0.01 0" mass="1.5" diaginertia="0.00245 0.00245 0.001875"/>
                <joint name="joint5" class="axis_wrist"
                       range="-2.0943951023931953 2.0943951023931953"
                       actuatorfrcrange="-30 30"/>
                <geom name="link5_wrist" class="visual" type="cylinder" size="0.05 0.055"
                      material="arm6_grey"/>
                <geom name="link5_collision" class="collision" fromto="0 0 -0.05 0 0 0.05"
                      size="0.05"/>

                <!-- A_5: Rz(0) Tz(0) Tx(0) Rx(-90 deg) -->
                <body name="link6" quat="0.70710678118654752 -0.70710678118654752 0 0" gravcomp="1">
                  <!-- flange: 0.3 kg, cylinder r 0.04 m, l 0.04 m along z -->
                  <inertial pos="0 0 0.065" mass="0.3" diaginertia="0.00016 0.00016 0.00024"/>
                  <joint name="joint6" class="axis_wrist"
                         range="-6.283185307179586 6.283185307179586"
                         armature="0.02" actuatorfrcrange="-15 15"/>
                  <geom name="link6_neck" class="visual" type="cylinder" pos="0 0 0.0575"
                        size="0.035 0.0125"/>
                  <geom name="link6_flange" class="visual" type="cylinder" pos="0 0 0.075"
                        size="0.04 0.005" material="arm6_steel"/>
                  <geom name="link6_collision" class="collision" fromto="0 0 0.045 0 0 0.07"
                        size="0.04"/>
                  <!-- A_6: Rz(0) Tz(0.080) Tx(0) Rx(0): DH frame 6, the mounting face -->
                  <site name="flange" pos="0 0 0.08"/>
                  <!-- tool centre point: at the flange until a tool is mounted -->
                  <site name="tcp" pos="0 0 0.08" rgba="0.2 1 0.2 1"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <!-- the base is welded to its parent, so MuJoCo's parent-child filter does not cover it -->
    <exclude body1="arm6" body2="link1"/>
    <!-- the wrist is built so that J5 at its limits does not bring the flange onto the forearm -->
    <exclude body1="link4" body2="link6"/>
  </contact>

  <actuator>
    <!-- position servos: tau = kp (ctrl - q) - kv qdot, clamped to the torque limit of dh.toml;
         gravity compensation is added through the joint (actuatorgravcomp) and the total is
         clamped by the joint's actuatorfrcrange. Gains: README "Servo gains". -->
    <position name="act1" joint="joint1" class="arm6" kp="30000" kv="416" forcerange="-300 300"
              ctrlrange="-2.9670597283903604 2.9670597283903604"/>
    <position name="act2" joint="joint2" class="arm6" kp="45000" kv="626" forcerange="-300 300"
              ctrlrange="-1.9198621771937625 1.9198621771937625"/>
    <position name="act3" joint="joint3" class="arm6" kp="12000" kv="164" forcerange="-150 150"
              ctrlrange="-1.9198621771937625 2.705260340591211"/>
    <position name="act4" joint="joint4" class="arm6" kp="800" kv="10.7" forcerange="-30 30"
              ctrlrange="-3.141592653589793 3.141592653589793"/>
    <position name="act5" joint="joint5" class="arm6" kp="800" kv="10.7" forcerange="-30 30"
              ctrlrange="-2.0943951023931953 2.0943951023931953"/>
    <position name="act6" joint="joint6" class="arm6" kp="300" kv="3.7" forcerange="-15 15"
              ctrlrange="-6.283185307179586 6.283185307179586"/>
  </actuator>

  <sensor>
    <jointpos name="joint1_pos" joint="joint1"/>
    <jointpos name="joint2_pos" joint="joint2"/>
    <jointpos name="joint3_pos" joint="joint3"/>
    <jointpos name="joint4_pos" joint="joint4"/>
    <jointpos name="joint5_pos" joint="joint5"/>
    <jointpos name="joint6_pos" joint="joint6"/>
    <jointvel name="joint1_vel" joint="joint1"/>
    <jointvel name="joint2_vel" joint="joint2"/>
    <jointvel name="joint3_vel" joint="joint3"/>
    <jointvel name="joint4_vel" joint="joint4"/>
    <jointvel name="joint5_vel" joint="joint5"/>
    <jointvel name="joint6_vel" joint="joint6"/>
    <!-- total motor torque at each joint: servo + gravity compensation -->
    <jointactuatorfrc name="joint1_torque" joint="joint1"/>
    <jointactuatorfrc name="joint2_torque" joint="joint2"/>
    <jointactuatorfrc name="joint3_torque" joint="joint3"/>
    <jointactuatorfrc name="joint4_torque" joint="joint4"/>
    <jointactuatorfrc name="joint5_torque" joint="joint5"/>
    <jointactuatorfrc name="joint6_torque" joint="joint6"/>
  </sensor>

  <keyframe>
    <!-- home: upper arm 0.1 rad forward, forearm 0.5 rad below horizontal, flange pointing straight
         down (q5 = pi/2 - q2 - q3) at base-frame (0.483, 0, 0.601) m -->
    <key name="home" qpos="0 0.1 0.4 0 1.0707963267948966 0"
         ctrl="0 0.1 0.4 0 1.0707963267948966 0"/>
  </keyframe>
</mujoco>
