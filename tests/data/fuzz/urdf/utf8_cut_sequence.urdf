<robot name="a">
  <link name="bÃ"/>
</robot>
