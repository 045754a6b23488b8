<!--
  conveyor: infeed belt conveyor with a part stop and a through-beam photo-eye at the pick position.

  Frame: z up, origin on the floor below the stop face, +x = belt travel. The belt is a static box
  whose surface velocity (model.geom_surfacevel[belt, 0] in m/s along local +x) the plant sets at
  run time; parts ride on it by friction and queue against the stop. Dimensions and their sources:
  README.md.
-->
<mujoco model="conveyor">
  <default>
    <default class="visual">
      <geom group="2" contype="0" conaffinity="0" density="0"/>
    </default>
    <default class="collision">
      <geom group="3"/>
      <!-- belt: low-friction accumulation belt (acetal modular belt on steel, mu ~0.2-0.3,
           belt makers' friction tables); priority 1 makes the belt's friction win over the
           part's in belt contacts. mu 0.5 made a part held at the stop chatter (README) -->
      <default class="belt">
        <geom priority="1" friction="0.3 0.005 0.0001" condim="3"/>
      </default>
      <!-- guide rails and stop: low-friction UHMW-PE wear strips, mu ~0.15 -->
      <default class="guide">
        <geom priority="1" friction="0.15 0.005 0.0001" condim="3"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="conveyor">
      <!-- belt: 1.5 m x 0.20 m x 0.02 m, x from -1.40 to +0.10, top surface at z = 0.80 -->
      <geom name="belt" class="belt" type="box" size="0.75 0.10 0.01" pos="-0.65 0 0.79"
            surfacevel="0.25 0 0 0 0 0"/>
      <geom name="belt_visual" class="visual" type="box" size="0.75 0.10 0.01" pos="-0.65 0 0.79"
            rgba="0.15 0.15 0.15 1"/>

      <!-- part stop: upstream face at x = 0, 20 mm above the belt, full belt width -->
      <geom name="stop" class="guide" type="box" size="0.01 0.10 0.01" pos="0.01 0 0.81"/>
      <geom name="stop_visual" class="visual" type="box" size="0.01 0.10 0.01" pos="0.01 0 0.81"
            rgba="0.85 0.55 0.10 1"/>

      <!-- guide rails: channel 0.07 m wide (0.04-0.06 m parts), 5..35 mm above the belt,
           x from -1.40 to -0.07 (they end before the pick zone so the fingers fit beside the part) -->
      <geom name="rail_l" class="guide" type="box" size="0.665 0.005 0.015" pos="-0.735 0.040 0.82"/>
      <geom name="rail_r" class="guide" type="box" size="0.665 0.005 0.015" pos="-0.735 -0.040 0.82"/>
      <geom name="rail_l_visual" class="visual" type="box" size="0.665 0.005 0.015"
            pos="-0.735 0.040 0.82" rgba="0.9 0.9 0.9 1"/>
      <geom name="rail_r_visual" class="visual" type="box" size="0.665 0.005 0.015"
            pos="-0.735 -0.040 0.82" rgba="0.9 0.9 0.9 1"/>

      <!-- frame: side members under the belt edges (z 0.72..0.80) and four legs 40 x 40 mm -->
      <geom name="side_l" class="collision" type="box" size="0.75 0.01 0.04" pos="-0.65 0.11 0.76"/>
      <geom name="side_r" class="collision" type="box" size="0.75 0.01 0.04" pos="-0.65 -0.11 0.76"/>
      <geom name="leg_1" class="collision" type="box" size="0.02 0.02 0.36" pos="-1.32 0.10 0.36"/>
      <geom name="leg_2" class="collision" type="box" size="0.02 0.02 0.36" pos="-1.32 -0.10 0.36"/>
      <geom name="leg_3" class="collision" type="box" size="0.02 0.02 0.36" pos="0.02 0.10 0.36"/>
      <geom name="leg_4" class="collision" type="box" size="0.02 0.02 0.36" pos="0.02 -0.10 0.36"/>
      <geom name="side_l_visual" class="visual" type="box" size="0.75 0.01 0.04" pos="-0.65 0.11 0.76"
            rgba="0.35 0.45 0.55 1"/>
      <geom name="side_r_visual" class="visual" type="box" size="0.75 0.01 0.04" pos="-0.65 -0.11 0.76"
            rgba="0.35 0.45 0.55 1"/>
      <geom name="leg_1_visual" class="visual" type="box" size="0.02 0.02 0.36" pos="-1.32 0.10 0.36"
            rgba="0.35 0.45 0.55 1"/>
      <geom name="leg_2_visual" class="visual" type="box" size="0.02 0.02 0.36" pos="-1.32 -0.10 0.36"
            rgba="0.35 0.45 0.55 1"/>
      <geom name="leg_3_visual" class="visual" type="box" size="0.02 0.02 0.36" pos="0.02 0.10 0.36"
            rgba="0.35 0.45 0.55 1"/>
      <geom name="leg_4_visual" class="visual" type="box" size="0.02 0.02 0.36" pos="0.02 -0.10 0.36"
            rgba="0.35 0.45 0.55 1"/>

      <!-- photo-eye reflector on the -y side: its face at y = -0.125 ends the clear beam -->
      <geom name="reflector" class="collision" type="box" size="0.010 0.005 0.020"
            pos="-0.003 -0.130 0.815"/>
      <geom name="reflector_visual" class="visual" type="box" size="0.010 0.005 0.020"
            pos="-0.003 -0.130 0.815" rgba="0.8 0.1 0.1 1"/>

      <!-- photo-eye emitter/receiver on the +y side, in its own body: a rangefinder ignores the
           geoms of the body that holds its site, and must still see the belt-side reflector -->
      <body name="eye_mount" pos="-0.003 0.125 0.815">
        <geom name="eye_housing" class="collision" type="box" size="0.010 0.005 0.020" pos="0 0.005 0"/>
        <geom name="eye_housing_visual" class="visual" type="box" size="0.010 0.005 0.020"
              pos="0 0.005 0" rgba="0.1 0.1 0.8 1"/>
        <!-- beam along the site's +z = conveyor -y, 15 mm above the belt, 3 mm upstream of the stop -->
        <site name="eye" pos="0 0 0" zaxis="0 -1 0" size="0.003" rgba="1 0 0 1"/>
      </body>

      <site name="pick" pos="0 0 0.80" size="0.005" rgba="0 1 0 1"/>
      <site name="infeed" pos="-1.2 0 0.80" size="0.005" rgba="0 0 1 1"/>
    </body>
  </worldbody>

  <sensor>
    <!-- clear beam reads 0.250 m (eye to reflector face); a part in the beam reads less -->
    <rangefinder name="part_present" site="eye" cutoff="0.5"/>
  </sensor>
</mujoco>
