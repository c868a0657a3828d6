<mujoco model="ragdoll">
  <!-- kane's own model of ball joints on a free body (tests/mjcf.rs): a torso floating free,
       two arms and two legs on ball joints, elbows and knees on hinges. -->
  <compiler angle="degree"/>
  <worldbody>
    <body name="torso" pos="0 0 1.3" euler="5 -10 20">
      <freejoint name="root"/>
      <inertial pos="0 0 0.1" mass="10" fullinertia="0.4 0.35 0.12 0.01 -0.02 0.005"/>
      <body name="left_arm" pos="0 0.2 0.3" euler="0 0 30">
        <joint name="left_shoulder" type="ball"/>
        <inertial pos="0 0.05 -0.15" mass="1.5" diaginertia="0.02 0.02 0.003"/>
        <body name="left_forearm" pos="0 0.05 -0.3">
          <joint name="left_elbow" axis="0 1 0"/>
          <inertial pos="0 0 -0.12" mass="1" diaginertia="0.01 0.01 0.002"/>
        </body>
      </body>
      <body name="right_arm" pos="0 -0.2 0.3" quat="0.95 0.1 0 -0.3">
        <joint name="right_shoulder" type="ball" pos="0 0 0.02"/>
        <inertial pos="0 -0.05 -0.15" mass="1.5" diaginertia="0.02 0.02 0.003"/>
        <body name="right_forearm" pos="0 -0.05 -0.3">
          <joint name="right_elbow" axis="0 1 0"/>
          <inertial pos="0 0 -0.12" mass="1" diaginertia="0.01 0.01 0.002"/>
        </body>
      </body>
      <body name="left_thigh" pos="0 0.1 -0.1">
        <joint name="left_hip" type="ball"/>
        <inertial pos="0 0 -0.2" mass="4" diaginertia="0.08 0.08 0.01"/>
        <body name="left_shin" pos="0 0 -0.42">
          <joint name="left_knee" axis="0 1 0"/>
          <inertial pos="0 0 -0.2" mass="3" diaginertia="0.05 0.05 0.006"/>
        </body>
      </body>
      <body name="right_thigh" pos="0 -0.1 -0.1">
        <joint name="right_hip" type="ball"/>
        <inertial pos="0 0 -0.2" mass="4" diaginertia="0.08 0.08 0.01"/>
        <body name="right_shin" pos="0 0 -0.42">
          <joint name="right_knee" axis="0 1 0"/>
          <inertial pos="0 0 -0.2" mass="3" diaginertia="0.05 0.05 0.006"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
