<?xml version="1.0"?>
<!-- Two 6-joint arms 0.5 m apart whose tips can meet (kane test fixture, CC0). -->
<robot name="two_arms">
  <link name="base">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="a1" type="revolute">
    <parent link="base"/>
    <child link="a_link1"/>
    <origin xyz="0.0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" velocity="10" lower="-6.3" upper="6.3"/>
  </joint>
  <link name="a_link1">
    <inertial>
      <origin xyz="0.0 0.005 0.05" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="a2" type="revolute">
    <parent link="a_link1"/>
    <child link="a_link2"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="10" lower="-6.3" upper="6.3"/>
  </joint>
  <link name="a_link2">
    <inertial>
      <origin xyz="0.01 0.005 0.060000000000000005" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="a3" type="revolute">
    <parent link="a_link2"/>
    <child link="a_link3"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="10" lower="-6.3" upper="6.3"/>
  </joint>
  <link name="a_link3">
    <inertial>
      <origin xyz="0.0 0.005 0.07" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="a4" type="revolute">
    <parent link="a_link3"/>
    <child link="a_link4"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="100" velocity="10" lower="-6.3" upper="6.3"/>
  </joint>
  <link name="a_link4">
    <inertial>
      <origin xyz="0.01 0.005 0.08" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="a5" type="revolute">
    <parent link="a_link4"/>
    <child link="a_link5"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="10" lower="-6.3" upper="6.3"/>
  </joint>
  <link name="a_link5">
    <inertial>
      <origin xyz="0.0 0.005 0.09" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="a6" type="revolute">
    <parent link="a_link5"/>
    <child link="a_link6"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" velocity="10" lower="-6.3" upper="6.3"/>
  </joint>
  <link name="a_link6">
    <inertial>
      <origin xyz="0.01 0.005 0.1" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="a_tip_joint" type="fixed">
    <parent link="a_link6"/>
    <child link="a_tip"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
  </joint>
  <link name="a_tip"/>
  <joint name="b1" type="revolute">
    <parent link="base"/>
    <child link="b_link1"/>
    <origin xyz="0.5 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" velocity="10" lower="-6.3" upper="6.3"/>
  </joint>
  <link name="b_link1">
    <inertial>
      <origin xyz="0.0 0.005 0.05" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="b2" type="revolute">
    <parent link="b_link1"/>
    <child link="b_link2"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="10" lower="-6.3" upper="6.3"/>
  </joint>
  <link name="b_link2">
    <inertial>
      <origin xyz="0.01 0.005 0.060000000000000005" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="b3" type="revolute">
    <parent link="b_link2"/>
    <child link="b_link3"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="10" lower="-6.3" upper="6.3"/>
  </joint>
  <link name="b_link3">
    <inertial>
      <origin xyz="0.0 0.005 0.07" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="b4" type="revolute">
    <parent link="b_link3"/>
    <child link="b_link4"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="100" velocity="10" lower="-6.3" upper="6.3"/>
  </joint>
  <link name="b_link4">
    <inertial>
      <origin xyz="0.01 0.005 0.08" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="b5" type="revolute">
    <parent link="b_link4"/>
    <child link="b_link5"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="10" lower="-6.3" upper="6.3"/>
  </joint>
  <link name="b_link5">
    <inertial>
      <origin xyz="0.0 0.005 0.09" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="b6" type="revolute">
    <parent link="b_link5"/>
    <child link="b_link6"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" velocity="10" lower="-6.3" upper="6.3"/>
  </joint>
  <link name="b_link6">
    <inertial>
      <origin xyz="0.01 0.005 0.1" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="b_tip_joint" type="fixed">
    <parent link="b_link6"/>
    <child link="b_tip"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
  </joint>
  <link name="b_tip"/>
</robot>
