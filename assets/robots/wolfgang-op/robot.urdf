<?xml version="1.0" ?>
<robot name="wolfgang" version="1.0">
  <link name="base_link">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="0.0001"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="base_link_to_base" type="fixed">
    <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
    <parent link="base_link"/>
    <child link="torso"/>
  </joint>
  <link name="torso">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="-0.00564376 -0.0026297 0.109553"/>
      <mass value="2.0839"/>
      <inertia ixx="0.0183896" ixy="-6.80173e-05" ixz="-0.00140827" iyy="0.0158772" iyz="0.000104074" izz="0.00780317"/>
    </inertial>
    <visual>
      <origin rpy="-3.14159 1.5708 0.0" xyz="-0.0015 0.053 0.2035"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-64-body.stl"/>
      </geometry>
      <material name="mx-64-body_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-3.14159 1.5708 0.0" xyz="0.01605 0.053 0.2035"/>
      <geometry>
        <box size="0.0402 0.041 0.0611"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.2326e-32 -1.5708 0.0" xyz="-0.0015 -0.053 0.2035"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-64-body.stl"/>
      </geometry>
      <material name="mx-64-body_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.2326e-32 -1.5708 0.0" xyz="0.01605 -0.053 0.2035"/>
      <geometry>
        <box size="0.0402 0.041 0.0611"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="0.0 -0.0 1.5708" xyz="-0.01485 -0.059 0.152"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/nuc_holder_right_front.stl"/>
      </geometry>
      <material name="nuc_holder_right_front_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <visual>
      <origin rpy="-1.5708 6.08341e-17 1.5708" xyz="-0.057 0.077 0.213915"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/torso_bumper_right.stl"/>
      </geometry>
      <material name="torso_bumper_right_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 6.08341e-17 1.5708" xyz="-0.0635 0.0675 0.177415"/>
      <geometry>
        <box size="0.019 0.073 0.013"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="2.25876 6.08341e-17 1.5708" xyz="-0.0831853 0.0675 0.193936"/>
      <geometry>
        <box size="0.019 0.0468795 0.005"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-2.25876 6.08341e-17 1.5708" xyz="-0.0831853 0.0675 0.160894"/>
      <geometry>
        <box size="0.019 0.0468795 0.005"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-5.55112e-17 8.2173e-33 -1.5708" xyz="-0.01 0.001 0.118"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/core.stl"/>
      </geometry>
      <material name="core_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <visual>
      <origin rpy="-5.55112e-17 5.55112e-17 -1.5708" xyz="-0.0175 -0.0035 0.0295"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/battery.stl"/>
      </geometry>
      <material name="battery_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-5.55112e-17 5.55112e-17 -1.5708" xyz="-0.0375 -0.0035 0.0295"/>
      <geometry>
        <box size="0.14 0.04 0.044"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.5708 -0.0 -1.5708" xyz="0.0 -0.055 0.026"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-106_body.stl"/>
      </geometry>
      <material name="mx-106_body_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 -0.0 -1.5708" xyz="0.01805 -0.055 0.026"/>
      <geometry>
        <box size="0.0402 0.046 0.0651"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 -6.08341e-17 -1.5708" xyz="0.053 0.077 0.213915"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/torso_bumper_left.stl"/>
      </geometry>
      <material name="torso_bumper_left_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 -6.08341e-17 -1.5708" xyz="0.0595 0.0675 0.177415"/>
      <geometry>
        <box size="0.019 0.073 0.013"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="2.25876 -6.08341e-17 -1.5708" xyz="0.0791853 0.0675 0.193936"/>
      <geometry>
        <box size="0.019 0.0468795 0.005"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-2.25876 -6.08341e-17 -1.5708" xyz="0.0791853 0.0675 0.160894"/>
      <geometry>
        <box size="0.019 0.0468795 0.005"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.11022e-16 1.0261e-16 1.5708" xyz="-0.04715 -0.0589 0.152"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/nuc_holder_right_back.stl"/>
      </geometry>
      <material name="nuc_holder_right_back_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <visual>
      <origin rpy="1.5708 -0.0 -1.5708" xyz="-2.2754e-16 0.055 0.026"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-106_body.stl"/>
      </geometry>
      <material name="mx-106_body_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 -0.0 -1.5708" xyz="0.01805 0.055 0.026"/>
      <geometry>
        <box size="0.0402 0.046 0.0651"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="0.0 -0.0 1.5708" xyz="-0.0375 -0.00925 0.0295"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/battery_clip.stl"/>
      </geometry>
      <material name="battery_clip_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <visual>
      <origin rpy="1.11022e-16 1.0261e-16 1.5708" xyz="-0.04715 0.0359 0.149"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/nuc_holder_left_back.stl"/>
      </geometry>
      <material name="nuc_holder_left_back_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>

    <visual>
      <origin rpy="-3.14159 1.5708 0.0" xyz="-0.0015 -0.036 0.2035"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/imu_holder.stl"/>
      </geometry>
      <material name="imu_holder_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <visual>
      <origin rpy="0.0 -0.0 0.0" xyz="-0.062 0.075 0.003"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/torso_bottom.stl"/>
      </geometry>
      <material name="torso_bottom_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="0.0 -0.0 0.0" xyz="-0.002 6.93889e-17 0.043"/>
      <geometry>
        <box size="0.12 0.15 0.08"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 -0.0 1.5708" xyz="-0.0095 2.94903e-16 0.211"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-64-body.stl"/>
      </geometry>
      <material name="mx-64-body_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 -0.0 1.5708" xyz="0.00805 2.94903e-16 0.211"/>
      <geometry>
        <box size="0.0402 0.041 0.0611"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 -6.08341e-17 1.5708" xyz="-0.057 -0.077 0.213915"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/torso_bumper_left.stl"/>
      </geometry>
      <material name="torso_bumper_left_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 -6.08341e-17 1.5708" xyz="-0.0635 -0.0675 0.177415"/>
      <geometry>
        <box size="0.019 0.073 0.013"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="2.25876 -6.08341e-17 1.5708" xyz="-0.0831853 -0.0675 0.193936"/>
      <geometry>
        <box size="0.019 0.0468795 0.005"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-2.25876 -6.08341e-17 1.5708" xyz="-0.0831853 -0.0675 0.160894"/>
      <geometry>
        <box size="0.019 0.0468795 0.005"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="0.0 -0.0 1.5708" xyz="0.03 5.89806e-17 0.006"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/speaker_holder.stl"/>
      </geometry>
      <material name="speaker_holder_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <visual>
      <origin rpy="1.11022e-16 2.83582e-16 1.5708" xyz="-0.002 -0.0115 0.152"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/nuc_main.stl"/>
      </geometry>
      <material name="nuc_main_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <visual>
      <origin rpy="-1.5708 6.08341e-17 -1.5708" xyz="0.053 -0.077 0.213915"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/torso_bumper_right.stl"/>
      </geometry>
      <material name="torso_bumper_right_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 6.08341e-17 -1.5708" xyz="0.0595 -0.0675 0.177415"/>
      <geometry>
        <box size="0.019 0.073 0.013"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="2.25876 6.08341e-17 -1.5708" xyz="0.0791853 -0.0675 0.193936"/>
      <geometry>
        <box size="0.019 0.0468795 0.005"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-2.25876 6.08341e-17 -1.5708" xyz="0.0791853 -0.0675 0.160894"/>
      <geometry>
        <box size="0.019 0.0468795 0.005"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="0.0 -0.0 1.5708" xyz="-0.077 -0.075 0.083"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/torso_top.stl"/>
      </geometry>
      <material name="torso_top_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <visual>
      <origin rpy="-5.55112e-17 -1.64346e-32 -1.5708" xyz="-0.002 -3.19189e-16 0.088"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/baseplate_odroid_xu4_core.stl"/>
      </geometry>
      <material name="baseplate_odroid_xu4_core_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="0.0 -0.0 1.5708" xyz="-0.0045 2.498e-16 0.1405"/>
      <geometry>
        <box size="0.15 0.125 0.115"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="0.0923293 -0.0 1.5708" xyz="0.053 2.498e-16 0.115383"/>
      <geometry>
        <box size="0.15 0.01 0.0547657"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="0.0 -0.0 1.5708" xyz="0.058 2.498e-16 0.175725"/>
      <geometry>
        <box size="0.15 0.01 0.0654503"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="0.0 -0.0 1.5708" xyz="-0.005 2.498e-16 0.2155"/>
      <geometry>
        <box size="0.15 0.136 0.035"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="0.0 -0.0 1.5708" xyz="0.0314886 3.95288e-17 0.011"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/dummy_speaker.stl"/>
      </geometry>
      <material name="dummy_speaker_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <visual>
      <origin rpy="0.0 -0.0 1.5708" xyz="-0.01485 0.036 0.149"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/nuc_holder_left_front.stl"/>
      </geometry>
      <material name="nuc_holder_left_front_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <visual>
      <origin rpy="0.0 -0.0 1.5708" xyz="-0.0375 -0.00925 0.0295"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/battery_cage.stl"/>
      </geometry>
      <material name="battery_cage_material">
        <color rgba="0.4 0.4 0.4 1.0"/>
      </material>
    </visual>
  </link>
  <!-- Renamed due to extrinsic calibration -->
  <link name="imu_frame_uncalibrated">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="imu_frame_uncalibrated_frame" type="fixed">
    <origin rpy="5.31321e-16 -3.12873e-17 4.65401e-17" xyz="-0.0369749 -0.0474614 0.224"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="torso"/>
    <child link="imu_frame_uncalibrated"/>
  </joint>
  <link name="r_shoulder">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="-0.0135397 0.0284022 -1.54699e-06"/>
      <mass value="0.041445"/>
      <inertia ixx="1.85473e-05" ixy="7.63058e-06" ixz="-9.41386e-10" iyy="2.76649e-05" iyz="8.71825e-10" izz="3.49573e-05"/>
    </inertial>
    <visual>
      <origin rpy="-1.5708 2.89513e-24 1.5708" xyz="-0.02595 0.042 2.77556e-17"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/sea_connector.stl"/>
      </geometry>
      <material name="sea_connector_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 2.89513e-24 1.5708" xyz="-0.02845 0.042 2.78944e-17"/>
      <geometry>
        <cylinder length="0.005" radius="0.025"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 2.89513e-24 1.5708" xyz="-0.01695 0.042 8.32667e-17"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/sea_ninjaflex.stl"/>
      </geometry>
      <material name="sea_ninjaflex_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 2.89513e-24 1.5708" xyz="-0.02145 0.042 8.35165e-17"/>
      <geometry>
        <cylinder length="0.009" radius="0.025"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="2.4048e-34 -1.72563e-31 -1.5783e-33" xyz="0.0 0.0 2.77556e-17"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/shoulder_connector.stl"/>
      </geometry>
      <material name="shoulder_connector_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="2.4048e-34 -1.72563e-31 -1.5783e-33" xyz="-4.84753e-37 0.00075 2.77556e-17"/>
      <geometry>
        <box size="0.0639 0.0015 0.034"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="2.4048e-34 -1.72563e-31 -1.5783e-33" xyz="0.0312 0.0225 2.77556e-17"/>
      <geometry>
        <box size="0.0015 0.045 0.028"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="2.4048e-34 -1.72563e-31 -1.5783e-33" xyz="-0.0312 0.0225 2.77556e-17"/>
      <geometry>
        <box size="0.0015 0.045 0.028"/>
      </geometry>
    </collision>
  </link>
  <link name="r_upper_arm">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="9.77435e-05 -0.0325821 -0.0239229"/>
      <mass value="0.228498"/>
      <inertia ixx="0.000241455" ixy="8.09479e-07" ixz="7.57095e-08" iyy="0.000179491" iyz="-2.7985e-06" izz="0.000371127"/>
    </inertial>
    <visual>
      <origin rpy="-1.5708 4.16334e-16 -2.10942e-15" xyz="1.38778e-17 1.11022e-16 -0.0235"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-64-body.stl"/>
      </geometry>
      <material name="mx-64-body_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 4.16334e-16 -2.10942e-15" xyz="-2.31426e-17 -0.01755 -0.0235"/>
      <geometry>
        <box size="0.0402 0.041 0.0611"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 -1.5708 0.0" xyz="0.0265 -0.144 -0.0235"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/upper_arm.stl"/>
      </geometry>
      <material name="upper_arm_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.72085e-15 -1.5708 0.0" xyz="0.025125 -0.144 -0.0235"/>
      <geometry>
        <cylinder length="0.00225" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.72085e-15 -1.5708 0.0" xyz="0.025125 -0.014 -0.0235"/>
      <geometry>
        <cylinder length="0.00225" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 -1.5708 0.0" xyz="0.025125 -0.079 -0.0235"/>
      <geometry>
        <box size="0.04 0.00225 0.13"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 -8.88178e-16 1.5708" xyz="-0.0147 -0.0105 -0.0235"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/connector_shoulder.stl"/>
      </geometry>
      <material name="connector_shoulder_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 -8.88178e-16 1.5708" xyz="-0.01935 -0.0105 -0.0235"/>
      <geometry>
        <box size="0.036 0.04 0.0093"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 1.5708 0.0" xyz="-0.0265 -0.144 -0.0235"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/upper_arm.stl"/>
      </geometry>
      <material name="upper_arm_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.88738e-15 1.5708 0.0" xyz="-0.025125 -0.144 -0.0235"/>
      <geometry>
        <cylinder length="0.00225" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.88738e-15 1.5708 0.0" xyz="-0.025125 -0.014 -0.0235"/>
      <geometry>
        <cylinder length="0.00225" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 1.5708 0.0" xyz="-0.025125 -0.079 -0.0235"/>
      <geometry>
        <box size="0.04 0.00225 0.13"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.5708 -8.88178e-16 1.5708" xyz="0.0147 -0.0105 -0.0235"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/connector_shoulder.stl"/>
      </geometry>
      <material name="connector_shoulder_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 -8.88178e-16 1.5708" xyz="0.01935 -0.0105 -0.0235"/>
      <geometry>
        <box size="0.036 0.04 0.0093"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.72085e-15 -1.5708 0.0" xyz="0.024 -0.064 -0.038499"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/upper_arm_spacer.stl"/>
      </geometry>
      <material name="upper_arm_spacer_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.72085e-15 -1.5708 0.0" xyz="0.001 -0.0715 -0.023699"/>
      <geometry>
        <box size="0.0376 0.023 0.046"/>
      </geometry>
    </collision>
  </link>
  <link name="r_lower_arm">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.000436307 -0.0605126 -0.0235553"/>
      <mass value="0.207774"/>
      <inertia ixx="0.001088" ixy="-1.16188e-06" ixz="-5.01515e-09" iyy="8.90324e-05" iyz="-3.22666e-08" izz="0.00110076"/>
    </inertial>
    <visual>
      <origin rpy="-1.5708 -1.02349e-15 -3.14159" xyz="3.19189e-16 -0.163682 -0.0065"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/lower_arm.stl"/>
      </geometry>
      <material name="lower_arm_material">
        <color rgba="0.960784 0.960784 0.960784 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-8.99281e-15 -1.02349e-15 -3.14159" xyz="3.19651e-16 -0.163682 -0.0055"/>
      <geometry>
        <cylinder length="0.002" radius="0.04"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 -1.02349e-15 -3.14159" xyz="0.0015 -0.0631823 -0.0055"/>
      <geometry>
        <box size="0.044 0.002 0.145"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-8.99281e-15 -1.02349e-15 -3.14159" xyz="3.31308e-16 -0.193682 -0.0055"/>
      <geometry>
        <cylinder length="0.002" radius="0.032"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 -1.25729e-15 0.252688" xyz="-0.0282 -0.187682 -0.0055"/>
      <geometry>
        <box size="0.012 0.002 0.029"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 3.23926e-15 -0.252688" xyz="0.0282 -0.187682 -0.0055"/>
      <geometry>
        <box size="0.012 0.002 0.029"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 5.6205e-16 -5.30016e-31" xyz="0.0 -3.46945e-18 -0.0235"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-64-body.stl"/>
      </geometry>
      <material name="mx-64-body_material">
        <color rgba="0.960784 0.960784 0.960784 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 5.6205e-16 -5.30016e-31" xyz="-1.94844e-18 -0.01755 -0.0235"/>
      <geometry>
        <box size="0.0402 0.041 0.0611"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.5708 1.84661e-15 9.4369e-16" xyz="2.70617e-16 -0.163682 -0.0065"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/hand.stl"/>
      </geometry>
      <material name="hand_material">
        <color rgba="0.960784 0.960784 0.960784 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-3.14159 1.84661e-15 9.4369e-16" xyz="2.5077e-16 -0.163682 -0.0235"/>
      <geometry>
        <cylinder length="0.034" radius="0.04"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.14159 1.84661e-15 9.4369e-16" xyz="2.82411e-16 -0.193682 -0.0235"/>
      <geometry>
        <cylinder length="0.034" radius="0.032"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -3.66153e-15 2.8889" xyz="0.0282 -0.187682 -0.0235"/>
      <geometry>
        <box size="0.012 0.034 0.029"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 8.55892e-17 -2.8889" xyz="-0.0282 -0.187682 -0.0235"/>
      <geometry>
        <box size="0.012 0.034 0.029"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 -7.02563e-16 -3.14159" xyz="2.84495e-16 -0.163682 -0.0425"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/lower_arm.stl"/>
      </geometry>
      <material name="lower_arm_material">
        <color rgba="0.960784 0.960784 0.960784 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.4988e-14 -7.02563e-16 -3.14159" xyz="2.84495e-16 -0.163682 -0.0415"/>
      <geometry>
        <cylinder length="0.002" radius="0.04"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 -7.02563e-16 -3.14159" xyz="0.0015 -0.0631823 -0.0415"/>
      <geometry>
        <box size="0.044 0.002 0.145"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.4988e-14 -7.02563e-16 -3.14159" xyz="2.89491e-16 -0.193682 -0.0415"/>
      <geometry>
        <cylinder length="0.002" radius="0.032"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 -3.06687e-15 0.252688" xyz="-0.0282 -0.187682 -0.0415"/>
      <geometry>
        <box size="0.012 0.002 0.029"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 4.42737e-15 -0.252688" xyz="0.0282 -0.187682 -0.0415"/>
      <geometry>
        <box size="0.012 0.002 0.029"/>
      </geometry>
    </collision>
  </link>
  <link name="r_wrist">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="r_wrist_frame" type="fixed">
    <origin rpy="1.5708 7.31053e-15 -1.5708" xyz="3.1225e-16 -0.226182 -0.0235"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="r_lower_arm"/>
    <child link="r_wrist"/>
  </joint>
  <joint name="RElbow" type="revolute">
    <origin rpy="-1.5708 1.27676e-15 -1.5708" xyz="0.024 -0.144 -0.0235"/>
    <axis xyz="0.0 0.0 1.0"/>
    <parent link="r_upper_arm"/>
    <child link="r_lower_arm"/>
    <limit effort="7.3" lower="-0.78" upper="1.5708" velocity="8.17"/>
    <dynamics damping="0.65" friction="1.73"/>
  </joint>
  <joint name="RShoulderRoll" type="revolute">
    <origin rpy="1.5708 8.32338e-16 -1.5708" xyz="-0.01695 0.042 0.0"/>
    <axis xyz="-0.0 -0.0 -1.0"/>
    <parent link="r_shoulder"/>
    <child link="r_upper_arm"/>
    <limit effort="7.3" lower="-0.33" upper="3.1416" velocity="8.17"/>
    <dynamics damping="0.65" friction="1.73"/>
  </joint>
  <joint name="RShoulderPitch" type="revolute">
    <origin rpy="-4.34612e-17 1.66533e-15 -3.14159" xyz="-0.0015 -0.0765 0.2035"/>
    <axis xyz="-0.0 1.0 -0.0"/>
    <parent link="torso"/>
    <child link="r_shoulder"/>
    <limit effort="7.3" lower="-3.14159" upper="3.14159" velocity="8.17"/>
    <dynamics damping="0.65" friction="1.73"/>
  </joint>
  <link name="l_shoulder">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="-0.0135397 0.0284022 1.54699e-06"/>
      <mass value="0.041445"/>
      <inertia ixx="1.85473e-05" ixy="7.63058e-06" ixz="9.41386e-10" iyy="2.76649e-05" iyz="-8.71825e-10" izz="3.49573e-05"/>
    </inertial>
    <visual>
      <origin rpy="1.5708 2.69257e-16 -1.5708" xyz="-0.02595 0.042 -2.77556e-17"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/sea_connector.stl"/>
      </geometry>
      <material name="sea_connector_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 2.69257e-16 -1.5708" xyz="-0.02845 0.042 -2.77556e-17"/>
      <geometry>
        <cylinder length="0.005" radius="0.025"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="4.03198e-33 -5.25487e-46 -1.08705e-48" xyz="0.0 0.0 -2.77556e-17"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/shoulder_connector.stl"/>
      </geometry>
      <material name="shoulder_connector_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="4.03198e-33 -5.25487e-46 -1.08705e-48" xyz="2.51309e-51 0.00075 -2.77556e-17"/>
      <geometry>
        <box size="0.0639 0.0015 0.034"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="4.03198e-33 -5.25487e-46 -1.08705e-48" xyz="0.0312 0.0225 -2.77556e-17"/>
      <geometry>
        <box size="0.0015 0.045 0.028"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="4.03198e-33 -5.25487e-46 -1.08705e-48" xyz="-0.0312 0.0225 -2.77556e-17"/>
      <geometry>
        <box size="0.0015 0.045 0.028"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.5708 3.67828e-16 -1.5708" xyz="-0.01695 0.042 -5.55112e-17"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/sea_ninjaflex.stl"/>
      </geometry>
      <material name="sea_ninjaflex_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 3.67828e-16 -1.5708" xyz="-0.02145 0.042 -5.83823e-17"/>
      <geometry>
        <cylinder length="0.009" radius="0.025"/>
      </geometry>
    </collision>
  </link>
  <link name="l_upper_arm">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="9.77435e-05 -0.0325821 -0.0239229"/>
      <mass value="0.228498"/>
      <inertia ixx="0.000241455" ixy="8.09479e-07" ixz="7.57095e-08" iyy="0.000179491" iyz="-2.7985e-06" izz="0.000371127"/>
    </inertial>
    <visual>
      <origin rpy="-1.5708 -4.38538e-15 -2.0118e-29" xyz="0.0 2.77556e-17 -0.0235"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-64-body.stl"/>
      </geometry>
      <material name="mx-64-body_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 -4.38538e-15 -2.0118e-29" xyz="5.82097e-17 -0.01755 -0.0235"/>
      <geometry>
        <box size="0.0402 0.041 0.0611"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 3.44169e-15 1.5708" xyz="-0.0147 -0.0105 -0.0235"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/connector_shoulder.stl"/>
      </geometry>
      <material name="connector_shoulder_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 3.44169e-15 1.5708" xyz="-0.01935 -0.0105 -0.0235"/>
      <geometry>
        <box size="0.036 0.04 0.0093"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.5708 3.44169e-15 1.5708" xyz="0.0147 -0.0105 -0.0235"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/connector_shoulder.stl"/>
      </geometry>
      <material name="connector_shoulder_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 3.44169e-15 1.5708" xyz="0.01935 -0.0105 -0.0235"/>
      <geometry>
        <box size="0.036 0.04 0.0093"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="4.35589e-15 -1.5708 0.0" xyz="0.024 -0.064 -0.038499"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/upper_arm_spacer.stl"/>
      </geometry>
      <material name="upper_arm_spacer_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="4.35589e-15 -1.5708 0.0" xyz="0.001 -0.0715 -0.023699"/>
      <geometry>
        <box size="0.0376 0.023 0.046"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 1.5708 0.0" xyz="-0.0265 -0.144 -0.0235"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/upper_arm.stl"/>
      </geometry>
      <material name="upper_arm_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-4.35589e-15 1.5708 0.0" xyz="-0.025125 -0.144 -0.0235"/>
      <geometry>
        <cylinder length="0.00225" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-4.35589e-15 1.5708 0.0" xyz="-0.025125 -0.014 -0.0235"/>
      <geometry>
        <cylinder length="0.00225" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 1.5708 0.0" xyz="-0.025125 -0.079 -0.0235"/>
      <geometry>
        <box size="0.04 0.00225 0.13"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 -1.5708 0.0" xyz="0.0265 -0.144 -0.0235"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/upper_arm.stl"/>
      </geometry>
      <material name="upper_arm_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="4.35589e-15 -1.5708 0.0" xyz="0.025125 -0.144 -0.0235"/>
      <geometry>
        <cylinder length="0.00225" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="4.35589e-15 -1.5708 0.0" xyz="0.025125 -0.014 -0.0235"/>
      <geometry>
        <cylinder length="0.00225" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 -1.5708 0.0" xyz="0.025125 -0.079 -0.0235"/>
      <geometry>
        <box size="0.04 0.00225 0.13"/>
      </geometry>
    </collision>
  </link>
  <link name="l_lower_arm">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="-0.000436306 -0.0605126 -0.0235553"/>
      <mass value="0.207774"/>
      <inertia ixx="0.001088" ixy="-1.14836e-05" ixz="5.01178e-09" iyy="8.90324e-05" iyz="-3.22666e-08" izz="0.00110076"/>
    </inertial>
    <visual>
      <origin rpy="-1.5708 1.77494e-30 1.26218e-29" xyz="0.0 -1.73472e-18 -0.0235"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-64-body.stl"/>
      </geometry>
      <material name="mx-64-body_material">
        <color rgba="0.960784 0.960784 0.960784 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 1.77494e-30 1.26218e-29" xyz="6.42385e-29 -0.01755 -0.0235"/>
      <geometry>
        <box size="0.0402 0.041 0.0611"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.5708 -1.0102e-29 1.41995e-29" xyz="-6.93889e-18 -0.163682 -0.0405"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/lower_arm.stl"/>
      </geometry>
      <material name="lower_arm_material">
        <color rgba="0.960784 0.960784 0.960784 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-3.14159 -1.0102e-29 1.41995e-29" xyz="-6.93889e-18 -0.163682 -0.0415"/>
      <geometry>
        <cylinder length="0.002" radius="0.04"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -1.0102e-29 1.41995e-29" xyz="-0.0015 -0.0631823 -0.0415"/>
      <geometry>
        <box size="0.044 0.002 0.145"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.14159 -1.0102e-29 1.41995e-29" xyz="-1.19349e-17 -0.193682 -0.0415"/>
      <geometry>
        <cylinder length="0.002" radius="0.032"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -1.8682e-28 2.8889" xyz="0.0282 -0.187682 -0.0415"/>
      <geometry>
        <box size="0.012 0.002 0.029"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 2.06383e-28 -2.8889" xyz="-0.0282 -0.187682 -0.0415"/>
      <geometry>
        <box size="0.012 0.002 0.029"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 1.65734e-29 -3.14159" xyz="-8.32667e-17 -0.163682 -0.0405"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/hand.stl"/>
      </geometry>
      <material name="hand_material">
        <color rgba="0.960784 0.960784 0.960784 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-5.54302e-28 1.65734e-29 -3.14159" xyz="-8.32667e-17 -0.163682 -0.0235"/>
      <geometry>
        <cylinder length="0.034" radius="0.04"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-5.54302e-28 1.65734e-29 -3.14159" xyz="-8.32667e-17 -0.193682 -0.0235"/>
      <geometry>
        <cylinder length="0.034" radius="0.032"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 -1.54627e-28 0.252688" xyz="-0.0282 -0.187682 -0.0235"/>
      <geometry>
        <box size="0.012 0.034 0.029"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 1.22533e-28 -0.252688" xyz="0.0282 -0.187682 -0.0235"/>
      <geometry>
        <box size="0.012 0.034 0.029"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.5708 -1.65734e-29 4.01294e-27" xyz="-6.245e-17 -0.163682 -0.0045"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/lower_arm.stl"/>
      </geometry>
      <material name="lower_arm_material">
        <color rgba="0.960784 0.960784 0.960784 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-3.14159 -1.65734e-29 4.01294e-27" xyz="-6.245e-17 -0.163682 -0.0055"/>
      <geometry>
        <cylinder length="0.002" radius="0.04"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -1.65734e-29 4.01294e-27" xyz="-0.0015 -0.0631823 -0.0055"/>
      <geometry>
        <box size="0.044 0.002 0.145"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.14159 -1.65734e-29 4.01294e-27" xyz="-7.24421e-17 -0.193682 -0.0055"/>
      <geometry>
        <cylinder length="0.002" radius="0.032"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -1.23201e-28 2.8889" xyz="0.0282 -0.187682 -0.0055"/>
      <geometry>
        <box size="0.012 0.002 0.029"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 1.55295e-28 -2.8889" xyz="-0.0282 -0.187682 -0.0055"/>
      <geometry>
        <box size="0.012 0.002 0.029"/>
      </geometry>
    </collision>
  </link>
  <link name="l_wrist">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="l_wrist_frame" type="fixed">
    <origin rpy="-1.5708 1.69653e-16 -1.5708" xyz="-7.63278e-17 -0.225182 -0.0235"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="l_lower_arm"/>
    <child link="l_wrist"/>
  </joint>
  <joint name="LElbow" type="revolute">
    <origin rpy="-1.5708 3.08909e-14 1.5708" xyz="-0.024 -0.144 -0.0235"/>
    <axis xyz="0.0 0.0 1.0"/>
    <parent link="l_upper_arm"/>
    <child link="l_lower_arm"/>
    <limit effort="7.3" lower="-1.5708" upper="0.78" velocity="8.17"/>
    <dynamics damping="0.65" friction="1.73"/>
  </joint>
  <joint name="LShoulderRoll" type="revolute">
    <origin rpy="-1.5708 -5.19331e-15 1.5708" xyz="-0.01695 0.042 -2.77556e-17"/>
    <axis xyz="-0.0 -0.0 -1.0"/>
    <parent link="l_shoulder"/>
    <child link="l_upper_arm"/>
    <limit effort="7.3" lower="-3.1416" upper="0.33" velocity="8.17"/>
    <dynamics damping="0.65" friction="1.73"/>
  </joint>
  <joint name="LShoulderPitch" type="revolute">
    <origin rpy="-3.14159 1.66533e-16 3.14159" xyz="-0.0015 0.0765 0.2035"/>
    <axis xyz="-0.0 1.0 -0.0"/>
    <parent link="torso"/>
    <child link="l_shoulder"/>
    <limit effort="7.3" lower="-3.14159" upper="3.14159" velocity="8.17"/>
    <dynamics damping="0.65" friction="1.73"/>
  </joint>
  <link name="r_hip_1">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="1.20984e-11 0.010315 -1.06799e-07"/>
      <mass value="0.0689735"/>
      <inertia ixx="2.18955e-05" ixy="-2.44475e-14" ixz="3.06793e-15" iyy="0.00010714" iyz="-6.56688e-11" izz="0.000110523"/>
    </inertial>
    <visual>
      <origin rpy="-5.5278e-33 -0.0 0.0" xyz="0.0 -0.0006 -0.018"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/hip_u_connector.stl"/>
      </geometry>
      <material name="hip_u_connector_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 1.5708 0.0" xyz="0.0 0.0014 3.46945e-18"/>
      <geometry>
        <box size="0.036 0.1 0.004"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 1.5708 0.0" xyz="-0.048 0.0259 3.46945e-18"/>
      <geometry>
        <box size="0.0260229 0.004 0.053"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 1.5708 0.0" xyz="0.048 0.0259 3.46945e-18"/>
      <geometry>
        <box size="0.0260229 0.004 0.053"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 1.5708 0.0" xyz="0.0 -0.0006 0.002"/>
      <geometry>
        <cylinder length="0.004" radius="0.025"/>
      </geometry>
    </collision>
  </link>
  <link name="r_hip_2">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="1.38724e-05 -0.0155281 -0.0486407"/>
      <mass value="0.319807"/>
      <inertia ixx="0.000268627" ixy="6.08561e-08" ixz="6.67248e-07" iyy="0.000268049" iyz="3.87608e-06" izz="0.000121331"/>
    </inertial>
    <visual>
      <origin rpy="-1.5708 4.34181e-16 -6.8556e-16" xyz="6.93889e-18 0.0 -0.026"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-106_body.stl"/>
      </geometry>
      <material name="mx-106_body_material">
        <color rgba="0.262745 0.282353 0.301961 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 4.34181e-16 -6.8556e-16" xyz="-4.16733e-18 -0.01805 -0.026"/>
      <geometry>
        <box size="0.0402 0.046 0.0651"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-3.14159 -3.01408e-17 1.5708" xyz="-0.0145 -0.021 -0.043"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/motor_connector.stl"/>
      </geometry>
      <material name="motor_connector_material">
        <color rgba="0.262745 0.282353 0.301961 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-3.14159 -3.01408e-17 1.5708" xyz="-0.0175 -0.007 -0.04585"/>
      <geometry>
        <box size="0.028 0.006 0.0057"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.14159 -3.01408e-17 1.5708" xyz="-0.01875 -0.007 -0.05165"/>
      <geometry>
        <box size="0.028 0.0035 0.0059"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="2.03474e-16 7.21579e-17 -3.14159" xyz="0.014 0.0105 -0.0892"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/thrustbearingholder.stl"/>
      </geometry>
      <material name="thrustbearingholder_material">
        <color rgba="0.262745 0.282353 0.301961 1.0"/>
      </material>
    </visual>
    <visual>
      <origin rpy="-3.14159 -2.1475e-16 -1.5708" xyz="0.0145 0.007 -0.043"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/motor_connector.stl"/>
      </geometry>
      <material name="motor_connector_material">
        <color rgba="0.262745 0.282353 0.301961 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-3.14159 -2.1475e-16 -1.5708" xyz="0.0175 -0.007 -0.04585"/>
      <geometry>
        <box size="0.028 0.006 0.0057"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.14159 -2.1475e-16 -1.5708" xyz="0.01875 -0.007 -0.05165"/>
      <geometry>
        <box size="0.028 0.0035 0.0059"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 -1.5708 0.0" xyz="-4.44089e-15 -1.11022e-16 -0.0691"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-106_body.stl"/>
      </geometry>
      <material name="mx-106_body_material">
        <color rgba="0.262745 0.282353 0.301961 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 -1.5708 0.0" xyz="-4.45282e-15 -0.01805 -0.0691"/>
      <geometry>
        <box size="0.0402 0.046 0.0651"/>
      </geometry>
    </collision>
  </link>
  <link name="r_upper_leg">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.00493985 -0.0283223 -0.133144"/>
      <mass value="0.242311"/>
      <inertia ixx="0.000501721" ixy="8.33582e-06" ixz="1.67743e-05" iyy="0.000458929" iyz="-4.68914e-06" izz="0.000113409"/>
    </inertial>
    <visual>
      <origin rpy="-1.5708 -0.523599 3.14159" xyz="0.0182355 -0.0226528 -0.130164"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/knee_connector.stl"/>
      </geometry>
      <material name="knee_connector_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 -0.523599 3.14159" xyz="0.0157399 -0.04075 -0.134486"/>
      <geometry>
        <box size="0.042 0.0179826 0.0245"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 -0.523599 3.14159" xyz="0.0140324 -0.051 -0.137444"/>
      <geometry>
        <box size="0.034 0.0248125 0.004"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="2.67816e-33 1.87111e-31 -7.84766e-32" xyz="-3.46945e-18 0.002 0.0"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/upper_leg.stl"/>
      </geometry>
      <material name="upper_leg_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 1.87111e-31 -7.84766e-32" xyz="-3.46945e-18 0.001 -2.67816e-36"/>
      <geometry>
        <cylinder length="0.002" radius="0.018"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 1.87111e-31 -7.84766e-32" xyz="0.009329 0.001 -0.143"/>
      <geometry>
        <cylinder length="0.002" radius="0.01"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 1.87111e-31 -7.84766e-32" xyz="0.0148403 0.001 -0.132659"/>
      <geometry>
        <cylinder length="0.002" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="2.77263e-33 -0.261799 -7.91942e-32" xyz="0.00259365 0.001 -0.0830903"/>
      <geometry>
        <box size="0.038 0.002 0.102099"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.14159 0.261799 3.14159" xyz="0.00161489 0.001 -0.0253454"/>
      <geometry>
        <box size="0.01 0.002 0.01"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 1.87111e-31 -7.84766e-32" xyz="0.009329 0.001 -0.143"/>
      <geometry>
        <cylinder length="0.002" radius="0.01"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 1.87111e-31 -7.84766e-32" xyz="-0.00400978 0.001 -0.00242195"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 1.87111e-31 -7.84766e-32" xyz="-0.00770728 0.001 -0.00682845"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 1.87111e-31 -7.84766e-32" xyz="-0.0105834 0.001 -0.0118101"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 1.87111e-31 -7.84766e-32" xyz="-0.0125508 0.001 -0.0172154"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 1.87111e-31 -7.84766e-32" xyz="-0.0135497 0.001 -0.0228803"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 1.87111e-31 -7.84766e-32" xyz="-0.0135497 0.001 -0.0286326"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 1.87111e-31 -7.84766e-32" xyz="-0.0125508 0.001 -0.0342975"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 -0.523599 3.14159" xyz="-2.3657e-07 -0.052 -3.21056e-07"/>
      <geometry>
        <cylinder length="0.002" radius="0.018"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 -0.523599 3.14159" xyz="-0.00392295 -0.0265 -0.169043"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/xh-540.stl"/>
      </geometry>
      <material name="xh-540_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 -0.523599 3.14159" xyz="0.00382705 -0.0265 -0.15562"/>
      <geometry>
        <box size="0.034 0.0585 0.044"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.5708 -1.25941e-15 -6.88035e-16" xyz="0.014 -0.055 -0.138"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/spring_holder_upper.stl"/>
      </geometry>
      <material name="spring_holder_upper_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 -1.25941e-15 -6.88035e-16" xyz="0.014 -0.066 -0.138"/>
      <geometry>
        <cylinder length="0.022" radius="0.014"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 -0.523599 3.14159" xyz="-2.3657e-07 -0.001 -3.21056e-07"/>
      <geometry>
        <cylinder length="0.002" radius="0.018"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="8.32667e-17 -8.32667e-17 -7.99057e-16" xyz="-3.46945e-18 -0.053 -6.93889e-18"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/upper_leg.stl"/>
      </geometry>
      <material name="upper_leg_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 -8.32667e-17 -7.99057e-16" xyz="-2.8302e-18 -0.054 -7.02216e-18"/>
      <geometry>
        <cylinder length="0.002" radius="0.018"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -8.32667e-17 -7.99057e-16" xyz="0.009329 -0.054 -0.143"/>
      <geometry>
        <cylinder length="0.002" radius="0.01"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -8.32667e-17 -7.99057e-16" xyz="0.0148403 -0.054 -0.132659"/>
      <geometry>
        <cylinder length="0.002" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="8.6204e-17 -0.261799 -7.71168e-16" xyz="0.00259365 -0.054 -0.0830903"/>
      <geometry>
        <box size="0.038 0.002 0.102099"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.14159 0.261799 3.14159" xyz="0.00161489 -0.054 -0.0253454"/>
      <geometry>
        <box size="0.01 0.002 0.01"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -8.32667e-17 -7.99057e-16" xyz="0.009329 -0.054 -0.143"/>
      <geometry>
        <cylinder length="0.002" radius="0.01"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -8.32667e-17 -7.99057e-16" xyz="-0.00400978 -0.054 -0.00242195"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -8.32667e-17 -7.99057e-16" xyz="-0.00770728 -0.054 -0.00682845"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -8.32667e-17 -7.99057e-16" xyz="-0.0105834 -0.054 -0.0118101"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -8.32667e-17 -7.99057e-16" xyz="-0.0125508 -0.054 -0.0172154"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -8.32667e-17 -7.99057e-16" xyz="-0.0135497 -0.054 -0.0228803"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -8.32667e-17 -7.99057e-16" xyz="-0.0135497 -0.054 -0.0286326"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -8.32667e-17 -7.99057e-16" xyz="-0.0125508 -0.054 -0.0342975"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 0.523599 -7.03051e-16" xyz="0.0186686 -0.0303472 -0.130414"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/knee_connector.stl"/>
      </geometry>
      <material name="knee_connector_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 0.523599 -7.03051e-16" xyz="0.0161729 -0.01225 -0.134736"/>
      <geometry>
        <box size="0.042 0.0179826 0.0245"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 0.523599 -7.03051e-16" xyz="0.0144654 -0.00200004 -0.137694"/>
      <geometry>
        <box size="0.034 0.0248125 0.004"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.5708 0.261799 3.14159" xyz="0.0220754 -0.053 -0.0939778"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/upper_leg_spacer.stl"/>
      </geometry>
      <material name="upper_leg_spacer_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 0.261799 3.14159" xyz="0.00281079 -0.0265 -0.0836106"/>
      <geometry>
        <box size="0.03515 0.038 0.053"/>
      </geometry>
    </collision>
  </link>
  <link name="r_lower_leg">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.00142428 0.0183569 -0.0617082"/>
      <mass value="0.0880635"/>
      <inertia ixx="0.000284456" ixy="8.11186e-07" ixz="-8.85963e-06" iyy="0.000238908" iyz="2.73593e-05" izz="7.56932e-05"/>
    </inertial>
    <visual>
      <origin rpy="-1.29858e-17 1.20206e-16 -1.87639e-31" xyz="0.02797 0.068019 -0.15413"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/knee_spacer.stl"/>
      </geometry>
      <material name="knee_spacer_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 1.20206e-16 -1.87639e-31" xyz="4.35337e-09 0.049 -2.49321e-07"/>
      <geometry>
        <cylinder length="0.0015" radius="0.018"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.29858e-17 3.88714e-17 3.24404e-33" xyz="4.3715e-16 0.0525 -0.17"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/lower_leg.stl"/>
      </geometry>
      <material name="lower_leg_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 3.88714e-17 3.24404e-33" xyz="4.38382e-16 0.0515 -0.17"/>
      <geometry>
        <cylinder length="0.002" radius="0.018"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 3.88714e-17 3.24404e-33" xyz="-4.51635e-17 0.0515 8.32667e-17"/>
      <geometry>
        <cylinder length="0.002" radius="0.018"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 3.88714e-17 3.24404e-33" xyz="-0.004 0.0515 -0.165"/>
      <geometry>
        <cylinder length="0.002" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 3.88714e-17 3.24404e-33" xyz="0.004 0.0515 -0.005"/>
      <geometry>
        <cylinder length="0.002" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.30354e-17 0.0872664 -2.27771e-16" xyz="-9.2229e-05 0.0515 -0.085786"/>
      <geometry>
        <box size="0.034 0.002 0.16"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.4561e-17 4.65191e-17 3.07336e-31" xyz="6.93889e-18 -0.0015 -0.17"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/lower_leg.stl"/>
      </geometry>
      <material name="lower_leg_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 4.65191e-17 3.07336e-31" xyz="6.93889e-18 -0.0025 -0.17"/>
      <geometry>
        <cylinder length="0.002" radius="0.018"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 4.65191e-17 3.07336e-31" xyz="1.33524e-17 -0.0025 2.77556e-17"/>
      <geometry>
        <cylinder length="0.002" radius="0.018"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 4.65191e-17 3.07336e-31" xyz="-0.004 -0.0025 -0.165"/>
      <geometry>
        <cylinder length="0.002" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 4.65191e-17 3.07336e-31" xyz="0.004 -0.0025 -0.005"/>
      <geometry>
        <cylinder length="0.002" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.46166e-17 0.0872664 1.27392e-18" xyz="-9.2229e-05 -0.0025 -0.085786"/>
      <geometry>
        <box size="0.034 0.002 0.16"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.5708 1.48353 3.14159" xyz="-0.00951565 -0.0015 -0.03402"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/lower_leg_spacer.stl"/>
      </geometry>
      <material name="lower_leg_spacer_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 1.48353 3.14159" xyz="0.00253479 0.024 -0.0569148"/>
      <geometry>
        <box size="0.064485 0.0335 0.051"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="7.13209e-18 -5.78502e-18 -2.31072e-30" xyz="2.96985e-15 -0.0035 -0.17"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/springholder_new.stl"/>
      </geometry>
      <material name="springholder_new_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 -5.78502e-18 -2.31072e-30" xyz="5.30114e-15 -0.024 1.00475e-14"/>
      <geometry>
        <cylinder length="0.003" radius="0.0165"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -5.78502e-18 -2.31072e-30" xyz="5.30994e-15 -0.01435 1.00475e-14"/>
      <geometry>
        <cylinder length="0.0163" radius="0.0105"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="3.14159 -0.174533 3.14159" xyz="0.0202407 0.0033 0.0613528"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/spring_holder_lower.stl"/>
      </geometry>
      <material name="spring_holder_lower_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="3.14159 -0.0872665 3.14159" xyz="0.0125977 -0.00805 -0.0413085"/>
      <geometry>
        <box size="0.014 0.0091 0.031"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-6.57331e-32 -8.99202e-18 -8.70947e-32" xyz="0.02797 0.017519 -0.15413"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/knee_spacer.stl"/>
      </geometry>
      <material name="knee_spacer_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 -8.99202e-18 -8.70947e-32" xyz="4.35337e-09 -0.00150002 -2.49321e-07"/>
      <geometry>
        <cylinder length="0.0015" radius="0.018"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="4.49839e-17 -5.78502e-18 4.78903e-30" xyz="1.38778e-17 -0.0035 0.0"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/springholder_bottom.stl"/>
      </geometry>
      <material name="springholder_bottom_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 -5.78502e-18 4.78903e-30" xyz="1.88287e-17 -0.0035 0.00135"/>
      <geometry>
        <cylinder length="0.0027" radius="0.015"/>
      </geometry>
    </collision>
  </link>
  <link name="r_ankle">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="-0.0204557 -0.0155281 -0.0260036"/>
      <mass value="0.319807"/>
      <inertia ixx="0.000116775" ixy="-4.53798e-06" ixz="6.10986e-07" iyy="0.000268473" iyz="-7.45081e-07" izz="0.000272856"/>
    </inertial>
    <visual>
      <origin rpy="1.5708 8.07766e-17 1.5708" xyz="-0.0261 -0.021 -0.0405"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/motor_connector.stl"/>
      </geometry>
      <material name="motor_connector_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 8.07766e-17 1.5708" xyz="-0.02325 -0.007 -0.0435"/>
      <geometry>
        <box size="0.028 0.006 0.0057"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 8.07766e-17 1.5708" xyz="-0.01745 -0.007 -0.04475"/>
      <geometry>
        <box size="0.028 0.0035 0.0059"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 -1.5708 0.0" xyz="-0.0431 -5.55112e-17 -0.026"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-106_body.stl"/>
      </geometry>
      <material name="mx-106_body_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 -1.5708 0.0" xyz="-0.0431 -0.01805 -0.026"/>
      <geometry>
        <box size="0.0402 0.046 0.0651"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 -1.33068e-15 -1.5708" xyz="-0.0261 0.007 -0.0115"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/motor_connector.stl"/>
      </geometry>
      <material name="motor_connector_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 -1.33068e-15 -1.5708" xyz="-0.02325 -0.007 -0.0085"/>
      <geometry>
        <box size="0.028 0.006 0.0057"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 -1.33068e-15 -1.5708" xyz="-0.01745 -0.007 -0.00725"/>
      <geometry>
        <box size="0.028 0.0035 0.0059"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="3.14159 1.5708 0.0" xyz="0.0201 0.0105 -0.0109"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/thrustbearingholder.stl"/>
      </geometry>
      <material name="thrustbearingholder_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <visual>
      <origin rpy="-1.5708 3.4122e-32 1.32553e-17" xyz="1.38778e-17 -5.55112e-17 -0.026"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-106_body.stl"/>
      </geometry>
      <material name="mx-106_body_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 3.4122e-32 1.32553e-17" xyz="2.15684e-17 -0.01805 -0.026"/>
      <geometry>
        <box size="0.0402 0.046 0.0651"/>
      </geometry>
    </collision>
  </link>
  <link name="r_foot">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0119697 0.0911089 -0.0298585"/>
      <mass value="0.26824"/>
      <inertia ixx="0.000884107" ixy="-3.29345e-05" ixz="5.01436e-06" iyy="0.00031783" iyz="-1.77693e-05" izz="0.00115364"/>
    </inertial>
    <visual>
      <origin rpy="-3.52812e-15 1.12974e-16 -1.00224e-17" xyz="-0.03 0.0065 -0.034"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/load_cell.stl"/>
      </geometry>
      <material name="load_cell_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-3.52812e-15 1.12974e-16 -1.00224e-17" xyz="-0.03 0.0065 -0.032"/>
      <geometry>
        <box size="0.008 0.04 0.004"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="5.20592e-17 -2.1633e-18 2.92836e-19" xyz="-6.93889e-18 0.046 -0.036"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/ankle.stl"/>
      </geometry>
      <material name="ankle_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="5.20592e-17 -2.1633e-18 2.92836e-19" xyz="-6.93673e-18 0.046 -0.034"/>
      <geometry>
        <box size="0.048 0.1 0.004"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="5.20592e-17 -2.1633e-18 2.92836e-19" xyz="-6.87261e-18 0.094 -0.011"/>
      <geometry>
        <box size="0.021 0.004 0.05"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="5.20592e-17 -2.1633e-18 2.92836e-19" xyz="-6.9512e-18 -0.002 -0.011"/>
      <geometry>
        <box size="0.021 0.004 0.05"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="5.20592e-17 -2.1633e-18 2.92836e-19" xyz="-6.97387e-18 -0.002 -0.032"/>
      <geometry>
        <box size="0.048 0.004 0.008"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="5.48556e-17 0.320679 4.65142e-18" xyz="-0.0104 -0.002 -0.0093"/>
      <geometry>
        <box size="0.014 0.004 0.0442561"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="5.48556e-17 -0.320679 -4.06575e-18" xyz="0.0104 -0.002 -0.0093"/>
      <geometry>
        <box size="0.014 0.004 0.0442561"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="5.48556e-17 0.320679 4.65142e-18" xyz="-0.0104 0.094 -0.0093"/>
      <geometry>
        <box size="0.014 0.004 0.0442561"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="5.48556e-17 -0.320679 -4.06575e-18" xyz="0.0104 0.094 -0.0093"/>
      <geometry>
        <box size="0.014 0.004 0.0442561"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="5.20592e-17 -2.1633e-18 2.92836e-19" xyz="-6.89528e-18 0.094 -0.032"/>
      <geometry>
        <box size="0.048 0.004 0.008"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-3.52812e-15 1.12974e-16 -1.00224e-17" xyz="0.06 0.1635 -0.034"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/load_cell.stl"/>
      </geometry>
      <material name="load_cell_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-3.52812e-15 1.12974e-16 -1.00224e-17" xyz="0.06 0.1635 -0.032"/>
      <geometry>
        <box size="0.008 0.04 0.004"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-2.92213e-15 1.32096e-19 -1.13088e-17" xyz="-0.03 0.1635 -0.034"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/load_cell.stl"/>
      </geometry>
      <material name="load_cell_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-2.92213e-15 1.32096e-19 -1.13088e-17" xyz="-0.03 0.1635 -0.032"/>
      <geometry>
        <box size="0.008 0.04 0.004"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.35293e-15 -2.61682e-15 -1.5708" xyz="-0.145 0.085 -0.0395"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/foot_printed_right.stl"/>
      </geometry>
      <material name="foot_printed_right_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.35293e-15 -2.61682e-15 -1.5708" xyz="0.015 0.092 -0.03775"/>
      <geometry>
        <box size="0.154 0.106 0.0035"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.35293e-15 -2.61682e-15 -1.5708" xyz="0.015 0.0055 -0.03775"/>
      <geometry>
        <box size="0.019 0.078 0.0035"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.35293e-15 -2.61682e-15 -1.5708" xyz="0.015 0.177 -0.03775"/>
      <geometry>
        <box size="0.016 0.078 0.0035"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.35293e-15 -2.61682e-15 -1.5708" xyz="-0.03 0.085 -0.0325"/>
      <geometry>
        <box size="0.14 0.016 0.007"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.35293e-15 -2.61682e-15 -1.5708" xyz="0.06 0.1155 -0.0325"/>
      <geometry>
        <box size="0.079 0.016 0.007"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.35293e-15 -2.61682e-15 -1.5708" xyz="0.046 0.025 -0.0325"/>
      <geometry>
        <box size="0.02 0.044 0.007"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.35293e-15 -2.61682e-15 -1.5708" xyz="0.046 0.086 -0.0325"/>
      <geometry>
        <box size="0.02 0.044 0.007"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-7.26031e-15 9.3687e-16 3.14159" xyz="0.06 0.0065 -0.034"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/load_cell.stl"/>
      </geometry>
      <material name="load_cell_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-7.26031e-15 9.3687e-16 3.14159" xyz="0.06 0.0065 -0.032"/>
      <geometry>
        <box size="0.008 0.04 0.004"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.42744e-16 -6.57336e-16 -1.5708" xyz="0.0234568 0.0618337 -0.0463905"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/foot_cover.stl"/>
      </geometry>
      <material name="foot_cover_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.42744e-16 -6.57336e-16 -1.5708" xyz="0.0149998 0.120225 -0.0192245"/>
      <geometry>
        <box size="0.04 0.106 0.019"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.14159 0.489949 1.5708" xyz="0.0149998 0.1625 -0.0232245"/>
      <geometry>
        <box size="0.051 0.074 0.002"/>
      </geometry>
    </collision>
  </link>
  <link name="r_sole">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="r_sole_frame" type="fixed">
    <origin rpy="-4.1858e-16 2.36866e-15 1.5708" xyz="0.0152219 0.0907683 -0.0529"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="r_foot"/>
    <child link="r_sole"/>
  </joint>
  <link name="r_toe">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="r_toe_frame" type="fixed">
    <origin rpy="-1.35775e-15 2.56512e-15 1.5708" xyz="0.015 0.1845 -0.03775"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="r_foot"/>
    <child link="r_toe"/>
  </joint>
  <link name="rlb">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="1.39932e-17 0.000155519 -0.00775879"/>
      <mass value="0.00165976"/>
      <inertia ixx="4.3352e-08" ixy="-3.37492e-26" ixz="6.89534e-25" iyy="4.44049e-08" iyz="-1.0993e-09" izz="3.04397e-08"/>
    </inertial>
    <visual>
      <origin rpy="3.23006e-18 -1.19123e-17 2.03698e-19" xyz="1.38778e-17 0.0 -0.01"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/flex_stollen.stl"/>
      </geometry>
      <material name="flex_stollen_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="3.23006e-18 -1.19123e-17 2.03698e-19" xyz="1.39155e-17 4.95295e-21 -0.005"/>
      <geometry>
        <cylinder length="0.01" radius="0.006"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.23006e-18 -1.19123e-17 2.03698e-19" xyz="1.38778e-17 0.0 -0.01"/>
      <geometry>
        <sphere radius="0.006"/>
      </geometry>
    </collision>
  </link>
  <link name="r_cleat_l_back">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="r_cleat_l_back_frame" type="fixed">
    <origin rpy="-1.17224e-15 -1.58433e-17 -3.14159" xyz="0.0 -0.0005 -0.014"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="rlb"/>
    <child link="r_cleat_l_back"/>
  </joint>
  <joint name="RLB" type="fixed">
    <origin rpy="-2.99252e-16 -3.15564e-16 -1.5708" xyz="-0.03 -0.007 -0.034"/>
    <axis xyz="0.0 1.22465e-16 1.0"/>
    <parent link="r_foot"/>
    <child link="rlb"/>
    <limit effort="0.0" lower="0" upper="0" velocity="0.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="rlf">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="-1.36915e-17 0.000155519 -0.00775879"/>
      <mass value="0.00165976"/>
      <inertia ixx="4.3352e-08" ixy="9.47585e-26" ixz="8.92562e-25" iyy="4.44049e-08" iyz="-1.0993e-09" izz="3.04397e-08"/>
    </inertial>
    <visual>
      <origin rpy="-3.73069e-18 2.62616e-17 -9.07888e-20" xyz="-1.38778e-17 0.0 -0.01"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/flex_stollen.stl"/>
      </geometry>
      <material name="flex_stollen_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-3.73069e-18 2.62616e-17 -9.07888e-20" xyz="-1.36827e-17 -5.81894e-21 -0.005"/>
      <geometry>
        <cylinder length="0.01" radius="0.006"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.73069e-18 2.62616e-17 -9.07888e-20" xyz="-1.38778e-17 0.0 -0.01"/>
      <geometry>
        <sphere radius="0.006"/>
      </geometry>
    </collision>
  </link>
  <link name="r_cleat_l_front">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="r_cleat_l_front_frame" type="fixed">
    <origin rpy="2.44346e-16 2.736e-16 -3.14159" xyz="-1.38778e-17 -0.0005 -0.014"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="rlf"/>
    <child link="r_cleat_l_front"/>
  </joint>
  <joint name="RLF" type="fixed">
    <origin rpy="-1.37387e-15 4.73288e-16 -1.5708" xyz="-0.03 0.177 -0.034"/>
    <axis xyz="0.0 1.22465e-16 1.0"/>
    <parent link="r_foot"/>
    <child link="rlf"/>
    <limit effort="0.0" lower="0" upper="0" velocity="0.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="rrf">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="-4.15201e-17 0.000155519 -0.00775879"/>
      <mass value="0.00165976"/>
      <inertia ixx="4.3352e-08" ixy="-1.71608e-26" ixz="2.07716e-24" iyy="4.44049e-08" iyz="-1.0993e-09" izz="3.04397e-08"/>
    </inertial>
    <visual>
      <origin rpy="-2.05778e-18 -5.89301e-17 1.25017e-18" xyz="-4.16334e-17 1.38778e-17 -0.01"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/flex_stollen.stl"/>
      </geometry>
      <material name="flex_stollen_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-2.05778e-18 -5.89301e-17 1.25017e-18" xyz="-4.16005e-17 1.38593e-17 -0.005"/>
      <geometry>
        <cylinder length="0.01" radius="0.006"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-2.05778e-18 -5.89301e-17 1.25017e-18" xyz="-4.16334e-17 1.38778e-17 -0.01"/>
      <geometry>
        <sphere radius="0.006"/>
      </geometry>
    </collision>
  </link>
  <link name="r_cleat_r_front">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="r_cleat_r_front_frame" type="fixed">
    <origin rpy="6.44157e-16 8.47782e-16 -3.14159" xyz="-6.93889e-17 -0.0005 -0.014"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="rrf"/>
    <child link="r_cleat_r_front"/>
  </joint>
  <joint name="RRF" type="fixed">
    <origin rpy="1.04209e-15 -2.09028e-15 -1.5708" xyz="0.06 0.177 -0.034"/>
    <axis xyz="0.0 1.22465e-16 1.0"/>
    <parent link="r_foot"/>
    <child link="rrf"/>
    <limit effort="0.0" lower="0" upper="0" velocity="0.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="rrb">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="-1.37337e-17 0.000155519 -0.00775879"/>
      <mass value="0.00165976"/>
      <inertia ixx="4.3352e-08" ixy="-5.41947e-26" ixz="3.45502e-24" iyy="4.44049e-08" iyz="-1.0993e-09" izz="3.04397e-08"/>
    </inertial>
    <visual>
      <origin rpy="3.60539e-18 -8.45708e-17 1.33887e-18" xyz="-1.38778e-17 0.0 -0.01"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/flex_stollen.stl"/>
      </geometry>
      <material name="flex_stollen_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="3.60539e-18 -8.45708e-17 1.33887e-18" xyz="-1.3776e-17 -5.86161e-21 -0.005"/>
      <geometry>
        <cylinder length="0.01" radius="0.006"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.60539e-18 -8.45708e-17 1.33887e-18" xyz="-1.38778e-17 0.0 -0.01"/>
      <geometry>
        <sphere radius="0.006"/>
      </geometry>
    </collision>
  </link>
  <link name="r_cleat_r_back">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="r_cleat_r_back_frame" type="fixed">
    <origin rpy="3.0848e-17 -1.36062e-15 3.14159" xyz="-1.38778e-17 -0.0005 -0.014"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="rrb"/>
    <child link="r_cleat_r_back"/>
  </joint>
  <joint name="RRB" type="fixed">
    <origin rpy="-1.81929e-15 5.34084e-15 -1.5708" xyz="0.06 -0.007 -0.034"/>
    <axis xyz="0.0 1.22465e-16 1.0"/>
    <parent link="r_foot"/>
    <child link="rrb"/>
    <limit effort="0.0" lower="0" upper="0" velocity="0.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="RAnkleRoll" type="revolute">
    <origin rpy="-1.46564e-14 1.54833 -1.5708" xyz="-0.0691 -1.11022e-16 -0.026"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <parent link="r_ankle"/>
    <child link="r_foot"/>
    <limit effort="10" lower="-1.4" upper="1.58" velocity="5.76"/>
    <dynamics damping="1.23" friction="2.55"/>
  </joint>
  <joint name="RAnklePitch" type="revolute">
    <origin rpy="-1.5708 4.23642e-15 1.2925e-15" xyz="4.16334e-16 0.0505 -0.17"/>
    <axis xyz="-0.0 -0.0 -1.0"/>
    <parent link="r_lower_leg"/>
    <child link="r_ankle"/>
    <limit effort="10" lower="-0.37" upper="1.42" velocity="5.76"/>
    <dynamics damping="1.23" friction="2.55"/>
  </joint>
  <joint name="RKnee" type="revolute">
    <origin rpy="1.05132e-15 -0.261799 -2.52921e-15" xyz="-0.00392295 -0.051 -0.169043"/>
    <axis xyz="-0.0 -1.0 -0.0"/>
    <parent link="r_upper_leg"/>
    <child link="r_lower_leg"/>
    <limit effort="12.9" lower="-2.8" upper="0.2" velocity="3.87"/>
    <dynamics damping="2.92" friction="1.49"/>
  </joint>
  <joint name="RHipPitch" type="revolute">
    <origin rpy="-1.5708 1.5708 0.0" xyz="-0.0265 -9.71445e-17 -0.0691"/>
    <axis xyz="-0.0 1.0 -0.0"/>
    <parent link="r_hip_2"/>
    <child link="r_upper_leg"/>
    <limit effort="10" lower="-2.77" upper="0.79" velocity="5.76"/>
    <dynamics damping="1.23" friction="2.55"/>
  </joint>
  <joint name="RHipRoll" type="revolute">
    <origin rpy="-3.14159 1.5708 0.0" xyz="-0.046 0.0414 6.93889e-18"/>
    <axis xyz="-0.0 -0.0 -1.0"/>
    <parent link="r_hip_1"/>
    <child link="r_hip_2"/>
    <limit effort="10" lower="-1.9" upper="1.6" velocity="5.76"/>
    <dynamics damping="1.23" friction="2.55"/>
  </joint>
  <joint name="RHipYaw" type="revolute">
    <origin rpy="-1.5708 -0.0 0.0" xyz="7.99361e-15 -0.055 4.68375e-17"/>
    <axis xyz="-0.0 1.0 -0.0"/>
    <parent link="torso"/>
    <child link="r_hip_1"/>
    <limit effort="10" lower="-1.5708" upper="1.5708" velocity="5.76"/>
    <dynamics damping="1.23" friction="2.55"/>
  </joint>
  <link name="l_hip_1">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="1.20984e-11 0.010315 -1.06799e-07"/>
      <mass value="0.0689735"/>
      <inertia ixx="2.18955e-05" ixy="-2.44475e-14" ixz="3.06793e-15" iyy="0.00010714" iyz="-6.56688e-11" izz="0.000110523"/>
    </inertial>
    <visual>
      <origin rpy="0.0 -0.0 0.0" xyz="0.0 -0.0006 -0.018"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/hip_u_connector.stl"/>
      </geometry>
      <material name="hip_u_connector_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 1.5708 0.0" xyz="0.0 0.0014 3.46945e-18"/>
      <geometry>
        <box size="0.036 0.1 0.004"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 1.5708 0.0" xyz="-0.048 0.0259 3.46945e-18"/>
      <geometry>
        <box size="0.0260229 0.004 0.053"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 1.5708 0.0" xyz="0.048 0.0259 3.46945e-18"/>
      <geometry>
        <box size="0.0260229 0.004 0.053"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 1.5708 0.0" xyz="0.0 -0.0006 0.002"/>
      <geometry>
        <cylinder length="0.004" radius="0.025"/>
      </geometry>
    </collision>
  </link>
  <link name="l_hip_2">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="-3.60783e-06 -0.0155281 -0.0486443"/>
      <mass value="0.319807"/>
      <inertia ixx="0.000268673" ixy="-7.40992e-08" ixz="-6.18751e-07" iyy="0.000268098" iyz="3.88325e-06" izz="0.000121333"/>
    </inertial>
    <visual>
      <origin rpy="-3.14159 1.52095e-16 -1.5708" xyz="0.0145 0.007 -0.043"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/motor_connector.stl"/>
      </geometry>
      <material name="motor_connector_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-3.14159 1.52095e-16 -1.5708" xyz="0.0175 -0.007 -0.04585"/>
      <geometry>
        <box size="0.028 0.006 0.0057"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.14159 1.52095e-16 -1.5708" xyz="0.01875 -0.007 -0.05165"/>
      <geometry>
        <box size="0.028 0.0035 0.0059"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 -1.96517e-16 7.99616e-16" xyz="6.93889e-18 0.0 -0.026"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-106_body.stl"/>
      </geometry>
      <material name="mx-106_body_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 -1.96517e-16 7.99616e-16" xyz="-3.08152e-18 -0.01805 -0.026"/>
      <geometry>
        <box size="0.0402 0.046 0.0651"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 1.5708 0.0" xyz="2.08167e-17 -6.93889e-18 -0.0691"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-106_body.stl"/>
      </geometry>
      <material name="mx-106_body_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 1.5708 0.0" xyz="2.282e-17 -0.01805 -0.0691"/>
      <geometry>
        <box size="0.0402 0.046 0.0651"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="3.14159 -1.57669e-16 1.5708" xyz="-0.0145 -0.021 -0.043"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/motor_connector.stl"/>
      </geometry>
      <material name="motor_connector_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="3.14159 -1.57669e-16 1.5708" xyz="-0.0175 -0.007 -0.04585"/>
      <geometry>
        <box size="0.028 0.006 0.0057"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.14159 -1.57669e-16 1.5708" xyz="-0.01875 -0.007 -0.05165"/>
      <geometry>
        <box size="0.028 0.0035 0.0059"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.52095e-16 2.65906e-16 -3.14159" xyz="0.0151 0.0105 -0.0892"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/thrustbearingholder.stl"/>
      </geometry>
      <material name="thrustbearingholder_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
  </link>
  <link name="l_upper_leg">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="-0.00463142 -0.132966 0.0263223"/>
      <mass value="0.242311"/>
      <inertia ixx="0.000495112" ixy="-2.80704e-05" ixz="2.53373e-06" iyy="0.000120828" iyz="4.33405e-06" izz="0.000454597"/>
    </inertial>
    <visual>
      <origin rpy="3.14159 6.1423e-17 0.523599" xyz="-0.0182355 -0.130164 0.0283472"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/knee_connector.stl"/>
      </geometry>
      <material name="knee_connector_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="3.14159 6.1423e-17 0.523599" xyz="-0.0157399 -0.134486 0.01025"/>
      <geometry>
        <box size="0.042 0.0179826 0.0245"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.14159 6.1423e-17 0.523599" xyz="-0.0140324 -0.137444 3.76764e-08"/>
      <geometry>
        <box size="0.034 0.0248125 0.004"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.14159 -5.23638e-16 -9.5356e-16" xyz="4.4347e-08 -3.96328e-07 0.05"/>
      <geometry>
        <cylinder length="0.002" radius="0.018"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.28647e-15 9.85727e-17 -2.61799" xyz="-0.0178025 -0.129914 0.0206528"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/knee_connector.stl"/>
      </geometry>
      <material name="knee_connector_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.28647e-15 9.85727e-17 -2.61799" xyz="-0.0153069 -0.134236 0.03875"/>
      <geometry>
        <box size="0.042 0.0179826 0.0245"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.28647e-15 9.85727e-17 -2.61799" xyz="-0.0135994 -0.137194 0.049"/>
      <geometry>
        <box size="0.034 0.0248125 0.004"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="5.2714e-16 -4.13578e-16 -2.61799" xyz="0.00435596 -0.168793 0.0245"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/xh-540.stl"/>
      </geometry>
      <material name="xh-540_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="5.2714e-16 -4.13578e-16 -2.61799" xyz="-0.00339404 -0.15537 0.0245"/>
      <geometry>
        <box size="0.034 0.0585 0.044"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-9.82513e-16 6.31125e-16 2.61799" xyz="-0.014 -0.138 0.053"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/spring_holder_upper.stl"/>
      </geometry>
      <material name="spring_holder_upper_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-9.82513e-16 6.31125e-16 2.61799" xyz="-0.014 -0.138 0.064"/>
      <geometry>
        <cylinder length="0.022" radius="0.014"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="0.0 -9.66999e-33 0.0" xyz="4.4347e-08 3.96328e-07 -0.001"/>
      <geometry>
        <cylinder length="0.002" radius="0.018"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.5708 -2.22045e-16 -3.14159" xyz="0.0 0.0 -0.002"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/upper_leg.stl"/>
      </geometry>
      <material name="upper_leg_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-3.14159 -2.22045e-16 -3.14159" xyz="3.19189e-19 -3.17488e-19 -0.003"/>
      <geometry>
        <cylinder length="0.002" radius="0.018"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.14159 -2.22045e-16 -3.14159" xyz="-0.009329 -0.143 -0.003"/>
      <geometry>
        <cylinder length="0.002" radius="0.01"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.14159 -2.22045e-16 -3.14159" xyz="-0.0148403 -0.132659 -0.003"/>
      <geometry>
        <cylinder length="0.002" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -1.42394e-16 2.87979" xyz="-0.00259365 -0.0830903 -0.003"/>
      <geometry>
        <box size="0.038 0.002 0.102099"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 1.42394e-16 -0.261799" xyz="-0.00161489 -0.0253454 -0.003"/>
      <geometry>
        <box size="0.01 0.002 0.01"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.14159 -2.22045e-16 -3.14159" xyz="-0.009329 -0.143 -0.003"/>
      <geometry>
        <cylinder length="0.002" radius="0.01"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.14159 -2.22045e-16 -3.14159" xyz="0.00400978 -0.00242195 -0.003"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.14159 -2.22045e-16 -3.14159" xyz="0.00770728 -0.00682845 -0.003"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.14159 -2.22045e-16 -3.14159" xyz="0.0105834 -0.0118101 -0.003"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.14159 -2.22045e-16 -3.14159" xyz="0.0125508 -0.0172154 -0.003"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.14159 -2.22045e-16 -3.14159" xyz="0.0135497 -0.0228803 -0.003"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.14159 -2.22045e-16 -3.14159" xyz="0.0135497 -0.0286326 -0.003"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.14159 -2.22045e-16 -3.14159" xyz="0.0125508 -0.0342975 -0.003"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.5708 3.88578e-16 3.14159" xyz="1.73472e-17 6.93889e-18 0.053"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/upper_leg.stl"/>
      </geometry>
      <material name="upper_leg_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="3.14159 3.88578e-16 3.14159" xyz="1.71113e-17 6.37161e-18 0.052"/>
      <geometry>
        <cylinder length="0.002" radius="0.018"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.14159 3.88578e-16 3.14159" xyz="-0.009329 -0.143 0.052"/>
      <geometry>
        <cylinder length="0.002" radius="0.01"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.14159 3.88578e-16 3.14159" xyz="-0.0148403 -0.132659 0.052"/>
      <geometry>
        <cylinder length="0.002" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 3.66606e-16 2.87979" xyz="-0.00259365 -0.0830903 0.052"/>
      <geometry>
        <box size="0.038 0.002 0.102099"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 -3.66606e-16 -0.261799" xyz="-0.00161489 -0.0253454 0.052"/>
      <geometry>
        <box size="0.01 0.002 0.01"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.14159 3.88578e-16 3.14159" xyz="-0.009329 -0.143 0.052"/>
      <geometry>
        <cylinder length="0.002" radius="0.01"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.14159 3.88578e-16 3.14159" xyz="0.00400978 -0.00242195 0.052"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.14159 3.88578e-16 3.14159" xyz="0.00770728 -0.00682845 0.052"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.14159 3.88578e-16 3.14159" xyz="0.0105834 -0.0118101 0.052"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.14159 3.88578e-16 3.14159" xyz="0.0125508 -0.0172154 0.052"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.14159 3.88578e-16 3.14159" xyz="0.0135497 -0.0228803 0.052"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.14159 3.88578e-16 3.14159" xyz="0.0135497 -0.0286326 0.052"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.14159 3.88578e-16 3.14159" xyz="0.0125508 -0.0342975 0.052"/>
      <geometry>
        <cylinder length="0.002" radius="0.017"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-9.30089e-16 -9.78424e-16 -0.261799" xyz="-0.0220754 -0.0939778 -0.002"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/upper_leg_spacer.stl"/>
      </geometry>
      <material name="upper_leg_spacer_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-9.30089e-16 -9.78424e-16 -0.261799" xyz="-0.00281079 -0.0836106 0.0245"/>
      <geometry>
        <box size="0.03515 0.038 0.053"/>
      </geometry>
    </collision>
  </link>
  <link name="l_lower_leg">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.00142428 -0.0188696 -0.0617069"/>
      <mass value="0.0880635"/>
      <inertia ixx="0.000284966" ixy="-1.11661e-06" ixz="-8.91127e-06" iyy="0.000238923" iyz="-2.54481e-05" izz="7.61706e-05"/>
    </inertial>
    <visual>
      <origin rpy="3.14159 -2.7177e-17 1.78089e-30" xyz="5.2458e-15 0.0035 0.17"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/springholder_new.stl"/>
      </geometry>
      <material name="springholder_new_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 -2.7177e-17 1.78089e-30" xyz="5.30965e-15 0.024 -1.00198e-14"/>
      <geometry>
        <cylinder length="0.003" radius="0.0165"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 -2.7177e-17 1.78089e-30" xyz="5.31051e-15 0.01435 -1.00198e-14"/>
      <geometry>
        <cylinder length="0.0163" radius="0.0105"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="2.81675e-17 9.32698e-14 -3.14159" xyz="0.00217889 -0.0033 -0.145095"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/spring_holder_lower.stl"/>
      </geometry>
      <material name="spring_holder_lower_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="2.8275e-17 -0.0872664 -3.14159" xyz="0.0124789 0.00805 -0.0426663"/>
      <geometry>
        <box size="0.014 0.0091 0.031"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-3.14159 7.62793e-17 -4.63861e-30" xyz="1.38778e-17 0.0035 0.0"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/springholder_bottom.stl"/>
      </geometry>
      <material name="springholder_bottom_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 7.62793e-17 -4.63861e-30" xyz="1.53241e-17 0.0035 -0.00135"/>
      <geometry>
        <cylinder length="0.0027" radius="0.015"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="3.55107e-18 5.35814e-17 1.13857e-31" xyz="0.02797 -0.031481 -0.15413"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/knee_spacer.stl"/>
      </geometry>
      <material name="knee_spacer_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 5.35814e-17 1.13857e-31" xyz="4.35337e-09 -0.0505 -2.49321e-07"/>
      <geometry>
        <cylinder length="0.0015" radius="0.018"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.5708 1.48353 3.14159" xyz="-0.00951565 -0.0495 -0.03402"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/lower_leg_spacer.stl"/>
      </geometry>
      <material name="lower_leg_spacer_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 1.48353 3.14159" xyz="0.00253479 -0.024 -0.0569148"/>
      <geometry>
        <box size="0.064485 0.0335 0.051"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-4.88838e-32 1.50937e-17 -4.85271e-32" xyz="0.02797 0.019019 -0.15413"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/knee_spacer.stl"/>
      </geometry>
      <material name="knee_spacer_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 1.50937e-17 -4.85271e-32" xyz="4.35337e-09 -1.89754e-08 -2.49321e-07"/>
      <geometry>
        <cylinder length="0.0015" radius="0.018"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.47349e-18 3.96832e-17 4.56098e-32" xyz="1.17961e-16 -0.0505 -0.17"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/lower_leg.stl"/>
      </geometry>
      <material name="lower_leg_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 3.96832e-17 4.56098e-32" xyz="1.18429e-16 -0.0515 -0.17"/>
      <geometry>
        <cylinder length="0.002" radius="0.018"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 3.96832e-17 4.56098e-32" xyz="-6.6812e-17 -0.0515 5.55112e-17"/>
      <geometry>
        <cylinder length="0.002" radius="0.018"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 3.96832e-17 4.56098e-32" xyz="-0.004 -0.0515 -0.165"/>
      <geometry>
        <cylinder length="0.002" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 3.96832e-17 4.56098e-32" xyz="0.004 -0.0515 -0.005"/>
      <geometry>
        <cylinder length="0.002" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.47911e-18 0.0872664 4.89508e-17" xyz="-9.2229e-05 -0.0515 -0.085786"/>
      <geometry>
        <box size="0.034 0.002 0.16"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="3.957e-17 6.87133e-17 -1.40498e-32" xyz="1.80411e-16 0.0035 -0.17"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/lower_leg.stl"/>
      </geometry>
      <material name="lower_leg_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 6.87133e-17 -1.40498e-32" xyz="1.80521e-16 0.0025 -0.17"/>
      <geometry>
        <cylinder length="0.002" radius="0.018"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 6.87133e-17 -1.40498e-32" xyz="-3.94553e-18 0.0025 5.55112e-17"/>
      <geometry>
        <cylinder length="0.002" radius="0.018"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 6.87133e-17 -1.40498e-32" xyz="-0.004 0.0025 -0.165"/>
      <geometry>
        <cylinder length="0.002" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 6.87133e-17 -1.40498e-32" xyz="0.004 0.0025 -0.005"/>
      <geometry>
        <cylinder length="0.002" radius="0.02"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.97211e-17 0.0872664 1.47095e-17" xyz="-9.2229e-05 0.0025 -0.085786"/>
      <geometry>
        <box size="0.034 0.002 0.16"/>
      </geometry>
    </collision>
  </link>
  <link name="l_ankle">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0204593 -0.0155281 -0.0260139"/>
      <mass value="0.319807"/>
      <inertia ixx="0.000116773" ixy="4.53857e-06" ixz="-6.75013e-07" iyy="0.000268424" iyz="-7.24073e-07" izz="0.00027281"/>
    </inertial>
    <visual>
      <origin rpy="1.5708 1.52434e-16 -1.5708" xyz="0.0261 0.007 -0.0405"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/motor_connector.stl"/>
      </geometry>
      <material name="motor_connector_material">
        <color rgba="0.262745 0.282353 0.301961 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.5708 1.52434e-16 -1.5708" xyz="0.02325 -0.007 -0.0435"/>
      <geometry>
        <box size="0.028 0.006 0.0057"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.5708 1.52434e-16 -1.5708" xyz="0.01745 -0.007 -0.04475"/>
      <geometry>
        <box size="0.028 0.0035 0.0059"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-3.14159 -1.5708 0.0" xyz="-0.0201 0.0105 -0.04"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/thrustbearingholder.stl"/>
      </geometry>
      <material name="thrustbearingholder_material">
        <color rgba="0.262745 0.282353 0.301961 1.0"/>
      </material>
    </visual>
    <visual>
      <origin rpy="-1.5708 1.17853e-16 1.5708" xyz="0.0261 -0.021 -0.0115"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/motor_connector.stl"/>
      </geometry>
      <material name="motor_connector_material">
        <color rgba="0.262745 0.282353 0.301961 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 1.17853e-16 1.5708" xyz="0.02325 -0.007 -0.0085"/>
      <geometry>
        <box size="0.028 0.006 0.0057"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-1.5708 1.17853e-16 1.5708" xyz="0.01745 -0.007 -0.00725"/>
      <geometry>
        <box size="0.028 0.0035 0.0059"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 -5.16101e-15 1.90688e-17" xyz="2.77556e-17 0.0 -0.026"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-106_body.stl"/>
      </geometry>
      <material name="mx-106_body_material">
        <color rgba="0.262745 0.282353 0.301961 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 -5.16101e-15 1.90688e-17" xyz="-5.8887e-17 -0.01805 -0.026"/>
      <geometry>
        <box size="0.0402 0.046 0.0651"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 1.5708 0.0" xyz="0.0431 0.0 -0.026"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-106_body.stl"/>
      </geometry>
      <material name="mx-106_body_material">
        <color rgba="0.262745 0.282353 0.301961 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 1.5708 0.0" xyz="0.0431 -0.01805 -0.026"/>
      <geometry>
        <box size="0.0402 0.046 0.0651"/>
      </geometry>
    </collision>
  </link>
  <link name="l_foot">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="-0.0120399 0.0911089 -0.0298585"/>
      <mass value="0.26824"/>
      <inertia ixx="0.000884107" ixy="3.21104e-05" ixz="-5.09223e-06" iyy="0.000317378" iyz="-1.77693e-05" izz="0.00115319"/>
    </inertial>
    <visual>
      <origin rpy="-4.38555e-15 -1.5553e-15 5.73848e-18" xyz="-0.06 0.1635 -0.034"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/load_cell.stl"/>
      </geometry>
      <material name="load_cell_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-4.38555e-15 -1.5553e-15 5.73848e-18" xyz="-0.06 0.1635 -0.032"/>
      <geometry>
        <box size="0.008 0.04 0.004"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="4.00009e-15 5.77818e-15 3.14159" xyz="0.03 0.0065 -0.034"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/load_cell.stl"/>
      </geometry>
      <material name="load_cell_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="4.00009e-15 5.77818e-15 3.14159" xyz="0.03 0.0065 -0.032"/>
      <geometry>
        <box size="0.008 0.04 0.004"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="5.77818e-15 6.88971e-15 -1.5708" xyz="-0.015 0.085 -0.0395"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/foot_printed_left.stl"/>
      </geometry>
      <material name="foot_printed_left_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="5.77818e-15 6.88971e-15 -1.5708" xyz="-0.015 0.092 -0.03775"/>
      <geometry>
        <box size="0.154 0.106 0.0035"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="5.77818e-15 6.88971e-15 -1.5708" xyz="-0.015 0.0055 -0.03775"/>
      <geometry>
        <box size="0.019 0.078 0.0035"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="5.77818e-15 6.88971e-15 -1.5708" xyz="-0.015 0.177 -0.03775"/>
      <geometry>
        <box size="0.016 0.078 0.0035"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="5.77818e-15 6.88971e-15 -1.5708" xyz="0.03 0.085 -0.0325"/>
      <geometry>
        <box size="0.14 0.016 0.007"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="5.77818e-15 6.88971e-15 -1.5708" xyz="-0.06 0.1155 -0.0325"/>
      <geometry>
        <box size="0.079 0.016 0.007"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="5.77818e-15 6.88971e-15 -1.5708" xyz="-0.046 0.025 -0.0325"/>
      <geometry>
        <box size="0.02 0.044 0.007"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="5.77818e-15 6.88971e-15 -1.5708" xyz="-0.046 0.086 -0.0325"/>
      <geometry>
        <box size="0.02 0.044 0.007"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="1.29452e-15 -3.52385e-15 -1.5708" xyz="-0.00654316 0.0618337 -0.0463905"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/foot_cover.stl"/>
      </geometry>
      <material name="foot_cover_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.29452e-15 -3.52385e-15 -1.5708" xyz="-0.0150002 0.120225 -0.0192245"/>
      <geometry>
        <box size="0.04 0.106 0.019"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.14159 0.489949 1.5708" xyz="-0.0150002 0.1625 -0.0232245"/>
      <geometry>
        <box size="0.051 0.074 0.002"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="2.07221e-17 1.23247e-32 4.97835e-31" xyz="0.0 0.046 -0.036"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/ankle.stl"/>
      </geometry>
      <material name="ankle_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="2.07221e-17 1.23247e-32 4.97835e-31" xyz="-4.05394e-35 0.046 -0.034"/>
      <geometry>
        <box size="0.048 0.1 0.004"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="2.07221e-17 1.23247e-32 4.97835e-31" xyz="1.24326e-34 0.094 -0.011"/>
      <geometry>
        <box size="0.021 0.004 0.05"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="2.07221e-17 1.23247e-32 4.97835e-31" xyz="-1.13781e-33 -0.002 -0.011"/>
      <geometry>
        <box size="0.021 0.004 0.05"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="2.07221e-17 1.23247e-32 4.97835e-31" xyz="-7.12147e-34 -0.002 -0.032"/>
      <geometry>
        <box size="0.048 0.004 0.008"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="2.18352e-17 0.320679 1.41653e-18" xyz="-0.0104 -0.002 -0.0093"/>
      <geometry>
        <box size="0.014 0.004 0.0442561"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="2.18352e-17 -0.320679 -1.41653e-18" xyz="0.0104 -0.002 -0.0093"/>
      <geometry>
        <box size="0.014 0.004 0.0442561"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="2.18352e-17 0.320679 1.41653e-18" xyz="-0.0104 0.094 -0.0093"/>
      <geometry>
        <box size="0.014 0.004 0.0442561"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="2.18352e-17 -0.320679 -1.41653e-18" xyz="0.0104 0.094 -0.0093"/>
      <geometry>
        <box size="0.014 0.004 0.0442561"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="2.07221e-17 1.23247e-32 4.97835e-31" xyz="5.49989e-34 0.094 -0.032"/>
      <geometry>
        <box size="0.048 0.004 0.008"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-4.38555e-15 -1.5553e-15 5.73848e-18" xyz="0.03 0.1635 -0.034"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/load_cell.stl"/>
      </geometry>
      <material name="load_cell_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-4.38555e-15 -1.5553e-15 5.73848e-18" xyz="0.03 0.1635 -0.032"/>
      <geometry>
        <box size="0.008 0.04 0.004"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-4.38555e-15 -1.5553e-15 5.73848e-18" xyz="-0.06 0.0065 -0.034"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/load_cell.stl"/>
      </geometry>
      <material name="load_cell_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-4.38555e-15 -1.5553e-15 5.73848e-18" xyz="-0.06 0.0065 -0.032"/>
      <geometry>
        <box size="0.008 0.04 0.004"/>
      </geometry>
    </collision>
  </link>
  <link name="l_sole">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="l_sole_frame" type="fixed">
    <origin rpy="-5.77818e-15 -6.98371e-15 1.5708" xyz="-0.0152219 0.0907683 -0.0529"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="l_foot"/>
    <child link="l_sole"/>
  </joint>
  <link name="l_toe">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="l_toe_frame" type="fixed">
    <origin rpy="-5.77818e-15 -6.88971e-15 1.5708" xyz="-0.015 0.1845 -0.03775"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="l_foot"/>
    <child link="l_toe"/>
  </joint>
  <link name="llb">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="1.39725e-17 0.000155519 -0.00775879"/>
      <mass value="0.00165976"/>
      <inertia ixx="4.3352e-08" ixy="-2.54026e-27" ixz="-3.40123e-27" iyy="4.44049e-08" iyz="-1.0993e-09" izz="3.04397e-08"/>
    </inertial>
    <visual>
      <origin rpy="3.52487e-31 -2.31079e-18 4.55783e-31" xyz="1.38778e-17 -1.38778e-17 -0.01"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/flex_stollen.stl"/>
      </geometry>
      <material name="flex_stollen_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="3.52487e-31 -2.31079e-18 4.55783e-31" xyz="1.38693e-17 -1.38778e-17 -0.005"/>
      <geometry>
        <cylinder length="0.01" radius="0.006"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.52487e-31 -2.31079e-18 4.55783e-31" xyz="1.38778e-17 -1.38778e-17 -0.01"/>
      <geometry>
        <sphere radius="0.006"/>
      </geometry>
    </collision>
  </link>
  <link name="l_cleat_l_back">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="l_cleat_l_back_frame" type="fixed">
    <origin rpy="1.67348e-16 -4.15297e-16 3.14159" xyz="1.38778e-17 -0.0005 -0.014"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="llb"/>
    <child link="l_cleat_l_back"/>
  </joint>
  <joint name="LLB" type="fixed">
    <origin rpy="1.75801e-15 -5.02709e-15 -1.5708" xyz="-0.06 -0.007 -0.034"/>
    <axis xyz="0.0 1.22465e-16 1.0"/>
    <parent link="l_foot"/>
    <child link="llb"/>
    <limit effort="0.0" lower="0" upper="0" velocity="0.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="llf">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="-1.37344e-17 0.000155519 -0.00775879"/>
      <mass value="0.00165976"/>
      <inertia ixx="4.3352e-08" ixy="2.25172e-27" ixz="8.03696e-25" iyy="4.44049e-08" iyz="-1.0993e-09" izz="3.04397e-08"/>
    </inertial>
    <visual>
      <origin rpy="1.27589e-31 2.04832e-18 -3.75079e-32" xyz="-1.38778e-17 0.0 -0.01"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/flex_stollen.stl"/>
      </geometry>
      <material name="flex_stollen_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.27589e-31 2.04832e-18 -3.75079e-32" xyz="-1.37779e-17 6.95996e-34 -0.005"/>
      <geometry>
        <cylinder length="0.01" radius="0.006"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.27589e-31 2.04832e-18 -3.75079e-32" xyz="-1.38778e-17 0.0 -0.01"/>
      <geometry>
        <sphere radius="0.006"/>
      </geometry>
    </collision>
  </link>
  <link name="l_cleat_l_front">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="l_cleat_l_front_frame" type="fixed">
    <origin rpy="3.06162e-16 -4.4319e-17 -3.14159" xyz="0.0 -0.0005 -0.014"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="llf"/>
    <child link="l_cleat_l_front"/>
  </joint>
  <joint name="LLF" type="fixed">
    <origin rpy="2.68959e-15 -5.26048e-15 -1.5708" xyz="-0.06 0.177 -0.034"/>
    <axis xyz="0.0 1.22465e-16 1.0"/>
    <parent link="l_foot"/>
    <child link="llf"/>
    <limit effort="0.0" lower="0" upper="0" velocity="0.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="lrf">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="2.78989e-17 0.000155519 -0.00775879"/>
      <mass value="0.00165976"/>
      <inertia ixx="4.3352e-08" ixy="2.25172e-27" ixz="8.03696e-25" iyy="4.44049e-08" iyz="-1.0993e-09" izz="3.04397e-08"/>
    </inertial>
    <visual>
      <origin rpy="1.27589e-31 2.04832e-18 -3.75079e-32" xyz="2.77556e-17 -3.46945e-18 -0.01"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/flex_stollen.stl"/>
      </geometry>
      <material name="flex_stollen_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="1.27589e-31 2.04832e-18 -3.75079e-32" xyz="2.78555e-17 -3.46945e-18 -0.005"/>
      <geometry>
        <cylinder length="0.01" radius="0.006"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.27589e-31 2.04832e-18 -3.75079e-32" xyz="2.77556e-17 -3.46945e-18 -0.01"/>
      <geometry>
        <sphere radius="0.006"/>
      </geometry>
    </collision>
  </link>
  <link name="l_cleat_r_front">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="l_cleat_r_front_frame" type="fixed">
    <origin rpy="3.00788e-16 -1.03785e-15 -3.14159" xyz="0.0 -0.0005 -0.014"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="lrf"/>
    <child link="l_cleat_r_front"/>
  </joint>
  <joint name="LRF" type="fixed">
    <origin rpy="2.68959e-15 -5.26048e-15 -1.5708" xyz="0.03 0.177 -0.034"/>
    <axis xyz="0.0 -1.22465e-16 -1.0"/>
    <parent link="l_foot"/>
    <child link="lrf"/>
    <limit effort="0.0" lower="0" upper="0" velocity="0.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="lrb">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="-1.38113e-17 0.000155519 -0.00775879"/>
      <mass value="0.00165976"/>
      <inertia ixx="4.3352e-08" ixy="1.6966e-26" ixz="-1.09118e-24" iyy="4.44049e-08" iyz="-1.0993e-09" izz="3.04397e-08"/>
    </inertial>
    <visual>
      <origin rpy="8.27693e-33 1.54334e-17 -1.78073e-30" xyz="-1.38778e-17 0.0 -0.01"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/flex_stollen.stl"/>
      </geometry>
      <material name="flex_stollen_material">
        <color rgba="0.717647 0.717647 0.717647 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="8.27693e-33 1.54334e-17 -1.78073e-30" xyz="-1.39495e-17 -1.8688e-33 -0.005"/>
      <geometry>
        <cylinder length="0.01" radius="0.006"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="8.27693e-33 1.54334e-17 -1.78073e-30" xyz="-1.38778e-17 0.0 -0.01"/>
      <geometry>
        <sphere radius="0.006"/>
      </geometry>
    </collision>
  </link>
  <link name="l_cleat_r_back">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="l_cleat_r_back_frame" type="fixed">
    <origin rpy="2.92719e-16 -4.05989e-17 -3.14159" xyz="0.0 -0.0005 -0.014"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="lrb"/>
    <child link="l_cleat_r_back"/>
  </joint>
  <joint name="LRB" type="fixed">
    <origin rpy="-1.44208e-14 -1.69268e-14 -1.5708" xyz="0.03 -0.007 -0.034"/>
    <axis xyz="0.0 1.22465e-16 1.0"/>
    <parent link="l_foot"/>
    <child link="lrb"/>
    <limit effort="0.0" lower="0" upper="0" velocity="0.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="LAnkleRoll" type="revolute">
    <origin rpy="1.5708 -1.5708 0.0" xyz="0.0691 1.66533e-16 -0.026"/>
    <axis xyz="-0.0 -1.0 -0.0"/>
    <parent link="l_ankle"/>
    <child link="l_foot"/>
    <limit effort="10" lower="-1.58" upper="1.4" velocity="5.76"/>
    <dynamics damping="1.23" friction="2.55"/>
  </joint>
  <joint name="LAnklePitch" type="revolute">
    <origin rpy="-1.5708 -1.45847e-15 3.14159" xyz="1.11022e-16 -0.0505 -0.17"/>
    <axis xyz="-0.0 -0.0 -1.0"/>
    <parent link="l_lower_leg"/>
    <child link="l_ankle"/>
    <limit effort="10" lower="-1.42" upper="0.37" velocity="5.76"/>
    <dynamics damping="1.23" friction="2.55"/>
  </joint>
  <joint name="LKnee" type="revolute">
    <origin rpy="1.5708 -4.90478e-17 2.87979" xyz="0.00435596 -0.168793 0.049"/>
    <axis xyz="-0.0 1.0 -0.0"/>
    <parent link="l_upper_leg"/>
    <child link="l_lower_leg"/>
    <limit effort="12.9" lower="-0.2" upper="2.8" velocity="3.87"/>
    <dynamics damping="2.92" friction="1.49"/>
  </joint>
  <joint name="LHipPitch" type="revolute">
    <origin rpy="2.67116e-16 -1.5708 0.0" xyz="0.026 6.93889e-18 -0.0691"/>
    <axis xyz="7.95491e-17 -3.00167e-16 -1.0"/>
    <parent link="l_hip_2"/>
    <child link="l_upper_leg"/>
    <limit effort="10" lower="-0.79" upper="2.77" velocity="5.76"/>
    <dynamics damping="1.23" friction="2.55"/>
  </joint>
  <joint name="LHipRoll" type="revolute">
    <origin rpy="3.14159 1.5708 0.0" xyz="-0.046 0.0414 6.93889e-18"/>
    <axis xyz="-0.0 -0.0 -1.0"/>
    <parent link="l_hip_1"/>
    <child link="l_hip_2"/>
    <limit effort="10" lower="-1.6" upper="1.9" velocity="5.76"/>
    <dynamics damping="1.23" friction="2.55"/>
  </joint>
  <joint name="LHipYaw" type="revolute">
    <origin rpy="-1.5708 -0.0 0.0" xyz="1.82493e-15 0.055 -4.22839e-18"/>
    <axis xyz="-0.0 1.0 -0.0"/>
    <parent link="torso"/>
    <child link="l_hip_1"/>
    <limit effort="10" lower="-1.5708" upper="1.5708" velocity="5.76"/>
    <dynamics damping="1.23" friction="2.55"/>
  </joint>
  <link name="neck">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0186912 -7.75177e-05 -0.0220143"/>
      <mass value="0.148233"/>
      <inertia ixx="3.89355e-05" ixy="-5.28709e-07" ixz="4.95698e-06" iyy="5.76318e-05" iyz="-2.28158e-08" izz="6.25414e-05"/>
    </inertial>
    <visual>
      <origin rpy="-7.1415e-32 2.28711e-32 -3.97109e-33" xyz="0.0035 0.0 -0.0093"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/connector_shoulder.stl"/>
      </geometry>
      <material name="connector_shoulder_material">
        <color rgba="0.247059 0.247059 0.247059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-7.1415e-32 2.28711e-32 -3.97109e-33" xyz="0.0035 1.6604e-34 -0.00465"/>
      <geometry>
        <box size="0.036 0.04 0.0093"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="3.14159 -1.5708 0.0" xyz="0.036 3.10152e-17 -0.024"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/mx-64-body.stl"/>
      </geometry>
      <material name="mx-64-body_material">
        <color rgba="0.247059 0.247059 0.247059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="3.14159 -1.5708 0.0" xyz="0.01845 3.8809e-17 -0.024"/>
      <geometry>
        <box size="0.0402 0.041 0.0611"/>
      </geometry>
    </collision>
  </link>
  <link name="head">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.000411708 0.0674937 -0.0200647"/>
      <mass value="0.301358"/>
      <inertia ixx="0.000344265" ixy="-2.07263e-05" ixz="1.05826e-06" iyy="0.000333713" iyz="5.11722e-05" izz="0.000421898"/>
    </inertial>
    <visual>
      <origin rpy="-1.5708 -1.5708 0.0" xyz="0.0432 0.0795 -0.0235"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/lense.stl"/>
      </geometry>
      <material name="lense_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-3.33067e-16 -1.5708 0.0" xyz="0.0351 0.0795 -0.0235"/>
      <geometry>
        <cylinder length="0.0162" radius="0.0215"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="-3.33067e-16 -1.5708 0.0" xyz="0.021 0.0795 -0.0235"/>
      <geometry>
        <cylinder length="0.012" radius="0.01675"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="3.88389e-31 -1.5433e-31 1.35585e-31" xyz="0.0 0.0 3.46945e-18"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/sea_ninjaflex.stl"/>
      </geometry>
      <material name="sea_ninjaflex_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="3.88389e-31 -1.5433e-31 1.35585e-31" xyz="-2.02057e-34 1.07341e-34 0.0045"/>
      <geometry>
        <cylinder length="0.009" radius="0.025"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-8.16317e-16 -2.22045e-16 3.14159" xyz="-2.08167e-17 -5.55112e-17 0.009"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/sea_connector.stl"/>
      </geometry>
      <material name="sea_connector_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-8.16317e-16 -2.22045e-16 3.14159" xyz="-1.95677e-17 -5.41482e-17 0.0115"/>
      <geometry>
        <cylinder length="0.005" radius="0.025"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.74915e-15 -1.11022e-15 -1.38778e-15" xyz="0.01 0.065 0.024"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/camera_side_basler_wolfgang_v2.2_right.stl"/>
      </geometry>
      <material name="camera_side_basler_wolfgang_v2.2_right_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.74915e-15 -1.11022e-15 -1.38778e-15" xyz="0.0007814 0.0775 0.00255051"/>
      <geometry>
        <box size="0.127 0.055 0.00710102"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.14124e-18 -9.99201e-16 -7.21645e-16" xyz="0.01 0.065 -0.051"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/camera_side_basler_wolfgang_v2.2_left.stl"/>
      </geometry>
      <material name="camera_side_basler_wolfgang_v2.2_left_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.14124e-18 -9.99201e-16 -7.21645e-16" xyz="0.0007814 0.0775 -0.0495505"/>
      <geometry>
        <box size="0.127 0.055 0.00710102"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="-1.5708 -1.5708 0.0" xyz="0.015 0.0795 -0.0235"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/basler_ace_gige_c-mount_v01.stl"/>
      </geometry>
      <material name="basler_ace_gige_c-mount_v01_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="-1.5708 -1.5708 0.0" xyz="-0.018 0.0795 -0.0235"/>
      <geometry>
        <box size="0.029 0.042 0.029"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="1.05471e-15 -1.5708 0.0" xyz="0.009 0.0795 -0.0235"/>
      <geometry>
        <cylinder length="0.012" radius="0.014"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="3.33067e-16 -1.5708 0.0" xyz="0.003 0.065 -0.037945"/>
      <geometry>
        <mesh filename="package://wolfgang_description/urdf/camera_lower_basler_wolfgang_imu_v2.2.stl"/>
      </geometry>
      <material name="camera_lower_basler_wolfgang_imu_v2.2_material">
        <color rgba="0.647059 0.647059 0.647059 1.0"/>
      </material>
    </visual>
    <collision>
      <origin rpy="3.33067e-16 -1.5708 0.0" xyz="1.9082e-17 0.029 -0.0505"/>
      <geometry>
        <box size="0.006 0.072 0.03"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.33067e-16 -1.5708 0.0" xyz="-4.77049e-17 0.029 0.0165"/>
      <geometry>
        <box size="0.006 0.072 0.03"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.33067e-16 -1.5708 0.0" xyz="1.82146e-17 0.0615 -0.017"/>
      <geometry>
        <box size="0.073 0.007 0.03"/>
      </geometry>
    </collision>
    <collision>
      <origin rpy="3.33067e-16 -1.5708 0.0" xyz="-0.0125 0.069 -0.0235"/>
      <geometry>
        <box size="0.045 0.022 0.055"/>
      </geometry>
    </collision>
  </link>
  <link name="camera">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="camera_frame" type="fixed">
    <origin rpy="-1.5708 -1.45465e-14 -3.33067e-16" xyz="0.0437 0.0795 -0.0235"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="head"/>
    <child link="camera"/>
  </joint>
  <!--
  Renamed due to extrinsic calibration
  -->
  <link name="camera_optical_frame_uncalibrated">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="camera_optical_frame_uncalibrated_frame" type="fixed">
    <origin rpy="3.14159 -1.5708 0.0" xyz="0.0432 0.08 -0.0235"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="head"/>
    <child link="camera_optical_frame_uncalibrated"/>
  </joint>
  <link name="imu_frame_2">
    <inertial>
      <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
      <mass value="1e-09"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="imu_frame_2_frame" type="fixed">
    <origin rpy="-1.5708 -3.88578e-16 3.33067e-16" xyz="-0.02545 0.0535 -0.0235"/>
    <axis xyz="0.0 0.0 0.0"/>
    <parent link="head"/>
    <child link="imu_frame_2"/>
  </joint>
  <joint name="HeadTilt" type="revolute">
    <origin rpy="-1.5708 3.17216e-15 -5.33479e-15" xyz="0.036 0.0235 -0.024"/>
    <axis xyz="-0.0 -0.0 1.0"/>
    <parent link="neck"/>
    <child link="head"/>
    <limit effort="7.3" lower="-1.923" upper="1.24" velocity="8.17"/>
    <dynamics damping="0.65" friction="1.73"/>
  </joint>
  <joint name="HeadPan" type="revolute">
    <origin rpy="-3.14159 3.41087e-16 -4.44089e-16" xyz="-0.0095 2.82644e-16 0.2345"/>
    <axis xyz="-0.0 -0.0 -1.0"/>
    <parent link="torso"/>
    <child link="neck"/>
    <limit effort="7.3" lower="-2.35619" upper="2.35619" velocity="8.17"/>
    <dynamics damping="0.65" friction="1.73"/>
  </joint>
  <transmission name="HeadPanTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="HeadPan">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="HeadPanMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="HeadTiltTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="HeadTilt">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="HeadTiltMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="LShoulderPitchTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="LShoulderPitch">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="LShoulderPitchMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="LShoulderRollTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="LShoulderRoll">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="LShoulderRollTransmission">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="LElbowTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="LElbow">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="LElbowMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="RShoulderPitchTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RShoulderPitch">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="RShoulderPitchMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="RShoulderRollTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RShoulderRoll">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="RShoulderRollMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="RElbowTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RElbow">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="RElbowMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="LHipYawTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="LHipYaw">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="LHipYawMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="LHipRollTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="LHipRoll">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="LHipRollMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="LHipPitchTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="LHipPitch">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="LHipPitchMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="LKneeTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="LKnee">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="LKneeMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="LAnklePitchTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="LAnklePitch">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="LAnklePitchMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="LAnkleRollTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="LAnkleRoll">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="LAnkleRollMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="RHipYawTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RHipYaw">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="RHipYawMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="RHipRollTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RHipRoll">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="RHipRollMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="RHipPitchTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RHipPitch">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="RHipPitchMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="RKneeTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RKnee">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="RKneeMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="RAnklePitchTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RAnklePitch">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="RAnklePitchMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="RAnkleRollTransmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RAnkleRoll">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="RAnkleRollMotor">
      <mechanicalReduction>1.0</mechanicalReduction>
    </actuator>
  </transmission>
  <gazebo reference="r_foot">
    <material>Gazebo/FlatBlack</material>
    <kp>1000000.0</kp>
    <kd>100.0</kd>
    <mu1>1.0</mu1>
    <mu2>1.0</mu2>
    <fdir1>1 0 0</fdir1>
    <maxVel>1.0</maxVel>
    <minDepth>0.00</minDepth>
  </gazebo>
  <gazebo reference="l_foot">
    <material>Gazebo/FlatBlack</material>
    <kp>1000000.0</kp>
    <kd>100.0</kd>
    <mu1>1.0</mu1>
    <mu2>1.0</mu2>
    <fdir1>1 0 0</fdir1>
    <maxVel>1.0</maxVel>
    <minDepth>0.00</minDepth>
  </gazebo>
  <gazebo>
    <plugin filename="libgazebo_ros_control.so" name="gazebo_ros_control">
      <robotNamespace>$(arg sim_ns)</robotNamespace>
    </plugin>
  </gazebo>
  <gazebo reference="camera_optical_frame">
    <sensor name="camera" type="camera">
      <pose>-0.050000 -0.010000 0.000000 -1.5708 0.000000 -3.141592</pose>
      <camera name="__default__">
        <horizontal_fov>0.57</horizontal_fov>
        <image>
          <width>620</width>
          <height>480</height>
        </image>
        <clip>
          <near>0.001000</near>
          <far>100.000000</far>
        </clip>
      </camera>
      <always_on>1</always_on>
      <update_rate>30.000000</update_rate>
      <visualize>1</visualize>
      <plugin filename="libgazebo_ros_camera.so" name="camera_controller">
        <alwaysOn>true</alwaysOn>
        <updateRate>30</updateRate>
        <cameraName>camera</cameraName>
        <imageTopicName>camera/image_proc</imageTopicName>
        <cameraInfoTopicName>camera_info</cameraInfoTopicName>
        <frameName>camera_optical_frame</frameName>
        <hackBaseline>0.07</hackBaseline>
        <distortionK1>0.0</distortionK1>
        <distortionK2>0.0</distortionK2>
        <distortionK3>0.0</distortionK3>
        <distortionT1>0.0</distortionT1>
        <distortionT2>0.0</distortionT2>
      </plugin>
    </sensor>
  </gazebo>
  <gazebo reference="imu_frame_uncalibrated">
    <gravity>true</gravity>
    <sensor name="imu_sensor" type="imu">
      <always_on>true</always_on>
      <update_rate>100</update_rate>
      <visualize>true</visualize>
      <topic>__default_topic__</topic>
      <plugin filename="libgazebo_ros_imu_sensor.so" name="imu_plugin">
        <topicName>imu</topicName>
        <bodyName>imu_frame_uncalibrated</bodyName>
        <updateRateHZ>100.0</updateRateHZ>
        <gaussianNoise>0.0</gaussianNoise>
        <xyzOffset>0 0 0</xyzOffset>
        <rpyOffset>0 0 0</rpyOffset>
        <frameName>imu_frame_uncalibrated</frameName>
      </plugin>
      <pose>0 0 0 0 0 0</pose>
    </sensor>
  </gazebo>
  <gazebo reference="imu_frame_2">
    <gravity>true</gravity>
    <sensor name="imu_head" type="imu">
      <always_on>true</always_on>
      <update_rate>100</update_rate>
      <visualize>true</visualize>
      <topic>__default_topic__</topic>
      <plugin filename="libgazebo_ros_imu_sensor.so" name="imu_plugin">
        <topicName>imu_head</topicName>
        <bodyName>head</bodyName>
        <updateRateHZ>100.0</updateRateHZ>
        <gaussianNoise>0.0</gaussianNoise>
        <xyzOffset>0 0 0</xyzOffset>
        <rpyOffset>0 0 0</rpyOffset>
        <frameName>head</frameName>
      </plugin>
      <pose>0 0 0 0 0 0</pose>
    </sensor>
  </gazebo>
  <gazebo>
    <plugin filename="libgazebo_ros_f3d.so" name="gazebo_ros_f3d">
      <alwaysOn>true</alwaysOn>
      <updateRate>100.0</updateRate>
      <bodyName>llb</bodyName>
      <topicName>sim_strain_gauges/llb</topicName>
      <robotNamespace>$(arg sim_ns)</robotNamespace>
    </plugin>
    <plugin filename="libgazebo_ros_f3d.so" name="gazebo_ros_f3d">
      <alwaysOn>true</alwaysOn>
      <updateRate>100.0</updateRate>
      <bodyName>llf</bodyName>
      <topicName>sim_strain_gauges/llf</topicName>
      <robotNamespace>$(arg sim_ns)</robotNamespace>
    </plugin>
    <plugin filename="libgazebo_ros_f3d.so" name="gazebo_ros_f3d">
      <alwaysOn>true</alwaysOn>
      <updateRate>100.0</updateRate>
      <bodyName>lrf</bodyName>
      <topicName>sim_strain_gauges/lrf</topicName>
      <robotNamespace>$(arg sim_ns)</robotNamespace>
    </plugin>
    <plugin filename="libgazebo_ros_f3d.so" name="gazebo_ros_f3d">
      <alwaysOn>true</alwaysOn>
      <updateRate>100.0</updateRate>
      <bodyName>lrb</bodyName>
      <topicName>sim_strain_gauges/lrb</topicName>
      <robotNamespace>$(arg sim_ns)</robotNamespace>
    </plugin>
    <plugin filename="libgazebo_ros_f3d.so" name="gazebo_ros_f3d">
      <alwaysOn>true</alwaysOn>
      <updateRate>100.0</updateRate>
      <bodyName>rlb</bodyName>
      <topicName>sim_strain_gauges/rlb</topicName>
      <robotNamespace>$(arg sim_ns)</robotNamespace>
    </plugin>
    <plugin filename="libgazebo_ros_f3d.so" name="gazebo_ros_f3d">
      <alwaysOn>true</alwaysOn>
      <updateRate>100.0</updateRate>
      <bodyName>rlf</bodyName>
      <topicName>sim_strain_gauges/rlf</topicName>
      <robotNamespace>$(arg sim_ns)</robotNamespace>
    </plugin>
    <plugin filename="libgazebo_ros_f3d.so" name="gazebo_ros_f3d">
      <alwaysOn>true</alwaysOn>
      <updateRate>100.0</updateRate>
      <bodyName>rrf</bodyName>
      <topicName>sim_strain_gauges/rrf</topicName>
      <robotNamespace>$(arg sim_ns)</robotNamespace>
    </plugin>
    <plugin filename="libgazebo_ros_f3d.so" name="gazebo_ros_f3d">
      <alwaysOn>true</alwaysOn>
      <updateRate>100.0</updateRate>
      <bodyName>rrb</bodyName>
      <topicName>sim_strain_gauges/rrb</topicName>
      <robotNamespace>$(arg sim_ns)</robotNamespace>
    </plugin>
  </gazebo>
</robot>
