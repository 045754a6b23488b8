<!--
  gripper_vacuum: single vacuum cup with an inline ejector on an ISO 9409-1-50 flange adapter.

  Frame: the robot flange; z along the flange normal, away from the robot. The cup is a body of
  its own so the adhesion actuator `cup` (ctrl 0 = vacuum off .. 1 = full vacuum) pulls only at
  the cup's contacts. Site `tcp` at the cup face, 0.100 m from the flange. Numbers and sources:
  README.md.
-->
<mujoco model="gripper_vacuum">
  <default>
    <default class="visual">
      <geom group="2" contype="0" conaffinity="0" density="0"/>
    </default>
    <default class="collision">
      <geom group="3"/>
      <!-- cup lip: NBR rubber, mu 1.0; suction reaches across a 2 mm gap (inactive contacts within
           gap, no repulsion until touching), so the
           cup grips a part it touches or nearly touches -->
      <default class="cup">
        <geom priority="1" condim="4" friction="1.0 0.005 0.0001" solref="0.01 1"
              solimp="0.99 0.999 0.001" margin="0" gap="0.002"/>
      </default>
    </default>
  </default>

  <custom>
    <!-- The vacuum circuit, read by the plant (cell.sim.blocks.grip_hold) and quoted in README.md:
         working vacuum of the single-stage ejector, Pa (F = dp A = the adhesion gain below);
         time constant of the first-order build-up dp(t) = dp_full (1 - exp(-t / tau)) once the
         cup seals, s (tau = V dp_full / (p_atm S0): 20 cm3 of cup and hose, 6 l/min suction);
         the vacuum switch's set point as a fraction of dp_full (grasp_ok above it). -->
    <numeric name="vacuum_full_pa" data="60000"/>
    <numeric name="vacuum_tau_s" data="0.12"/>
    <numeric name="vacuum_switch_fraction" data="0.8"/>
  </custom>

  <worldbody>
    <body name="gripper">
      <!-- mass: ejector body 0.35 kg + adapter 0.10 kg + tube 0.03 kg, cup 0.02 kg = 0.50 kg -->
      <inertial pos="0 0 0.035" mass="0.48" diaginertia="0.0004 0.0004 0.0002"/>
      <geom name="adapter" class="collision" type="cylinder" size="0.0315 0.005" pos="0 0 0.005"/>
      <geom name="adapter_visual" class="visual" type="cylinder" size="0.0315 0.005" pos="0 0 0.005"
            rgba="0.25 0.25 0.25 1"/>
      <!-- ejector block 50 x 60 x 50 mm, z 0.010..0.060 -->
      <geom name="ejector" class="collision" type="box" size="0.025 0.03 0.025" pos="0 0 0.035"/>
      <geom name="ejector_visual" class="visual" type="box" size="0.025 0.03 0.025" pos="0 0 0.035"
            rgba="0.2 0.35 0.6 1"/>
      <!-- cup stem, 16 mm diameter, z 0.060..0.085 -->
      <geom name="stem" class="collision" type="cylinder" size="0.008 0.0125" pos="0 0 0.0725"/>
      <geom name="stem_visual" class="visual" type="cylinder" size="0.008 0.0125" pos="0 0 0.0725"
            rgba="0.75 0.75 0.78 1"/>
      <site name="tcp" pos="0 0 0.100" size="0.004" rgba="1 0 0 1"/>

      <!-- 30 mm bellows cup, z 0.085..0.100 (face at the tcp) -->
      <body name="cup" pos="0 0 0.0925">
        <geom name="cup" class="cup" type="cylinder" size="0.015 0.0075" mass="0.02"/>
        <geom name="cup_visual" class="visual" type="cylinder" size="0.015 0.0075"
              rgba="0.1 0.1 0.1 1"/>
        <site name="cup_touch" type="cylinder" size="0.016 0.003" pos="0 0 0.0075" rgba="0 1 0 0.3"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- F = dp A = 60 kPa x pi (0.015 m)^2 = 42.4 N at full vacuum (ctrl 1) -->
    <adhesion name="cup" body="cup" ctrlrange="0 1" gain="42.4"/>
  </actuator>

  <sensor>
    <touch name="cup_touch" site="cup_touch"/>
  </sensor>
</mujoco>
