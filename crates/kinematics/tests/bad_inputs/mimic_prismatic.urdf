<?xml version="1.0"?>
<!-- A prismatic joint that mimics the revolute joint before it (as gripper fingers do). -->
<robot name="m">
  <link name="base"/><link name="l1"/><link name="l2"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="finger" type="prismatic"><parent link="l1"/><child link="l2"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/><mimic joint="j1" multiplier="0.5"/></joint>
</robot>
