<robot name="a">
  <link name="b"/>
</robot>
Ú