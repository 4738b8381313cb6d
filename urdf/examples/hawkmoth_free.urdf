<?xml version="1.0"?>
<!-- Free-flying hawkmoth: the inertias, wings and hinge of urdf/hawkmoth.urdf on a floating base (six body degrees of freedom: X-Y-Z Euler angles, then translation), with its own link and joint names and the right wing first in the file. 16 states. -->
<robot name="hawkmoth_free" xmlns:flapbody="https://flapbody.github.io/urdf-extension/1">
  <link name="world"/>
  <joint name="base" type="floating">
    <parent link="world"/>
    <child link="thorax"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="thorax">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0016479999999999999"/>
      <inertia ixx="1.6000000000000001e-08" ixy="0" ixz="0" iyy="2.0800000000000001e-07" iyz="0" izz="2.0800000000000001e-07"/>
    </inertial>
  </link>
  <joint name="hinge_R" type="continuous">
    <parent link="thorax"/>
    <child link="stroke_R"/>
    <origin xyz="0.0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="stroke_R"/>
  <joint name="feather_R" type="continuous">
    <parent link="stroke_R"/>
    <child link="forewing_R"/>
    <origin xyz="0 0 0" rpy="3.1415926535897931 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="forewing_R">
    <inertial>
      <origin xyz="-0.0047937232617779272 0.022836000000000013 0" rpy="0 0 0"/>
      <mass value="9.3936000000000003e-05"/>
      <inertia ixx="2.0754535488443981e-08" ixy="-1.3967100744860982e-09" ixz="0" iyy="3.1518755449251439e-09" iyz="0" izz="2.3906411033369125e-08"/>
    </inertial>
  </link>
  <joint name="hinge_L" type="continuous">
    <parent link="thorax"/>
    <child link="stroke_L"/>
    <origin xyz="0.0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
  </joint>
  <link name="stroke_L"/>
  <joint name="feather_L" type="continuous">
    <parent link="stroke_L"/>
    <child link="forewing_L"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="forewing_L">
    <inertial>
      <origin xyz="-0.0047937232617779272 0.022836000000000013 0" rpy="0 0 0"/>
      <mass value="9.3936000000000003e-05"/>
      <inertia ixx="2.0754535488443981e-08" ixy="-1.3967100744860982e-09" ixz="0" iyy="3.1518755449251439e-09" iyz="0" izz="2.3906411033369125e-08"/>
    </inertial>
  </link>
  <flapbody:environment gravity="9.8100000000000005" air_density="1.2250000000000001"/>
  <flapbody:stroke frequency="26.300000000000001" alpha_m_deg="30" actuated="hinge_R hinge_L"/>
  <flapbody:wing name="R" link="forewing_R" flap_joint="hinge_R" pitch_joint="feather_R" length="0.051900000000000002" area="0.00094780000000000005" r1_hat="0.44" r2_hat="0.52500000000000002" pitch_axis="0.25"/>
  <flapbody:wing name="L" link="forewing_L" flap_joint="hinge_L" pitch_joint="feather_L" length="0.051900000000000002" area="0.00094780000000000005" r1_hat="0.44" r2_hat="0.52500000000000002" pitch_axis="0.25"/>
</robot>
