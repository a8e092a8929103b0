<?xml version="1.0"?>
<robot name="ball">
  <link name="ball">
    <visual>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="ball_colour"><color rgba="0.30 0.70 0.30 1"/></material>
    </visual>
  </link>
</robot>
