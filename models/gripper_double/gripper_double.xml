<!--
  gripper_double: two parallel finger modules `a` and `b` on one bracket, 180 degrees apart about
  the flange axis, each pointing perpendicular to it (machine-tending double gripper: unload the
  finished part with one, load the raw part with the other, J6 turns 180 degrees between them).

  Frame: the robot flange; z along the flange normal, away from the robot. tcp_a at
  (+0.160, 0, 0.090) with its z axis along flange +x, tcp_b at (-0.160, 0, 0.090) with its z axis
  along flange -x; both have their y axis (finger travel) along the flange axis (+z / -z), so
  the fingers close in line with the wrist: with the flange pointing into a machine they close
  along the approach, clear of side-mounted fixture jaws. Each module is the parallel gripper's finger set on a compact palm (tcp 0.060
  from the bracket face). Numbers and sources: README.md.
-->
<mujoco model="gripper_double">
  <default>
    <default class="visual">
      <geom group="2" contype="0" conaffinity="0" density="0"/>
    </default>
    <default class="collision">
      <geom group="3"/>
      <!-- rubber finger pads: mu 1.0 (rubber on steel/aluminium, ~0.8-1.0), torsional friction
           for a steadier hold, stiff so the measured aperture is the part width -->
      <default class="pad">
        <geom priority="1" condim="4" friction="1.0 0.005 0.0001" solref="0.01 1"
              solimp="0.99 0.999 0.001"/>
      </default>
    </default>
    <default class="finger">
      <!-- drive damping 400 N s/m per finger: free aperture speed 2 x 60 N / 400 = 0.30 m/s
           (0.15 m/s per finger, electric long-stroke grippers); armature 2 kg = reflected inertia
           of the screw drive, J_motor (2 pi / lead)^2 = 5e-6 kg m2 x (2 pi / 0.010 m)^2 -->
      <joint type="slide" range="0 0.045" ref="0.045" damping="400" armature="2"/>
    </default>
  </default>

  <worldbody>
    <body name="gripper">
      <!-- adapter 0.10 kg + bracket 0.35 kg; each module 0.45 kg palm + 2 x 0.05 kg fingers -->
      <inertial pos="0 0 0.035" mass="0.45" diaginertia="0.0003 0.0003 0.0002"/>
      <geom name="adapter" class="collision" type="cylinder" size="0.0315 0.005" pos="0 0 0.005"/>
      <geom name="adapter_visual" class="visual" type="cylinder" size="0.0315 0.005" pos="0 0 0.005"
            rgba="0.25 0.25 0.25 1"/>
      <!-- bracket 60 x 60 x 60 mm, z 0.010..0.070 -->
      <geom name="bracket" class="collision" type="box" size="0.03 0.03 0.055" pos="0 0 0.065"/>
      <geom name="bracket_visual" class="visual" type="box" size="0.03 0.03 0.055" pos="0 0 0.065"
            rgba="0.3 0.3 0.32 1"/>
      <!-- gripper a: module frame = its approach frame (z out of the bracket); palm z 0..0.025,
           tcp_a at module z = 0.060 -->
      <!-- extension arms 70 mm long carry each module out from the bracket, so the wrist housing
           (arm6 link5, r 0.05 m) stays 0.11 m above the working TCP: clear of conveyor rails,
           fixture jaws and the part -->
      <geom name="a_arm" class="collision" type="box" size="0.035 0.02 0.02" pos="0.065 0 0.09" mass="0.15"/>
      <geom name="b_arm" class="collision" type="box" size="0.035 0.02 0.02" pos="-0.065 0 0.09" mass="0.15"/>
      <geom name="a_arm_visual" class="visual" type="box" size="0.035 0.02 0.02" pos="0.065 0 0.09"
            rgba="0.3 0.3 0.32 1"/>
      <geom name="b_arm_visual" class="visual" type="box" size="0.035 0.02 0.02" pos="-0.065 0 0.09"
            rgba="0.3 0.3 0.32 1"/>
      <body name="a_palm" pos="0.10 0 0.09" quat="0.5 0.5 0.5 0.5">
        <inertial pos="0 0 0.0125" mass="0.45" diaginertia="0.0006 0.0001 0.0006"/>
        <geom name="a_palm" class="collision" type="box" size="0.025 0.06 0.0125" pos="0 0 0.0125"/>
        <geom name="a_palm_visual" class="visual" type="box" size="0.025 0.06 0.0125" pos="0 0 0.0125"
              rgba="0.2 0.35 0.6 1"/>
        <site name="tcp_a" pos="0 0 0.060" size="0.004" rgba="1 0 0 1"/>
        <body name="a_finger_l" pos="0 -0.045 0.060">
          <joint name="a_finger_l" class="finger" axis="0 -1 0"/>
          <geom name="a_pad_l" class="pad" type="box" size="0.01 0.002 0.015" pos="0 -0.002 0" mass="0.01"/>
          <geom name="a_finger_l" class="collision" type="box" size="0.01 0.004 0.025" pos="0 -0.008 -0.01"
                mass="0.04"/>
          <geom name="a_pad_l_visual" class="visual" type="box" size="0.01 0.002 0.015" pos="0 -0.002 0"
                rgba="0.1 0.1 0.1 1"/>
          <geom name="a_finger_l_visual" class="visual" type="box" size="0.01 0.004 0.025"
                pos="0 -0.008 -0.01" rgba="0.75 0.75 0.78 1"/>
          <site name="a_pad_l" type="box" size="0.011 0.003 0.016" pos="0 -0.001 0" rgba="0 1 0 0.3"/>
        </body>
        <body name="a_finger_r" pos="0 0.045 0.060">
          <joint name="a_finger_r" class="finger" axis="0 1 0"/>
          <geom name="a_pad_r" class="pad" type="box" size="0.01 0.002 0.015" pos="0 0.002 0" mass="0.01"/>
          <geom name="a_finger_r" class="collision" type="box" size="0.01 0.004 0.025" pos="0 0.008 -0.01"
                mass="0.04"/>
          <geom name="a_pad_r_visual" class="visual" type="box" size="0.01 0.002 0.015" pos="0 0.002 0"
                rgba="0.1 0.1 0.1 1"/>
          <geom name="a_finger_r_visual" class="visual" type="box" size="0.01 0.004 0.025"
                pos="0 0.008 -0.01" rgba="0.75 0.75 0.78 1"/>
          <site name="a_pad_r" type="box" size="0.011 0.003 0.016" pos="0 0.001 0" rgba="0 1 0 0.3"/>
        </body>
      </body>
      <!-- gripper b: module frame = its approach frame (z out of the bracket); palm z 0..0.025,
           tcp_b at module z = 0.060 -->
      <body name="b_palm" pos="-0.10 0 0.09" quat="-0.5 -0.5 0.5 0.5">
        <inertial pos="0 0 0.0125" mass="0.45" diaginertia="0.0006 0.0001 0.0006"/>
        <geom name="b_palm" class="collision" type="box" size="0.025 0.06 0.0125" pos="0 0 0.0125"/>
        <geom name="b_palm_visual" class="visual" type="box" size="0.025 0.06 0.0125" pos="0 0 0.0125"
              rgba="0.6 0.35 0.2 1"/>
        <site name="tcp_b" pos="0 0 0.060" size="0.004" rgba="1 0 0 1"/>
        <body name="b_finger_l" pos="0 -0.045 0.060">
          <joint name="b_finger_l" class="finger" axis="0 -1 0"/>
          <geom name="b_pad_l" class="pad" type="box" size="0.01 0.002 0.015" pos="0 -0.002 0" mass="0.01"/>
          <geom name="b_finger_l" class="collision" type="box" size="0.01 0.004 0.025" pos="0 -0.008 -0.01"
                mass="0.04"/>
          <geom name="b_pad_l_visual" class="visual" type="box" size="0.01 0.002 0.015" pos="0 -0.002 0"
                rgba="0.1 0.1 0.1 1"/>
          <geom name="b_finger_l_visual" class="visual" type="box" size="0.01 0.004 0.025"
                pos="0 -0.008 -0.01" rgba="0.75 0.75 0.78 1"/>
          <site name="b_pad_l" type="box" size="0.011 0.003 0.016" pos="0 -0.001 0" rgba="0 1 0 0.3"/>
        </body>
        <body name="b_finger_r" pos="0 0.045 0.060">
          <joint name="b_finger_r" class="finger" axis="0 1 0"/>
          <geom name="b_pad_r" class="pad" type="box" size="0.01 0.002 0.015" pos="0 0.002 0" mass="0.01"/>
          <geom name="b_finger_r" class="collision" type="box" size="0.01 0.004 0.025" pos="0 0.008 -0.01"
                mass="0.04"/>
          <geom name="b_pad_r_visual" class="visual" type="box" size="0.01 0.002 0.015" pos="0 0.002 0"
                rgba="0.1 0.1 0.1 1"/>
          <geom name="b_finger_r_visual" class="visual" type="box" size="0.01 0.004 0.025"
                pos="0 0.008 -0.01" rgba="0.75 0.75 0.78 1"/>
          <site name="b_pad_r" type="box" size="0.011 0.003 0.016" pos="0 0.001 0" rgba="0 1 0 0.3"/>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <!-- aperture between each module's pad faces, m -->
    <fixed name="a_finger_gap">
      <joint joint="a_finger_l" coef="1"/>
      <joint joint="a_finger_r" coef="1"/>
    </fixed>
    <fixed name="b_finger_gap">
      <joint joint="b_finger_l" coef="1"/>
      <joint joint="b_finger_r" coef="1"/>
    </fixed>
  </tendon>

  <equality>
    <joint name="a_finger_coupling" joint1="a_finger_r" joint2="a_finger_l" solref="0.01 1"
           solimp="0.99 0.999 0.001"/>
    <joint name="b_finger_coupling" joint1="b_finger_r" joint2="b_finger_l" solref="0.01 1"
           solimp="0.99 0.999 0.001"/>
  </equality>

  <actuator>
    <!-- ctrl = commanded aperture (m): 0.09 open, 0 close; 60 N per pad -->
    <position name="a_fingers" tendon="a_finger_gap" kp="6000" forcerange="-60 60" ctrlrange="0 0.09"/>
    <position name="b_fingers" tendon="b_finger_gap" kp="6000" forcerange="-60 60" ctrlrange="0 0.09"/>
  </actuator>

  <sensor>
    <tendonpos name="a_finger_pos" tendon="a_finger_gap"/>
    <touch name="a_pad_l" site="a_pad_l"/>
    <touch name="a_pad_r" site="a_pad_r"/>
    <tendonpos name="b_finger_pos" tendon="b_finger_gap"/>
    <touch name="b_pad_l" site="b_pad_l"/>
    <touch name="b_pad_r" site="b_pad_r"/>
  </sensor>
</mujoco>
