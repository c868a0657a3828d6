<mujoco model="ur5">
  <compiler angle="radian" />
  <worldbody>
    <body name="base_link">
      <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="4" diaginertia="0.0072 0.00443333 0.00443333" />
      <body name="shoulder_link" pos="0 0 0.089159">
        <inertial pos="0 0 0" mass="3.7" diaginertia="0.0102675 0.0102675 0.00666" />
        <joint name="shoulder_pan_joint" range="-6.28319 6.28319" actuatorfrcrange="-150 150" />
        <body name="upper_arm_link" pos="0 0.13585 0" quat="0.707107 0 0.707107 0">
          <inertial pos="0 0 0.28" mass="8.393" diaginertia="0.226891 0.226891 0.0151074" />
          <joint name="shoulder_lift_joint" range="-6.28319 6.28319" actuatorfrcrange="-150 150" axis="0 1 0" />
          <body name="forearm_link" pos="0 -0.1197 0.425">
            <inertial pos="0 0 0.25" mass="2.275" diaginertia="0.0494433 0.0494433 0.004095" />
            <joint name="elbow_joint" range="-3.14159 3.14159" actuatorfrcrange="-150 150" axis="0 1 0" />
            <body name="wrist_1_link" pos="0 0 0.39225" quat="0.707107 0 0.707107 0">
              <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="1.219" diaginertia="0.21942 0.111173 0.111173" />
              <joint name="wrist_1_joint" range="-6.28319 6.28319" actuatorfrcrange="-28 28" axis="0 1 0" />
              <body name="wrist_2_link" pos="0 0.093 0">
                <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="1.219" diaginertia="0.21942 0.111173 0.111173" />
                <joint name="wrist_2_joint" range="-6.28319 6.28319" actuatorfrcrange="-28 28" />
                <body name="wrist_3_link" pos="0 0 0.09465">
                  <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.1879" diaginertia="0.033822 0.0171365 0.0171365" />
                  <joint name="wrist_3_joint" range="-6.28319 6.28319" actuatorfrcrange="-28 28" axis="0 1 0" />
                  <body name="ee_link" pos="0 0.0823 0" quat="0.707107 0 0 0.707107">
                    <inertial pos="0 0 0" mass="0" diaginertia="0 0 0" />
                  </body>
                  <body name="tool0" pos="0 0.0823 0" quat="0.707107 -0.707107 0 0">
                    <inertial pos="0 0 0" mass="0" diaginertia="0 0 0" />
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="base" quat="0 0 0 -1">
        <inertial pos="0 0 0" mass="0" diaginertia="0 0 0" />
      </body>
    </body>
  </worldbody>
</mujoco>