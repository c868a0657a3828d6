<mujoco model="solo">
  <compiler angle="radian" />
  <worldbody>
    <body name="base_link">
      <freejoint name="root" />
      <inertial pos="0 0 0" quat="0 0.707107 0 0.707107" mass="1.16115" diaginertia="0.0247612 0.0193811 0.00578574" />
      <body name="FL_SHOULDER" pos="0.1946 0.0875 0">
        <inertial pos="-0.078707 0.01 0" quat="0.529086 0.529086 0.469114 0.469114" mass="0.148538" diaginertia="0.000417563 0.00041107 2.46069e-05" />
        <joint name="FL_HAA" range="-10 10" actuatorfrcrange="-1000 1000" axis="1 0 0" />
        <body name="FL_UPPER_LEG" pos="0 0.014 0">
          <inertial pos="1.377e-05 0.0193585 -0.078707" quat="0.705834 0.0424071 -0.0424071 0.705834" mass="0.148538" diaginertia="0.000417563 0.00041107 2.46069e-05" />
          <joint name="FL_HFE" range="-10 10" actuatorfrcrange="-1000 1000" axis="0 1 0" />
          <body name="FL_LOWER_LEG" pos="0 0.03745 -0.16">
            <inertial pos="0 0.00787644 -0.0892822" quat="0.707048 0.00912005 -0.00912005 0.707048" mass="0.0307" diaginertia="0.000120369 0.00012024 2.0813e-06" />
            <joint name="FL_KFE" range="-10 10" actuatorfrcrange="-1000 1000" axis="0 1 0" />
            <body name="FL_FOOT" pos="0 0.008 -0.16">
              <inertial pos="0 0 0.00035767" quat="0.707107 0 0 0.707107" mass="0.00693606" diaginertia="8.4e-07 5.7e-07 5.3e-07" />
            </body>
          </body>
        </body>
      </body>
      <body name="FR_SHOULDER" pos="0.1946 -0.0875 0">
        <inertial pos="-0.078707 -0.01 0" quat="0.469114 0.469114 0.529086 0.529086" mass="0.148538" diaginertia="0.000417563 0.00041107 2.46069e-05" />
        <joint name="FR_HAA" range="-10 10" actuatorfrcrange="-1000 1000" axis="1 0 0" />
        <body name="FR_UPPER_LEG" pos="0 -0.014 0">
          <inertial pos="-1.377e-05 -0.0193585 -0.078707" quat="0.705834 -0.0424071 0.0424071 0.705834" mass="0.148538" diaginertia="0.000417563 0.00041107 2.46069e-05" />
          <joint name="FR_HFE" range="-10 10" actuatorfrcrange="-1000 1000" axis="0 1 0" />
          <body name="FR_LOWER_LEG" pos="0 -0.03745 -0.16">
            <inertial pos="0 -0.00787644 -0.0892822" quat="0.707048 -0.00912005 0.00912005 0.707048" mass="0.0307" diaginertia="0.000120369 0.00012024 2.0813e-06" />
            <joint name="FR_KFE" range="-10 10" actuatorfrcrange="-1000 1000" axis="0 1 0" />
            <body name="FR_FOOT" pos="0 -0.008 -0.16">
              <inertial pos="0 0 0.00035767" quat="0.707107 0 0 0.707107" mass="0.00693606" diaginertia="8.4e-07 5.7e-07 5.3e-07" />
            </body>
          </body>
        </body>
      </body>
      <body name="HL_SHOULDER" pos="-0.1946 0.0875 0">
        <inertial pos="0.078707 0.01 0" quat="0.529086 0.529086 0.469114 0.469114" mass="0.148538" diaginertia="0.000417563 0.00041107 2.46069e-05" />
        <joint name="HL_HAA" range="-10 10" actuatorfrcrange="-1000 1000" axis="1 0 0" />
        <body name="HL_UPPER_LEG" pos="0 0.014 0">
          <inertial pos="1.377e-05 0.0193585 -0.078707" quat="0.705834 0.0424071 -0.0424071 0.705834" mass="0.148538" diaginertia="0.000417563 0.00041107 2.46069e-05" />
          <joint name="HL_HFE" range="-10 10" actuatorfrcrange="-1000 1000" axis="0 1 0" />
          <body name="HL_LOWER_LEG" pos="0 0.03745 -0.16">
            <inertial pos="0 0.00787644 -0.0892822" quat="0.707048 0.00912005 -0.00912005 0.707048" mass="0.0307" diaginertia="0.000120369 0.00012024 2.0813e-06" />
            <joint name="HL_KFE" range="-10 10" actuatorfrcrange="-1000 1000" axis="0 1 0" />
            <body name="HL_FOOT" pos="0 0.008 -0.16">
              <inertial pos="0 0 0.00035767" quat="0.707107 0 0 0.707107" mass="0.00693606" diaginertia="8.4e-07 5.7e-07 5.3e-07" />
            </body>
          </body>
        </body>
      </body>
      <body name="HR_SHOULDER" pos="-0.1946 -0.0875 0">
        <inertial pos="0.078707 -0.01 0" quat="0.469114 0.469114 0.529086 0.529086" mass="0.148538" diaginertia="0.000417563 0.00041107 2.46069e-05" />
        <joint name="HR_HAA" range="-10 10" actuatorfrcrange="-1000 1000" axis="1 0 0" />
        <body name="HR_UPPER_LEG" pos="0 -0.014 0">
          <inertial pos="-1.377e-05 -0.0193585 -0.078707" quat="0.705834 -0.0424071 0.0424071 0.705834" mass="0.148538" diaginertia="0.000417563 0.00041107 2.46069e-05" />
          <joint name="HR_HFE" range="-10 10" actuatorfrcrange="-1000 1000" axis="0 1 0" />
          <body name="HR_LOWER_LEG" pos="0 -0.03745 -0.16">
            <inertial pos="0 -0.00787644 -0.0892822" quat="0.707048 -0.00912005 0.00912005 0.707048" mass="0.0307" diaginertia="0.000120369 0.00012024 2.0813e-06" />
            <joint name="HR_KFE" range="-10 10" actuatorfrcrange="-1000 1000" axis="0 1 0" />
            <body name="HR_FOOT" pos="0 -0.008 -0.16">
              <inertial pos="0 0 0.00035767" quat="0.707107 0 0 0.707107" mass="0.00693606" diaginertia="8.4e-07 5.7e-07 5.3e-07" />
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>