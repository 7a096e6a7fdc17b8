<?xml version="1.0"?>
<robot name="meshbot">
  <link name="base">
    <collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><box size="0.2 0.2 0.2"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
  <link name="l1">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="ply_bad_keyword.ply" scale="1 1 1"/></geometry></collision>
  </link>
  <joint name="j2" type="revolute">
    <origin xyz="0 0 0.5" rpy="0 0 0"/><parent link="l1"/><child link="l2"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
  <link name="l2">
    <collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
</robot>
