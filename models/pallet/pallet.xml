<!--
  pallet: output pallet on a fixed stand; a flat board 0.40 m x 0.30 m whose top is at z = 0.80.

  Frame: z up, origin on the floor under the board centre; board x = 0.40 m side, y = 0.30 m side.
  No border lip: a lip tall enough to matter would catch parts set down at the edge slots. The lead
  adds one site and one touch sensor per slot (rows x cols from the scenario) on body `board`.
  Numbers and sources: README.md.
-->
<mujoco model="pallet">
  <default>
    <default class="visual">
      <geom group="2" contype="0" conaffinity="0" density="0"/>
    </default>
    <default class="collision">
      <geom group="3"/>
      <!-- plastic (HDPE) pallet board: mu ~0.3 against steel parts -->
      <default class="board">
        <geom priority="1" condim="3" friction="0.3 0.005 0.0001"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="pallet">
      <!-- stand: a 0.44 x 0.34 m frame at z 0.70..0.76 on four 40 x 40 mm legs -->
      <geom name="stand_top" class="collision" type="box" size="0.22 0.17 0.03" pos="0 0 0.73"/>
      <geom name="leg_1" class="collision" type="box" size="0.02 0.02 0.35" pos="0.19 0.14 0.35"/>
      <geom name="leg_2" class="collision" type="box" size="0.02 0.02 0.35" pos="-0.19 0.14 0.35"/>
      <geom name="leg_3" class="collision" type="box" size="0.02 0.02 0.35" pos="0.19 -0.14 0.35"/>
      <geom name="leg_4" class="collision" type="box" size="0.02 0.02 0.35" pos="-0.19 -0.14 0.35"/>
      <geom name="stand_top_visual" class="visual" type="box" size="0.22 0.17 0.03" pos="0 0 0.73"
            rgba="0.35 0.45 0.55 1"/>
      <geom name="leg_1_visual" class="visual" type="box" size="0.02 0.02 0.35" pos="0.19 0.14 0.35"
            rgba="0.35 0.45 0.55 1"/>
      <geom name="leg_2_visual" class="visual" type="box" size="0.02 0.02 0.35" pos="-0.19 0.14 0.35"
            rgba="0.35 0.45 0.55 1"/>
      <geom name="leg_3_visual" class="visual" type="box" size="0.02 0.02 0.35" pos="0.19 -0.14 0.35"
            rgba="0.35 0.45 0.55 1"/>
      <geom name="leg_4_visual" class="visual" type="box" size="0.02 0.02 0.35" pos="-0.19 -0.14 0.35"
            rgba="0.35 0.45 0.55 1"/>
      <!-- board in its own welded body so per-slot touch sensors see only board contacts;
           body origin at the board's top centre (0, 0, 0.80) -->
      <body name="board" pos="0 0 0.80">
        <geom name="board" class="board" type="box" size="0.20 0.15 0.02" pos="0 0 -0.02"/>
        <geom name="board_visual" class="visual" type="box" size="0.20 0.15 0.02" pos="0 0 -0.02"
              rgba="0.2 0.5 0.3 1"/>
        <site name="board_top" pos="0 0 0" size="0.005" rgba="0 1 0 1"/>
      </body>
    </body>
  </worldbody>
</mujoco>
