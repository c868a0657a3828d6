<!-- kane's own test model (tests/mjcf.rs): every geom shape whose mass kane computes, a geom's
     `mass` and `density`, classes through `class` and `childclass`, a geom group outside the
     compiler's inertiagrouprange, orientations in radians, two joints in one body, gravity. -->
<mujoco model="shapes">
  <compiler angle="radian" inertiagrouprange="0 2"/>
  <option gravity="0.5 -1 -9.8"/>
  <default>
    <geom density="800"/>
    <default class="heavy">
      <geom density="2500" type="box"/>
    </default>
  </default>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <body name="base" pos="0 0 1" euler="0.1 0.2 0.3">
      <joint name="yaw" axis="0 0 1"/>
      <geom type="cylinder" size="0.1 0.2" pos="0 0 0.1"/>
      <geom class="heavy" size="0.05 0.1 0.02" pos="0.2 0 0" euler="0.3 0 0.5"/>
      <geom type="sphere" size="0.3" group="3"/>
      <body name="arm" pos="0.3 0 0" childclass="heavy">
        <joint name="pitch" axis="0 1 0" pos="0 0 0.05"/>
        <joint name="reach" type="slide" axis="1 0 0"/>
        <geom type="ellipsoid" size="0.2 0.05 0.03" pos="0.2 0 0" quat="0.9 0.1 0.2 0.3"/>
        <geom type="capsule" fromto="0 0 0 0.4 0.1 0.05" size="0.02" mass="0.7"/>
        <body name="tip" pos="0.4 0 0" xyaxes="0 1 0 -1 0 0.2">
          <joint name="roll" axis="1 0.5 0"/>
          <geom type="cylinder" fromto="0 0 0 0 0.1 0.1" size="0.03"/>
          <geom size="0.02 0.03 0.04"/>
          <geom type="sphere" size="0.05" pos="0.1 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
