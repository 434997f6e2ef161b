<?xml version="1.0"?>
<!-- HRP-4-class humanoid: our own description (BSD-2-Clause, Copyright 2026 the hrp4_balance
     authors; see README.md for where the figures come from). 34 actuated joints; the joint
     index is the order of the movable joints in this file. x forward, y left, z up at the zero
     pose (legs straight, arms hanging). SI units. -->
<robot name="hrp4">
  <link name="BODY">
    <inertial>
      <origin xyz="-0.01 0 0.05" rpy="0 0 0"/>
      <mass value="6.97"/>
      <inertia ixx="5.4134e-02" ixy="0" ixz="0" iyy="2.9739e-02" iyz="0" izz="5.4134e-02"/>
    </inertial>
  </link>
  <joint name="IMU_JOINT" type="fixed">
    <parent link="BODY"/>
    <child link="IMU"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
  </joint>
  <link name="IMU"/>
  <joint name="R_HIP_Y" type="revolute">
    <parent link="BODY"/>
    <child link="R_HIP_Y_LINK"/>
    <origin xyz="0 -0.09 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398" upper="0.785398" velocity="8.8" effort="100"/>
  </joint>
  <joint name="R_HIP_R" type="revolute">
    <parent link="R_HIP_Y_LINK"/>
    <child link="R_HIP_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.436332" upper="0.436332" velocity="5.5" effort="100"/>
  </joint>
  <joint name="R_HIP_P" type="revolute">
    <parent link="R_HIP_R_LINK"/>
    <child link="R_HIP_P_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.3439" upper="0.418879" velocity="5.4" effort="100"/>
  </joint>
  <joint name="R_KNEE_P" type="revolute">
    <parent link="R_HIP_P_LINK"/>
    <child link="R_KNEE_P_LINK"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.18166" velocity="4.1" effort="100"/>
  </joint>
  <joint name="R_ANKLE_P" type="revolute">
    <parent link="R_KNEE_P_LINK"/>
    <child link="R_ANKLE_P_LINK"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.994838" upper="0.261799" velocity="4.6" effort="100"/>
  </joint>
  <joint name="R_ANKLE_R" type="revolute">
    <parent link="R_ANKLE_P_LINK"/>
    <child link="R_ANKLE_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.593412" upper="0.593412" velocity="9.8" effort="100"/>
  </joint>
  <link name="R_HIP_Y_LINK">
    <inertial>
      <origin xyz="-0.01 0 0.05" rpy="0 0 0"/>
      <mass value="1.07"/>
      <inertia ixx="1.4623e-03" ixy="0" ixz="0" iyy="1.7833e-03" iyz="0" izz="1.4623e-03"/>
    </inertial>
  </link>
  <link name="R_HIP_R_LINK">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.55"/>
      <inertia ixx="5.8667e-04" ixy="0" ixz="0" iyy="7.5167e-04" iyz="0" izz="7.5167e-04"/>
    </inertial>
  </link>
  <!-- R thigh -->
  <link name="R_HIP_P_LINK">
    <inertial>
      <origin xyz="0 -0.005 -0.12" rpy="0 0 0"/>
      <mass value="2.14"/>
      <inertia ixx="1.7833e-02" ixy="0" ixz="0" iyy="1.8208e-02" iyz="0" izz="3.9412e-03"/>
    </inertial>
  </link>
  <!-- R shank -->
  <link name="R_KNEE_P_LINK">
    <inertial>
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <mass value="2.02"/>
      <inertia ixx="1.6514e-02" ixy="0" ixz="0" iyy="1.6833e-02" iyz="0" izz="3.0468e-03"/>
    </inertial>
  </link>
  <link name="R_ANKLE_P_LINK">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="1.5000e-04" ixy="0" ixz="0" iyy="1.5000e-04" iyz="0" izz="1.5000e-04"/>
    </inertial>
  </link>
  <!-- R foot: sole plate box, bottom face = sole plane -->
  <link name="R_ANKLE_R_LINK">
    <inertial>
      <origin xyz="0.015 0 -0.06" rpy="0 0 0"/>
      <mass value="1.34"/>
      <inertia ixx="2.0100e-03" ixy="0" ixz="0" iyy="4.8687e-03" iyz="0" izz="6.0747e-03"/>
    </inertial>
    <visual>
      <origin xyz="0.015 0 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.225 0.125 0.02"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.015 0 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.225 0.125 0.02"/></geometry>
    </collision>
  </link>
  <joint name="R_ANKLE_FT_JOINT" type="fixed">
    <parent link="R_ANKLE_R_LINK"/>
    <child link="R_ANKLE_FT"/>
    <origin xyz="0 0 -0.065" rpy="0 0 0"/>
  </joint>
  <link name="R_ANKLE_FT"/>
  <joint name="R_SOLE_JOINT" type="fixed">
    <parent link="R_ANKLE_R_LINK"/>
    <child link="R_SOLE"/>
    <origin xyz="0.015 0 -0.09" rpy="0 0 0"/>
  </joint>
  <link name="R_SOLE"/>
  <joint name="L_HIP_Y" type="revolute">
    <parent link="BODY"/>
    <child link="L_HIP_Y_LINK"/>
    <origin xyz="0 0.09 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398" upper="0.785398" velocity="8.8" effort="100"/>
  </joint>
  <joint name="L_HIP_R" type="revolute">
    <parent link="L_HIP_Y_LINK"/>
    <child link="L_HIP_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.436332" upper="0.436332" velocity="5.5" effort="100"/>
  </joint>
  <joint name="L_HIP_P" type="revolute">
    <parent link="L_HIP_R_LINK"/>
    <child link="L_HIP_P_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.3439" upper="0.418879" velocity="5.4" effort="100"/>
  </joint>
  <joint name="L_KNEE_P" type="revolute">
    <parent link="L_HIP_P_LINK"/>
    <child link="L_KNEE_P_LINK"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.18166" velocity="4.1" effort="100"/>
  </joint>
  <joint name="L_ANKLE_P" type="revolute">
    <parent link="L_KNEE_P_LINK"/>
    <child link="L_ANKLE_P_LINK"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.994838" upper="0.261799" velocity="4.6" effort="100"/>
  </joint>
  <joint name="L_ANKLE_R" type="revolute">
    <parent link="L_ANKLE_P_LINK"/>
    <child link="L_ANKLE_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.593412" upper="0.593412" velocity="9.8" effort="100"/>
  </joint>
  <link name="L_HIP_Y_LINK">
    <inertial>
      <origin xyz="-0.01 0 0.05" rpy="0 0 0"/>
      <mass value="1.07"/>
      <inertia ixx="1.4623e-03" ixy="0" ixz="0" iyy="1.7833e-03" iyz="0" izz="1.4623e-03"/>
    </inertial>
  </link>
  <link name="L_HIP_R_LINK">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.55"/>
      <inertia ixx="5.8667e-04" ixy="0" ixz="0" iyy="7.5167e-04" iyz="0" izz="7.5167e-04"/>
    </inertial>
  </link>
  <!-- L thigh -->
  <link name="L_HIP_P_LINK">
    <inertial>
      <origin xyz="0 0.005 -0.12" rpy="0 0 0"/>
      <mass value="2.14"/>
      <inertia ixx="1.7833e-02" ixy="0" ixz="0" iyy="1.8208e-02" iyz="0" izz="3.9412e-03"/>
    </inertial>
  </link>
  <!-- L shank -->
  <link name="L_KNEE_P_LINK">
    <inertial>
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <mass value="2.02"/>
      <inertia ixx="1.6514e-02" ixy="0" ixz="0" iyy="1.6833e-02" iyz="0" izz="3.0468e-03"/>
    </inertial>
  </link>
  <link name="L_ANKLE_P_LINK">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="1.5000e-04" ixy="0" ixz="0" iyy="1.5000e-04" iyz="0" izz="1.5000e-04"/>
    </inertial>
  </link>
  <!-- L foot: sole plate box, bottom face = sole plane -->
  <link name="L_ANKLE_R_LINK">
    <inertial>
      <origin xyz="0.015 0 -0.06" rpy="0 0 0"/>
      <mass value="1.34"/>
      <inertia ixx="2.0100e-03" ixy="0" ixz="0" iyy="4.8687e-03" iyz="0" izz="6.0747e-03"/>
    </inertial>
    <visual>
      <origin xyz="0.015 0 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.225 0.125 0.02"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.015 0 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.225 0.125 0.02"/></geometry>
    </collision>
  </link>
  <joint name="L_ANKLE_FT_JOINT" type="fixed">
    <parent link="L_ANKLE_R_LINK"/>
    <child link="L_ANKLE_FT"/>
    <origin xyz="0 0 -0.065" rpy="0 0 0"/>
  </joint>
  <link name="L_ANKLE_FT"/>
  <joint name="L_SOLE_JOINT" type="fixed">
    <parent link="L_ANKLE_R_LINK"/>
    <child link="L_SOLE"/>
    <origin xyz="0.015 0 -0.09" rpy="0 0 0"/>
  </joint>
  <link name="L_SOLE"/>
  <joint name="CHEST_P" type="revolute">
    <parent link="BODY"/>
    <child link="CHEST_P_LINK"/>
    <origin xyz="0 0 0.18" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.20944" upper="0.523599" velocity="5.4" effort="100"/>
  </joint>
  <joint name="CHEST_Y" type="revolute">
    <parent link="CHEST_P_LINK"/>
    <child link="CHEST_Y_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.610865" upper="0.610865" velocity="5.8" effort="100"/>
  </joint>
  <joint name="NECK_Y" type="revolute">
    <parent link="CHEST_Y_LINK"/>
    <child link="NECK_Y_LINK"/>
    <origin xyz="0 0 0.41" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.22173" upper="1.22173" velocity="4" effort="20"/>
  </joint>
  <joint name="NECK_P" type="revolute">
    <parent link="NECK_Y_LINK"/>
    <child link="NECK_P_LINK"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.523599" upper="0.436332" velocity="4" effort="20"/>
  </joint>
  <link name="CHEST_P_LINK">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.55"/>
      <inertia ixx="5.8667e-04" ixy="0" ixz="0" iyy="5.8667e-04" iyz="0" izz="5.8667e-04"/>
    </inertial>
  </link>
  <!-- torso (with the batteries and computers) -->
  <link name="CHEST_Y_LINK">
    <inertial>
      <origin xyz="-0.02 0 0.19" rpy="0 0 0"/>
      <mass value="8.7"/>
      <inertia ixx="1.6153e-01" ixy="0" ixz="0" iyy="1.3369e-01" iyz="0" izz="8.5840e-02"/>
    </inertial>
  </link>
  <link name="NECK_Y_LINK">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.54"/>
      <inertia ixx="2.7450e-04" ixy="0" ixz="0" iyy="2.7450e-04" iyz="0" izz="2.2500e-04"/>
    </inertial>
  </link>
  <!-- head: the top of the box is the top of the robot -->
  <link name="NECK_P_LINK">
    <inertial>
      <origin xyz="0.01 0 0.09" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="4.1083e-03" ixy="0" ixz="0" iyy="4.5750e-03" iyz="0" izz="3.2833e-03"/>
    </inertial>
    <visual>
      <origin xyz="0.01 0 0.095" rpy="0 0 0"/>
      <geometry><box size="0.16 0.14 0.19"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.01 0 0.095" rpy="0 0 0"/>
      <geometry><box size="0.16 0.14 0.19"/></geometry>
    </collision>
  </link>
  <joint name="R_SHOULDER_P" type="revolute">
    <parent link="CHEST_Y_LINK"/>
    <child link="R_SHOULDER_P_LINK"/>
    <origin xyz="0 -0.165 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.56563" upper="1.0472" velocity="2.9" effort="60"/>
  </joint>
  <joint name="R_SHOULDER_R" type="revolute">
    <parent link="R_SHOULDER_P_LINK"/>
    <child link="R_SHOULDER_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.55334" upper="0.174533" velocity="2.5" effort="60"/>
  </joint>
  <joint name="R_SHOULDER_Y" type="revolute">
    <parent link="R_SHOULDER_R_LINK"/>
    <child link="R_SHOULDER_Y_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6057" upper="1.6057" velocity="5" effort="40"/>
  </joint>
  <joint name="R_ELBOW_P" type="revolute">
    <parent link="R_SHOULDER_Y_LINK"/>
    <child link="R_ELBOW_P_LINK"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.14675" upper="0.0349066" velocity="2.1" effort="40"/>
  </joint>
  <joint name="R_WRIST_Y" type="revolute">
    <parent link="R_ELBOW_P_LINK"/>
    <child link="R_WRIST_Y_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6057" upper="1.6057" velocity="3.8" effort="20"/>
  </joint>
  <joint name="R_WRIST_P" type="revolute">
    <parent link="R_WRIST_Y_LINK"/>
    <child link="R_WRIST_P_LINK"/>
    <origin xyz="0 0 -0.23" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.39626" upper="1.39626" velocity="3.8" effort="20"/>
  </joint>
  <joint name="R_WRIST_R" type="revolute">
    <parent link="R_WRIST_P_LINK"/>
    <child link="R_WRIST_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.46608" upper="1.46608" velocity="3.8" effort="20"/>
  </joint>
  <joint name="R_HAND_J0" type="revolute">
    <parent link="R_WRIST_R_LINK"/>
    <child link="R_HAND_J0_LINK"/>
    <origin xyz="0.03 0.01 -0.06" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5708" velocity="14.6" effort="10"/>
  </joint>
  <joint name="R_HAND_J1" type="revolute">
    <parent link="R_WRIST_R_LINK"/>
    <child link="R_HAND_J1_LINK"/>
    <origin xyz="0 0 -0.14" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.349066" upper="1.5708" velocity="16" effort="10"/>
  </joint>
  <link name="R_SHOULDER_P_LINK">
    <inertial>
      <origin xyz="0 -0.02 0" rpy="0 0 0"/>
      <mass value="0.38"/>
      <inertia ixx="3.1033e-04" ixy="0" ixz="0" iyy="3.1033e-04" iyz="0" izz="3.1033e-04"/>
    </inertial>
  </link>
  <link name="R_SHOULDER_R_LINK">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.53"/>
      <inertia ixx="5.7417e-04" ixy="0" ixz="0" iyy="5.7417e-04" iyz="0" izz="4.3283e-04"/>
    </inertial>
  </link>
  <!-- R upper arm -->
  <link name="R_SHOULDER_Y_LINK">
    <inertial>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="1.1"/>
      <inertia ixx="4.4917e-03" ixy="0" ixz="0" iyy="4.4917e-03" iyz="0" izz="8.9833e-04"/>
    </inertial>
  </link>
  <link name="R_ELBOW_P_LINK">
    <inertial>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <mass value="0.31"/>
      <inertia ixx="1.8600e-04" ixy="0" ixz="0" iyy="1.8600e-04" iyz="0" izz="1.8600e-04"/>
    </inertial>
  </link>
  <!-- R forearm -->
  <link name="R_WRIST_Y_LINK">
    <inertial>
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <mass value="0.22"/>
      <inertia ixx="6.3983e-04" ixy="0" ixz="0" iyy="6.3983e-04" iyz="0" izz="9.1667e-05"/>
    </inertial>
  </link>
  <link name="R_WRIST_P_LINK">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.3333e-05" ixy="0" ixz="0" iyy="1.3333e-05" iyz="0" izz="1.3333e-05"/>
    </inertial>
  </link>
  <!-- R hand: FT sensor and palm; palm box face at y = 0.02 -->
  <link name="R_WRIST_R_LINK">
    <inertial>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="2.8542e-04" ixy="0" ixz="0" iyy="3.2708e-04" iyz="0" izz="1.0833e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.09" rpy="0 0 0"/>
      <geometry><box size="0.06 0.04 0.1"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.09" rpy="0 0 0"/>
      <geometry><box size="0.06 0.04 0.1"/></geometry>
    </collision>
  </link>
  <!-- R thumb -->
  <link name="R_HAND_J0_LINK">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="1.9333e-05" ixy="0" ixz="0" iyy="1.9333e-05" iyz="0" izz="5.3333e-06"/>
    </inertial>
  </link>
  <!-- R fingers -->
  <link name="R_HAND_J1_LINK">
    <inertial>
      <origin xyz="0 0 -0.035" rpy="0 0 0"/>
      <mass value="0.33"/>
      <inertia ixx="1.4575e-04" ixy="0" ixz="0" iyy="2.3375e-04" iyz="0" izz="1.1000e-04"/>
    </inertial>
  </link>
  <joint name="R_WRIST_FT_JOINT" type="fixed">
    <parent link="R_WRIST_R_LINK"/>
    <child link="R_WRIST_FT"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
  </joint>
  <link name="R_WRIST_FT"/>
  <joint name="R_PALM_JOINT" type="fixed">
    <parent link="R_WRIST_R_LINK"/>
    <child link="R_PALM"/>
    <origin xyz="0 0.02 -0.09" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="R_PALM"/>
  <joint name="L_SHOULDER_P" type="revolute">
    <parent link="CHEST_Y_LINK"/>
    <child link="L_SHOULDER_P_LINK"/>
    <origin xyz="0 0.165 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.56563" upper="1.0472" velocity="2.9" effort="60"/>
  </joint>
  <joint name="L_SHOULDER_R" type="revolute">
    <parent link="L_SHOULDER_P_LINK"/>
    <child link="L_SHOULDER_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.174533" upper="1.55334" velocity="2.5" effort="60"/>
  </joint>
  <joint name="L_SHOULDER_Y" type="revolute">
    <parent link="L_SHOULDER_R_LINK"/>
    <child link="L_SHOULDER_Y_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6057" upper="1.6057" velocity="5" effort="40"/>
  </joint>
  <joint name="L_ELBOW_P" type="revolute">
    <parent link="L_SHOULDER_Y_LINK"/>
    <child link="L_ELBOW_P_LINK"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.14675" upper="0.0349066" velocity="2.1" effort="40"/>
  </joint>
  <joint name="L_WRIST_Y" type="revolute">
    <parent link="L_ELBOW_P_LINK"/>
    <child link="L_WRIST_Y_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6057" upper="1.6057" velocity="3.8" effort="20"/>
  </joint>
  <joint name="L_WRIST_P" type="revolute">
    <parent link="L_WRIST_Y_LINK"/>
    <child link="L_WRIST_P_LINK"/>
    <origin xyz="0 0 -0.23" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.39626" upper="1.39626" velocity="3.8" effort="20"/>
  </joint>
  <joint name="L_WRIST_R" type="revolute">
    <parent link="L_WRIST_P_LINK"/>
    <child link="L_WRIST_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.46608" upper="1.46608" velocity="3.8" effort="20"/>
  </joint>
  <joint name="L_HAND_J0" type="revolute">
    <parent link="L_WRIST_R_LINK"/>
    <child link="L_HAND_J0_LINK"/>
    <origin xyz="0.03 -0.01 -0.06" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="0" velocity="14.6" effort="10"/>
  </joint>
  <joint name="L_HAND_J1" type="revolute">
    <parent link="L_WRIST_R_LINK"/>
    <child link="L_HAND_J1_LINK"/>
    <origin xyz="0 0 -0.14" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="0.349066" velocity="16" effort="10"/>
  </joint>
  <link name="L_SHOULDER_P_LINK">
    <inertial>
      <origin xyz="0 0.02 0" rpy="0 0 0"/>
      <mass value="0.38"/>
      <inertia ixx="3.1033e-04" ixy="0" ixz="0" iyy="3.1033e-04" iyz="0" izz="3.1033e-04"/>
    </inertial>
  </link>
  <link name="L_SHOULDER_R_LINK">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.53"/>
      <inertia ixx="5.7417e-04" ixy="0" ixz="0" iyy="5.7417e-04" iyz="0" izz="4.3283e-04"/>
    </inertial>
  </link>
  <!-- L upper arm -->
  <link name="L_SHOULDER_Y_LINK">
    <inertial>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="1.1"/>
      <inertia ixx="4.4917e-03" ixy="0" ixz="0" iyy="4.4917e-03" iyz="0" izz="8.9833e-04"/>
    </inertial>
  </link>
  <link name="L_ELBOW_P_LINK">
    <inertial>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <mass value="0.31"/>
      <inertia ixx="1.8600e-04" ixy="0" ixz="0" iyy="1.8600e-04" iyz="0" izz="1.8600e-04"/>
    </inertial>
  </link>
  <!-- L forearm -->
  <link name="L_WRIST_Y_LINK">
    <inertial>
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <mass value="0.22"/>
      <inertia ixx="6.3983e-04" ixy="0" ixz="0" iyy="6.3983e-04" iyz="0" izz="9.1667e-05"/>
    </inertial>
  </link>
  <link name="L_WRIST_P_LINK">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.3333e-05" ixy="0" ixz="0" iyy="1.3333e-05" iyz="0" izz="1.3333e-05"/>
    </inertial>
  </link>
  <!-- L hand: FT sensor and palm; palm box face at y = -0.02 -->
  <link name="L_WRIST_R_LINK">
    <inertial>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="2.8542e-04" ixy="0" ixz="0" iyy="3.2708e-04" iyz="0" izz="1.0833e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.09" rpy="0 0 0"/>
      <geometry><box size="0.06 0.04 0.1"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.09" rpy="0 0 0"/>
      <geometry><box size="0.06 0.04 0.1"/></geometry>
    </collision>
  </link>
  <!-- L thumb -->
  <link name="L_HAND_J0_LINK">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="1.9333e-05" ixy="0" ixz="0" iyy="1.9333e-05" iyz="0" izz="5.3333e-06"/>
    </inertial>
  </link>
  <!-- L fingers -->
  <link name="L_HAND_J1_LINK">
    <inertial>
      <origin xyz="0 0 -0.035" rpy="0 0 0"/>
      <mass value="0.33"/>
      <inertia ixx="1.4575e-04" ixy="0" ixz="0" iyy="2.3375e-04" iyz="0" izz="1.1000e-04"/>
    </inertial>
  </link>
  <joint name="L_WRIST_FT_JOINT" type="fixed">
    <parent link="L_WRIST_R_LINK"/>
    <child link="L_WRIST_FT"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
  </joint>
  <link name="L_WRIST_FT"/>
  <joint name="L_PALM_JOINT" type="fixed">
    <parent link="L_WRIST_R_LINK"/>
    <child link="L_PALM"/>
    <origin xyz="0 -0.02 -0.09" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="L_PALM"/>
</robot>
