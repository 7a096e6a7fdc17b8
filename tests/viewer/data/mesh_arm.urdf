<?xml version="1.0"?>
<!-- A two-link robot whose second link's collision is a mesh (the mobile
     manipulator's wheel): the viewer draws the mesh under its fitted
     primitive, or, past --max-mesh-triangles, the primitive alone with a
     note (tests/viewer/browser_test.mjs). -->
<robot name="mesh_arm">
  <link name="base">
    <collision>
      <origin xyz="0 0 0.05"/>
      <geometry><box size="0.3 0.3 0.1"/></geometry>
    </collision>
  </link>
  <link name="upper">
    <collision>
      <origin xyz="0 0 0.3"/>
      <geometry><cylinder radius="0.04" length="0.4"/></geometry>
    </collision>
  </link>
  <link name="wheel">
    <collision name="wheel_mesh">
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><mesh filename="../../../robots/meshes/wheel.stl"/></geometry>
    </collision>
  </link>
  <joint name="lift" type="revolute">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="1"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="upper"/>
    <child link="wheel"/>
    <origin xyz="0 0 0.6"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
