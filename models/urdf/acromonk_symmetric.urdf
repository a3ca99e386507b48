<?xml version="1.0" encoding="utf-8"?>
<!--
  AcroMonk, the paper's symmetric schematic (Fig. 4): l = 0.31 m, lc = 0.16 m,
  m = 0.63 kg for each arm, the COM lc from the arm's bar-side end (hook_1 for
  arm 1, hook_2 for arm 2, so 0.15 m from the elbow). For teaching and
  comparison: the authors planned on the measured robot (acromonk.urdf), and
  their BF plan does not fit this model.

  Inertia about the COM: the authors' lumped arm 2 from their MJCF,
  diaginertia 0.00412099 0.00373661 0.000438013 kg m^2 with quat
  (0.695157 0.718837 -0.00537 -0.00015), a 92 degree turn about x. So the first
  principal axis is x, the rotation axis: ixx = 0.00412099 is the one that
  matters for the planar dynamics; the smallest (0.000438013) lies along the
  arm (local y), the remaining 0.00373661 along local z.

  Same frames and conventions as acromonk.urdf (x rotation axis, y forward,
  z up; frames hook_1, hook_2 at the grooves, imu on link_2). Offsets are dropped:
  the IMU keeps only its distance along the arm (0.15306 m from the elbow).
  Damping as in acromonk.urdf (the authors' identified values).
-->
<robot name="acromonk_symmetric">
  <link name="bar"/>

  <joint name="shoulder" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <parent link="bar"/>
    <child link="hook_1"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.1415926" upper="3.1415926" effort="0" velocity="40"/>
    <dynamics damping="0.044" friction="0"/>
  </joint>

  <link name="hook_1">
    <!-- m = 0.63 kg, lc = 0.16 m from hook_1 (paper Fig. 4) -->
    <inertial>
      <origin xyz="0 0.16 0" rpy="0 0 0"/>
      <mass value="0.63"/>
      <inertia ixx="0.00412099" ixy="0" ixz="0" iyy="0.000438013" iyz="0" izz="0.00373661"/>
    </inertial>
  </link>

  <joint name="elbow" type="revolute">
    <!-- l = 0.31 m (paper Fig. 4) -->
    <origin xyz="0 0.31 0" rpy="0 0 0"/>
    <parent link="hook_1"/>
    <child link="link_2"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.1415926" upper="3.1415926" effort="16" velocity="40"/>
    <dynamics damping="0.06" friction="0"/>
  </joint>

  <link name="link_2">
    <!-- m = 0.63 kg, lc = 0.16 m from hook_2, i.e. 0.31 - 0.16 = 0.15 m from the elbow -->
    <inertial>
      <origin xyz="0 0.15 0" rpy="0 0 0"/>
      <mass value="0.63"/>
      <inertia ixx="0.00412099" ixy="0" ixz="0" iyy="0.000438013" iyz="0" izz="0.00373661"/>
    </inertial>
  </link>

  <joint name="hook_2_mount" type="fixed">
    <origin xyz="0 0.31 0" rpy="0 0 0"/>
    <parent link="link_2"/>
    <child link="hook_2"/>
  </joint>
  <link name="hook_2"/>

  <joint name="imu_mount" type="fixed">
    <origin xyz="0 0.15306 0" rpy="0 1.5707963267948966 0"/>
    <parent link="link_2"/>
    <child link="imu"/>
  </joint>
  <link name="imu"/>
</robot>
