<!--
  machining_centre: a compact vertical machining centre as a robot-loaded cell station.

  Frame: z up, origin on the floor under the fixture centre, +x out through the door toward the
  robot. Enclosure (base, walls, roof), front opening 0.40 m x 0.35 m at z 0.80..1.15 in the front
  wall (outer face at x = 0.25), a counterweighted vertical sliding door, a fixture 0.25 m inside
  the front wall (seat top centre at (0, 0, 0.85)) with a fixed jaw at -y and a sliding clamp jaw
  at +y, a spindle above the opening height, and a stack light. Numbers and sources: README.md.
-->
<mujoco model="machining_centre">
  <default>
    <default class="visual">
      <geom group="2" contype="0" conaffinity="0" density="0"/>
    </default>
    <default class="collision">
      <geom group="3"/>
      <!-- clamp jaws: frictionless normal contact (condim 1, priority over the part), stiff:
           the seat alone carries the part's weight, so the seat touch sensor reads m g -->
      <default class="jaw">
        <geom priority="1" condim="1" solref="0.01 1" solimp="0.99 0.999 0.001"/>
      </default>
      <default class="seat">
        <geom priority="1" condim="3" friction="0.3 0.005 0.0001" solref="0.01 1"
              solimp="0.99 0.999 0.001"/>
      </default>
    </default>
    <default class="door">
      <!-- door drive: force-limited position servo; travel speed limited by the drive's damping,
           v_max = forcerange / damping = 100 N / 150 N s/m = 0.67 m/s -->
      <joint type="slide" damping="150" armature="1"/>
      <position kp="5000" forcerange="-100 100"/>
    </default>
    <default class="clamp">
      <!-- clamp cylinder: 100 N, speed limited by its flow restriction: 100 / 1200 = 0.083 m/s -->
      <joint type="slide" damping="1200" armature="0.5"/>
      <position kp="50000" forcerange="-100 100"/>
    </default>
  </default>

  <worldbody>
    <body name="machining_centre">
      <!-- machine bed: the whole footprint up to the working height z = 0.80 -->
      <geom name="bed" class="collision" type="box" size="0.40 0.45 0.40" pos="-0.15 0 0.40"/>
      <geom name="bed_visual" class="visual" type="box" size="0.40 0.45 0.40" pos="-0.15 0 0.40"
            rgba="0.55 0.58 0.62 1"/>
      <!-- front wall x 0.23..0.25 around the opening y -0.20..0.20, z 0.80..1.40 (tall enough for
           the arm6 forearm and wrist reaching the fixture from above) -->
      <geom name="front_left" class="collision" type="box" size="0.01 0.125 0.50" pos="0.24 0.325 1.30"/>
      <geom name="front_right" class="collision" type="box" size="0.01 0.125 0.50" pos="0.24 -0.325 1.30"/>
      <geom name="lintel" class="collision" type="box" size="0.01 0.20 0.20" pos="0.24 0 1.60"/>
      <geom name="front_left_visual" class="visual" type="box" size="0.01 0.125 0.50"
            pos="0.24 0.325 1.30" rgba="0.85 0.86 0.88 1"/>
      <geom name="front_right_visual" class="visual" type="box" size="0.01 0.125 0.50"
            pos="0.24 -0.325 1.30" rgba="0.85 0.86 0.88 1"/>
      <geom name="lintel_visual" class="visual" type="box" size="0.01 0.20 0.20" pos="0.24 0 1.60"
            rgba="0.85 0.86 0.88 1"/>
      <!-- side walls, back wall, roof -->
      <geom name="side_left" class="collision" type="box" size="0.39 0.01 0.50" pos="-0.16 0.44 1.30"/>
      <geom name="side_right" class="collision" type="box" size="0.39 0.01 0.50" pos="-0.16 -0.44 1.30"/>
      <geom name="back" class="collision" type="box" size="0.01 0.43 0.50" pos="-0.54 0 1.30"/>
      <geom name="roof" class="collision" type="box" size="0.40 0.45 0.01" pos="-0.15 0 1.81"/>
      <geom name="side_left_visual" class="visual" type="box" size="0.39 0.01 0.50"
            pos="-0.16 0.44 1.30" rgba="0.85 0.86 0.88 0.35"/>
      <geom name="side_right_visual" class="visual" type="box" size="0.39 0.01 0.50"
            pos="-0.16 -0.44 1.30" rgba="0.85 0.86 0.88 0.35"/>
      <geom name="back_visual" class="visual" type="box" size="0.01 0.43 0.50" pos="-0.54 0 1.30"
            rgba="0.85 0.86 0.88 1"/>
      <geom name="roof_visual" class="visual" type="box" size="0.40 0.45 0.01" pos="-0.15 0 1.81"
            rgba="0.85 0.86 0.88 1"/>

      <!-- fixture: base plate z 0.80..0.83, seat pedestal 25 x 25 mm with its top at z = 0.85 -->
      <geom name="fixture_base" class="collision" type="box" size="0.06 0.08 0.015" pos="0 0 0.815"/>
      <geom name="fixture_base_visual" class="visual" type="box" size="0.06 0.08 0.015"
            pos="0 0 0.815" rgba="0.3 0.3 0.35 1"/>
      <!-- fixed jaw: face at y = -0.0255 (0.5 mm from a centred 0.05 m part), 14 mm above the seat -->
      <geom name="fixed_jaw" class="jaw" type="box" size="0.015 0.01 0.017" pos="0 -0.0355 0.847"/>
      <geom name="fixed_jaw_visual" class="visual" type="box" size="0.015 0.01 0.017"
            pos="0 -0.0355 0.847" rgba="0.2 0.4 0.7 1"/>
      <site name="fixture" pos="0 0 0.85" size="0.004" rgba="0 1 0 1"/>
      <!-- seat pedestal in its own (welded) body: the touch sensor counts only contacts with the
           geoms of its site's body, so jaw contacts never enter the part-present reading -->
      <body name="seat" pos="0 0 0.85">
        <geom name="seat" class="seat" type="box" size="0.0125 0.0125 0.01" pos="0 0 -0.01"/>
        <geom name="seat_visual" class="visual" type="box" size="0.0125 0.0125 0.01" pos="0 0 -0.01"
              rgba="0.6 0.6 0.65 1"/>
        <site name="seat" type="box" size="0.02 0.02 0.004" rgba="0 1 0 0.2"/>
      </body>

      <!-- clamp jaw: slides along -y from its open face y = +0.0455 to +0.0135 (stroke 0.032 m,
           1 mm short of the seat; parts 0.040..0.060 m wide) -->
      <body name="clamp_jaw" pos="0 0.0555 0.847">
        <joint name="clamp" class="clamp" axis="0 -1 0" range="0 0.032"/>
        <geom name="clamp_jaw" class="jaw" type="box" size="0.015 0.01 0.017" mass="1.0"/>
        <geom name="clamp_jaw_visual" class="visual" type="box" size="0.015 0.01 0.017"
              rgba="0.2 0.4 0.7 1"/>
      </body>

      <!-- door: 0.44 x 0.64 m panel 5 mm in front of the wall, open = up by 0.62 m -->
      <body name="door" pos="0.26 0 1.10" gravcomp="1">
        <joint name="door" class="door" axis="0 0 1" range="0 0.62"/>
        <geom name="door" class="collision" type="box" size="0.005 0.22 0.32" mass="8"/>
        <geom name="door_visual" class="visual" type="box" size="0.005 0.22 0.32"
              rgba="0.85 0.86 0.88 1"/>
        <geom name="door_window" class="visual" type="box" size="0.006 0.15 0.10" pos="0 0 0.03"
              rgba="0.4 0.6 0.8 0.6"/>
      </body>

      <!-- spindle head on a column at the back; nose at z = 1.45, tool tip at z = 1.35
           (above the loading robot's wrist and forearm, which reach in under it) -->
      <geom name="column" class="collision" type="box" size="0.06 0.10 0.45" pos="-0.46 0 1.35"/>
      <geom name="spindle_head" class="collision" type="box" size="0.26 0.08 0.10" pos="-0.14 0 1.60"/>
      <geom name="column_visual" class="visual" type="box" size="0.06 0.10 0.45" pos="-0.46 0 1.35"
            rgba="0.3 0.45 0.6 1"/>
      <geom name="spindle_head_visual" class="visual" type="box" size="0.26 0.08 0.10"
            pos="-0.14 0 1.60" rgba="0.3 0.45 0.6 1"/>
      <body name="spindle" pos="0 0 1.50">
        <joint name="spindle" type="hinge" axis="0 0 1" armature="0.01"/>
        <geom name="spindle_nose" class="collision" type="cylinder" size="0.04 0.025" pos="0 0 -0.025"
              mass="2"/>
        <geom name="tool" class="collision" type="cylinder" size="0.006 0.025" pos="0 0 -0.075"
              mass="0.05"/>
        <geom name="spindle_nose_visual" class="visual" type="cylinder" size="0.04 0.025"
              pos="0 0 -0.025" rgba="0.7 0.7 0.7 1"/>
        <geom name="tool_visual" class="visual" type="cylinder" size="0.006 0.025" pos="0 0 -0.075"
              rgba="0.9 0.75 0.2 1"/>
        <geom name="spindle_mark" class="visual" type="box" size="0.005 0.02 0.02" pos="0.04 0 -0.025"
              rgba="0.1 0.1 0.1 1"/>
      </body>

      <!-- status lamp (stack light) on the roof, front left corner; the plant colours `lamp` -->
      <geom name="lamp_pole" class="visual" type="cylinder" size="0.01 0.05" pos="0.15 0.38 1.87"
            rgba="0.2 0.2 0.2 1"/>
      <geom name="lamp" class="visual" type="cylinder" size="0.03 0.05" pos="0.15 0.38 1.97"
            rgba="0.3 0.3 0.3 1"/>

      <site name="approach" pos="0.45 0 0.90" size="0.006" rgba="1 0.5 0 1"/>
    </body>
  </worldbody>

  <contact>
    <!-- the jaw slides beside the seat pedestal; they never carry load between them -->
    <exclude body1="seat" body2="clamp_jaw"/>
  </contact>

  <actuator>
    <position name="door" class="door" joint="door" ctrlrange="0 0.62"/>
    <position name="clamp" class="clamp" joint="clamp" ctrlrange="0 0.032"/>
    <!-- spindle: 8000 rpm = 837.8 rad/s, 10 N m motor -->
    <velocity name="spindle" joint="spindle" kv="0.1" ctrlrange="0 837.8" forcerange="-10 10"/>
  </actuator>

  <sensor>
    <jointpos name="door_pos" joint="door"/>
    <jointpos name="clamp_pos" joint="clamp"/>
    <touch name="part_present" site="seat"/>
    <jointvel name="spindle_vel" joint="spindle"/>
  </sensor>
</mujoco>
