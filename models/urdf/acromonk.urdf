<?xml version="1.0" encoding="utf-8"?>
<!--
  AcroMonk, as its authors measured it.

  Source of every number: the authors' SolidWorks export
  (upstream models/acromonk.urdf, BSD-3-Clause, github.com/dfki-ric-underactuated-lab/acromonk)
  and the MJCF beside it (upstream models/acromonk_mujoco.xml) for damping.
  Changes against that file, and why:
    * The world-fixed Base and stick links are dropped: bars belong to the ladder
      (acromonk_bt/ladder.py), not to the robot. The root link `bar` is the support bar.
    * Joints renamed: virtul_joint_hook_1 -> shoulder (hook on the support bar),
      joint_1 -> elbow (the qdd100). Link names hook_1, link_2, hook_2 are kept;
      IMU -> imu.
    * The shoulder rotation uses rpy = -pi/2 exactly (authors: -1.5708), so that
      q1 = 0 is the downward vertical; their zero is 3.67e-6 rad away.
    * The small out-of-plane (x) and out-of-line (z) offsets are KEPT: with them
      M(q) and g(q) agree with the authors' file to 1e-9 (tests/test_model.py),
      and the authors' Drake plans were computed on them.
    * Limits: effort 16 Nm (qdd100 peak), velocity 40 rad/s (qdd100 maximum
      speed, paper Sec. II-B; the authors' file says 43).
    * Damping from the authors' MJCF / SHGO identification (paper Sec. IV-C):
      0.044 N m s/rad hook on bar, 0.06 N m s/rad elbow. RobotModel ignores it
      unless asked.

  Frames: x is the rotation axis (towards the viewer), y points forward along the
  ladder, z up. `hook_1` and `hook_2` are at the hook grooves (where the bar
  centre rests), `imu` is the pi3hat IMU on link_2.

  Arms, lumped (printed by `acromonk model info`):
    arm 1 = hook_1 (carries the motor): 1.0419 kg, COM 0.2344 m from its hook.
    arm 2 = link_2 + hook_2 + imu: 0.631065 kg, COM 0.125 m from the elbow
    (the authors' MJCF lumps it the same: mass 0.631065, diaginertia
    0.00412099 0.00373661 0.000438013).
-->
<robot name="acromonk">
  <!-- The support bar: the fixed pivot the pinned model hangs from. -->
  <link name="bar"/>

  <joint name="shoulder" type="revolute">
    <!-- hook_1's groove sits on the bar centre; rpy turns the arm's local +y downwards -->
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <parent link="bar"/>
    <child link="hook_1"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.1415926" upper="3.1415926" effort="0" velocity="40"/>
    <!-- hook-on-bar rotational loss, authors' MJCF damping="0.044" -->
    <dynamics damping="0.044" friction="0"/>
  </joint>

  <link name="hook_1">
    <!-- authors' URDF link hook_1 (arm with motor housing, electronics, hook) -->
    <inertial>
      <origin xyz="-0.0074828 0.23347 -0.020697" rpy="0 0 0"/>
      <mass value="1.0419"/>
      <inertia ixx="0.0017085" ixy="-1.1165E-05" ixz="-5.9438E-12"
               iyy="0.00071761" iyz="-4.3578E-06" izz="0.0011807"/>
    </inertial>
  </link>

  <joint name="elbow" type="revolute">
    <!-- authors' URDF joint_1: the qdd100 axis, 0.31401 m along the arm, 2 cm off line -->
    <origin xyz="0.0221 0.31401 -0.02" rpy="0 0 0"/>
    <parent link="hook_1"/>
    <child link="link_2"/>
    <axis xyz="1 0 0"/>
    <!-- qdd100: 16 Nm peak torque, 40 rad/s maximum speed (paper Sec. II-B) -->
    <limit lower="-3.1415926" upper="3.1415926" effort="16" velocity="40"/>
    <!-- motor loss, authors' MJCF damping="0.06" -->
    <dynamics damping="0.06" friction="0"/>
  </joint>

  <link name="link_2">
    <!-- authors' URDF link link_2 -->
    <inertial>
      <origin xyz="0.00039594 0.091773 3.1856E-05" rpy="0 0 0"/>
      <mass value="0.49759"/>
      <inertia ixx="0.00099182" ixy="-2.7785E-06" ixz="-1.7253E-10"
               iyy="0.0003858" iyz="-2.3071E-08" izz="0.00063822"/>
    </inertial>
  </link>

  <joint name="hook_2_mount" type="fixed">
    <!-- authors' URDF virtual_joint_hook_2 -->
    <origin xyz="-0.0221 0.31401 -0.02" rpy="0 0 0"/>
    <parent link="link_2"/>
    <child link="hook_2"/>
  </joint>

  <link name="hook_2">
    <!-- authors' URDF link hook_2 -->
    <inertial>
      <origin xyz="0.0236 -0.035143 0.027199" rpy="0 0 0"/>
      <mass value="0.1009"/>
      <inertia ixx="0.00014182" ixy="-1.0624E-11" ixz="5.6845E-12"
               iyy="3.885E-05" iyz="-4.3578E-06" izz="0.00011814"/>
    </inertial>
  </link>

  <joint name="imu_mount" type="fixed">
    <!-- authors' URDF joint IMU (pi3hat on link_2) -->
    <origin xyz="0.00959 0.15306 0.0015645" rpy="0 1.5707963267948966 0"/>
    <parent link="link_2"/>
    <child link="imu"/>
  </joint>

  <link name="imu">
    <!-- authors' URDF link IMU -->
    <inertial>
      <origin xyz="0.0071635 -0.0014434 0.00087298" rpy="0 0 0"/>
      <mass value="0.032575"/>
      <inertia ixx="1.2236E-05" ixy="-3.9023E-07" ixz="-5.1339E-07"
               iyy="8.4139E-06" iyz="3.5873E-07" izz="2.0142E-05"/>
    </inertial>
  </link>
</robot>
