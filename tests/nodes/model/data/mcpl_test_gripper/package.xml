<?xml version="1.0"?>
<package format="3">
  <name>mcpl_test_gripper</name>
  <version>0.1.0</version>
  <description>A tiny parallel gripper for mcpl's model tests: package:// meshes in four formats.</description>
  <maintainer email="mcpl@example.org">mcpl</maintainer>
  <license>MIT</license>
</package>
