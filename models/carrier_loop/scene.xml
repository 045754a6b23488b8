<!-- carrier_loop alone on a floor, written by `python -m cell.devices.scenes` from cell.devices.carrier_loop.build_default_carrier_loop() (the model is built in code: edit the builder, not this file). -->
<mujoco model="carrier_loop scene">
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
    <body name="carrier_loop">
      <geom name="fwd_l" class="collision" size="2 0.015 0.01" pos="2 0.07 0.79" type="box" conaffinity="0" priority="1" friction="0.3" surfacevel="0.2" rgba="0.15 0.15 0.15 1"/>
      <geom class="visual" size="2 0.015 0.01" pos="2 0.07 0.79" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="fwd_r" class="collision" size="2 0.015 0.01" pos="2 -0.07 0.79" type="box" conaffinity="0" priority="1" friction="0.3" surfacevel="0.2" rgba="0.15 0.15 0.15 1"/>
      <geom class="visual" size="2 0.015 0.01" pos="2 -0.07 0.79" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="fwd_guide_l" class="collision" size="2 0.005 0.015" pos="2 0.109 0.815" type="box" contype="16" conaffinity="0" priority="1" friction="0.15" rgba="0.35 0.45 0.55 1"/>
      <geom class="visual" size="2 0.005 0.015" pos="2 0.109 0.815" type="box" rgba="0.35 0.45 0.55 1"/>
      <geom name="fwd_guide_r" class="collision" size="2 0.005 0.015" pos="2 -0.109 0.815" type="box" contype="16" conaffinity="0" priority="1" friction="0.15" rgba="0.35 0.45 0.55 1"/>
      <geom class="visual" size="2 0.005 0.015" pos="2 -0.109 0.815" type="box" rgba="0.35 0.45 0.55 1"/>
      <geom name="fwd_frame" class="collision" size="2 0.114 0.005" pos="2 0 0.705" type="box" conaffinity="0" rgba="0.35 0.45 0.55 1"/>
      <geom class="visual" size="2 0.114 0.005" pos="2 0 0.705" type="box" rgba="0.35 0.45 0.55 1"/>
      <geom name="ret_l" class="collision" size="2 0.015 0.01" pos="2 0.07 0.49" type="box" conaffinity="0" priority="1" friction="0.3" surfacevel="-0.2" rgba="0.15 0.15 0.15 1"/>
      <geom class="visual" size="2 0.015 0.01" pos="2 0.07 0.49" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="ret_r" class="collision" size="2 0.015 0.01" pos="2 -0.07 0.49" type="box" conaffinity="0" priority="1" friction="0.3" surfacevel="-0.2" rgba="0.15 0.15 0.15 1"/>
      <geom class="visual" size="2 0.015 0.01" pos="2 -0.07 0.49" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="ret_guide_l" class="collision" size="2 0.005 0.015" pos="2 0.109 0.515" type="box" contype="16" conaffinity="0" priority="1" friction="0.15" rgba="0.35 0.45 0.55 1"/>
      <geom class="visual" size="2 0.005 0.015" pos="2 0.109 0.515" type="box" rgba="0.35 0.45 0.55 1"/>
      <geom name="ret_guide_r" class="collision" size="2 0.005 0.015" pos="2 -0.109 0.515" type="box" contype="16" conaffinity="0" priority="1" friction="0.15" rgba="0.35 0.45 0.55 1"/>
      <geom class="visual" size="2 0.005 0.015" pos="2 -0.109 0.515" type="box" rgba="0.35 0.45 0.55 1"/>
      <geom name="ret_frame" class="collision" size="2 0.114 0.005" pos="2 0 0.405" type="box" conaffinity="0" rgba="0.35 0.45 0.55 1"/>
      <geom class="visual" size="2 0.114 0.005" pos="2 0 0.405" type="box" rgba="0.35 0.45 0.55 1"/>
      <site name="reader_st1" size="0.01" pos="1.9 0 0.76" group="4" rgba="0.2 0.2 0.9 1"/>
      <site name="reader_st2" size="0.01" pos="2.9 0 0.76" group="4" rgba="0.2 0.2 0.9 1"/>
      <site name="reader_load" size="0.01" pos="0.9 0 0.76" group="4" rgba="0.2 0.2 0.9 1"/>
      <body name="gate_load" pos="1.02 0 0.796" gravcomp="1">
        <joint name="gate_load" type="slide" range="-0.026 0"/>
        <geom name="blade_load" class="collision" size="0.005 0.03 0.02" pos="0.005 0 -0.02" type="box" contype="8" conaffinity="0" priority="1" friction="0.15" rgba="0.85 0.55 0.1 1" mass="0.3"/>
        <geom class="visual" size="0.005 0.03 0.02" pos="0.005 0 -0.02" type="box" rgba="0.85 0.55 0.1 1"/>
      </body>
      <body name="eye_arrival_load" pos="1.01 0 0.74">
        <site name="eye_arrival_load" size="0.004" group="4" rgba="1 0 0 1"/>
      </body>
      <body name="gate_st1" pos="2.02 0 0.796" gravcomp="1">
        <joint name="gate_st1" type="slide" range="-0.026 0"/>
        <geom name="blade_st1" class="collision" size="0.005 0.03 0.02" pos="0.005 0 -0.02" type="box" contype="8" conaffinity="0" priority="1" friction="0.15" rgba="0.85 0.55 0.1 1" mass="0.3"/>
        <geom class="visual" size="0.005 0.03 0.02" pos="0.005 0 -0.02" type="box" rgba="0.85 0.55 0.1 1"/>
      </body>
      <body name="eye_arrival_st1" pos="2.01 0 0.74">
        <site name="eye_arrival_st1" size="0.004" group="4" rgba="1 0 0 1"/>
      </body>
      <body name="gate_st2" pos="3.02 0 0.796" gravcomp="1">
        <joint name="gate_st2" type="slide" range="-0.026 0"/>
        <geom name="blade_st2" class="collision" size="0.005 0.03 0.02" pos="0.005 0 -0.02" type="box" contype="8" conaffinity="0" priority="1" friction="0.15" rgba="0.85 0.55 0.1 1" mass="0.3"/>
        <geom class="visual" size="0.005 0.03 0.02" pos="0.005 0 -0.02" type="box" rgba="0.85 0.55 0.1 1"/>
      </body>
      <body name="eye_arrival_st2" pos="3.01 0 0.74">
        <site name="eye_arrival_st2" size="0.004" group="4" rgba="1 0 0 1"/>
      </body>
      <body name="gate_end" pos="3.985 0 0.796" gravcomp="1">
        <joint name="gate_end" type="slide" range="-0.026 0"/>
        <geom name="blade_end" class="collision" size="0.005 0.03 0.02" pos="0.005 0 -0.02" type="box" contype="8" conaffinity="0" priority="1" friction="0.15" rgba="0.85 0.55 0.1 1" mass="0.3"/>
        <geom class="visual" size="0.005 0.03 0.02" pos="0.005 0 -0.02" type="box" rgba="0.85 0.55 0.1 1"/>
      </body>
      <body name="eye_arrival_end" pos="3.975 0 0.74">
        <site name="eye_arrival_end" size="0.004" group="4" rgba="1 0 0 1"/>
      </body>
      <body name="gate_return" pos="0.225 0 0.496" gravcomp="1">
        <joint name="gate_return" type="slide" range="-0.026 0"/>
        <geom name="blade_return" class="collision" size="0.005 0.03 0.02" pos="-0.005 0 -0.02" type="box" contype="8" conaffinity="0" priority="1" friction="0.15" rgba="0.85 0.55 0.1 1" mass="0.3"/>
        <geom class="visual" size="0.005 0.03 0.02" pos="-0.005 0 -0.02" type="box" rgba="0.85 0.55 0.1 1"/>
      </body>
      <body name="eye_arrival_return" pos="0.235 0 0.44">
        <site name="eye_arrival_return" size="0.004" group="4" rgba="1 0 0 1"/>
      </body>
      <body name="lift_st1" pos="1.9 0 0.77" gravcomp="1">
        <joint name="lift_st1" type="slide" range="0 0.038"/>
        <geom name="lift_st1" class="collision" size="0.0975 0.045 0.01" pos="-0.0125 0 -0.01" type="box" contype="4" conaffinity="0" priority="1" friction="0.15" rgba="0.3 0.6 0.3 1" mass="1"/>
        <geom class="visual" size="0.0975 0.045 0.01" pos="-0.0125 0 -0.01" type="box" rgba="0.3 0.6 0.3 1"/>
        <geom name="pin_st1" class="collision" size="0.008 0.0085" pos="0 0 0.0085" quat="0 1 0 0" type="capsule" contype="4" conaffinity="0" rgba="0.9 0.9 0.9 1" mass="0.05"/>
        <geom class="visual" size="0.008 0.0085" pos="0 0 0.0085" quat="0 1 0 0" type="capsule" rgba="0.9 0.9 0.9 1"/>
      </body>
      <body name="eye_full_st1" pos="1.53 0 0.74">
        <site name="eye_full_st1" size="0.004" group="4" rgba="1 0 0 1"/>
      </body>
      <body name="lift_st2" pos="2.9 0 0.77" gravcomp="1">
        <joint name="lift_st2" type="slide" range="0 0.038"/>
        <geom name="lift_st2" class="collision" size="0.0975 0.045 0.01" pos="-0.0125 0 -0.01" type="box" contype="4" conaffinity="0" priority="1" friction="0.15" rgba="0.3 0.6 0.3 1" mass="1"/>
        <geom class="visual" size="0.0975 0.045 0.01" pos="-0.0125 0 -0.01" type="box" rgba="0.3 0.6 0.3 1"/>
        <geom name="pin_st2" class="collision" size="0.008 0.0085" pos="0 0 0.0085" quat="0 1 0 0" type="capsule" contype="4" conaffinity="0" rgba="0.9 0.9 0.9 1" mass="0.05"/>
        <geom class="visual" size="0.008 0.0085" pos="0 0 0.0085" quat="0 1 0 0" type="capsule" rgba="0.9 0.9 0.9 1"/>
      </body>
      <body name="eye_full_st2" pos="2.53 0 0.74">
        <site name="eye_full_st2" size="0.004" group="4" rgba="1 0 0 1"/>
      </body>
      <body name="eye_entry" pos="0.12 0 0.74">
        <site name="eye_entry" size="0.004" group="4" rgba="1 0 0 1"/>
      </body>
      <body name="eye_landing" pos="3.88 0 0.44">
        <site name="eye_landing" size="0.004" group="4" rgba="1 0 0 1"/>
      </body>
      <body name="unit_end" pos="0 0 0.8" gravcomp="1">
        <joint name="unit_end" type="slide" range="-0.3 0"/>
        <geom name="unit_end_l" class="collision" size="0.135 0.015 0.01" pos="4.14 0.07 -0.01" type="box" conaffinity="0" priority="1" friction="0.3" rgba="0.15 0.15 0.15 1" mass="2"/>
        <geom class="visual" size="0.135 0.015 0.01" pos="4.14 0.07 -0.01" type="box" rgba="0.15 0.15 0.15 1"/>
        <geom name="unit_end_r" class="collision" size="0.135 0.015 0.01" pos="4.14 -0.07 -0.01" type="box" conaffinity="0" priority="1" friction="0.3" rgba="0.15 0.15 0.15 1" mass="2"/>
        <geom class="visual" size="0.135 0.015 0.01" pos="4.14 -0.07 -0.01" type="box" rgba="0.15 0.15 0.15 1"/>
        <geom name="unit_end_wall" class="collision" size="0.005 0.114 0.04" pos="4.28 0 0.01" type="box" contype="16" conaffinity="0" priority="1" friction="0.15" rgba="0.35 0.45 0.55 1"/>
        <geom class="visual" size="0.005 0.114 0.04" pos="4.28 0 0.01" type="box" rgba="0.35 0.45 0.55 1"/>
        <geom class="collision" size="0.135 0.005 0.015" pos="4.14 0.109 0.015" type="box" contype="16" conaffinity="0" priority="1" friction="0.15" rgba="0.35 0.45 0.55 1"/>
        <geom class="visual" size="0.135 0.005 0.015" pos="4.14 0.109 0.015" type="box" rgba="0.35 0.45 0.55 1"/>
        <geom class="collision" size="0.135 0.005 0.015" pos="4.14 -0.109 0.015" type="box" contype="16" conaffinity="0" priority="1" friction="0.15" rgba="0.35 0.45 0.55 1"/>
        <geom class="visual" size="0.135 0.005 0.015" pos="4.14 -0.109 0.015" type="box" rgba="0.35 0.45 0.55 1"/>
        <site name="unit_end_home" size="0.004" pos="4.255 0 -0.03" group="4"/>
        <site name="unit_end_edge" size="0.004" pos="4.025 0 -0.03" group="4"/>
      </body>
      <body name="unit_start" pos="0 0 0.8" gravcomp="1">
        <joint name="unit_start" type="slide" range="-0.3 0"/>
        <geom name="unit_start_l" class="collision" size="0.135 0.015 0.01" pos="-0.14 0.07 -0.01" type="box" conaffinity="0" priority="1" friction="0.3" rgba="0.15 0.15 0.15 1" mass="2"/>
        <geom class="visual" size="0.135 0.015 0.01" pos="-0.14 0.07 -0.01" type="box" rgba="0.15 0.15 0.15 1"/>
        <geom name="unit_start_r" class="collision" size="0.135 0.015 0.01" pos="-0.14 -0.07 -0.01" type="box" conaffinity="0" priority="1" friction="0.3" rgba="0.15 0.15 0.15 1" mass="2"/>
        <geom class="visual" size="0.135 0.015 0.01" pos="-0.14 -0.07 -0.01" type="box" rgba="0.15 0.15 0.15 1"/>
        <geom name="unit_start_wall" class="collision" size="0.005 0.114 0.04" pos="-0.28 0 0.01" type="box" contype="16" conaffinity="0" priority="1" friction="0.15" rgba="0.35 0.45 0.55 1"/>
        <geom class="visual" size="0.005 0.114 0.04" pos="-0.28 0 0.01" type="box" rgba="0.35 0.45 0.55 1"/>
        <geom class="collision" size="0.135 0.005 0.015" pos="-0.14 0.109 0.015" type="box" contype="16" conaffinity="0" priority="1" friction="0.15" rgba="0.35 0.45 0.55 1"/>
        <geom class="visual" size="0.135 0.005 0.015" pos="-0.14 0.109 0.015" type="box" rgba="0.35 0.45 0.55 1"/>
        <geom class="collision" size="0.135 0.005 0.015" pos="-0.14 -0.109 0.015" type="box" contype="16" conaffinity="0" priority="1" friction="0.15" rgba="0.35 0.45 0.55 1"/>
        <geom class="visual" size="0.135 0.005 0.015" pos="-0.14 -0.109 0.015" type="box" rgba="0.35 0.45 0.55 1"/>
        <site name="unit_start_home" size="0.004" pos="-0.255 0 -0.03" group="4"/>
        <site name="unit_start_edge" size="0.004" pos="-0.025 0 -0.03" group="4"/>
      </body>
    </body>
    <body name="carrier0" pos="0.9 0 0.8">
      <joint name="carrier0" type="free"/>
      <geom name="carrier0_l" class="collision" size="0.12 0.04575 0.01" pos="0 0.05425 0.01" type="box" contype="0" conaffinity="20" rgba="0.55 0.55 0.6 1" mass="1.2"/>
      <geom name="carrier0_r" class="collision" size="0.12 0.04575 0.01" pos="0 -0.05425 0.01" type="box" contype="0" conaffinity="20" rgba="0.55 0.55 0.6 1" mass="1.2"/>
      <geom name="carrier0_front" class="collision" size="0.05575 0.0085 0.01" pos="0.06425 0 0.01" type="box" contype="0" conaffinity="4" rgba="0.55 0.55 0.6 1" mass="0.24"/>
      <geom name="carrier0_back" class="collision" size="0.05575 0.0085 0.01" pos="-0.06425 0 0.01" type="box" contype="0" conaffinity="4" rgba="0.55 0.55 0.6 1" mass="0.24"/>
      <geom name="carrier0_runner_l" class="collision" size="0.004 0.11" pos="0 0.07 0.004" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" mass="0"/>
      <geom name="carrier0_runner_r" class="collision" size="0.004 0.11" pos="0 -0.07 0.004" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" mass="0"/>
      <geom name="carrier0_nose" class="collision" size="0.004 0.1 0.01" pos="0.116 0 0.01" type="box" contype="2" conaffinity="18" mass="0"/>
      <geom name="carrier0_tail" class="collision" size="0.004 0.1 0.01" pos="-0.116 0 0.01" type="box" contype="2" conaffinity="18" mass="0"/>
      <geom name="carrier0_lug" class="collision" size="0.01 0.02 0.01" pos="0.11 0 -0.01" type="box" contype="0" conaffinity="8" rgba="0.85 0.55 0.1 1" mass="0.12"/>
      <geom class="visual" size="0.01 0.02 0.01" pos="0.11 0 -0.01" type="box" rgba="0.85 0.55 0.1 1"/>
      <geom class="visual" size="0.12 0.1 0.01" pos="0 0 0.01" type="box" rgba="0.55 0.55 0.6 1"/>
      <geom name="part0" class="visual" size="0.06 0.05 0.02" pos="0 0 0.04" type="box" rgba="0.8 0.3 0.2 0"/>
      <site name="tag0" group="4"/>
      <site name="part0" pos="0 0 0.04" group="4"/>
    </body>
    <body name="carrier1" pos="0.66 0 0.8">
      <joint name="carrier1" type="free"/>
      <geom name="carrier1_l" class="collision" size="0.12 0.04575 0.01" pos="0 0.05425 0.01" type="box" contype="0" conaffinity="20" rgba="0.55 0.55 0.6 1" mass="1.2"/>
      <geom name="carrier1_r" class="collision" size="0.12 0.04575 0.01" pos="0 -0.05425 0.01" type="box" contype="0" conaffinity="20" rgba="0.55 0.55 0.6 1" mass="1.2"/>
      <geom name="carrier1_front" class="collision" size="0.05575 0.0085 0.01" pos="0.06425 0 0.01" type="box" contype="0" conaffinity="4" rgba="0.55 0.55 0.6 1" mass="0.24"/>
      <geom name="carrier1_back" class="collision" size="0.05575 0.0085 0.01" pos="-0.06425 0 0.01" type="box" contype="0" conaffinity="4" rgba="0.55 0.55 0.6 1" mass="0.24"/>
      <geom name="carrier1_runner_l" class="collision" size="0.004 0.11" pos="0 0.07 0.004" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" mass="0"/>
      <geom name="carrier1_runner_r" class="collision" size="0.004 0.11" pos="0 -0.07 0.004" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" mass="0"/>
      <geom name="carrier1_nose" class="collision" size="0.004 0.1 0.01" pos="0.116 0 0.01" type="box" contype="2" conaffinity="18" mass="0"/>
      <geom name="carrier1_tail" class="collision" size="0.004 0.1 0.01" pos="-0.116 0 0.01" type="box" contype="2" conaffinity="18" mass="0"/>
      <geom name="carrier1_lug" class="collision" size="0.01 0.02 0.01" pos="0.11 0 -0.01" type="box" contype="0" conaffinity="8" rgba="0.85 0.55 0.1 1" mass="0.12"/>
      <geom class="visual" size="0.01 0.02 0.01" pos="0.11 0 -0.01" type="box" rgba="0.85 0.55 0.1 1"/>
      <geom class="visual" size="0.12 0.1 0.01" pos="0 0 0.01" type="box" rgba="0.55 0.55 0.6 1"/>
      <geom name="part1" class="visual" size="0.06 0.05 0.02" pos="0 0 0.04" type="box" rgba="0.8 0.3 0.2 0"/>
      <site name="tag1" group="4"/>
      <site name="part1" pos="0 0 0.04" group="4"/>
    </body>
    <body name="carrier2" pos="0.42 0 0.8">
      <joint name="carrier2" type="free"/>
      <geom name="carrier2_l" class="collision" size="0.12 0.04575 0.01" pos="0 0.05425 0.01" type="box" contype="0" conaffinity="20" rgba="0.55 0.55 0.6 1" mass="1.2"/>
      <geom name="carrier2_r" class="collision" size="0.12 0.04575 0.01" pos="0 -0.05425 0.01" type="box" contype="0" conaffinity="20" rgba="0.55 0.55 0.6 1" mass="1.2"/>
      <geom name="carrier2_front" class="collision" size="0.05575 0.0085 0.01" pos="0.06425 0 0.01" type="box" contype="0" conaffinity="4" rgba="0.55 0.55 0.6 1" mass="0.24"/>
      <geom name="carrier2_back" class="collision" size="0.05575 0.0085 0.01" pos="-0.06425 0 0.01" type="box" contype="0" conaffinity="4" rgba="0.55 0.55 0.6 1" mass="0.24"/>
      <geom name="carrier2_runner_l" class="collision" size="0.004 0.11" pos="0 0.07 0.004" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" mass="0"/>
      <geom name="carrier2_runner_r" class="collision" size="0.004 0.11" pos="0 -0.07 0.004" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" mass="0"/>
      <geom name="carrier2_nose" class="collision" size="0.004 0.1 0.01" pos="0.116 0 0.01" type="box" contype="2" conaffinity="18" mass="0"/>
      <geom name="carrier2_tail" class="collision" size="0.004 0.1 0.01" pos="-0.116 0 0.01" type="box" contype="2" conaffinity="18" mass="0"/>
      <geom name="carrier2_lug" class="collision" size="0.01 0.02 0.01" pos="0.11 0 -0.01" type="box" contype="0" conaffinity="8" rgba="0.85 0.55 0.1 1" mass="0.12"/>
      <geom class="visual" size="0.01 0.02 0.01" pos="0.11 0 -0.01" type="box" rgba="0.85 0.55 0.1 1"/>
      <geom class="visual" size="0.12 0.1 0.01" pos="0 0 0.01" type="box" rgba="0.55 0.55 0.6 1"/>
      <geom name="part2" class="visual" size="0.06 0.05 0.02" pos="0 0 0.04" type="box" rgba="0.8 0.3 0.2 0"/>
      <site name="tag2" group="4"/>
      <site name="part2" pos="0 0 0.04" group="4"/>
    </body>
    <body name="carrier3" pos="0.18 0 0.8">
      <joint name="carrier3" type="free"/>
      <geom name="carrier3_l" class="collision" size="0.12 0.04575 0.01" pos="0 0.05425 0.01" type="box" contype="0" conaffinity="20" rgba="0.55 0.55 0.6 1" mass="1.2"/>
      <geom name="carrier3_r" class="collision" size="0.12 0.04575 0.01" pos="0 -0.05425 0.01" type="box" contype="0" conaffinity="20" rgba="0.55 0.55 0.6 1" mass="1.2"/>
      <geom name="carrier3_front" class="collision" size="0.05575 0.0085 0.01" pos="0.06425 0 0.01" type="box" contype="0" conaffinity="4" rgba="0.55 0.55 0.6 1" mass="0.24"/>
      <geom name="carrier3_back" class="collision" size="0.05575 0.0085 0.01" pos="-0.06425 0 0.01" type="box" contype="0" conaffinity="4" rgba="0.55 0.55 0.6 1" mass="0.24"/>
      <geom name="carrier3_runner_l" class="collision" size="0.004 0.11" pos="0 0.07 0.004" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" mass="0"/>
      <geom name="carrier3_runner_r" class="collision" size="0.004 0.11" pos="0 -0.07 0.004" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" mass="0"/>
      <geom name="carrier3_nose" class="collision" size="0.004 0.1 0.01" pos="0.116 0 0.01" type="box" contype="2" conaffinity="18" mass="0"/>
      <geom name="carrier3_tail" class="collision" size="0.004 0.1 0.01" pos="-0.116 0 0.01" type="box" contype="2" conaffinity="18" mass="0"/>
      <geom name="carrier3_lug" class="collision" size="0.01 0.02 0.01" pos="0.11 0 -0.01" type="box" contype="0" conaffinity="8" rgba="0.85 0.55 0.1 1" mass="0.12"/>
      <geom class="visual" size="0.01 0.02 0.01" pos="0.11 0 -0.01" type="box" rgba="0.85 0.55 0.1 1"/>
      <geom class="visual" size="0.12 0.1 0.01" pos="0 0 0.01" type="box" rgba="0.55 0.55 0.6 1"/>
      <geom name="part3" class="visual" size="0.06 0.05 0.02" pos="0 0 0.04" type="box" rgba="0.8 0.3 0.2 0"/>
      <site name="tag3" group="4"/>
      <site name="part3" pos="0 0 0.04" group="4"/>
    </body>
    <body name="carrier4" pos="0.125 0 0.5">
      <joint name="carrier4" type="free"/>
      <geom name="carrier4_l" class="collision" size="0.12 0.04575 0.01" pos="0 0.05425 0.01" type="box" contype="0" conaffinity="20" rgba="0.55 0.55 0.6 1" mass="1.2"/>
      <geom name="carrier4_r" class="collision" size="0.12 0.04575 0.01" pos="0 -0.05425 0.01" type="box" contype="0" conaffinity="20" rgba="0.55 0.55 0.6 1" mass="1.2"/>
      <geom name="carrier4_front" class="collision" size="0.05575 0.0085 0.01" pos="0.06425 0 0.01" type="box" contype="0" conaffinity="4" rgba="0.55 0.55 0.6 1" mass="0.24"/>
      <geom name="carrier4_back" class="collision" size="0.05575 0.0085 0.01" pos="-0.06425 0 0.01" type="box" contype="0" conaffinity="4" rgba="0.55 0.55 0.6 1" mass="0.24"/>
      <geom name="carrier4_runner_l" class="collision" size="0.004 0.11" pos="0 0.07 0.004" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" mass="0"/>
      <geom name="carrier4_runner_r" class="collision" size="0.004 0.11" pos="0 -0.07 0.004" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" mass="0"/>
      <geom name="carrier4_nose" class="collision" size="0.004 0.1 0.01" pos="0.116 0 0.01" type="box" contype="2" conaffinity="18" mass="0"/>
      <geom name="carrier4_tail" class="collision" size="0.004 0.1 0.01" pos="-0.116 0 0.01" type="box" contype="2" conaffinity="18" mass="0"/>
      <geom name="carrier4_lug" class="collision" size="0.01 0.02 0.01" pos="0.11 0 -0.01" type="box" contype="0" conaffinity="8" rgba="0.85 0.55 0.1 1" mass="0.12"/>
      <geom class="visual" size="0.01 0.02 0.01" pos="0.11 0 -0.01" type="box" rgba="0.85 0.55 0.1 1"/>
      <geom class="visual" size="0.12 0.1 0.01" pos="0 0 0.01" type="box" rgba="0.55 0.55 0.6 1"/>
      <geom name="part4" class="visual" size="0.06 0.05 0.02" pos="0 0 0.04" type="box" rgba="0.8 0.3 0.2 0"/>
      <site name="tag4" group="4"/>
      <site name="part4" pos="0 0 0.04" group="4"/>
    </body>
    <body name="carrier5" pos="0.365 0 0.5">
      <joint name="carrier5" type="free"/>
      <geom name="carrier5_l" class="collision" size="0.12 0.04575 0.01" pos="0 0.05425 0.01" type="box" contype="0" conaffinity="20" rgba="0.55 0.55 0.6 1" mass="1.2"/>
      <geom name="carrier5_r" class="collision" size="0.12 0.04575 0.01" pos="0 -0.05425 0.01" type="box" contype="0" conaffinity="20" rgba="0.55 0.55 0.6 1" mass="1.2"/>
      <geom name="carrier5_front" class="collision" size="0.05575 0.0085 0.01" pos="0.06425 0 0.01" type="box" contype="0" conaffinity="4" rgba="0.55 0.55 0.6 1" mass="0.24"/>
      <geom name="carrier5_back" class="collision" size="0.05575 0.0085 0.01" pos="-0.06425 0 0.01" type="box" contype="0" conaffinity="4" rgba="0.55 0.55 0.6 1" mass="0.24"/>
      <geom name="carrier5_runner_l" class="collision" size="0.004 0.11" pos="0 0.07 0.004" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" mass="0"/>
      <geom name="carrier5_runner_r" class="collision" size="0.004 0.11" pos="0 -0.07 0.004" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" mass="0"/>
      <geom name="carrier5_nose" class="collision" size="0.004 0.1 0.01" pos="0.116 0 0.01" type="box" contype="2" conaffinity="18" mass="0"/>
      <geom name="carrier5_tail" class="collision" size="0.004 0.1 0.01" pos="-0.116 0 0.01" type="box" contype="2" conaffinity="18" mass="0"/>
      <geom name="carrier5_lug" class="collision" size="0.01 0.02 0.01" pos="0.11 0 -0.01" type="box" contype="0" conaffinity="8" rgba="0.85 0.55 0.1 1" mass="0.12"/>
      <geom class="visual" size="0.01 0.02 0.01" pos="0.11 0 -0.01" type="box" rgba="0.85 0.55 0.1 1"/>
      <geom class="visual" size="0.12 0.1 0.01" pos="0 0 0.01" type="box" rgba="0.55 0.55 0.6 1"/>
      <geom name="part5" class="visual" size="0.06 0.05 0.02" pos="0 0 0.04" type="box" rgba="0.8 0.3 0.2 0"/>
      <site name="tag5" group="4"/>
      <site name="part5" pos="0 0 0.04" group="4"/>
    </body>
    <body name="carrier6" pos="0.605 0 0.5">
      <joint name="carrier6" type="free"/>
      <geom name="carrier6_l" class="collision" size="0.12 0.04575 0.01" pos="0 0.05425 0.01" type="box" contype="0" conaffinity="20" rgba="0.55 0.55 0.6 1" mass="1.2"/>
      <geom name="carrier6_r" class="collision" size="0.12 0.04575 0.01" pos="0 -0.05425 0.01" type="box" contype="0" conaffinity="20" rgba="0.55 0.55 0.6 1" mass="1.2"/>
      <geom name="carrier6_front" class="collision" size="0.05575 0.0085 0.01" pos="0.06425 0 0.01" type="box" contype="0" conaffinity="4" rgba="0.55 0.55 0.6 1" mass="0.24"/>
      <geom name="carrier6_back" class="collision" size="0.05575 0.0085 0.01" pos="-0.06425 0 0.01" type="box" contype="0" conaffinity="4" rgba="0.55 0.55 0.6 1" mass="0.24"/>
      <geom name="carrier6_runner_l" class="collision" size="0.004 0.11" pos="0 0.07 0.004" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" mass="0"/>
      <geom name="carrier6_runner_r" class="collision" size="0.004 0.11" pos="0 -0.07 0.004" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" mass="0"/>
      <geom name="carrier6_nose" class="collision" size="0.004 0.1 0.01" pos="0.116 0 0.01" type="box" contype="2" conaffinity="18" mass="0"/>
      <geom name="carrier6_tail" class="collision" size="0.004 0.1 0.01" pos="-0.116 0 0.01" type="box" contype="2" conaffinity="18" mass="0"/>
      <geom name="carrier6_lug" class="collision" size="0.01 0.02 0.01" pos="0.11 0 -0.01" type="box" contype="0" conaffinity="8" rgba="0.85 0.55 0.1 1" mass="0.12"/>
      <geom class="visual" size="0.01 0.02 0.01" pos="0.11 0 -0.01" type="box" rgba="0.85 0.55 0.1 1"/>
      <geom class="visual" size="0.12 0.1 0.01" pos="0 0 0.01" type="box" rgba="0.55 0.55 0.6 1"/>
      <geom name="part6" class="visual" size="0.06 0.05 0.02" pos="0 0 0.04" type="box" rgba="0.8 0.3 0.2 0"/>
      <site name="tag6" group="4"/>
      <site name="part6" pos="0 0 0.04" group="4"/>
    </body>
    <body name="carrier7" pos="0.845 0 0.5">
      <joint name="carrier7" type="free"/>
      <geom name="carrier7_l" class="collision" size="0.12 0.04575 0.01" pos="0 0.05425 0.01" type="box" contype="0" conaffinity="20" rgba="0.55 0.55 0.6 1" mass="1.2"/>
      <geom name="carrier7_r" class="collision" size="0.12 0.04575 0.01" pos="0 -0.05425 0.01" type="box" contype="0" conaffinity="20" rgba="0.55 0.55 0.6 1" mass="1.2"/>
      <geom name="carrier7_front" class="collision" size="0.05575 0.0085 0.01" pos="0.06425 0 0.01" type="box" contype="0" conaffinity="4" rgba="0.55 0.55 0.6 1" mass="0.24"/>
      <geom name="carrier7_back" class="collision" size="0.05575 0.0085 0.01" pos="-0.06425 0 0.01" type="box" contype="0" conaffinity="4" rgba="0.55 0.55 0.6 1" mass="0.24"/>
      <geom name="carrier7_runner_l" class="collision" size="0.004 0.11" pos="0 0.07 0.004" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" mass="0"/>
      <geom name="carrier7_runner_r" class="collision" size="0.004 0.11" pos="0 -0.07 0.004" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" mass="0"/>
      <geom name="carrier7_nose" class="collision" size="0.004 0.1 0.01" pos="0.116 0 0.01" type="box" contype="2" conaffinity="18" mass="0"/>
      <geom name="carrier7_tail" class="collision" size="0.004 0.1 0.01" pos="-0.116 0 0.01" type="box" contype="2" conaffinity="18" mass="0"/>
      <geom name="carrier7_lug" class="collision" size="0.01 0.02 0.01" pos="0.11 0 -0.01" type="box" contype="0" conaffinity="8" rgba="0.85 0.55 0.1 1" mass="0.12"/>
      <geom class="visual" size="0.01 0.02 0.01" pos="0.11 0 -0.01" type="box" rgba="0.85 0.55 0.1 1"/>
      <geom class="visual" size="0.12 0.1 0.01" pos="0 0 0.01" type="box" rgba="0.55 0.55 0.6 1"/>
      <geom name="part7" class="visual" size="0.06 0.05 0.02" pos="0 0 0.04" type="box" rgba="0.8 0.3 0.2 0"/>
      <site name="tag7" group="4"/>
      <site name="part7" pos="0 0 0.04" group="4"/>
    </body>
  </worldbody>

  <actuator>
    <general name="gate_load" joint="gate_load" ctrlrange="-0.026 0" ctrllimited="true" forcelimited="true" forcerange="-300 300" biastype="affine" gainprm="20000" biasprm="0 -20000 -160"/>
    <general name="gate_st1" joint="gate_st1" ctrlrange="-0.026 0" ctrllimited="true" forcelimited="true" forcerange="-300 300" biastype="affine" gainprm="20000" biasprm="0 -20000 -160"/>
    <general name="gate_st2" joint="gate_st2" ctrlrange="-0.026 0" ctrllimited="true" forcelimited="true" forcerange="-300 300" biastype="affine" gainprm="20000" biasprm="0 -20000 -160"/>
    <general name="gate_end" joint="gate_end" ctrlrange="-0.026 0" ctrllimited="true" forcelimited="true" forcerange="-300 300" biastype="affine" gainprm="20000" biasprm="0 -20000 -160"/>
    <general name="gate_return" joint="gate_return" ctrlrange="-0.026 0" ctrllimited="true" forcelimited="true" forcerange="-300 300" biastype="affine" gainprm="20000" biasprm="0 -20000 -160"/>
    <general name="lift_st1" joint="lift_st1" ctrlrange="0 0.038" ctrllimited="true" forcelimited="true" forcerange="-1500 1500" biastype="affine" gainprm="150000" biasprm="0 -150000 -1550"/>
    <general name="lift_st2" joint="lift_st2" ctrlrange="0 0.038" ctrllimited="true" forcelimited="true" forcerange="-1500 1500" biastype="affine" gainprm="150000" biasprm="0 -150000 -1550"/>
    <general name="unit_end" joint="unit_end" ctrlrange="-0.3 0" ctrllimited="true" forcelimited="true" forcerange="-1500 1500" biastype="affine" gainprm="60000" biasprm="0 -60000 -1300"/>
    <general name="unit_start" joint="unit_start" ctrlrange="-0.3 0" ctrllimited="true" forcelimited="true" forcerange="-1500 1500" biastype="affine" gainprm="60000" biasprm="0 -60000 -1300"/>
  </actuator>

  <sensor>
    <jointpos joint="gate_load" name="gate_load_pos"/>
    <rangefinder site="eye_arrival_load" name="arrival_load" cutoff="0.1"/>
    <jointpos joint="gate_st1" name="gate_st1_pos"/>
    <rangefinder site="eye_arrival_st1" name="arrival_st1" cutoff="0.1"/>
    <jointpos joint="gate_st2" name="gate_st2_pos"/>
    <rangefinder site="eye_arrival_st2" name="arrival_st2" cutoff="0.1"/>
    <jointpos joint="gate_end" name="gate_end_pos"/>
    <rangefinder site="eye_arrival_end" name="arrival_end" cutoff="0.1"/>
    <jointpos joint="gate_return" name="gate_return_pos"/>
    <rangefinder site="eye_arrival_return" name="arrival_return" cutoff="0.1"/>
    <jointpos joint="lift_st1" name="lift_st1_pos"/>
    <rangefinder site="eye_full_st1" name="full_st1" cutoff="0.1"/>
    <jointpos joint="lift_st2" name="lift_st2_pos"/>
    <rangefinder site="eye_full_st2" name="full_st2" cutoff="0.1"/>
    <rangefinder site="eye_entry" name="entry" cutoff="0.1"/>
    <rangefinder site="eye_landing" name="landing" cutoff="0.1"/>
    <rangefinder site="unit_end_home" name="unit_end_home" cutoff="0.1"/>
    <rangefinder site="unit_end_edge" name="unit_end_edge" cutoff="0.1"/>
    <jointpos joint="unit_end" name="unit_end_pos"/>
    <rangefinder site="unit_start_home" name="unit_start_home" cutoff="0.1"/>
    <rangefinder site="unit_start_edge" name="unit_start_edge" cutoff="0.1"/>
    <jointpos joint="unit_start" name="unit_start_pos"/>
  </sensor>
</mujoco>
