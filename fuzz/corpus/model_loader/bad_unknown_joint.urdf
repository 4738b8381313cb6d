<?xml version="1.0"?>
<robot name="hawkmoth" xmlns:flapbody="https://flapbody.github.io/urdf-extension/1">
  <link name="world"/>
  <joint name="heave" type="prismatic">
    <parent link="world"/>
    <child link="heave_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1000" upper="1000" effort="0" velocity="1000"/>
  </joint>
  <link name="heave_link"/>
  <joint name="body_pitch" type="continuous">
    <parent link="heave_link"/>
    <child link="body"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="body">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0016479999999999999"/>
      <inertia ixx="1.6000000000000001e-08" ixy="0" ixz="0" iyy="2.0800000000000001e-07" iyz="0" izz="2.0800000000000001e-07"/>
    </inertial>
  </link>
  <joint name="flap_left" type="continuous">
    <parent link="body"/>
    <child link="stroke_left"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
  </joint>
  <link name="stroke_left"/>
  <joint name="wing_pitch_left" type="continuous">
    <parent link="stroke_left"/>
    <child link="wing_left"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="wing_left">
    <inertial>
      <origin xyz="-0.0047937232617779272 0.022836000000000013 0" rpy="0 0 0"/>
      <mass value="9.3936000000000003e-05"/>
      <inertia ixx="2.0754535488443981e-08" ixy="-1.3967100744860982e-09" ixz="0" iyy="3.1518755449251439e-09" iyz="0" izz="2.3906411033369125e-08"/>
    </inertial>
  </link>
  <joint name="flap_right" type="continuous">
    <parent link="body"/>
    <child link="stroke_right"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="stroke_right"/>
  <joint name="wing_pitch_right" type="continuous">
    <parent link="stroke_right"/>
    <child link="wing_right"/>
    <origin xyz="0 0 0" rpy="3.1415926535897931 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wing_right">
    <inertial>
      <origin xyz="-0.0047937232617779272 0.022836000000000013 0" rpy="0 0 0"/>
      <mass value="9.3936000000000003e-05"/>
      <inertia ixx="2.0754535488443981e-08" ixy="-1.3967100744860982e-09" ixz="0" iyy="3.1518755449251439e-09" iyz="0" izz="2.3906411033369125e-08"/>
    </inertial>
  </link>
  <flapbody:environment gravity="9.8100000000000005" air_density="1.2250000000000001"/>
  <flapbody:stroke frequency="26.300000000000001" alpha_m_deg="30" actuated="flap_left flap_right"/>
  <flapbody:wing name="left" link="wing_left" flap_joint="flap_left" pitch_joint="nowhere" length="0.051900000000000002" area="0.00094780000000000005" r1_hat="0.44" r2_hat="0.52500000000000002" pitch_axis="0.25"/>
  <flapbody:wing name="right" link="wing_right" flap_joint="flap_right" pitch_joint="wing_pitch_right" length="0.051900000000000002" area="0.00094780000000000005" r1_hat="0.44" r2_hat="0.52500000000000002" pitch_axis="0.25"/>
</robot>
