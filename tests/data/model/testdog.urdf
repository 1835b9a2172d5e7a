<?xml version="1.0" encoding="utf-8"?>
<!-- quadmpc test data: an invented Unitree-style quadruped, larger than the A1, to
     test that the loader reads every number from the URDF: hips at (+-0.2, +-0.06,
     -0.01), thigh offset 0.09, thigh 0.25 m, calf 0.26 m with the foot 0.005 m forward,
     foot radius 0.025 m, calf axis -y (so the calf limits are positive), root link
     "base" (no "trunk"), feet named <LEG>_toe attached by <LEG>_foot_fixed.
     Masses: base 9.0, per leg 0.7 + 1.3 + 0.25 + 0.05 => total 18.2 kg. -->
<robot name="testdog">
  <link name="base">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <box size="0.4 0.2 0.12"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <box size="0.4 0.2 0.12"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="0.01 0 0.005"/>
      <mass value="9"/>
      <inertia ixx="0.05" ixy="0" ixz="0.001" iyy="0.12" iyz="0" izz="0.14"/>
    </inertial>
  </link>
  <joint name="FR_hip_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0.2 -0.06 -0.01"/>
    <parent link="base"/>
    <child link="FR_hip"/>
    <axis xyz="1 0 0"/>
    <dynamics damping="0.02" friction="0.3"/>
    <limit effort="44" lower="-0.9" upper="0.7" velocity="25"/>
  </joint>
  <link name="FR_hip">
    <visual>
      <origin rpy="1.5707963268 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.04" radius="0.046"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="1.5707963268 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.04" radius="0.046"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="-0.004 -0.01 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.0009" iyz="0" izz="0.0007"/>
    </inertial>
  </link>
  <joint name="FR_thigh_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 -0.09 0"/>
    <parent link="FR_hip"/>
    <child link="FR_thigh"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0.02" friction="0.3"/>
    <limit effort="44" lower="-1.5" upper="3.5" velocity="25"/>
  </joint>
  <link name="FR_thigh">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -0.125"/>
      <geometry>
        <cylinder length="0.25" radius="0.015"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 -0.125"/>
      <geometry>
        <cylinder length="0.25" radius="0.015"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="-0.004 0.02 -0.04"/>
      <mass value="1.3"/>
      <inertia ixx="0.008" ixy="0" ixz="0.0004" iyy="0.0075" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="FR_calf_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 -0.25"/>
    <parent link="FR_thigh"/>
    <child link="FR_calf"/>
    <axis xyz="0 -1 0"/>
    <dynamics damping="0.02" friction="0.3"/>
    <limit effort="44" lower="0.8" upper="2.8" velocity="25"/>
  </joint>
  <link name="FR_calf">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -0.13"/>
      <geometry>
        <cylinder length="0.26" radius="0.008"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 -0.13"/>
      <geometry>
        <cylinder length="0.26" radius="0.008"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="0.005 0 -0.12"/>
      <mass value="0.25"/>
      <inertia ixx="0.004" ixy="0" ixz="-0.0002" iyy="0.004" iyz="0" izz="5e-05"/>
    </inertial>
  </link>
  <joint name="FR_foot_fixed" type="fixed">
    <origin rpy="0 0 0" xyz="0.005 0 -0.26"/>
    <parent link="FR_calf"/>
    <child link="FR_toe"/>
  </joint>
  <link name="FR_toe">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <sphere radius="0.025"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <sphere radius="0.025"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>
  <joint name="FL_hip_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0.2 0.06 -0.01"/>
    <parent link="base"/>
    <child link="FL_hip"/>
    <axis xyz="1 0 0"/>
    <dynamics damping="0.02" friction="0.3"/>
    <limit effort="44" lower="-0.9" upper="0.7" velocity="25"/>
  </joint>
  <link name="FL_hip">
    <visual>
      <origin rpy="1.5707963268 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.04" radius="0.046"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="1.5707963268 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.04" radius="0.046"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="-0.004 0.01 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.0006" ixy="-0" ixz="0" iyy="0.0009" iyz="-0" izz="0.0007"/>
    </inertial>
  </link>
  <joint name="FL_thigh_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0.09 0"/>
    <parent link="FL_hip"/>
    <child link="FL_thigh"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0.02" friction="0.3"/>
    <limit effort="44" lower="-1.5" upper="3.5" velocity="25"/>
  </joint>
  <link name="FL_thigh">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -0.125"/>
      <geometry>
        <cylinder length="0.25" radius="0.015"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 -0.125"/>
      <geometry>
        <cylinder length="0.25" radius="0.015"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="-0.004 -0.02 -0.04"/>
      <mass value="1.3"/>
      <inertia ixx="0.008" ixy="-0" ixz="0.0004" iyy="0.0075" iyz="-0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="FL_calf_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 -0.25"/>
    <parent link="FL_thigh"/>
    <child link="FL_calf"/>
    <axis xyz="0 -1 0"/>
    <dynamics damping="0.02" friction="0.3"/>
    <limit effort="44" lower="0.8" upper="2.8" velocity="25"/>
  </joint>
  <link name="FL_calf">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -0.13"/>
      <geometry>
        <cylinder length="0.26" radius="0.008"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 -0.13"/>
      <geometry>
        <cylinder length="0.26" radius="0.008"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="0.005 0 -0.12"/>
      <mass value="0.25"/>
      <inertia ixx="0.004" ixy="0" ixz="-0.0002" iyy="0.004" iyz="0" izz="5e-05"/>
    </inertial>
  </link>
  <joint name="FL_foot_fixed" type="fixed">
    <origin rpy="0 0 0" xyz="0.005 0 -0.26"/>
    <parent link="FL_calf"/>
    <child link="FL_toe"/>
  </joint>
  <link name="FL_toe">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <sphere radius="0.025"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <sphere radius="0.025"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>
  <joint name="RR_hip_joint" type="revolute">
    <origin rpy="0 0 0" xyz="-0.2 -0.06 -0.01"/>
    <parent link="base"/>
    <child link="RR_hip"/>
    <axis xyz="1 0 0"/>
    <dynamics damping="0.02" friction="0.3"/>
    <limit effort="44" lower="-0.9" upper="0.7" velocity="25"/>
  </joint>
  <link name="RR_hip">
    <visual>
      <origin rpy="1.5707963268 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.04" radius="0.046"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="1.5707963268 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.04" radius="0.046"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="0.004 -0.01 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.0006" ixy="-0" ixz="-0" iyy="0.0009" iyz="0" izz="0.0007"/>
    </inertial>
  </link>
  <joint name="RR_thigh_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 -0.09 0"/>
    <parent link="RR_hip"/>
    <child link="RR_thigh"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0.02" friction="0.3"/>
    <limit effort="44" lower="-1.5" upper="3.5" velocity="25"/>
  </joint>
  <link name="RR_thigh">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -0.125"/>
      <geometry>
        <cylinder length="0.25" radius="0.015"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 -0.125"/>
      <geometry>
        <cylinder length="0.25" radius="0.015"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="-0.004 0.02 -0.04"/>
      <mass value="1.3"/>
      <inertia ixx="0.008" ixy="0" ixz="0.0004" iyy="0.0075" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="RR_calf_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 -0.25"/>
    <parent link="RR_thigh"/>
    <child link="RR_calf"/>
    <axis xyz="0 -1 0"/>
    <dynamics damping="0.02" friction="0.3"/>
    <limit effort="44" lower="0.8" upper="2.8" velocity="25"/>
  </joint>
  <link name="RR_calf">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -0.13"/>
      <geometry>
        <cylinder length="0.26" radius="0.008"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 -0.13"/>
      <geometry>
        <cylinder length="0.26" radius="0.008"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="0.005 0 -0.12"/>
      <mass value="0.25"/>
      <inertia ixx="0.004" ixy="0" ixz="-0.0002" iyy="0.004" iyz="0" izz="5e-05"/>
    </inertial>
  </link>
  <joint name="RR_foot_fixed" type="fixed">
    <origin rpy="0 0 0" xyz="0.005 0 -0.26"/>
    <parent link="RR_calf"/>
    <child link="RR_toe"/>
  </joint>
  <link name="RR_toe">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <sphere radius="0.025"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <sphere radius="0.025"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>
  <joint name="RL_hip_joint" type="revolute">
    <origin rpy="0 0 0" xyz="-0.2 0.06 -0.01"/>
    <parent link="base"/>
    <child link="RL_hip"/>
    <axis xyz="1 0 0"/>
    <dynamics damping="0.02" friction="0.3"/>
    <limit effort="44" lower="-0.9" upper="0.7" velocity="25"/>
  </joint>
  <link name="RL_hip">
    <visual>
      <origin rpy="1.5707963268 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.04" radius="0.046"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="1.5707963268 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.04" radius="0.046"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="0.004 0.01 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.0006" ixy="0" ixz="-0" iyy="0.0009" iyz="-0" izz="0.0007"/>
    </inertial>
  </link>
  <joint name="RL_thigh_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0.09 0"/>
    <parent link="RL_hip"/>
    <child link="RL_thigh"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0.02" friction="0.3"/>
    <limit effort="44" lower="-1.5" upper="3.5" velocity="25"/>
  </joint>
  <link name="RL_thigh">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -0.125"/>
      <geometry>
        <cylinder length="0.25" radius="0.015"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 -0.125"/>
      <geometry>
        <cylinder length="0.25" radius="0.015"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="-0.004 -0.02 -0.04"/>
      <mass value="1.3"/>
      <inertia ixx="0.008" ixy="-0" ixz="0.0004" iyy="0.0075" iyz="-0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="RL_calf_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 -0.25"/>
    <parent link="RL_thigh"/>
    <child link="RL_calf"/>
    <axis xyz="0 -1 0"/>
    <dynamics damping="0.02" friction="0.3"/>
    <limit effort="44" lower="0.8" upper="2.8" velocity="25"/>
  </joint>
  <link name="RL_calf">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -0.13"/>
      <geometry>
        <cylinder length="0.26" radius="0.008"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 -0.13"/>
      <geometry>
        <cylinder length="0.26" radius="0.008"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="0.005 0 -0.12"/>
      <mass value="0.25"/>
      <inertia ixx="0.004" ixy="0" ixz="-0.0002" iyy="0.004" iyz="0" izz="5e-05"/>
    </inertial>
  </link>
  <joint name="RL_foot_fixed" type="fixed">
    <origin rpy="0 0 0" xyz="0.005 0 -0.26"/>
    <parent link="RL_calf"/>
    <child link="RL_toe"/>
  </joint>
  <link name="RL_toe">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <sphere radius="0.025"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <sphere radius="0.025"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>
</robot>
