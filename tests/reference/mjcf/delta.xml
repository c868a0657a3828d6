<mujoco model="delta">
  <!-- kane's own delta robot (tests/contacts.rs): three actuated arms, each carrying a
       parallelogram of two rods on ball joints down to the moving platform; the tree is cut
       at five of the six rods' lower ends, which contact sets close again (point on point).
       Base radius 0.2, arms 0.25, rods 0.5, platform radius 0.05, parallelogram width 0.05.
       The arms hang from one fixed body, `base`: Pinocchio's MJCF parser (4.1) reads only the
       first child of <worldbody>. -->
  <compiler angle="radian"/>
  <worldbody>
    <body name="base">
    <body name="arm1" pos="0.2 0 0" euler="0 0 0">
      <joint name="motor1" type="hinge" axis="0 1 0"/>
      <inertial pos="0.125 0 0" mass="0.3" diaginertia="0.0002 0.0015625 0.0015625"/>
      <body name="roda1" pos="0.25 -0.025 0">
        <joint name="elbowa1" type="ball"/>
        <inertial pos="-0.2 0 -0.15" mass="0.08" fullinertia="0.0006064 0.00166666667 0.00107026667 0 -0.0007952 0"/>
        <body name="platform" pos="-0.4 0 -0.3" euler="0 0 0">
          <joint name="wrist" type="ball"/>
          <inertial pos="-0.05 0.025 0" mass="0.4" diaginertia="0.0004 0.0004 0.0007"/>
          <body name="seatb1" pos="0 0.05 0"/>
          <body name="seata2" pos="-0.0533493649054 0.0808012701892 0"/>
          <body name="seatb2" pos="-0.0966506350946 0.0558012701892 0"/>
          <body name="seata3" pos="-0.0966506350946 -0.00580127018922 0"/>
          <body name="seatb3" pos="-0.0533493649054 -0.0308012701892 0"/>
        </body>
      </body>
      <body name="rodb1" pos="0.25 0.025 0">
        <joint name="elbowb1" type="ball"/>
        <inertial pos="-0.2 0 -0.15" mass="0.08" fullinertia="0.0006064 0.00166666667 0.00107026667 0 -0.0007952 0"/>
        <body name="endb1" pos="-0.4 0 -0.3"/>
      </body>
    </body>
    <body name="arm2" pos="-0.1 0.173205080757 0" euler="0 0 2.0943951023932">
      <joint name="motor2" type="hinge" axis="0 1 0"/>
      <inertial pos="0.125 0 0" mass="0.3" diaginertia="0.0002 0.0015625 0.0015625"/>
      <body name="roda2" pos="0.25 -0.025 0">
        <joint name="elbowa2" type="ball"/>
        <inertial pos="-0.2 0 -0.15" mass="0.08" fullinertia="0.0006064 0.00166666667 0.00107026667 0 -0.0007952 0"/>
        <body name="enda2" pos="-0.4 0 -0.3"/>
      </body>
      <body name="rodb2" pos="0.25 0.025 0">
        <joint name="elbowb2" type="ball"/>
        <inertial pos="-0.2 0 -0.15" mass="0.08" fullinertia="0.0006064 0.00166666667 0.00107026667 0 -0.0007952 0"/>
        <body name="endb2" pos="-0.4 0 -0.3"/>
      </body>
    </body>
    <body name="arm3" pos="-0.1 -0.173205080757 0" euler="0 0 4.18879020478639">
      <joint name="motor3" type="hinge" axis="0 1 0"/>
      <inertial pos="0.125 0 0" mass="0.3" diaginertia="0.0002 0.0015625 0.0015625"/>
      <body name="roda3" pos="0.25 -0.025 0">
        <joint name="elbowa3" type="ball"/>
        <inertial pos="-0.2 0 -0.15" mass="0.08" fullinertia="0.0006064 0.00166666667 0.00107026667 0 -0.0007952 0"/>
        <body name="enda3" pos="-0.4 0 -0.3"/>
      </body>
      <body name="rodb3" pos="0.25 0.025 0">
        <joint name="elbowb3" type="ball"/>
        <inertial pos="-0.2 0 -0.15" mass="0.08" fullinertia="0.0006064 0.00166666667 0.00107026667 0 -0.0007952 0"/>
        <body name="endb3" pos="-0.4 0 -0.3"/>
      </body>
    </body>
    </body>
  </worldbody>
</mujoco>
