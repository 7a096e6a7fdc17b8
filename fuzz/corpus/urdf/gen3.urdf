<?xml version="1.0"?>
<!-- Kinova Gen3 7-DOF (no vision module) with primitive collision geometry.
     Kinematics (joint origins, axes, limits, efforts) copied unchanged from
     Kinovarobotics/ros_kortex @ 6cd75d4, GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf.
     Collision geometry: one capsule per link, clearance::fit_enclosing_capsule
     of the link's real mesh, written as a cylinder (same radius, length = core
     length), radius and length grown by 1e-6 m and rounded up to 1e-6 m.
     See README.md. -->
<robot name="gen3">
  <link name="base_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="-0.004301668 0.000000000 0.081910041" rpy="0 0 0"/>
      <geometry><cylinder radius="0.050752" length="0.163823"/></geometry>
    </collision>
  </link>
  <link name="shoulder_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000000000 -0.006934810 -0.073288543" rpy="0 0 0"/>
      <geometry><cylinder radius="0.052993" length="0.112388"/></geometry>
    </collision>
  </link>
  <joint name="joint_1" type="continuous">
    <origin xyz="0 0 0.15643" rpy="3.1416 2.7629E-18 -4.9305E-36"/>
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="1.3963"/>
  </joint>
  <link name="half_arm_1_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000019278 -0.099510409 -0.018702858" rpy="-1.6883680716822458 -3.141245074131962 3.1412837127678137"/>
      <geometry><cylinder radius="0.052135" length="0.203271"/></geometry>
    </collision>
  </link>
  <joint name="joint_2" type="revolute">
    <origin xyz="0 0.005375 -0.12838" rpy="1.5708 2.1343E-17 -1.1102E-16"/>
    <parent link="shoulder_link"/>
    <child link="half_arm_1_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.24" upper="2.24" effort="39" velocity="1.3963"/>
  </joint>
  <link name="half_arm_2_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000000000 -0.004116550 -0.118711767" rpy="0 0 0"/>
      <geometry><cylinder radius="0.051737" length="0.194418"/></geometry>
    </collision>
  </link>
  <joint name="joint_3" type="continuous">
    <origin xyz="0 -0.21038 -0.006375" rpy="-1.5708 1.2326E-32 -2.9122E-16"/>
    <parent link="half_arm_1_link"/>
    <child link="half_arm_2_link"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="1.3963"/>
  </joint>
  <link name="forearm_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000080922 -0.100270256 -0.008675312" rpy="-1.6830536737628645 -0.00075313373594115916 0.00084280588890525091"/>
      <geometry><cylinder radius="0.047339" length="0.208278"/></geometry>
    </collision>
  </link>
  <joint name="joint_4" type="revolute">
    <origin xyz="0 0.006375 -0.21038" rpy="1.5708 -6.6954E-17 -1.6653E-16"/>
    <parent link="half_arm_2_link"/>
    <child link="forearm_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.57" upper="2.57" effort="39" velocity="1.3963"/>
  </joint>
  <link name="spherical_wrist_1_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000000000 -0.009594455 -0.060711043" rpy="0 0 0"/>
      <geometry><cylinder radius="0.044596" length="0.092574"/></geometry>
    </collision>
  </link>
  <joint name="joint_5" type="continuous">
    <origin xyz="0 -0.20843 -0.006375" rpy="-1.5708 2.2204E-16 -6.373E-17"/>
    <parent link="forearm_link"/>
    <child link="spherical_wrist_1_link"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="1.2218"/>
  </joint>
  <link name="spherical_wrist_2_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000278689 -0.051771542 -0.012267886" rpy="-1.9042895881955593 -0.0050922954642299767 0.00715333889111991"/>
      <geometry><cylinder radius="0.043264" length="0.109782"/></geometry>
    </collision>
  </link>
  <joint name="joint_6" type="revolute">
    <origin xyz="0 0.00017505 -0.10593" rpy="1.5708 9.2076E-28 -8.2157E-15"/>
    <parent link="spherical_wrist_1_link"/>
    <child link="spherical_wrist_2_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09" upper="2.09" effort="9" velocity="1.2218"/>
  </joint>
  <link name="bracelet_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="-0.000045355 0.000000000 -0.038675501" rpy="0 0 0"/>
      <geometry><cylinder radius="0.038679" length="0.032923"/></geometry>
    </collision>
  </link>
  <joint name="joint_7" type="continuous">
    <origin xyz="0 -0.10593 -0.00017505" rpy="-1.5708 -5.5511E-17 9.6396E-17"/>
    <parent link="spherical_wrist_2_link"/>
    <child link="bracelet_link"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="1.2218"/>
  </joint>
  <link name="end_effector_link"/>
  <joint name="end_effector" type="fixed">
    <origin xyz="0 0 -0.0615250000000001" rpy="3.14159265358979 1.09937075168372E-32 0"/>
    <parent link="bracelet_link"/>
    <child link="end_effector_link"/>
  </joint>
</robot>
