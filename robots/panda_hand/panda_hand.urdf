<?xml version="1.0" encoding="utf-8"?>
<!--
  panda_hand.urdf: one Franka Emika Panda (FER) arm with its Franka Hand (two fingers) and a flat
  contact pad held between the closed fingers, plain URDF (no xacro). A tree: the fingers are a
  side branch of panda_hand, so the controller's chain panda_link0 -> panda_pad_contact lumps them
  at the opening robot.lumped_joints gives (config/robots/panda_hand.yaml).
  The arm (panda_link0..8) is robots/panda/panda.urdf's, unchanged. The hand, its TCP and the
  fingers are franka_description's (robots/panda_hand/SOURCES.md):
    frankaemika/franka_description @ b299b39d9692bfae795184df32a98ce7778d56af
      end_effectors/common/franka_hand.xacro        (joints, origins, axes, limits, mimic,
                                                      finger collision boxes, mesh references)
      end_effectors/franka_hand/inertials.yaml       (mass, CoM, inertia of hand and fingers)
      end_effectors/franka_hand/franka_hand_arguments.xacro (rpy_ee 0 0 -pi/4, tcp 0.1034 m)
  The visual and hand collision meshes are referenced as upstream does (package://); the project
  does not ship them: the model ignores geometry, the simulation uses the pad's box.
  The pad (panda_pad, panda_pad_contact) is this project's. All licensed Apache-2.0 (Franka Robotics
  GmbH) but the pad. Units: m, rad, kg, kg*m^2, N*m, rad/s.
