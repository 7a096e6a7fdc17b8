<?xml version="1.0"?>
<!-- Dual-arm box (the hand-written primitive robot of the unit tests; the
     default robot is mobile_manipulator.urdf): a 0.66 x 0.60 x 0.30 m box base with two Kinova Gen3
     7-DOF arms (as robots/gen3.urdf, links and joints prefixed left_ / right_)
     on its top face at y = +-0.15 m, both facing forward (+x). base_link is
     the root, its frame on the floor at the centre of the footprint, x
     forward, z up; the base's planar pose (x, y, yaw) is given to the monitor,
     so it has no joint here. See README.md. -->
<robot name="dual_arm_box">
  <link name="base_link">
    <collision name="base_box">
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><box size="0.66 0.60 0.30"/></geometry>
    </collision>
  </link>
  <joint name="left_arm_mount" type="fixed">
    <origin xyz="0 0.15 0.30" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="left_base_link"/>
  </joint>
  <link name="left_base_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="-0.004301668 0.000000000 0.081910041" rpy="0 0 0"/>
      <geometry><cylinder radius="0.050752" length="0.163823"/></geometry>
    </collision>
  </link>
  <link name="left_shoulder_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000000000 -0.006934810 -0.073288543" rpy="0 0 0"/>
      <geometry><cylinder radius="0.052993" length="0.112388"/></geometry>
    </collision>
  </link>
  <joint name="left_joint_1" type="continuous">
    <origin xyz="0 0 0.15643" rpy="3.1416 2.7629E-18 -4.9305E-36"/>
    <parent link="left_base_link"/>
    <child link="left_shoulder_link"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="1.3963"/>
  </joint>
  <link name="left_half_arm_1_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000019278 -0.099510409 -0.018702858" rpy="-1.6883680716822458 -3.141245074131962 3.1412837127678137"/>
      <geometry><cylinder radius="0.052135" length="0.203271"/></geometry>
    </collision>
  </link>
  <joint name="left_joint_2" type="revolute">
    <origin xyz="0 0.005375 -0.12838" rpy="1.5708 2.1343E-17 -1.1102E-16"/>
    <parent link="left_shoulder_link"/>
    <child link="left_half_arm_1_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.24" upper="2.24" effort="39" velocity="1.3963"/>
  </joint>
  <link name="left_half_arm_2_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000000000 -0.004116550 -0.118711767" rpy="0 0 0"/>
      <geometry><cylinder radius="0.051737" length="0.194418"/></geometry>
    </collision>
  </link>
  <joint name="left_joint_3" type="continuous">
    <origin xyz="0 -0.21038 -0.006375" rpy="-1.5708 1.2326E-32 -2.9122E-16"/>
    <parent link="left_half_arm_1_link"/>
    <child link="left_half_arm_2_link"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="1.3963"/>
  </joint>
  <link name="left_forearm_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000080922 -0.100270256 -0.008675312" rpy="-1.6830536737628645 -0.00075313373594115916 0.00084280588890525091"/>
      <geometry><cylinder radius="0.047339" length="0.208278"/></geometry>
    </collision>
  </link>
  <joint name="left_joint_4" type="revolute">
    <origin xyz="0 0.006375 -0.21038" rpy="1.5708 -6.6954E-17 -1.6653E-16"/>
    <parent link="left_half_arm_2_link"/>
    <child link="left_forearm_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.57" upper="2.57" effort="39" velocity="1.3963"/>
  </joint>
  <link name="left_spherical_wrist_1_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000000000 -0.009594455 -0.060711043" rpy="0 0 0"/>
      <geometry><cylinder radius="0.044596" length="0.092574"/></geometry>
    </collision>
  </link>
  <joint name="left_joint_5" type="continuous">
    <origin xyz="0 -0.20843 -0.006375" rpy="-1.5708 2.2204E-16 -6.373E-17"/>
    <parent link="left_forearm_link"/>
    <child link="left_spherical_wrist_1_link"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="1.2218"/>
  </joint>
  <link name="left_spherical_wrist_2_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000278689 -0.051771542 -0.012267886" rpy="-1.9042895881955593 -0.0050922954642299767 0.00715333889111991"/>
      <geometry><cylinder radius="0.043264" length="0.109782"/></geometry>
    </collision>
  </link>
  <joint name="left_joint_6" type="revolute">
    <origin xyz="0 0.00017505 -0.10593" rpy="1.5708 9.2076E-28 -8.2157E-15"/>
    <parent link="left_spherical_wrist_1_link"/>
    <child link="left_spherical_wrist_2_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09" upper="2.09" effort="9" velocity="1.2218"/>
  </joint>
  <link name="left_bracelet_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="-0.000045355 0.000000000 -0.038675501" rpy="0 0 0"/>
      <geometry><cylinder radius="0.038679" length="0.032923"/></geometry>
    </collision>
  </link>
  <joint name="left_joint_7" type="continuous">
    <origin xyz="0 -0.10593 -0.00017505" rpy="-1.5708 -5.5511E-17 9.6396E-17"/>
    <parent link="left_spherical_wrist_2_link"/>
    <child link="left_bracelet_link"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="1.2218"/>
  </joint>
  <link name="left_end_effector_link"/>
  <joint name="left_end_effector" type="fixed">
    <origin xyz="0 0 -0.0615250000000001" rpy="3.14159265358979 1.09937075168372E-32 0"/>
    <parent link="left_bracelet_link"/>
    <child link="left_end_effector_link"/>
  </joint>
  <joint name="right_arm_mount" type="fixed">
    <origin xyz="0 -0.15 0.30" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="right_base_link"/>
  </joint>
  <link name="right_base_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="-0.004301668 0.000000000 0.081910041" rpy="0 0 0"/>
      <geometry><cylinder radius="0.050752" length="0.163823"/></geometry>
    </collision>
  </link>
  <link name="right_shoulder_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000000000 -0.006934810 -0.073288543" rpy="0 0 0"/>
      <geometry><cylinder radius="0.052993" length="0.112388"/></geometry>
    </collision>
  </link>
  <joint name="right_joint_1" type="continuous">
    <origin xyz="0 0 0.15643" rpy="3.1416 2.7629E-18 -4.9305E-36"/>
    <parent link="right_base_link"/>
    <child link="right_shoulder_link"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="1.3963"/>
  </joint>
  <link name="right_half_arm_1_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000019278 -0.099510409 -0.018702858" rpy="-1.6883680716822458 -3.141245074131962 3.1412837127678137"/>
      <geometry><cylinder radius="0.052135" length="0.203271"/></geometry>
    </collision>
  </link>
  <joint name="right_joint_2" type="revolute">
    <origin xyz="0 0.005375 -0.12838" rpy="1.5708 2.1343E-17 -1.1102E-16"/>
    <parent link="right_shoulder_link"/>
    <child link="right_half_arm_1_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.24" upper="2.24" effort="39" velocity="1.3963"/>
  </joint>
  <link name="right_half_arm_2_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000000000 -0.004116550 -0.118711767" rpy="0 0 0"/>
      <geometry><cylinder radius="0.051737" length="0.194418"/></geometry>
    </collision>
  </link>
  <joint name="right_joint_3" type="continuous">
    <origin xyz="0 -0.21038 -0.006375" rpy="-1.5708 1.2326E-32 -2.9122E-16"/>
    <parent link="right_half_arm_1_link"/>
    <child link="right_half_arm_2_link"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="1.3963"/>
  </joint>
  <link name="right_forearm_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000080922 -0.100270256 -0.008675312" rpy="-1.6830536737628645 -0.00075313373594115916 0.00084280588890525091"/>
      <geometry><cylinder radius="0.047339" length="0.208278"/></geometry>
    </collision>
  </link>
  <joint name="right_joint_4" type="revolute">
    <origin xyz="0 0.006375 -0.21038" rpy="1.5708 -6.6954E-17 -1.6653E-16"/>
    <parent link="right_half_arm_2_link"/>
    <child link="right_forearm_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.57" upper="2.57" effort="39" velocity="1.3963"/>
  </joint>
  <link name="right_spherical_wrist_1_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000000000 -0.009594455 -0.060711043" rpy="0 0 0"/>
      <geometry><cylinder radius="0.044596" length="0.092574"/></geometry>
    </collision>
  </link>
  <joint name="right_joint_5" type="continuous">
    <origin xyz="0 -0.20843 -0.006375" rpy="-1.5708 2.2204E-16 -6.373E-17"/>
    <parent link="right_forearm_link"/>
    <child link="right_spherical_wrist_1_link"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="1.2218"/>
  </joint>
  <link name="right_spherical_wrist_2_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="0.000278689 -0.051771542 -0.012267886" rpy="-1.9042895881955593 -0.0050922954642299767 0.00715333889111991"/>
      <geometry><cylinder radius="0.043264" length="0.109782"/></geometry>
    </collision>
  </link>
  <joint name="right_joint_6" type="revolute">
    <origin xyz="0 0.00017505 -0.10593" rpy="1.5708 9.2076E-28 -8.2157E-15"/>
    <parent link="right_spherical_wrist_1_link"/>
    <child link="right_spherical_wrist_2_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09" upper="2.09" effort="9" velocity="1.2218"/>
  </joint>
  <link name="right_bracelet_link">
    <!-- fit_enclosing_capsule of the real mesh, as a cylinder: our loader reads it as the capsule with this radius and core length -->
    <collision>
      <origin xyz="-0.000045355 0.000000000 -0.038675501" rpy="0 0 0"/>
      <geometry><cylinder radius="0.038679" length="0.032923"/></geometry>
    </collision>
  </link>
  <joint name="right_joint_7" type="continuous">
    <origin xyz="0 -0.10593 -0.00017505" rpy="-1.5708 -5.5511E-17 9.6396E-17"/>
    <parent link="right_spherical_wrist_2_link"/>
    <child link="right_bracelet_link"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="1.2218"/>
  </joint>
  <link name="right_end_effector_link"/>
  <joint name="right_end_effector" type="fixed">
    <origin xyz="0 0 -0.0615250000000001" rpy="3.14159265358979 1.09937075168372E-32 0"/>
    <parent link="right_bracelet_link"/>
    <child link="right_end_effector_link"/>
  </joint>
</robot>
