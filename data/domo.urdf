<?xml version="1.0"?>
<!-- Domo, the upper-torso humanoid of Edsinger 2007 (thesis ch. 4, Fig. 4-1): 29 actuated joints
     (2 arms x 6, 2 hands x 4, head 9; names and order as include/domo/body/joints.hpp) and passive
     finger joints as <mimic>. Frames: {W} = torso base, x forward, y left, z up, gravity -z. Every
     link frame is parallel to {W} at the zero posture (arms hanging, palms toward the body).
     Dimensions, masses, limits and conventions: docs/body-model.md. -->
<robot name="domo">
  <mujoco><compiler discardvisual="false" fusestatic="false"/></mujoco>
  <material name="domo_grey"><color rgba="0.6 0.62 0.65 1"/></material>
  <!-- fixed base; its frame is {W}. Mass includes both shoulder actuator packs (ms = 1.8 kg each, Fig. 4-12) -->
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.22" rpy="0 0 0"/>
      <mass value="11.6"/>
      <inertia ixx="2.103e-01" ixy="0" ixz="0" iyy="1.933e-01" iyz="0" izz="9.435e-02"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><box size="0.2 0.24 0.4"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><box size="0.2 0.24 0.4"/></geometry>
    </collision>
  </link>
  <!-- ============================ right arm (thesis §4.3.1, Fig. 4-5) ============================ -->
  <!-- spherical shoulder: pitch, roll and yaw axes meet at the shoulder centre; +pitch raises the arm forward -->
  <joint name="right_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="right_shoulder_pitch_link"/>
    <origin xyz="0 -0.19 0.42" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1" upper="3" velocity="1.5" effort="40"/>
  </joint>
  <!-- differential hub between shoulder pitch and roll (actuators in the torso) -->
  <link name="right_shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.800e-05" ixy="0" ixz="0" iyy="1.800e-05" iyz="0" izz="1.800e-05"/>
    </inertial>
  </link>
  <!-- +roll abducts (arm away from the body) -->
  <joint name="right_shoulder_roll" type="revolute">
    <parent link="right_shoulder_pitch_link"/>
    <child link="right_shoulder_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.35" upper="2.6" velocity="1.5" effort="40"/>
  </joint>
  <link name="right_shoulder_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.800e-05" ixy="0" ixz="0" iyy="1.800e-05" iyz="0" izz="1.800e-05"/>
    </inertial>
  </link>
  <!-- about the upper-arm axis; +yaw rotates the arm inward -->
  <joint name="right_shoulder_yaw" type="revolute">
    <parent link="right_shoulder_roll_link"/>
    <child link="right_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" velocity="2" effort="20"/>
  </joint>
  <!-- bicep: mb = 1.2 kg plus the wrist actuators mw = 1.2 kg lumped with it (Fig. 4-12) -->
  <link name="right_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="2.4"/>
      <inertia ixx="1.180e-02" ixy="0" ixz="0" iyy="1.180e-02" iyz="0" izz="2.430e-03"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.23"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.23"/></geometry>
    </collision>
  </link>
  <!-- l1 below the shoulder centre; +pitch flexes the elbow -->
  <joint name="right_elbow_pitch" type="revolute">
    <parent link="right_upper_arm"/>
    <child link="right_forearm"/>
    <origin xyz="0 0 -0.28" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.5" velocity="2" effort="20"/>
  </joint>
  <!-- forearm tube, wrist drive cables and electronics -->
  <link name="right_forearm">
    <inertial>
      <origin xyz="0 0 -0.135" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="4.808e-04" ixy="0" ixz="0" iyy="4.808e-04" iyz="0" izz="8.000e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.135" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.23"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.135" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.23"/></geometry>
    </collision>
  </link>
  <!-- at the wrist centre, l2 below the elbow, about the forearm axis -->
  <joint name="right_wrist_roll" type="revolute">
    <parent link="right_forearm"/>
    <child link="right_wrist_roll_link"/>
    <origin xyz="0 0 -0.27" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" velocity="3" effort="5"/>
  </joint>
  <link name="right_wrist_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="8.000e-06" ixy="0" ixz="0" iyy="8.000e-06" iyz="0" izz="8.000e-06"/>
    </inertial>
  </link>
  <!-- at the wrist centre; +pitch bends the hand toward the palm -->
  <joint name="right_wrist_pitch" type="revolute">
    <parent link="right_wrist_roll_link"/>
    <child link="right_palm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" velocity="3" effort="5"/>
  </joint>
  <!-- palm (hand mass mh = 0.45 kg = palm + fingers, Fig. 4-12) -->
  <link name="right_palm">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.26"/>
      <inertia ixx="1.582e-04" ixy="0" ixz="0" iyy="2.773e-04" iyz="0" izz="1.582e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.08 0.03 0.08"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.08 0.03 0.08"/></geometry>
    </collision>
  </link>
  <!-- {H} at the wrist centre: z toward the fingers, x out of the palm -->
  <joint name="right_hand_frame" type="fixed">
    <parent link="right_palm"/>
    <child link="right_hand"/>
    <origin xyz="0 0 0" rpy="3.1415926535897931 0 1.5707963267948966"/>
  </joint>
  <!-- hand frame {H} (thesis Fig. 4-1) -->
  <link name="right_hand">
  </link>
  <!-- spread about the palm normal x_H; +spread moves finger 1 toward +y_H -->
  <joint name="right_spread" type="revolute">
    <parent link="right_palm"/>
    <child link="right_finger1_base"/>
    <origin xyz="0.022 0 -0.09" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.2" velocity="2" effort="1"/>
  </joint>
  <link name="right_finger1_base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.000e-07" ixy="0" ixz="0" iyy="2.000e-07" iyz="0" izz="2.000e-07"/>
    </inertial>
  </link>
  <!-- passive: finger 2 spreads symmetrically to finger 1 (spur gears), mimic of right_spread x -1 -->
  <joint name="right_spread_mirror" type="revolute">
    <parent link="right_palm"/>
    <child link="right_finger2_base"/>
    <origin xyz="-0.022 0 -0.09" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.2" upper="0" velocity="2" effort="1"/>
    <mimic joint="right_spread" multiplier="-1" offset="0"/>
  </joint>
  <link name="right_finger2_base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.000e-07" ixy="0" ixz="0" iyy="2.000e-07" iyz="0" izz="2.000e-07"/>
    </inertial>
  </link>
  <!-- finger 0 top knuckle (SEA); finger 0 stands on the palm face and curls toward the finger tips -->
  <joint name="right_finger0" type="revolute">
    <parent link="right_palm"/>
    <child link="right_finger0_proximal"/>
    <origin xyz="0 0.015 -0.03" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="1.4" velocity="3" effort="2"/>
  </joint>
  <link name="right_finger0_proximal">
    <inertial>
      <origin xyz="0 0.02 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="3.848e-06" ixy="0" ixz="0" iyy="1.215e-06" iyz="0" izz="3.848e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0.02 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.036"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0.02 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.036"/></geometry>
    </collision>
  </link>
  <!-- passive: second knuckle coupled 1:1 to the top knuckle by a rigid cable -->
  <joint name="right_finger0_knuckle2" type="revolute">
    <parent link="right_finger0_proximal"/>
    <child link="right_finger0_middle"/>
    <origin xyz="0 0.04 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="1.4" velocity="3" effort="2"/>
    <mimic joint="right_finger0" multiplier="1" offset="0"/>
  </joint>
  <link name="right_finger0_middle">
    <inertial>
      <origin xyz="0 0.015 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.532e-06" ixy="0" ixz="0" iyy="8.100e-07" iyz="0" izz="1.532e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0.015 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.026"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0.015 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.026"/></geometry>
    </collision>
  </link>
  <!-- passive: spring-loaded fingertip, modelled rigid at 0.7 x the top knuckle -->
  <joint name="right_finger0_knuckle3" type="revolute">
    <parent link="right_finger0_middle"/>
    <child link="right_finger0_distal"/>
    <origin xyz="0 0.03 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.98" velocity="2.1" effort="2"/>
    <mimic joint="right_finger0" multiplier="0.7" offset="0"/>
  </joint>
  <link name="right_finger0_distal">
    <inertial>
      <origin xyz="0 0.01 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="4.158e-07" ixy="0" ixz="0" iyy="4.050e-07" iyz="0" izz="4.158e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0.01 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.016"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0.01 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.016"/></geometry>
    </collision>
  </link>
  <!-- finger 1 top knuckle (SEA); +flexion curls toward the palm side -->
  <joint name="right_finger1" type="revolute">
    <parent link="right_finger1_base"/>
    <child link="right_finger1_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.4" velocity="3" effort="2"/>
  </joint>
  <link name="right_finger1_proximal">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="3.848e-06" ixy="0" ixz="0" iyy="3.848e-06" iyz="0" izz="1.215e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.036"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.036"/></geometry>
    </collision>
  </link>
  <!-- passive: second knuckle coupled 1:1 to the top knuckle by a rigid cable -->
  <joint name="right_finger1_knuckle2" type="revolute">
    <parent link="right_finger1_proximal"/>
    <child link="right_finger1_middle"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.4" velocity="3" effort="2"/>
    <mimic joint="right_finger1" multiplier="1" offset="0"/>
  </joint>
  <link name="right_finger1_middle">
    <inertial>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.532e-06" ixy="0" ixz="0" iyy="1.532e-06" iyz="0" izz="8.100e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.026"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.026"/></geometry>
    </collision>
  </link>
  <!-- passive: spring-loaded fingertip, modelled rigid at 0.7 x the top knuckle -->
  <joint name="right_finger1_knuckle3" type="revolute">
    <parent link="right_finger1_middle"/>
    <child link="right_finger1_distal"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.98" velocity="2.1" effort="2"/>
    <mimic joint="right_finger1" multiplier="0.7" offset="0"/>
  </joint>
  <link name="right_finger1_distal">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="4.158e-07" ixy="0" ixz="0" iyy="4.158e-07" iyz="0" izz="4.050e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.016"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.016"/></geometry>
    </collision>
  </link>
  <!-- finger 2 top knuckle (SEA); +flexion curls toward the palm side -->
  <joint name="right_finger2" type="revolute">
    <parent link="right_finger2_base"/>
    <child link="right_finger2_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.4" velocity="3" effort="2"/>
  </joint>
  <link name="right_finger2_proximal">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="3.848e-06" ixy="0" ixz="0" iyy="3.848e-06" iyz="0" izz="1.215e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.036"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.036"/></geometry>
    </collision>
  </link>
  <!-- passive: second knuckle coupled 1:1 to the top knuckle by a rigid cable -->
  <joint name="right_finger2_knuckle2" type="revolute">
    <parent link="right_finger2_proximal"/>
    <child link="right_finger2_middle"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.4" velocity="3" effort="2"/>
    <mimic joint="right_finger2" multiplier="1" offset="0"/>
  </joint>
  <link name="right_finger2_middle">
    <inertial>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.532e-06" ixy="0" ixz="0" iyy="1.532e-06" iyz="0" izz="8.100e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.026"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.026"/></geometry>
    </collision>
  </link>
  <!-- passive: spring-loaded fingertip, modelled rigid at 0.7 x the top knuckle -->
  <joint name="right_finger2_knuckle3" type="revolute">
    <parent link="right_finger2_middle"/>
    <child link="right_finger2_distal"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.98" velocity="2.1" effort="2"/>
    <mimic joint="right_finger2" multiplier="0.7" offset="0"/>
  </joint>
  <link name="right_finger2_distal">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="4.158e-07" ixy="0" ixz="0" iyy="4.158e-07" iyz="0" izz="4.050e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.016"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.016"/></geometry>
    </collision>
  </link>
  <!-- ============================ left arm (thesis §4.3.1, Fig. 4-5) ============================ -->
  <!-- spherical shoulder: pitch, roll and yaw axes meet at the shoulder centre; +pitch raises the arm forward -->
  <joint name="left_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="left_shoulder_pitch_link"/>
    <origin xyz="0 0.19 0.42" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1" upper="3" velocity="1.5" effort="40"/>
  </joint>
  <!-- differential hub between shoulder pitch and roll (actuators in the torso) -->
  <link name="left_shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.800e-05" ixy="0" ixz="0" iyy="1.800e-05" iyz="0" izz="1.800e-05"/>
    </inertial>
  </link>
  <!-- +roll abducts (arm away from the body) -->
  <joint name="left_shoulder_roll" type="revolute">
    <parent link="left_shoulder_pitch_link"/>
    <child link="left_shoulder_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.35" upper="2.6" velocity="1.5" effort="40"/>
  </joint>
  <link name="left_shoulder_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.800e-05" ixy="0" ixz="0" iyy="1.800e-05" iyz="0" izz="1.800e-05"/>
    </inertial>
  </link>
  <!-- about the upper-arm axis; +yaw rotates the arm inward -->
  <joint name="left_shoulder_yaw" type="revolute">
    <parent link="left_shoulder_roll_link"/>
    <child link="left_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.5" upper="1.5" velocity="2" effort="20"/>
  </joint>
  <!-- bicep: mb = 1.2 kg plus the wrist actuators mw = 1.2 kg lumped with it (Fig. 4-12) -->
  <link name="left_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="2.4"/>
      <inertia ixx="1.180e-02" ixy="0" ixz="0" iyy="1.180e-02" iyz="0" izz="2.430e-03"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.23"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.23"/></geometry>
    </collision>
  </link>
  <!-- l1 below the shoulder centre; +pitch flexes the elbow -->
  <joint name="left_elbow_pitch" type="revolute">
    <parent link="left_upper_arm"/>
    <child link="left_forearm"/>
    <origin xyz="0 0 -0.28" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.5" velocity="2" effort="20"/>
  </joint>
  <!-- forearm tube, wrist drive cables and electronics -->
  <link name="left_forearm">
    <inertial>
      <origin xyz="0 0 -0.135" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="4.808e-04" ixy="0" ixz="0" iyy="4.808e-04" iyz="0" izz="8.000e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.135" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.23"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.135" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.23"/></geometry>
    </collision>
  </link>
  <!-- at the wrist centre, l2 below the elbow, about the forearm axis -->
  <joint name="left_wrist_roll" type="revolute">
    <parent link="left_forearm"/>
    <child link="left_wrist_roll_link"/>
    <origin xyz="0 0 -0.27" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.6" upper="1.6" velocity="3" effort="5"/>
  </joint>
  <link name="left_wrist_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="8.000e-06" ixy="0" ixz="0" iyy="8.000e-06" iyz="0" izz="8.000e-06"/>
    </inertial>
  </link>
  <!-- at the wrist centre; +pitch bends the hand toward the palm -->
  <joint name="left_wrist_pitch" type="revolute">
    <parent link="left_wrist_roll_link"/>
    <child link="left_palm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-1" upper="1" velocity="3" effort="5"/>
  </joint>
  <!-- palm (hand mass mh = 0.45 kg = palm + fingers, Fig. 4-12) -->
  <link name="left_palm">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.26"/>
      <inertia ixx="1.582e-04" ixy="0" ixz="0" iyy="2.773e-04" iyz="0" izz="1.582e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.08 0.03 0.08"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.08 0.03 0.08"/></geometry>
    </collision>
  </link>
  <!-- {H} at the wrist centre: z toward the fingers, x out of the palm -->
  <joint name="left_hand_frame" type="fixed">
    <parent link="left_palm"/>
    <child link="left_hand"/>
    <origin xyz="0 0 0" rpy="3.1415926535897931 0 -1.5707963267948966"/>
  </joint>
  <!-- hand frame {H} (thesis Fig. 4-1) -->
  <link name="left_hand">
  </link>
  <!-- spread about the palm normal x_H; +spread moves finger 1 toward +y_H -->
  <joint name="left_spread" type="revolute">
    <parent link="left_palm"/>
    <child link="left_finger1_base"/>
    <origin xyz="0.022 0 -0.09" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.2" velocity="2" effort="1"/>
  </joint>
  <link name="left_finger1_base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.000e-07" ixy="0" ixz="0" iyy="2.000e-07" iyz="0" izz="2.000e-07"/>
    </inertial>
  </link>
  <!-- passive: finger 2 spreads symmetrically to finger 1 (spur gears), mimic of left_spread x -1 -->
  <joint name="left_spread_mirror" type="revolute">
    <parent link="left_palm"/>
    <child link="left_finger2_base"/>
    <origin xyz="-0.022 0 -0.09" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.2" upper="0" velocity="2" effort="1"/>
    <mimic joint="left_spread" multiplier="-1" offset="0"/>
  </joint>
  <link name="left_finger2_base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.000e-07" ixy="0" ixz="0" iyy="2.000e-07" iyz="0" izz="2.000e-07"/>
    </inertial>
  </link>
  <!-- finger 0 top knuckle (SEA); finger 0 stands on the palm face and curls toward the finger tips -->
  <joint name="left_finger0" type="revolute">
    <parent link="left_palm"/>
    <child link="left_finger0_proximal"/>
    <origin xyz="0 -0.015 -0.03" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.4" velocity="3" effort="2"/>
  </joint>
  <link name="left_finger0_proximal">
    <inertial>
      <origin xyz="0 -0.02 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="3.848e-06" ixy="0" ixz="0" iyy="1.215e-06" iyz="0" izz="3.848e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.02 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.036"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 -0.02 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.036"/></geometry>
    </collision>
  </link>
  <!-- passive: second knuckle coupled 1:1 to the top knuckle by a rigid cable -->
  <joint name="left_finger0_knuckle2" type="revolute">
    <parent link="left_finger0_proximal"/>
    <child link="left_finger0_middle"/>
    <origin xyz="0 -0.04 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.4" velocity="3" effort="2"/>
    <mimic joint="left_finger0" multiplier="1" offset="0"/>
  </joint>
  <link name="left_finger0_middle">
    <inertial>
      <origin xyz="0 -0.015 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.532e-06" ixy="0" ixz="0" iyy="8.100e-07" iyz="0" izz="1.532e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.015 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.026"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 -0.015 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.026"/></geometry>
    </collision>
  </link>
  <!-- passive: spring-loaded fingertip, modelled rigid at 0.7 x the top knuckle -->
  <joint name="left_finger0_knuckle3" type="revolute">
    <parent link="left_finger0_middle"/>
    <child link="left_finger0_distal"/>
    <origin xyz="0 -0.03 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.98" velocity="2.1" effort="2"/>
    <mimic joint="left_finger0" multiplier="0.7" offset="0"/>
  </joint>
  <link name="left_finger0_distal">
    <inertial>
      <origin xyz="0 -0.01 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="4.158e-07" ixy="0" ixz="0" iyy="4.050e-07" iyz="0" izz="4.158e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.01 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.016"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 -0.01 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.016"/></geometry>
    </collision>
  </link>
  <!-- finger 1 top knuckle (SEA); +flexion curls toward the palm side -->
  <joint name="left_finger1" type="revolute">
    <parent link="left_finger1_base"/>
    <child link="left_finger1_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="1.4" velocity="3" effort="2"/>
  </joint>
  <link name="left_finger1_proximal">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="3.848e-06" ixy="0" ixz="0" iyy="3.848e-06" iyz="0" izz="1.215e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.036"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.036"/></geometry>
    </collision>
  </link>
  <!-- passive: second knuckle coupled 1:1 to the top knuckle by a rigid cable -->
  <joint name="left_finger1_knuckle2" type="revolute">
    <parent link="left_finger1_proximal"/>
    <child link="left_finger1_middle"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="1.4" velocity="3" effort="2"/>
    <mimic joint="left_finger1" multiplier="1" offset="0"/>
  </joint>
  <link name="left_finger1_middle">
    <inertial>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.532e-06" ixy="0" ixz="0" iyy="1.532e-06" iyz="0" izz="8.100e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.026"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.026"/></geometry>
    </collision>
  </link>
  <!-- passive: spring-loaded fingertip, modelled rigid at 0.7 x the top knuckle -->
  <joint name="left_finger1_knuckle3" type="revolute">
    <parent link="left_finger1_middle"/>
    <child link="left_finger1_distal"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.98" velocity="2.1" effort="2"/>
    <mimic joint="left_finger1" multiplier="0.7" offset="0"/>
  </joint>
  <link name="left_finger1_distal">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="4.158e-07" ixy="0" ixz="0" iyy="4.158e-07" iyz="0" izz="4.050e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.016"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.016"/></geometry>
    </collision>
  </link>
  <!-- finger 2 top knuckle (SEA); +flexion curls toward the palm side -->
  <joint name="left_finger2" type="revolute">
    <parent link="left_finger2_base"/>
    <child link="left_finger2_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="1.4" velocity="3" effort="2"/>
  </joint>
  <link name="left_finger2_proximal">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="3.848e-06" ixy="0" ixz="0" iyy="3.848e-06" iyz="0" izz="1.215e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.036"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.036"/></geometry>
    </collision>
  </link>
  <!-- passive: second knuckle coupled 1:1 to the top knuckle by a rigid cable -->
  <joint name="left_finger2_knuckle2" type="revolute">
    <parent link="left_finger2_proximal"/>
    <child link="left_finger2_middle"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="1.4" velocity="3" effort="2"/>
    <mimic joint="left_finger2" multiplier="1" offset="0"/>
  </joint>
  <link name="left_finger2_middle">
    <inertial>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.532e-06" ixy="0" ixz="0" iyy="1.532e-06" iyz="0" izz="8.100e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.026"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.026"/></geometry>
    </collision>
  </link>
  <!-- passive: spring-loaded fingertip, modelled rigid at 0.7 x the top knuckle -->
  <joint name="left_finger2_knuckle3" type="revolute">
    <parent link="left_finger2_middle"/>
    <child link="left_finger2_distal"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.98" velocity="2.1" effort="2"/>
    <mimic joint="left_finger2" multiplier="0.7" offset="0"/>
  </joint>
  <link name="left_finger2_distal">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="4.158e-07" ixy="0" ixz="0" iyy="4.158e-07" iyz="0" izz="4.050e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.016"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.016"/></geometry>
    </collision>
  </link>
  <!-- ============================ head (thesis §4.5.1, Fig. 4-11) ============================ -->
  <!-- +pan turns the head to the left -->
  <joint name="neck_pan" type="revolute">
    <parent link="torso"/>
    <child link="neck_pan_link"/>
    <origin xyz="0 0 0.46" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.4" upper="1.4" velocity="2" effort="5"/>
  </joint>
  <link name="neck_pan_link">
    <inertial>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="9.500e-05" ixy="0" ixz="0" iyy="9.500e-05" iyz="0" izz="1.600e-04"/>
    </inertial>
  </link>
  <!-- SEA universal joint (pitch, roll); +pitch nods forward -->
  <joint name="neck_pitch" type="revolute">
    <parent link="neck_pan_link"/>
    <child link="neck_pitch_link"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.8" velocity="1.5" effort="10"/>
  </joint>
  <link name="neck_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="8.000e-06" ixy="0" ixz="0" iyy="8.000e-06" iyz="0" izz="8.000e-06"/>
    </inertial>
  </link>
  <joint name="neck_roll" type="revolute">
    <parent link="neck_pitch_link"/>
    <child link="neck_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.4" velocity="1.5" effort="10"/>
  </joint>
  <link name="neck_link">
    <inertial>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="4.558e-04" ixy="0" ixz="0" iyy="4.558e-04" iyz="0" izz="2.450e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.1"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.1"/></geometry>
    </collision>
  </link>
  <!-- upper-head cable differential: roll and tilt about one centre -->
  <joint name="head_roll" type="revolute">
    <parent link="neck_link"/>
    <child link="head_roll_link"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.4" velocity="3" effort="3"/>
  </joint>
  <link name="head_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="8.000e-06" ixy="0" ixz="0" iyy="8.000e-06" iyz="0" izz="8.000e-06"/>
    </inertial>
  </link>
  <!-- +pitch tilts the head down -->
  <joint name="head_pitch" type="revolute">
    <parent link="head_roll_link"/>
    <child link="head_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="0.6" velocity="3" effort="3"/>
  </joint>
  <link name="head_link">
    <inertial>
      <origin xyz="-0.01 0 0.085" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="5.120e-03" ixy="0" ixz="0" iyy="4.520e-03" iyz="0" izz="4.520e-03"/>
    </inertial>
    <visual>
      <origin xyz="-0.01 0 0.085" rpy="0 0 0"/>
      <geometry><box size="0.14 0.16 0.16"/></geometry>
      <material name="domo_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.01 0 0.085" rpy="0 0 0"/>
      <geometry><box size="0.14 0.16 0.16"/></geometry>
    </collision>
  </link>
  <!-- shared by both cameras; +tilt looks down -->
  <joint name="eye_tilt" type="revolute">
    <parent link="head_link"/>
    <child link="eye_tilt_link"/>
    <origin xyz="0.07 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="0.6" velocity="15.7" effort="0.3"/>
  </joint>
  <link name="eye_tilt_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="8.667e-05" ixy="0" ixz="0" iyy="6.667e-06" iyz="0" izz="8.667e-05"/>
    </inertial>
  </link>
  <!-- +pan looks to the left -->
  <joint name="right_eye_pan" type="revolute">
    <parent link="eye_tilt_link"/>
    <child link="right_eye"/>
    <origin xyz="0 -0.05 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" velocity="15.7" effort="0.3"/>
  </joint>
  <link name="right_eye">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="6.480e-06" ixy="0" ixz="0" iyy="6.480e-06" iyz="0" izz="6.480e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.018"/></geometry>
      <material name="domo_grey"/>
    </visual>
  </link>
  <!-- {C}: origin at the focal point, z optical axis, x image right, y image down (Fig. 4-2) -->
  <joint name="right_camera_frame" type="fixed">
    <parent link="right_eye"/>
    <child link="right_camera"/>
    <origin xyz="0.025 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <link name="right_camera">
  </link>
  <!-- +pan looks to the left -->
  <joint name="left_eye_pan" type="revolute">
    <parent link="eye_tilt_link"/>
    <child link="left_eye"/>
    <origin xyz="0 0.05 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" velocity="15.7" effort="0.3"/>
  </joint>
  <link name="left_eye">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="6.480e-06" ixy="0" ixz="0" iyy="6.480e-06" iyz="0" izz="6.480e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.018"/></geometry>
      <material name="domo_grey"/>
    </visual>
  </link>
  <!-- {C}: origin at the focal point, z optical axis, x image right, y image down (Fig. 4-2) -->
  <joint name="left_camera_frame" type="fixed">
    <parent link="left_eye"/>
    <child link="left_camera"/>
    <origin xyz="0.025 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <link name="left_camera">
  </link>
  <!-- expressive eyelids: 0 open, +1 rad closed -->
  <joint name="eyelids" type="revolute">
    <parent link="head_link"/>
    <child link="eyelids_link"/>
    <origin xyz="0.07 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1" velocity="5" effort="0.3"/>
  </joint>
  <link name="eyelids_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.683e-05" ixy="0" ixz="0" iyy="3.333e-07" iyz="0" izz="1.683e-05"/>
    </inertial>
  </link>
</robot>
