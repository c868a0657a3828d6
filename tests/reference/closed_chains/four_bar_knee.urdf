<?xml version="1.0"?>
<!-- A planar four-bar knee (kane test fixture, CC0): crank 0.05 m, coupler 0.12 m, rocker 0.10 m, pivots 0.10 m apart; the frames coupler_end and rocker_end turned so that their z axes are the hinge axis (world y), for a revolute closure. -->
<robot name="four_bar_knee">
  <link name="thigh">
    <inertial>
      <origin xyz="0.05 0 0.1" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="crank" type="revolute">
    <parent link="thigh"/>
    <child link="crank_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="10" lower="-6.3" upper="6.3"/>
  </joint>
  <link name="crank_link">
    <inertial>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="coupler" type="revolute">
    <parent link="crank_link"/>
    <child link="coupler_link"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="10" lower="-6.3" upper="6.3"/>
  </joint>
  <link name="coupler_link">
    <inertial>
      <origin xyz="0.06 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="coupler_end_joint" type="fixed">
    <parent link="coupler_link"/>
    <child link="coupler_end"/>
    <origin xyz="0.12 0 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="coupler_end"/>
  <joint name="rocker" type="revolute">
    <parent link="thigh"/>
    <child link="rocker_link"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="10" lower="-6.3" upper="6.3"/>
  </joint>
  <link name="rocker_link">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <joint name="rocker_end_joint" type="fixed">
    <parent link="rocker_link"/>
    <child link="rocker_end"/>
    <origin xyz="0.1 0 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="rocker_end"/>
</robot>
