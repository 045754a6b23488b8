<!-- walking_beam alone on a floor, written by `python -m cell.devices.scenes` from cell.devices.walking_beam.build_walking_beam() (the model is built in code: edit the builder, not this file). -->
<mujoco model="walking_beam scene">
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
    <body name="walking_beam">
      <geom name="rail_l" class="collision" size="1.36 0.015 0.02" pos="1.2 0.055 0.48" type="box" rgba="0.35 0.36 0.38 1"/>
      <geom class="visual" size="1.36 0.015 0.02" pos="1.2 0.055 0.48" type="box" rgba="0.35 0.36 0.38 1"/>
      <geom class="visual" size="0.02 0.02 0.23" pos="0 0.055 0.23" type="box" rgba="0.35 0.36 0.38 1"/>
      <geom class="visual" size="0.02 0.02 0.23" pos="2.4 0.055 0.23" type="box" rgba="0.35 0.36 0.38 1"/>
      <geom name="rail_r" class="collision" size="1.36 0.015 0.02" pos="1.2 -0.055 0.48" type="box" rgba="0.35 0.36 0.38 1"/>
      <geom class="visual" size="1.36 0.015 0.02" pos="1.2 -0.055 0.48" type="box" rgba="0.35 0.36 0.38 1"/>
      <geom class="visual" size="0.02 0.02 0.23" pos="0 -0.055 0.23" type="box" rgba="0.35 0.36 0.38 1"/>
      <geom class="visual" size="0.02 0.02 0.23" pos="2.4 -0.055 0.23" type="box" rgba="0.35 0.36 0.38 1"/>
      <geom name="stop0bl" class="collision" size="0.005 0.015 0.004" pos="-0.1055 0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop0br" class="collision" size="0.005 0.015 0.004" pos="-0.1055 -0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop0fl" class="collision" size="0.005 0.015 0.004" pos="0.1055 0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop0fr" class="collision" size="0.005 0.015 0.004" pos="0.1055 -0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop1bl" class="collision" size="0.005 0.015 0.004" pos="0.4945 0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop1br" class="collision" size="0.005 0.015 0.004" pos="0.4945 -0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop1fl" class="collision" size="0.005 0.015 0.004" pos="0.7055 0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop1fr" class="collision" size="0.005 0.015 0.004" pos="0.7055 -0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop2bl" class="collision" size="0.005 0.015 0.004" pos="1.0945 0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop2br" class="collision" size="0.005 0.015 0.004" pos="1.0945 -0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop2fl" class="collision" size="0.005 0.015 0.004" pos="1.3055 0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop2fr" class="collision" size="0.005 0.015 0.004" pos="1.3055 -0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop3bl" class="collision" size="0.005 0.015 0.004" pos="1.6945 0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop3br" class="collision" size="0.005 0.015 0.004" pos="1.6945 -0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop3fl" class="collision" size="0.005 0.015 0.004" pos="1.9055 0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop3fr" class="collision" size="0.005 0.015 0.004" pos="1.9055 -0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop4bl" class="collision" size="0.005 0.015 0.004" pos="2.2945 0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop4br" class="collision" size="0.005 0.015 0.004" pos="2.2945 -0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop4fl" class="collision" size="0.005 0.015 0.004" pos="2.5055 0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <geom name="stop4fr" class="collision" size="0.005 0.015 0.004" pos="2.5055 -0.055 0.504" type="box" rgba="0.15 0.15 0.15 1"/>
      <site name="nest0" size="0.01" pos="0 0.03 0.4999" group="4" rgba="0.2 0.8 0.2 0.5"/>
      <site name="nest1" size="0.01" pos="0.6 0.03 0.4999" group="4" rgba="0.2 0.8 0.2 0.5"/>
      <site name="nest2" size="0.01" pos="1.2 0.03 0.4999" group="4" rgba="0.2 0.8 0.2 0.5"/>
      <site name="nest3" size="0.01" pos="1.8 0.03 0.4999" group="4" rgba="0.2 0.8 0.2 0.5"/>
      <site name="nest4" size="0.01" pos="2.4 0.03 0.4999" group="4" rgba="0.2 0.8 0.2 0.5"/>
      <body name="beam" pos="0 0 0.49" gravcomp="1">
        <joint name="advance" type="slide" range="-0.01 0.61" axis="1 0 0"/>
        <joint name="lift" type="slide" range="-0.005 0.035"/>
        <geom name="beam" class="collision" size="1 0.02 0.01" pos="0.9 0 -0.01" type="box" rgba="0.85 0.55 0.1 1" mass="15"/>
        <geom class="visual" size="1 0.02 0.01" pos="0.9 0 -0.01" type="box" rgba="0.85 0.55 0.1 1"/>
        <geom name="pin0b" class="collision" size="0.005 0.02 0.0025" pos="-0.1055 0 0.0025" type="box" rgba="0.15 0.15 0.15 1"/>
        <geom name="pin0f" class="collision" size="0.005 0.02 0.0025" pos="0.1055 0 0.0025" type="box" rgba="0.15 0.15 0.15 1"/>
        <geom name="pin1b" class="collision" size="0.005 0.02 0.0025" pos="0.4945 0 0.0025" type="box" rgba="0.15 0.15 0.15 1"/>
        <geom name="pin1f" class="collision" size="0.005 0.02 0.0025" pos="0.7055 0 0.0025" type="box" rgba="0.15 0.15 0.15 1"/>
        <geom name="pin2b" class="collision" size="0.005 0.02 0.0025" pos="1.0945 0 0.0025" type="box" rgba="0.15 0.15 0.15 1"/>
        <geom name="pin2f" class="collision" size="0.005 0.02 0.0025" pos="1.3055 0 0.0025" type="box" rgba="0.15 0.15 0.15 1"/>
        <geom name="pin3b" class="collision" size="0.005 0.02 0.0025" pos="1.6945 0 0.0025" type="box" rgba="0.15 0.15 0.15 1"/>
        <geom name="pin3f" class="collision" size="0.005 0.02 0.0025" pos="1.9055 0 0.0025" type="box" rgba="0.15 0.15 0.15 1"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general name="advance" joint="advance" ctrlrange="0 0.6" ctrllimited="true" forcelimited="true" forcerange="-5000 5000" biastype="affine" gainprm="160000" biasprm="0 -160000 -4000"/>
    <general name="lift" joint="lift" ctrlrange="0 0.03" ctrllimited="true" forcelimited="true" forcerange="-5000 5000" biastype="affine" gainprm="160000" biasprm="0 -160000 -4000"/>
  </actuator>

  <sensor>
    <rangefinder site="nest0" name="nest0" cutoff="0.1"/>
    <rangefinder site="nest1" name="nest1" cutoff="0.1"/>
    <rangefinder site="nest2" name="nest2" cutoff="0.1"/>
    <rangefinder site="nest3" name="nest3" cutoff="0.1"/>
    <rangefinder site="nest4" name="nest4" cutoff="0.1"/>
    <jointpos joint="advance" name="advance_pos"/>
    <jointpos joint="lift" name="lift_pos"/>
  </sensor>
</mujoco>
