<?xml version="1.0"?>
<robot name="box_small">
  <link name="box_small">
    <visual>
      <geometry><box size="0.04 0.04 0.04"/></geometry>
      <material name="box_small_colour"><color rgba="0.85 0.75 0.20 1"/></material>
    </visual>
  </link>
</robot>
