<?xml version="1.0"?>
<robot name="can">
  <link name="can">
    <visual>
      <geometry><cylinder radius="0.033" length="0.115"/></geometry>
      <material name="can_colour"><color rgba="0.75 0.15 0.15 1"/></material>
    </visual>
  </link>
</robot>
