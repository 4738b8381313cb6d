<?xml version="1.0"?>
<!-- flapbody model 'hawkmoth', generated from its morphology by flapbody (plugin/urdf_writer.cpp). -->
<!-- Do not edit by hand: edit the morphology JSON and regenerate. -->
<robot name="hawkmoth" xmlns:flapbody="https://flapbody.github.io/urdf-extension/1">
  <!-- source (model): Hassan, A. M. and Taha, H. E., Multi-Body Formulation of Flapping Wing Dynamics, Part II: Trim and Stability Analysis, Appendix A: Hawkmoth Morphological Parameters (after Sun, Wang and Xiong 2007 and Ellington 1984) -->
  <!-- Derived figures (docs/theory/MODEL.md §4; SI units; "both" = both wings): -->
  <!-- Beta chord: lambda = 0.88174337092349886, gamma = 1.1222188357208167, beta = B(lambda, gamma) = 1.0200634029017666, c_bar = S/R = 0.018262042389210021 m, AR = R^2/S = 2.8419603291833724 -->
  <!-- chord moments I_kl = 2 int_0^R r^k c^l dr (both): I_11 = 4.3287921600000023e-05 m^3, I_21 = 1.4073432113475008e-06 m^4, I_31 = 5.2569362889912702e-08 m^5, I_02 = 3.6347927260104958e-05 m^3, I_12 = 7.173005235462382e-07 m^4, I_03 = 7.3484138743393512e-07 m^4 -->
  <!-- wing mass m_w = 9.3936000000000003e-05 kg (each), m' = m_w/S = 0.099109516775691076 kg/m^2, r_cg = I_11/(2S) = R r1_hat = 0.022836000000000013 m -->
  <!-- I_x = m' I_21 = 1.3948110561420007e-07 kg m^2 (both, about the root chord lines); I_y = m' (x0^3 + (1-x0)^3)/3 I_03 = 1.0621008827239374e-08 kg m^2 (both, exact plate about the pitch axes; the paper's lumped m' d_hat^2 I_03 with d_hat = 1/2 - x0 gives 4.5518609259597313e-09) -->
  <!-- I_z = I_x + I_y = 1.5010211444143945e-07 kg m^2, I_F = I_x sin^2(alpha_m) + I_z cos^2(alpha_m) = 1.4744686223462959e-07 kg m^2 (both) -->
  <!-- C_La = 3.2613773270782911 /rad (extended lifting line), m_v = m_b + 2 m_w = 0.0018358719999999999 kg, k_L = rho C_La I_21 sin(alpha_m) cos(alpha_m) / (2 m_v) = 0.00066307919429080199 /rad^2 -->
  <!-- weight support: flapping-rate amplitude sqrt(2 g / k_L) = 172.01519059445158 rad/s, i.e. a flapping amplitude of 59.642222220315382 deg at 26.300000000000001 Hz (measured amplitude_deg: 60.5) -->

  <!-- Body DOFs "heave_pitch": world -prismatic z-> heave_link -revolute (pitch, positive nose up)-> body -->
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
    <!-- body: mass m_b and principal inertias about its centre of mass (frame origin) -->
    <!-- source body.inertia_kg_m2.ixx: assumption (not in the paper): prolate spheroid of revolution about x_B with length/diameter 5 and the paper's I_yb (semi-axes 24.6 mm and 4.9 mm), ixx = 2 b^2/(a^2 + b^2) iyy = iyy/13; roll does not enter the heave/pitch model -->
    <!-- source body.inertia_kg_m2.iyy: I_yb = 2080 mg cm^2, App. A -->
    <!-- source body.inertia_kg_m2.izz: assumption (not in the paper): same spheroid, izz = iyy; yaw does not enter the heave/pitch model -->
    <!-- source body.mass_kg: m_b = 1.648 g, App. A -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0016479999999999999"/>
      <inertia ixx="1.6000000000000001e-08" ixy="0" ixz="0" iyy="2.0800000000000001e-07" iyz="0" izz="2.0800000000000001e-07"/>
    </inertial>
  </link>

  <!-- left wing: flap_left about the body z axis through the hinge (positive phi sweeps the wing forward), wing_pitch_left about the span (positive eta raises the leading edge) -->
  <!-- source hinge.position_m: x_h = 0: wing hinges at the body centre of mass, as in the paper's 3-DOF model; lateral and vertical hinge offsets neglected -->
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
    <!-- exact thin plate of uniform areal density m' over the Beta planform, in the wing frame W (origin on the pitch axis at the root, y_W span, x_W toward the leading edge); inertia about the centre of mass -->
    <!-- source wing.area_m2: S = 947.8 mm^2 (one wing), App. A; the paper's c_bar = 18.3 mm is replaced by S/R = 18.262 mm so that the planform has area S exactly -->
    <!-- source wing.length_m: R = 51.9 mm, Hassan & Taha Part II, App. A -->
    <!-- source wing.mass_fraction: one wing = 5.7 % of the body mass, Wu, Zhang and Sun 2009 (J. Exp. Biol. 212, 3313-3329), as used in App. A; uniform areal density -->
    <!-- source wing.pitch_axis: assumption: pitch axis at the quarter chord (docs/theory/MODEL.md §4.3 default); the paper does not state its hinge line -->
    <!-- source wing.r1_hat: App. A (Ellington 1984 method of moments) -->
    <!-- source wing.r2_hat: App. A (Ellington 1984 method of moments) -->
    <inertial>
      <origin xyz="-0.0047937232617779272 0.022836000000000013 0" rpy="0 0 0"/>
      <mass value="9.3936000000000003e-05"/>
      <inertia ixx="2.0754535488443981e-08" ixy="-1.3967100744860982e-09" ixz="0" iyy="3.1518755449251439e-09" iyz="0" izz="2.3906411033369125e-08"/>
    </inertial>
  </link>

  <!-- right wing: flap_right about the body z axis through the hinge (positive phi sweeps the wing forward), wing_pitch_right about the span (positive eta raises the leading edge) -->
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
    <!-- exact thin plate of uniform areal density m' over the Beta planform, in the wing frame W (origin on the pitch axis at the root, y_W span, x_W toward the leading edge); inertia about the centre of mass -->
    <inertial>
      <origin xyz="-0.0047937232617779272 0.022836000000000013 0" rpy="0 0 0"/>
      <mass value="9.3936000000000003e-05"/>
      <inertia ixx="2.0754535488443981e-08" ixy="-1.3967100744860982e-09" ixz="0" iyy="3.1518755449251439e-09" iyz="0" izz="2.3906411033369125e-08"/>
    </inertial>
  </link>

  <!-- source environment: docs/theory/MODEL.md §2.1 defaults: g = 9.81 m/s^2, sea-level air density 1.225 kg/m^3 -->
  <flapbody:environment gravity="9.8100000000000005" air_density="1.2250000000000001"/>
  <!-- source stroke.alpha_m_deg: alpha_m = 30 deg, App. A -->
  <!-- source stroke.amplitude_deg: measured flapping amplitude Phi = 60.5 deg, App. A (informative: the trim torque sets the simulated amplitude) -->
  <!-- source stroke.frequency_hz: f = 26.3 Hz, App. A -->
  <flapbody:stroke frequency="26.300000000000001" alpha_m_deg="30" actuated="flap_left flap_right"/>
  <!-- source aero: C_La not given: extended lifting line C_La = pi AR / (1 + sqrt((pi AR / (2 pi))^2 + 1)) (docs/theory/MODEL.md §5.4, Taha et al.) -->
  <flapbody:wing name="left" link="wing_left" flap_joint="flap_left" pitch_joint="wing_pitch_left" length="0.051900000000000002" area="nan" r1_hat="0.44" r2_hat="0.52500000000000002" pitch_axis="0.25"/>
  <flapbody:wing name="right" link="wing_right" flap_joint="flap_right" pitch_joint="wing_pitch_right" length="0.051900000000000002" area="0.00094780000000000005" r1_hat="0.44" r2_hat="0.52500000000000002" pitch_axis="0.25"/>
</robot>
