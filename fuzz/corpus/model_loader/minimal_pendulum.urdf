<?xml version="1.0"?>
<robot name="p" xmlns:flapbody="https://flapbody.github.io/urdf-extension/1">
  <link name="world"/>
  <joint name="j" type="revolute">
    <parent link="world"/><child link="b"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="0" velocity="1"/>
  </joint>
  <link name="b"><inertial><origin xyz="0 0 -1"/><mass value="1"/>
    <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <flapbody:environment gravity="9.81" air_density="1.225"/>
</robot>
