<?xml version="1.0"?>
<!-- A wingless forced system (Kapitza's pendulum on a slider): a cart of 0.7 kg on a vertical
     prismatic joint carries a pendulum (0.3 kg, centre of mass 0.4 m below the pivot, I_yy
     0.005 kg m^2 about it) on a pin about y; the input is a vertical force
     tau(t) = tau_0 + U cos(omega t) on the slider at 5 Hz, the bias tau_0 = 9.81 N carrying the
     weight (1 kg). No wings, no aerodynamics. theta = 0 hangs down; at theta = pi (upright) a
     large enough U stabilizes the pendulum by averaging (Kapitza; with a heavy slider the
     threshold is U^2 > 2 g I_o (m_c + m)^2 omega^2 / (m l), about 93 N here; U = 150 N). -->
<robot name="kapitza_slider_pendulum" xmlns:flapbody="https://flapbody.github.io/urdf-extension/1">
  <link name="world"/>
  <joint name="lift" type="prismatic">
    <parent link="world"/>
    <child link="cart"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-10" upper="10" effort="0" velocity="100"/>
  </joint>
  <link name="cart">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="swing" type="continuous">
    <parent link="cart"/>
    <child link="arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0 0 -0.4" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <flapbody:stroke frequency="5" actuated="lift" amplitude="150" bias="9.81"/>
</robot>
