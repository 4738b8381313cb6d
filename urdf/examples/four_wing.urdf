<?xml version="1.0"?>
<!-- A dragonfly-like four-wing flyer on the heave/pitch body of the shipped models: a fore pair (R = 45 mm, S = 3.8 cm^2, 4 mg each) and a broader hind pair (R = 44 mm, S = 5.0 cm^2, 5 mg each), all four flap joints driven by one stroke (one U per actuated joint, 36 Hz). Every hinge is at the body's centre of mass, as the generator's models assume (docs/MORPHOLOGY.md): with the pairs' hinges apart along the body (as in a real dragonfly, about 8 mm) their lifts have a pitch moment that the trim balances with the bias and the mean flap angles (as for urdf/examples/hawkmoth_hinge_ahead.urdf), which the exact method takes minutes to solve for 12 states. Sizes are assumptions of the order of an Aeshna dragonfly's, not measurements; the wing inertials are the generator's thin Beta plates (plugin/urdf_writer.h); m_v = 0.75 g. -->
<robot name="four_wing" xmlns:flapbody="https://flapbody.github.io/urdf-extension/1">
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
      <mass value="0.00073200000000000001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="2.4999999999999999e-07" iyz="0" izz="2.4999999999999999e-07"/>
    </inertial>
  </link>
  <joint name="flap_fore_left" type="continuous">
    <parent link="body"/>
    <child link="stroke_fore_left"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
  </joint>
  <link name="stroke_fore_left"/>
  <joint name="wing_pitch_fore_left" type="continuous">
    <parent link="stroke_fore_left"/>
    <child link="wing_fore_left"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="wing_fore_left">
    <inertial>
      <origin xyz="-0.0022842224919084166 0.02205 0" rpy="0 0 0"/>
      <mass value="3.9999999999999998e-06"/>
      <inertia ixx="5.0544000000000069e-10" ixy="-2.0508702661163657e-12" ixz="0" iyy="2.9838892857313643e-11" iyz="0" izz="5.3527889285731433e-10"/>
    </inertial>
  </link>
  <joint name="flap_fore_right" type="continuous">
    <parent link="body"/>
    <child link="stroke_fore_right"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="stroke_fore_right"/>
  <joint name="wing_pitch_fore_right" type="continuous">
    <parent link="stroke_fore_right"/>
    <child link="wing_fore_right"/>
    <origin xyz="0 0 0" rpy="3.1415926535897931 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wing_fore_right">
    <inertial>
      <origin xyz="-0.0022842224919084166 0.02205 0" rpy="0 0 0"/>
      <mass value="3.9999999999999998e-06"/>
      <inertia ixx="5.0544000000000069e-10" ixy="-2.0508702661163657e-12" ixz="0" iyy="2.9838892857313643e-11" iyz="0" izz="5.3527889285731433e-10"/>
    </inertial>
  </link>
  <joint name="flap_hind_left" type="continuous">
    <parent link="body"/>
    <child link="stroke_hind_left"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
  </joint>
  <link name="stroke_hind_left"/>
  <joint name="wing_pitch_hind_left" type="continuous">
    <parent link="stroke_hind_left"/>
    <child link="wing_hind_left"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="wing_hind_left">
    <inertial>
      <origin xyz="-0.0031743881575540581 0.020239999999999998 0" rpy="0 0 0"/>
      <mass value="5.0000000000000004e-06"/>
      <inertia ixx="5.6918400000000034e-10" ixy="-1.2557763059975287e-11" ixz="0" iyy="7.3238252431771422e-11" iyz="0" izz="6.4242225243177176e-10"/>
    </inertial>
  </link>
  <joint name="flap_hind_right" type="continuous">
    <parent link="body"/>
    <child link="stroke_hind_right"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="stroke_hind_right"/>
  <joint name="wing_pitch_hind_right" type="continuous">
    <parent link="stroke_hind_right"/>
    <child link="wing_hind_right"/>
    <origin xyz="0 0 0" rpy="3.1415926535897931 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wing_hind_right">
    <inertial>
      <origin xyz="-0.0031743881575540581 0.020239999999999998 0" rpy="0 0 0"/>
      <mass value="5.0000000000000004e-06"/>
      <inertia ixx="5.6918400000000034e-10" ixy="-1.2557763059975287e-11" ixz="0" iyy="7.3238252431771422e-11" iyz="0" izz="6.4242225243177176e-10"/>
    </inertial>
  </link>
  <flapbody:environment gravity="9.8100000000000005" air_density="1.2250000000000001"/>
  <flapbody:stroke frequency="36" alpha_m_deg="30" actuated="flap_fore_left flap_fore_right flap_hind_left flap_hind_right"/>
  <flapbody:wing name="fore_left" link="wing_fore_left" flap_joint="flap_fore_left" pitch_joint="wing_pitch_fore_left" length="0.044999999999999998" area="0.00038000000000000002" r1_hat="0.48999999999999999" r2_hat="0.55000000000000004" pitch_axis="0.25"/>
  <flapbody:wing name="fore_right" link="wing_fore_right" flap_joint="flap_fore_right" pitch_joint="wing_pitch_fore_right" length="0.044999999999999998" area="0.00038000000000000002" r1_hat="0.48999999999999999" r2_hat="0.55000000000000004" pitch_axis="0.25"/>
  <flapbody:wing name="hind_left" link="wing_hind_left" flap_joint="flap_hind_left" pitch_joint="wing_pitch_hind_left" length="0.043999999999999997" area="0.00050000000000000001" r1_hat="0.46000000000000002" r2_hat="0.52000000000000002" pitch_axis="0.25"/>
  <flapbody:wing name="hind_right" link="wing_hind_right" flap_joint="flap_hind_right" pitch_joint="wing_pitch_hind_right" length="0.043999999999999997" area="0.00050000000000000001" r1_hat="0.46000000000000002" r2_hat="0.52000000000000002" pitch_axis="0.25"/>
</robot>
