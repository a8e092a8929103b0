<?xml version="1.0"?>
<!-- A tiny parallel gripper for mcpl's model tests. Meshes are named through package:// and come
     in four formats: palm.stl (ASCII STL), finger.obj, sensor.ply, lens.dae. -->
<robot name="mcpl_test_gripper">
  <material name="dark"><color rgba="0.2 0.2 0.2 1.0"/></material>

  <link name="palm">
    <visual>
      <origin xyz="-0.04 -0.02 -0.01"/>
      <geometry><mesh filename="package://mcpl_test_gripper/meshes/palm.stl" scale="0.08 0.04 0.02"/></geometry>
      <material name="dark"/>
    </visual>
  </link>

  <link name="left_finger">
    <visual>
      <origin xyz="-0.005 -0.01 0"/>
      <geometry><mesh filename="package://mcpl_test_gripper/meshes/finger.obj" scale="0.01 0.02 0.05"/></geometry>
    </visual>
  </link>
  <joint name="left_slide" type="prismatic">
    <parent link="palm"/>
    <child link="left_finger"/>
    <origin xyz="0 0.03 0.01"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.1"/>
  </joint>

  <link name="right_finger">
    <visual>
      <origin xyz="-0.005 -0.01 0"/>
      <geometry><mesh filename="package://mcpl_test_gripper/meshes/finger.obj" scale="0.01 0.02 0.05"/></geometry>
    </visual>
  </link>
  <joint name="right_slide" type="prismatic">
    <parent link="palm"/>
    <child link="right_finger"/>
    <origin xyz="0 -0.03 0.01"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.1"/>
    <mimic joint="left_slide" multiplier="1" offset="0"/>
  </joint>

  <!-- A mesh-less bracket between the palm and the sensor: the edge palm-sensor is the chain. -->
  <link name="bracket"/>
  <joint name="sensor_bracket" type="fixed">
    <parent link="palm"/>
    <child link="bracket"/>
    <origin xyz="-0.04 0 0"/>
  </joint>
  <link name="sensor">
    <visual>
      <geometry><mesh filename="package://mcpl_test_gripper/meshes/sensor.ply" scale="0.01 0.01 0.01"/></geometry>
    </visual>
    <visual>
      <geometry><mesh filename="package://mcpl_test_gripper/meshes/lens.dae"/></geometry>
    </visual>
  </link>
  <joint name="sensor_mount" type="fixed">
    <parent link="bracket"/>
    <child link="sensor"/>
    <origin xyz="0 0 0.02" rpy="0 -1.5707963267948966 0"/>
  </joint>
</robot>
