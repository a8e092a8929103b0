<?xml version="1.0"?>
<robot name="box_block">
  <link name="box_block">
    <visual>
      <geometry><box size="0.09 0.06 0.05"/></geometry>
      <material name="box_block_colour"><color rgba="0.20 0.45 0.80 1"/></material>
    </visual>
  </link>
</robot>
