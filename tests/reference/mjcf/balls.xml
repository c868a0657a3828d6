<mujoco model="balls">
  <!-- kane's own model of ball joints (tests/mjcf.rs): a fixed-base chain and a branch, a
       ball through a joint `pos`, in a rotated body, beside a hinge in one body, damped. -->
  <compiler angle="radian"/>
  <option gravity="0.3 -0.2 -9.81"/>
  <default>
    <joint damping="0.4"/>
  </default>
  <worldbody>
    <body name="post" pos="0.1 0 1.2">
      <joint name="turn" type="hinge" axis="0 0 1"/>
      <inertial pos="0.02 0 -0.1" mass="2" fullinertia="0.05 0.04 0.03 0.001 -0.002 0.003"/>
      <body name="upper" pos="0.2 0.05 0" quat="0.9 0.1 -0.3 0.2">
        <joint name="shoulder" type="ball" pos="0 0 0.05"/>
        <inertial pos="0.01 0.02 -0.25" quat="0.8 0.2 0.1 0.3" mass="1.3" diaginertia="0.02 0.018 0.004"/>
        <body name="lower" pos="0 0 -0.5" euler="0.3 -0.2 0.5">
          <joint name="elbow" type="hinge" axis="0 1 0" pos="0 0 0.02"/>
          <joint name="wrist" type="ball" pos="0.01 0 -0.03"/>
          <inertial pos="0 -0.01 -0.2" mass="0.8" diaginertia="0.01 0.011 0.002"/>
          <body name="hand" pos="0 0 -0.4">
            <joint name="grip" type="ball"/>
            <inertial pos="0.03 0 -0.05" mass="0.3" fullinertia="0.001 0.0012 0.0008 0.0001 0 -0.0002"/>
          </body>
        </body>
      </body>
      <body name="side" pos="-0.2 0 0">
        <joint name="hip" type="ball" pos="0 0.03 0"/>
        <inertial pos="0 0 -0.3" mass="1.1" diaginertia="0.03 0.03 0.005"/>
        <body name="shin" pos="0 0 -0.6">
          <joint name="knee" type="slide" axis="0 0.6 0.8"/>
          <inertial pos="0.02 0 -0.2" mass="0.6" diaginertia="0.008 0.007 0.001"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
