<?xml version="1.0"?>
<!-- Mobile manipulator: a 0.66 x 0.60 x 0.30 m box base with two Kinova Gen3
     7-DOF arms (as robots/gen3.urdf, links and joints prefixed left_ / right_)
     on its top face at y = +-0.15 m, both facing forward (+x). base_link is
     the root, its frame on the floor at the centre of the footprint, x
     forward, z up; the base's planar pose (x, y, yaw) is given to the monitor,
     so it has no joint here. See README.md. -->
<robot name="mobile_manipulator">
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
    <!-- fitted box -->
    <collision>
      <origin xyz="0.000193693 0.000078367 0.085424997" rpy="0 0 0"/>
      <geometry><box size="0.092495 0.092159 0.170852"/></geometry>
    </collision>
  </link>
  <link name="left_shoulder_link">
    <!-- fitted box -->
    <collision>
      <origin xyz="0.000000000 -0.001297241 -0.088375006" rpy="0 0 0"/>
      <geometry><box size="0.092719 0.094711 0.172003"/></geometry>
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
    <!-- fitted cylinder: our loader reads it as the enclosing capsule -->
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
    <!-- fitted box -->
    <collision>
      <origin xyz="-0.000033599 -0.008532450 -0.127969111" rpy="-0.0016840718706129972 -3.0620975086903077 1.5652413217238379"/>
      <geometry><box size="0.092383 0.092396 0.258708"/></geometry>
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
    <!-- fitted box -->
    <collision>
      <origin xyz="0.000056969 -0.089231023 -0.018874265" rpy="-0.0086439584888502626 1.6830578534515577 1.5628555193398821"/>
      <geometry><box size="0.073854 0.092005 0.272168"/></geometry>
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
    <!-- fitted box -->
    <collision>
      <origin xyz="0.000000808 -0.009023240 -0.071751842" rpy="0 0 0"/>
      <geometry><box size="0.070001 0.088049 0.138506"/></geometry>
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
    <!-- fitted box -->
    <collision>
      <origin xyz="-0.000088375 -0.047713808 -0.016904582" rpy="-0.034716111039950259 1.9044939676356245 1.5394443744661406"/>
      <geometry><box size="0.080415 0.070405 0.167059"/></geometry>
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
    <!-- fitted box -->
    <collision>
      <origin xyz="-0.000045355 0.000000000 -0.032212499" rpy="0 0 0"/>
      <geometry><box size="0.076556 0.075003 0.064428"/></geometry>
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
    <!-- fitted box -->
    <collision>
      <origin xyz="0.000193693 0.000078367 0.085424997" rpy="0 0 0"/>
      <geometry><box size="0.092495 0.092159 0.170852"/></geometry>
    </collision>
  </link>
  <link name="right_shoulder_link">
    <!-- fitted box -->
    <collision>
      <origin xyz="0.000000000 -0.001297241 -0.088375006" rpy="0 0 0"/>
      <geometry><box size="0.092719 0.094711 0.172003"/></geometry>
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
    <!-- fitted cylinder: our loader reads it as the enclosing capsule -->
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
    <!-- fitted box -->
    <collision>
      <origin xyz="-0.000033599 -0.008532450 -0.127969111" rpy="-0.0016840718706129972 -3.0620975086903077 1.5652413217238379"/>
      <geometry><box size="0.092383 0.092396 0.258708"/></geometry>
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
    <!-- fitted box -->
    <collision>
      <origin xyz="0.000056969 -0.089231023 -0.018874265" rpy="-0.0086439584888502626 1.6830578534515577 1.5628555193398821"/>
      <geometry><box size="0.073854 0.092005 0.272168"/></geometry>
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
    <!-- fitted box -->
    <collision>
      <origin xyz="0.000000808 -0.009023240 -0.071751842" rpy="0 0 0"/>
      <geometry><box size="0.070001 0.088049 0.138506"/></geometry>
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
    <!-- fitted box -->
    <collision>
      <origin xyz="-0.000088375 -0.047713808 -0.016904582" rpy="-0.034716111039950259 1.9044939676356245 1.5394443744661406"/>
      <geometry><box size="0.080415 0.070405 0.167059"/></geometry>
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
    <!-- fitted box -->
    <collision>
      <origin xyz="-0.000045355 0.000000000 -0.032212499" rpy="0 0 0"/>
      <geometry><box size="0.076556 0.075003 0.064428"/></geometry>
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
