<?xml version="1.0"?>
<package format="2">
  <name>drake_walk_models</name>
  <version>0.1.0</version>
  <description>Robot descriptions for drake-walk: an adult-size humanoid matching the robot of Choi, Kim and You (67.68 kg, CoM 0.687 m).</description>
  <maintainer email="drake-walk@example.invalid">drake-walk developers</maintainer>
  <license>BSD-3-Clause</license>
</package>