-->
<robot name="panda_hand">
  <link name="panda_link0">
    <inertial>
      <origin xyz="-0.041018 -0.00014 0.049974" rpy="0 0 0"/>
      <mass value="0.629769"/>
      <inertia ixx="0.00315" ixy="8.2904e-07" ixz="0.00015" iyy="0.00388" iyz="8.2299e-06" izz="0.004285"/>
    </inertial>
  </link>
  <joint name="panda_joint1" type="revolute">
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87.0" velocity="2.175"/>
    <safety_controller k_position="100.0" k_velocity="40.0" soft_lower_limit="-2.8973" soft_upper_limit="2.8973"/>
  </joint>
  <link name="panda_link1">
    <inertial>
      <origin xyz="0.003875 0.002081 -0.04762" rpy="0 0 0"/>
      <mass value="4.970684"/>
      <inertia ixx="0.70337" ixy="-0.000139" ixz="0.006772" iyy="0.70661" iyz="0.019169" izz="0.009117"/>
    </inertial>
  </link>
  <joint name="panda_joint2" type="revolute">
    <origin xyz="0 0 0" rpy="-1.570796326794897 0 0"/>
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87.0" velocity="2.175"/>
    <safety_controller k_position="100.0" k_velocity="40.0" soft_lower_limit="-1.7628" soft_upper_limit="1.7628"/>
  </joint>
  <link name="panda_link2">
    <inertial>
      <origin xyz="-0.003141 -0.02872 0.003495" rpy="0 0 0"/>
      <mass value="0.646926"/>
      <inertia ixx="0.007962" ixy="-0.003925" ixz="0.010254" iyy="0.02811" iyz="0.000704" izz="0.025995"/>
    </inertial>
  </link>
  <joint name="panda_joint3" type="revolute">
    <origin xyz="0 -0.316 0" rpy="1.570796326794897 0 0"/>
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87.0" velocity="2.175"/>
    <safety_controller k_position="100.0" k_velocity="40.0" soft_lower_limit="-2.8973" soft_upper_limit="2.8973"/>
  </joint>
  <link name="panda_link3">
    <inertial>
      <origin xyz="2.7518e-02 3.9252e-02 -6.6502e-02" rpy="0 0 0"/>
      <mass value="3.228604"/>
      <inertia ixx="0.037242" ixy="-0.004761" ixz="-0.011396" iyy="0.036155" iyz="-0.012805" izz="0.01083"/>
    </inertial>
  </link>
  <joint name="panda_joint4" type="revolute">
    <origin xyz="0.0825 0 0" rpy="1.570796326794897 0 0"/>
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87.0" velocity="2.175"/>
    <safety_controller k_position="100.0" k_velocity="40.0" soft_lower_limit="-3.0718" soft_upper_limit="-0.0698"/>
  </joint>
  <link name="panda_link4">
    <inertial>
      <origin xyz="-5.317e-02 1.04419e-01 2.7454e-02" rpy="0 0 0"/>
      <mass value="3.587895"/>
      <inertia ixx="0.025853" ixy="0.007796" ixz="-0.001332" iyy="0.019552" iyz="0.008641" izz="0.028323"/>
    </inertial>
  </link>
  <joint name="panda_joint5" type="revolute">
    <origin xyz="-0.0825 0.384 0" rpy="-1.570796326794897 0 0"/>
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12.0" velocity="2.61"/>
    <safety_controller k_position="100.0" k_velocity="40.0" soft_lower_limit="-2.8973" soft_upper_limit="2.8973"/>
  </joint>
  <link name="panda_link5">
    <inertial>
      <origin xyz="-1.1953e-02 4.1065e-02 -3.8437e-02" rpy="0 0 0"/>
      <mass value="1.225946"/>
      <inertia ixx="0.035549" ixy="-0.002117" ixz="-0.004037" iyy="0.029474" iyz="0.000229" izz="0.008627"/>
    </inertial>
  </link>
  <joint name="panda_joint6" type="revolute">
    <origin xyz="0 0 0" rpy="1.570796326794897 0 0"/>
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12.0" velocity="2.61"/>
    <safety_controller k_position="100.0" k_velocity="40.0" soft_lower_limit="-0.0175" soft_upper_limit="3.7525"/>
  </joint>
  <link name="panda_link6">
    <inertial>
      <origin xyz="6.0149e-02 -1.4117e-02 -1.0517e-02" rpy="0 0 0"/>
      <mass value="1.666555"/>
      <inertia ixx="0.001964" ixy="0.000109" ixz="-0.001158" iyy="0.004354" iyz="0.000341" izz="0.005433"/>
    </inertial>
  </link>
  <joint name="panda_joint7" type="revolute">
    <origin xyz="0.088 0 0" rpy="1.570796326794897 0 0"/>
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12.0" velocity="2.61"/>
    <safety_controller k_position="100.0" k_velocity="40.0" soft_lower_limit="-2.8973" soft_upper_limit="2.8973"/>
  </joint>
  <link name="panda_link7">
    <inertial>
      <origin xyz="1.0517e-02 -4.252e-03 6.1597e-02" rpy="0 0 0"/>
      <mass value="0.735522"/>
      <inertia ixx="0.012516" ixy="-0.000428" ixz="-0.001196" iyy="0.010027" iyz="-0.000741" izz="0.004815"/>
    </inertial>
  </link>
  <!-- Flange frame (Franka "F" frame, DH row "Flange": d = 0.107 m). Massless. -->
  <joint name="panda_joint8" type="fixed">
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
  </joint>
  <link name="panda_link8"/>

  <!-- Franka Hand on the flange (franka_hand.xacro with arm_id panda, connected_to panda_link8,
       rpy_ee 0 0 -pi/4 as franka_hand_arguments.xacro). -->
  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/>
  </joint>
  <link name="panda_hand">
    <visual>
      <geometry><mesh filename="package://franka_description/meshes/robot_ee/franka_hand/visual/hand.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://franka_description/meshes/robot_ee/franka_hand/collision/hand.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.0000376 0.0119128 0.0207260" rpy="0 0 0"/>
      <mass value="0.6544"/>
      <inertia ixx="0.00186" ixy="0.00000" ixz="0.00000" iyy="0.00030" iyz="-0.00002" izz="0.00174"/>
    </inertial>
  </link>
  <link name="panda_hand_tcp"/>
  <joint name="panda_hand_tcp_joint" type="fixed">
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
    <parent link="panda_hand"/>
    <child link="panda_hand_tcp"/>
  </joint>
  <link name="panda_leftfinger">
    <visual>
      <geometry><mesh filename="package://franka_description/meshes/robot_ee/franka_hand/visual/finger.dae"/></geometry>
    </visual>
    <!-- screw mount -->
    <collision>
      <origin xyz="0 18.5e-3 11e-3" rpy="0 0 0"/>
      <geometry><box size="22e-3 15e-3 20e-3"/></geometry>
    </collision>
    <!-- cartriage sledge -->
    <collision>
      <origin xyz="0 6.8e-3 2.2e-3" rpy="0 0 0"/>
      <geometry><box size="22e-3 8.8e-3 3.8e-3"/></geometry>
    </collision>
    <!-- diagonal finger -->
    <collision>
      <origin xyz="0 15.9e-3 28.35e-3" rpy="0.5235987755982988 0 0"/>
      <geometry><box size="17.5e-3 7e-3 23.5e-3"/></geometry>
    </collision>
    <!-- rubber tip with which to grasp -->
    <collision>
      <origin xyz="0 7.58e-3 45.25e-3" rpy="0 0 0"/>
      <geometry><box size="17.5e-3 15.2e-3 18.5e-3"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0.0152850 0.0219675" rpy="0 0 0"/>
      <mass value="0.0291"/>
      <inertia ixx="0.00000849" ixy="0.00000000" ixz="0.00000000" iyy="0.00000853" iyz="-0.00000106" izz="0.00000177"/>
    </inertial>
  </link>
  <link name="panda_rightfinger">
    <visual>
      <geometry><mesh filename="package://franka_description/meshes/robot_ee/franka_hand/visual/finger.dae"/></geometry>
    </visual>
    <!-- screw mount -->
    <collision>
      <origin xyz="0 18.5e-3 11e-3" rpy="0 0 0"/>
      <geometry><box size="22e-3 15e-3 20e-3"/></geometry>
    </collision>
    <!-- cartriage sledge -->
    <collision>
      <origin xyz="0 6.8e-3 2.2e-3" rpy="0 0 0"/>
      <geometry><box size="22e-3 8.8e-3 3.8e-3"/></geometry>
    </collision>
    <!-- diagonal finger -->
    <collision>
      <origin xyz="0 15.9e-3 28.35e-3" rpy="-0.5235987755982988 0 3.141592653589793"/>
      <geometry><box size="17.5e-3 7e-3 23.5e-3"/></geometry>
    </collision>
    <!-- rubber tip with which to grasp -->
    <collision>
      <origin xyz="0 7.58e-3 45.25e-3" rpy="0 0 0"/>
      <geometry><box size="17.5e-3 15.2e-3 18.5e-3"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0.0152850 0.0219675" rpy="0 0 0"/>
      <mass value="0.0291"/>
      <inertia ixx="0.00000849" ixy="0.00000000" ixz="0.00000000" iyy="0.00000853" iyz="-0.00000106" izz="0.00000177"/>
    </inertial>
  </link>
  <joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" lower="0.0" upper="0.04" velocity="0.2"/>
    <dynamics damping="0.3"/>
  </joint>
  <joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 3.141592653589793"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" lower="0.0" upper="0.04" velocity="0.2"/>
    <mimic joint="panda_finger_joint1"/>
    <dynamics damping="0.3"/>
  </joint>

  <!-- Contact pad (this project's, not Franka's): a flat rubber pad on a plate whose stem the closed
       fingers hold at the TCP. Plate and pad 0.10 x 0.10 x 0.01 m, stem and plate 0.20 kg, CoM on
       the TCP axis 0.01 m out. The pad's axes are the flange's (rpy undoes the hand's -pi/4), as on
       robots/panda/panda.urdf, so the same centre-of-pressure bounds (0.05 m half sizes) hold.
       panda_pad_contact: centre of the pad's contact surface, z along the TCP z axis, pointing out
       of the pad into the held object: the paper's hand frame L / R. -->
  <joint name="panda_pad_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0.7853981633974483"/>
    <parent link="panda_hand_tcp"/>
    <child link="panda_pad"/>
  </joint>
  <link name="panda_pad">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.20"/>
      <inertia ixx="0.00017" ixy="0" ixz="0" iyy="0.00017" iyz="0" izz="0.00033"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><box size="0.10 0.10 0.01"/></geometry>
    </collision>
  </link>
  <joint name="panda_pad_contact_joint" type="fixed">
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
    <parent link="panda_pad"/>
    <child link="panda_pad_contact"/>
  </joint>
  <link name="panda_pad_contact"/>

  <!-- Extensions other tools read, kept as public descriptions carry them (the loader ignores
       them): a transmission, gazebo and drake tags. -->
  <transmission name="panda_finger_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="panda_finger_joint1"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="panda_finger_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <gazebo reference="panda_leftfinger"><mu1>1.0</mu1><mu2>1.0</mu2></gazebo>
  <drake:collision_filter_group name="hand_group" xmlns:drake="http://drake.mit.edu">
    <drake:member link="panda_hand"/>
    <drake:member link="panda_leftfinger"/>
    <drake:member link="panda_rightfinger"/>
    <drake:ignored_collision_filter_group name="hand_group"/>
  </drake:collision_filter_group>
</robot>
