<!--
  gripper_parallel: electric two-finger parallel gripper on an ISO 9409-1-50 flange adapter.

  Frame: the robot flange; z along the flange normal, away from the robot (the approach
  direction). Fingers slide along y, coupled by a joint equality so they stay centred; one
  force-limited position servo `fingers` drives the aperture (tendon `finger_gap` = the distance
  between the pad faces, m). Site `tcp` at the grip centre, 0.110 m from the flange. Numbers and
  sources: README.md.
-->
<mujoco model="gripper_parallel">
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
      <!-- mass: palm 0.85 kg + adapter 0.10 kg + fingers 2 x 0.05 kg = 1.05 kg -->
      <inertial pos="0 0 0.028" mass="0.95" diaginertia="0.0012 0.0008 0.0009"/>
      <!-- flange adapter, 63 mm diameter x 10 mm -->
      <geom name="adapter" class="collision" type="cylinder" size="0.0315 0.005" pos="0 0 0.005"/>
      <geom name="adapter_visual" class="visual" type="cylinder" size="0.0315 0.005" pos="0 0 0.005"
            rgba="0.25 0.25 0.25 1"/>
      <!-- gripper housing 50 x 120 x 35 mm, z 0.010..0.045 -->
      <geom name="palm" class="collision" type="box" size="0.025 0.06 0.0175" pos="0 0 0.0275"/>
      <geom name="palm_visual" class="visual" type="box" size="0.025 0.06 0.0175" pos="0 0 0.0275"
            rgba="0.2 0.35 0.6 1"/>
      <site name="tcp" pos="0 0 0.110" size="0.004" rgba="1 0 0 1"/>

      <!-- each finger body frame sits at its pad face centre; q = distance of that face from
           the grip centre (ref 0.045: built open), so the aperture is q_l + q_r -->
      <body name="finger_l" pos="0 -0.045 0.110">
        <joint name="finger_l" class="finger" axis="0 -1 0"/>
        <geom name="pad_l" class="pad" type="box" size="0.01 0.002 0.015" pos="0 -0.002 0" mass="0.01"/>
        <geom name="finger_l" class="collision" type="box" size="0.01 0.004 0.04" pos="0 -0.008 -0.025"
              mass="0.04"/>
        <geom name="pad_l_visual" class="visual" type="box" size="0.01 0.002 0.015" pos="0 -0.002 0"
              rgba="0.1 0.1 0.1 1"/>
        <geom name="finger_l_visual" class="visual" type="box" size="0.01 0.004 0.04"
              pos="0 -0.008 -0.025" rgba="0.75 0.75 0.78 1"/>
        <site name="pad_l" type="box" size="0.011 0.003 0.016" pos="0 -0.001 0" rgba="0 1 0 0.3"/>
      </body>
      <body name="finger_r" pos="0 0.045 0.110">
        <joint name="finger_r" class="finger" axis="0 1 0"/>
        <geom name="pad_r" class="pad" type="box" size="0.01 0.002 0.015" pos="0 0.002 0" mass="0.01"/>
        <geom name="finger_r" class="collision" type="box" size="0.01 0.004 0.04" pos="0 0.008 -0.025"
              mass="0.04"/>
        <geom name="pad_r_visual" class="visual" type="box" size="0.01 0.002 0.015" pos="0 0.002 0"
              rgba="0.1 0.1 0.1 1"/>
        <geom name="finger_r_visual" class="visual" type="box" size="0.01 0.004 0.04"
              pos="0 0.008 -0.025" rgba="0.75 0.75 0.78 1"/>
        <site name="pad_r" type="box" size="0.011 0.003 0.016" pos="0 0.001 0" rgba="0 1 0 0.3"/>
      </body>
    </body>
  </worldbody>

  <tendon>
    <!-- aperture between the pad faces, m -->
    <fixed name="finger_gap">
      <joint joint="finger_l" coef="1"/>
      <joint joint="finger_r" coef="1"/>
    </fixed>
  </tendon>

  <equality>
    <!-- q_r = q_l: the fingers stay centred on the tcp -->
    <joint name="finger_coupling" joint1="finger_r" joint2="finger_l" solref="0.01 1"
           solimp="0.99 0.999 0.001"/>
  </equality>

  <actuator>
    <!-- ctrl = commanded aperture (m): 0.09 open, 0 close; grip force saturates at 60 N per pad -->
    <position name="fingers" tendon="finger_gap" kp="6000" forcerange="-60 60" ctrlrange="0 0.09"/>
  </actuator>

  <sensor>
    <tendonpos name="finger_pos" tendon="finger_gap"/>
    <touch name="pad_l" site="pad_l"/>
    <touch name="pad_r" site="pad_r"/>
  </sensor>
</mujoco>
