<mujoco model="panda">
  <compiler angle="radian" />
  <worldbody>
    <body name="panda_link0">
      <inertial pos="-0.041018 -0.00014 0.049974" quat="0.00630474 0.751245 0.00741775 0.659952" mass="0.629769" diaginertia="0.00430465 0.00387984 0.00313051" />
      <body name="panda_link1" pos="0 0 0.333">
        <inertial pos="0.003875 0.002081 -0.04762" quat="0.711549 0.00634354 -0.0131122 0.702485" mass="4.97068" diaginertia="0.707137 0.703435 0.00852456" />
        <joint name="panda_joint1" range="-2.8973 2.8973" actuatorfrcrange="-87 87" damping="0.003" />
        <body name="panda_link2" quat="0.707107 -0.707107 0 0">
          <inertial pos="-0.003141 -0.02872 0.003495" quat="-0.168175 0.828366 -0.122878 0.520027" mass="0.646926" diaginertia="0.0310326 0.0283001 0.00273425" />
          <joint name="panda_joint2" range="-1.7628 1.7628" actuatorfrcrange="-87 87" damping="0.003" />
          <body name="panda_link3" pos="0 -0.316 0" quat="0.707107 0.707107 0 0">
            <inertial pos="0.027518 0.039252 -0.066502" quat="0.662769 -0.00678333 0.252053 0.705096" mass="3.2286" diaginertia="0.0415014 0.0414793 0.00124635" />
            <joint name="panda_joint3" range="-2.8973 2.8973" actuatorfrcrange="-87 87" damping="0.003" />
            <body name="panda_link4" pos="0.0825 0 0" quat="0.707107 0.707107 0 0">
              <inertial pos="-0.05317 0.104419 0.027454" quat="0.65058 0.529822 -0.0962034 0.535518" mass="3.5879" diaginertia="0.0349596 0.0281483 0.0106201" />
              <joint name="panda_joint4" range="-3.0718 -0.0698" actuatorfrcrange="-87 87" damping="0.003" />
              <body name="panda_link5" pos="-0.0825 0.384 0" quat="0.707107 -0.707107 0 0">
                <inertial pos="-0.011953 0.041065 -0.038437" quat="0.987313 -0.0121953 0.0719187 -0.141037" mass="1.22595" diaginertia="0.0367625 0.0288531 0.00803437" />
                <joint name="panda_joint5" range="-2.8973 2.8973" actuatorfrcrange="-12 12" damping="0.003" />
                <body name="panda_link6" quat="0.707107 0.707107 0 0">
                  <inertial pos="0.060149 -0.014117 -0.010517" quat="0.101075 0.59332 0.0287227 0.798079" mass="1.66656" diaginertia="0.00584276 0.00431037 0.00159787" />
                  <joint name="panda_joint6" range="-0.0175 3.7525" actuatorfrcrange="-12 12" damping="0.003" />
                  <body name="panda_link7" pos="0.088 0 0" quat="0.707107 0.707107 0 0">
                    <inertial pos="0.010517 -0.004252 0.061597" quat="0.992939 -0.0762041 0.0733595 -0.0537067" mass="0.735522" diaginertia="0.0127345 0.0101055 0.00451803" />
                    <joint name="panda_joint7" range="-2.8973 2.8973" actuatorfrcrange="-12 12" damping="0.003" />
                    <body name="panda_link8" pos="0 0 0.107">
                      <inertial pos="0 0 0" mass="0" diaginertia="0 0 0" />
                      <body name="panda_hand" quat="0.92388 0 0 -0.382683">
                        <inertial pos="-0.01 0 0.03" quat="0.5 0.5 0.5 0.5" mass="0.73" diaginertia="0.0025 0.0017 0.001" />
                        <body name="panda_hand_tcp" pos="0 0 0.1034">
                          <inertial pos="0 0 0" mass="0" diaginertia="0 0 0" />
                        </body>
                        <body name="panda_leftfinger" pos="0 0 0.0584">
                          <inertial pos="0 0 0" mass="0.015" diaginertia="2.375e-06 2.375e-06 7.5e-07" />
                          <joint name="panda_finger_joint1" type="slide" range="0 0.04" actuatorfrcrange="-100 100" damping="0.3" axis="0 1 0" />
                        </body>
                        <body name="panda_rightfinger" pos="0 0 0.0584">
                          <inertial pos="0 0 0" mass="0.015" diaginertia="2.375e-06 2.375e-06 7.5e-07" />
                          <joint name="panda_finger_joint2" type="slide" range="0 0.04" actuatorfrcrange="-100 100" damping="0.3" axis="0 -1 0" />
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>