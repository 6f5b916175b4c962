<?xml version="1.0"?>
<!-- The smallest valid Domo description: the 29 joints of joints.hpp and the four chains. -->
<robot name="domo_minimal">
  <link name="torso"/>
  <joint name="right_shoulder_pitch" type="revolute"><parent link="torso"/><child link="right_arm0"/><origin xyz="0 -0.2 0.4"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="right_arm0"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="right_shoulder_roll" type="revolute"><parent link="right_arm0"/><child link="right_arm1"/><origin xyz="0 0 0"/><axis xyz="1e-320 0 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="right_arm1"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="right_shoulder_yaw" type="revolute"><parent link="right_arm1"/><child link="right_arm2"/><origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="right_arm2"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="right_elbow_pitch" type="revolute"><parent link="right_arm2"/><child link="right_arm3"/><origin xyz="0 0 -0.28"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="right_arm3"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="right_wrist_roll" type="revolute"><parent link="right_arm3"/><child link="right_arm4"/><origin xyz="0 0 -0.27"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="right_arm4"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="right_wrist_pitch" type="revolute"><parent link="right_arm4"/><child link="right_arm5"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="right_arm5"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="right_hand_frame" type="fixed"><parent link="right_arm5"/><child link="right_hand"/><origin xyz="0 0 0"/></joint>
  <link name="right_hand"/>
  <joint name="right_finger0" type="revolute"><parent link="right_arm5"/><child link="right_finger0_link"/><origin xyz="0 0 -0.1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="right_finger0_link"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="right_finger0_knuckle2" type="revolute"><parent link="right_finger0_link"/><child link="right_finger0_middle"/><origin xyz="0 0 -0.04"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/><mimic joint="right_finger0" multiplier="1"/></joint>
  <link name="right_finger0_middle"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="right_finger1" type="revolute"><parent link="right_arm5"/><child link="right_finger1_link"/><origin xyz="0 0 -0.1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="right_finger1_link"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="right_finger1_knuckle2" type="revolute"><parent link="right_finger1_link"/><child link="right_finger1_middle"/><origin xyz="0 0 -0.04"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/><mimic joint="right_finger1" multiplier="1"/></joint>
  <link name="right_finger1_middle"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="right_finger2" type="revolute"><parent link="right_arm5"/><child link="right_finger2_link"/><origin xyz="0 0 -0.1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="right_finger2_link"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="right_finger2_knuckle2" type="revolute"><parent link="right_finger2_link"/><child link="right_finger2_middle"/><origin xyz="0 0 -0.04"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/><mimic joint="right_finger2" multiplier="1"/></joint>
  <link name="right_finger2_middle"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="right_spread" type="revolute"><parent link="right_arm5"/><child link="right_spread_link"/><origin xyz="0 0 -0.1"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="right_spread_link"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="left_shoulder_pitch" type="revolute"><parent link="torso"/><child link="left_arm0"/><origin xyz="0 0.2 0.4"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="left_arm0"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="left_shoulder_roll" type="revolute"><parent link="left_arm0"/><child link="left_arm1"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="left_arm1"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="left_shoulder_yaw" type="revolute"><parent link="left_arm1"/><child link="left_arm2"/><origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="left_arm2"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="left_elbow_pitch" type="revolute"><parent link="left_arm2"/><child link="left_arm3"/><origin xyz="0 0 -0.28"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="left_arm3"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="left_wrist_roll" type="revolute"><parent link="left_arm3"/><child link="left_arm4"/><origin xyz="0 0 -0.27"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="left_arm4"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="left_wrist_pitch" type="revolute"><parent link="left_arm4"/><child link="left_arm5"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="left_arm5"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="left_hand_frame" type="fixed"><parent link="left_arm5"/><child link="left_hand"/><origin xyz="0 0 0"/></joint>
  <link name="left_hand"/>
  <joint name="left_finger0" type="revolute"><parent link="left_arm5"/><child link="left_finger0_link"/><origin xyz="0 0 -0.1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="left_finger0_link"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="left_finger0_knuckle2" type="revolute"><parent link="left_finger0_link"/><child link="left_finger0_middle"/><origin xyz="0 0 -0.04"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/><mimic joint="left_finger0" multiplier="1"/></joint>
  <link name="left_finger0_middle"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="left_finger1" type="revolute"><parent link="left_arm5"/><child link="left_finger1_link"/><origin xyz="0 0 -0.1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="left_finger1_link"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="left_finger1_knuckle2" type="revolute"><parent link="left_finger1_link"/><child link="left_finger1_middle"/><origin xyz="0 0 -0.04"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/><mimic joint="left_finger1" multiplier="1"/></joint>
  <link name="left_finger1_middle"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="left_finger2" type="revolute"><parent link="left_arm5"/><child link="left_finger2_link"/><origin xyz="0 0 -0.1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="left_finger2_link"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="left_finger2_knuckle2" type="revolute"><parent link="left_finger2_link"/><child link="left_finger2_middle"/><origin xyz="0 0 -0.04"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/><mimic joint="left_finger2" multiplier="1"/></joint>
  <link name="left_finger2_middle"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="left_spread" type="revolute"><parent link="left_arm5"/><child link="left_spread_link"/><origin xyz="0 0 -0.1"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="left_spread_link"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="neck_pan" type="revolute"><parent link="torso"/><child link="neck_pan_link"/><origin xyz="0 0 0.46"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="neck_pan_link"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="neck_pitch" type="revolute"><parent link="neck_pan_link"/><child link="neck_pitch_link"/><origin xyz="0 0 0.03"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="neck_pitch_link"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="neck_roll" type="revolute"><parent link="neck_pitch_link"/><child link="neck_roll_link"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="neck_roll_link"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="head_roll" type="revolute"><parent link="neck_roll_link"/><child link="head_roll_link"/><origin xyz="0 0 0.12"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="head_roll_link"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="head_pitch" type="revolute"><parent link="head_roll_link"/><child link="head_pitch_link"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="head_pitch_link"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="eye_tilt" type="revolute"><parent link="head_pitch_link"/><child link="eye_tilt_link"/><origin xyz="0.07 0 0.05"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="eye_tilt_link"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="right_eye_pan" type="revolute"><parent link="eye_tilt_link"/><child link="right_eye"/><origin xyz="0 -0.05 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="right_eye"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="right_camera_frame" type="fixed"><parent link="right_eye"/><child link="right_camera"/><origin xyz="0.02 0 0"/></joint>
  <link name="right_camera"/>
  <joint name="left_eye_pan" type="revolute"><parent link="eye_tilt_link"/><child link="left_eye"/><origin xyz="0 0.05 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="left_eye"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="left_camera_frame" type="fixed"><parent link="left_eye"/><child link="left_camera"/><origin xyz="0.02 0 0"/></joint>
  <link name="left_camera"/>
  <joint name="eyelids" type="revolute"><parent link="head_pitch_link"/><child link="eyelids_link"/><origin xyz="0.07 0 0.05"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="eyelids_link"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
</robot>
