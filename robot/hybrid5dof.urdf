<?xml version="1.0" ?>
<!--
  hybrid5dof: the whole 5-DOF hybrid machining robot (2 parallel + 3 serial DOF).

  Rendered from Python (hybrid5dof.description.render_urdf): every physical number
  arrives as a xacro argument built from hybrid5dof.params.Params, the single source
  of truth. The arguments have empty defaults on purpose: rendering without them fails.
  Only cosmetic sizes of the visuals are set here.

  Frames follow the modified-DH table of SPEC §2: base_link is DH frame 0 (z up),
  carriage/turntable/ram/wrist_4/wrist_5 are DH frames 1..5 and "tool" is frame 6.
  The parallel pair is a tree here (nut -> block revolute -> rod-in-block slide);
  URDF cannot close a loop, so the marker frames loop_<i>_nut_side (on the slider)
  and loop_<i>_rod_side (on the turntable) must coincide: the closed-loop model
  builds those constraints in code.
-->
<robot name="hybrid5dof">
  <material name="gantry_grey">
    <color rgba="0.55 0.57 0.60 1"/>
  </material>
  <material name="screw_steel">
    <color rgba="0.80 0.80 0.82 1"/>
  </material>
  <material name="nut_orange">
    <color rgba="0.95 0.50 0.10 1"/>
  </material>
  <material name="block_yellow">
    <color rgba="0.95 0.85 0.15 1"/>
  </material>
  <material name="rod_red">
    <color rgba="0.85 0.15 0.15 1"/>
  </material>
  <material name="carriage_navy">
    <color rgba="0.15 0.20 0.45 1"/>
  </material>
  <material name="turntable_blue">
    <color rgba="0.15 0.45 0.90 1"/>
  </material>
  <material name="ram_green">
    <color rgba="0.20 0.70 0.30 1"/>
  </material>
  <material name="wrist_purple">
    <color rgba="0.60 0.30 0.80 1"/>
  </material>
  <material name="wrist_cyan">
    <color rgba="0.10 0.80 0.85 1"/>
  </material>
  <material name="tool_black">
    <color rgba="0.10 0.10 0.10 1"/>
  </material>
  <!-- ===================== fixed structure: DH frame 0, gantry, screws ===================== -->
  <link name="base_link"/>
  <link name="gantry">
    <visual>
      <origin rpy="0 0 0" xyz="-0.29 -0.8 0.07"/>
      <geometry>
        <box size="0.08 2.86 0.10"/>
      </geometry>
      <material name="gantry_grey"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="-0.29 -0.8 0.07"/>
      <geometry>
        <box size="0.08 2.86 0.10"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="0 0 0" xyz="0.29 -0.8 0.07"/>
      <geometry>
        <box size="0.08 2.86 0.10"/>
      </geometry>
      <material name="gantry_grey"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0.29 -0.8 0.07"/>
      <geometry>
        <box size="0.08 2.86 0.10"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="0 0 0" xyz="0 0.6299999999999999 0.07"/>
      <geometry>
        <box size="0.6599999999999999 0.10 0.10"/>
      </geometry>
      <material name="gantry_grey"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0.6299999999999999 0.07"/>
      <geometry>
        <box size="0.6599999999999999 0.10 0.10"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="0 0 0" xyz="0 -2.23 0.07"/>
      <geometry>
        <box size="0.6599999999999999 0.10 0.10"/>
      </geometry>
      <material name="gantry_grey"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 -2.23 0.07"/>
      <geometry>
        <box size="0.6599999999999999 0.10 0.10"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="0 0 0" xyz="-0.29 0.6299999999999999 -1.3175000000000001"/>
      <geometry>
        <box size="0.10 0.10 2.6350000000000002"/>
      </geometry>
      <material name="gantry_grey"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="-0.29 0.6299999999999999 -1.3175000000000001"/>
      <geometry>
        <box size="0.10 0.10 2.6350000000000002"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="0 0 0" xyz="0.29 0.6299999999999999 -1.3175000000000001"/>
      <geometry>
        <box size="0.10 0.10 2.6350000000000002"/>
      </geometry>
      <material name="gantry_grey"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0.29 0.6299999999999999 -1.3175000000000001"/>
      <geometry>
        <box size="0.10 0.10 2.6350000000000002"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="0 0 0" xyz="-0.29 -2.23 -1.3175000000000001"/>
      <geometry>
        <box size="0.10 0.10 2.6350000000000002"/>
      </geometry>
      <material name="gantry_grey"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="-0.29 -2.23 -1.3175000000000001"/>
      <geometry>
        <box size="0.10 0.10 2.6350000000000002"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="0 0 0" xyz="0.29 -2.23 -1.3175000000000001"/>
      <geometry>
        <box size="0.10 0.10 2.6350000000000002"/>
      </geometry>
      <material name="gantry_grey"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0.29 -2.23 -1.3175000000000001"/>
      <geometry>
        <box size="0.10 0.10 2.6350000000000002"/>
      </geometry>
    </collision>
  </link>
  <joint name="gantry_mount" type="fixed">
    <parent link="base_link"/>
    <child link="gantry"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
  </joint>
  <link name="screw_1">
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="2.56" radius="0.02"/>
      </geometry>
      <material name="screw_steel"/>
    </visual>
    <collision>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="2.56" radius="0.02"/>
      </geometry>
    </collision>
  </link>
  <joint name="screw_1_mount" type="fixed">
    <parent link="base_link"/>
    <child link="screw_1"/>
    <origin rpy="0 0 0" xyz="-0.21 -0.8 0"/>
  </joint>
  <link name="screw_2">
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="2.56" radius="0.02"/>
      </geometry>
      <material name="screw_steel"/>
    </visual>
    <collision>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="2.56" radius="0.02"/>
      </geometry>
    </collision>
  </link>
  <joint name="screw_2_mount" type="fixed">
    <parent link="base_link"/>
    <child link="screw_2"/>
    <origin rpy="0 0 0" xyz="0.21 -0.8 0"/>
  </joint>
  <!-- ===================== equivalent serial chain (DH frames 1..6) ===================== -->
  <link name="carriage">
    <visual>
      <origin rpy="0 0 0" xyz="0 0.09 0"/>
      <geometry>
        <box size="0.3 0.03 0.24"/>
      </geometry>
      <material name="carriage_navy"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0.09 0"/>
      <geometry>
        <box size="0.3 0.03 0.24"/>
      </geometry>
    </collision>
  </link>
  <joint name="phi1" type="prismatic">
    <parent link="base_link"/>
    <child link="carriage"/>
    <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="20000.0" lower="-0.2" upper="1.8" velocity="5.0"/>
  </joint>
  <link name="turntable">
    <inertial>
      <origin rpy="0 0 0" xyz="0.0 0.0 -0.044182000000000006"/>
      <mass value="83.025"/>
      <inertia ixx="3.291706841" ixy="6.1008e-05" ixz="1.5858e-05" iyy="5.095170781999999" iyz="0.001019065" izz="2.367692766"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -0.04"/>
      <geometry>
        <cylinder length="0.05" radius="0.14"/>
      </geometry>
      <material name="turntable_blue"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 -0.04"/>
      <geometry>
        <cylinder length="0.05" radius="0.14"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <box size="0.9199999999999999 0.03 0.03"/>
      </geometry>
      <material name="rod_red"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <box size="0.9199999999999999 0.03 0.03"/>
      </geometry>
    </collision>
  </link>
  <joint name="phi2" type="revolute">
    <parent link="carriage"/>
    <child link="turntable"/>
    <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="5000.0" lower="-0.9250245035569946" upper="0.9250245035569946" velocity="12.0"/>
  </joint>
  <link name="ram">
    <inertial>
      <origin rpy="0 0 0" xyz="0.145437 -0.001306 -0.8489249999999999"/>
      <mass value="21.333"/>
      <inertia ixx="1.475990573" ixy="-0.003970014" ixz="-0.7481966329999999" iyy="2.366543574" iyz="-0.008327223" izz="0.911968216"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -1.2175"/>
      <geometry>
        <box size="0.12 0.12 2.435"/>
      </geometry>
      <material name="ram_green"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 -1.2175"/>
      <geometry>
        <box size="0.12 0.12 2.435"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="0 0 0" xyz="0.225 0 0"/>
      <geometry>
        <box size="0.45 0.09 0.09"/>
      </geometry>
      <material name="ram_green"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0.225 0 0"/>
      <geometry>
        <box size="0.45 0.09 0.09"/>
      </geometry>
    </collision>
  </link>
  <joint name="phi3" type="prismatic">
    <parent link="turntable"/>
    <child link="ram"/>
    <origin rpy="0 0 1.5707963267948966" xyz="0 0 1.085"/>
    <axis xyz="0 0 1"/>
    <limit effort="20000.0" lower="0.0" upper="1.2" velocity="5.0"/>
  </joint>
  <link name="wrist_4">
    <inertial>
      <origin rpy="0 0 0" xyz="0.0 0.2859908 -0.3760564"/>
      <mass value="8.022"/>
      <inertia ixx="0.14226597700000002" ixy="-8.2e-08" ixz="-7.899999999999999e-08" iyy="0.031202774" iyz="-0.032188731" izz="0.123206966"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -0.10"/>
      <geometry>
        <cylinder length="0.1" radius="0.06"/>
      </geometry>
      <material name="wrist_purple"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 -0.10"/>
      <geometry>
        <cylinder length="0.1" radius="0.06"/>
      </geometry>
    </collision>
  </link>
  <joint name="phi4" type="revolute">
    <parent link="ram"/>
    <child link="wrist_4"/>
    <origin rpy="0 0 0" xyz="0.45 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1000.0" lower="-6.283185307179586" upper="6.283185307179586" velocity="12.0"/>
  </joint>
  <link name="wrist_5">
    <inertial>
      <origin rpy="0 0 0" xyz="-0.052909 -0.1847253 -0.1847253"/>
      <mass value="9.12"/>
      <inertia ixx="0.036160107999999996" ixy="-0.013028529" ixz="-0.013067197" iyy="0.10682428" iyz="-0.012748550999999999" izz="0.106825978"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -0.06"/>
      <geometry>
        <cylinder length="0.12" radius="0.045"/>
      </geometry>
      <material name="wrist_cyan"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 -0.06"/>
      <geometry>
        <cylinder length="0.12" radius="0.045"/>
      </geometry>
    </collision>
  </link>
  <joint name="phi5" type="revolute">
    <parent link="wrist_4"/>
    <child link="wrist_5"/>
    <origin rpy="0.7853981633974483 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1000.0" lower="-6.283185307179586" upper="6.283185307179586" velocity="12.0"/>
  </joint>
  <link name="tool">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -0.04"/>
      <geometry>
        <cylinder length="0.08" radius="0.012"/>
      </geometry>
      <material name="tool_black"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 -0.04"/>
      <geometry>
        <cylinder length="0.08" radius="0.012"/>
      </geometry>
    </collision>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <sphere radius="0.018"/>
      </geometry>
      <material name="tool_black"/>
    </visual>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="wrist_5"/>
    <child link="tool"/>
    <origin rpy="-0.7853981633974483 0 0" xyz="0 0 0"/>
  </joint>
  <link name="nut_1">
    <inertial>
      <origin rpy="0 0 0" xyz="0.0 0.0 0.0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00125" ixy="0.0" ixz="0.0" iyy="0.0017000000000000001" iyz="0.0" izz="0.00205"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0.055"/>
      <geometry>
        <box size="0.12 0.16 0.05"/>
      </geometry>
      <material name="nut_orange"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0.055"/>
      <geometry>
        <box size="0.12 0.16 0.05"/>
      </geometry>
    </collision>
  </link>
  <joint name="X1" type="prismatic">
    <parent link="base_link"/>
    <child link="nut_1"/>
    <origin rpy="0 0 0" xyz="-0.21 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit effort="20000.0" lower="-0.48" upper="2.08" velocity="5.0"/>
  </joint>
  <link name="block_1">
    <inertial>
      <origin rpy="0 0 0" xyz="0.0 0.0 0.0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0008333333333333333" ixy="0.0" ixz="0.0" iyy="0.0011333333333333334" iyz="0.0" izz="0.0013666666666666666"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <box size="0.1 0.08 0.06"/>
      </geometry>
      <material name="block_yellow"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <box size="0.1 0.08 0.06"/>
      </geometry>
    </collision>
  </link>
  <joint name="beta1" type="revolute">
    <parent link="nut_1"/>
    <child link="block_1"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="0" lower="-1.5707963267948966" upper="1.5707963267948966" velocity="12.0"/>
  </joint>
  <link name="slider_1"/>
  <joint name="s1" type="prismatic">
    <parent link="block_1"/>
    <child link="slider_1"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="0" lower="0" upper="0.44894442963572145" velocity="5.0"/>
  </joint>
  <link name="loop_1_nut_side"/>
  <joint name="loop_1_nut_side_mount" type="fixed">
    <parent link="slider_1"/>
    <child link="loop_1_nut_side"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
  </joint>
  <!-- the matching marker on the rod: turntable frame turned by pi about x2 so z points up -->
  <link name="loop_1_rod_side"/>
  <joint name="loop_1_rod_side_mount" type="fixed">
    <parent link="turntable"/>
    <child link="loop_1_rod_side"/>
    <origin rpy="3.141592653589793 0 0" xyz="0 0 0"/>
  </joint>
  <link name="nut_2">
    <inertial>
      <origin rpy="0 0 0" xyz="0.0 0.0 0.0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00125" ixy="0.0" ixz="0.0" iyy="0.0017000000000000001" iyz="0.0" izz="0.00205"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0.055"/>
      <geometry>
        <box size="0.12 0.16 0.05"/>
      </geometry>
      <material name="nut_orange"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0.055"/>
      <geometry>
        <box size="0.12 0.16 0.05"/>
      </geometry>
    </collision>
  </link>
  <joint name="X2" type="prismatic">
    <parent link="base_link"/>
    <child link="nut_2"/>
    <origin rpy="0 0 0" xyz="0.21 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit effort="20000.0" lower="-0.48" upper="2.08" velocity="5.0"/>
  </joint>
  <link name="block_2">
    <inertial>
      <origin rpy="0 0 0" xyz="0.0 0.0 0.0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0008333333333333333" ixy="0.0" ixz="0.0" iyy="0.0011333333333333334" iyz="0.0" izz="0.0013666666666666666"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <box size="0.1 0.08 0.06"/>
      </geometry>
      <material name="block_yellow"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <box size="0.1 0.08 0.06"/>
      </geometry>
    </collision>
  </link>
  <joint name="beta2" type="revolute">
    <parent link="nut_2"/>
    <child link="block_2"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="0" lower="-1.5707963267948966" upper="1.5707963267948966" velocity="12.0"/>
  </joint>
  <link name="slider_2"/>
  <joint name="s2" type="prismatic">
    <parent link="block_2"/>
    <child link="slider_2"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit effort="0" lower="0" upper="0.44894442963572145" velocity="5.0"/>
  </joint>
  <link name="loop_2_nut_side"/>
  <joint name="loop_2_nut_side_mount" type="fixed">
    <parent link="slider_2"/>
    <child link="loop_2_nut_side"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
  </joint>
  <!-- the matching marker on the rod: turntable frame turned by pi about x2 so z points up -->
  <link name="loop_2_rod_side"/>
  <joint name="loop_2_rod_side_mount" type="fixed">
    <parent link="turntable"/>
    <child link="loop_2_rod_side"/>
    <origin rpy="3.141592653589793 0 0" xyz="0 0 0"/>
  </joint>
</robot>
