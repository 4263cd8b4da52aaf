<?xml version="1.0"?>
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
<robot name="hybrid5dof" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="L0" default=""/>
  <xacro:arg name="L1" default=""/>
  <xacro:arg name="L3" default=""/>
  <xacro:arg name="q_lower" default=""/>
  <xacro:arg name="q_upper" default=""/>
  <xacro:arg name="screw_min" default=""/>
  <xacro:arg name="screw_max" default=""/>
  <xacro:arg name="slide_max" default=""/>
  <xacro:arg name="block_limit" default=""/>
  <xacro:arg name="effort" default=""/>
  <xacro:arg name="velocity" default=""/>
  <xacro:arg name="block_size" default=""/>
  <xacro:arg name="inertials" default=""/>

  <xacro:property name="L0" value="$(arg L0)"/>
  <xacro:property name="L1" value="$(arg L1)"/>
  <xacro:property name="L3" value="$(arg L3)"/>
  <xacro:property name="lo" value="${[float(v) for v in '$(arg q_lower)'.split()]}"/>
  <xacro:property name="hi" value="${[float(v) for v in '$(arg q_upper)'.split()]}"/>
  <xacro:property name="screw_min" value="$(arg screw_min)"/>
  <xacro:property name="screw_max" value="$(arg screw_max)"/>
  <xacro:property name="slide_max" value="$(arg slide_max)"/>
  <xacro:property name="block_limit" value="$(arg block_limit)"/>
  <xacro:property name="effort" value="${[float(v) for v in '$(arg effort)'.split()]}"/>
  <xacro:property name="velocity" value="${[float(v) for v in '$(arg velocity)'.split()]}"/>
  <!-- inertials: "name m cx cy cz ixx ixy ixz iyy iyz izz; ..." (SI, about the COM) -->
  <xacro:property name="inertial_table"
      value="${dict((r.split()[0], [float(v) for v in r.split()[1:]]) for r in '$(arg inertials)'.split(';'))}"/>

  <!-- cosmetic sizes [m] -->
  <xacro:property name="floor_z" value="${-(L0 + hi[2] + 0.35)}"/>
  <xacro:property name="rail_length" value="${screw_max - screw_min + 0.3}"/>
  <xacro:property name="rail_centre" value="${-(screw_max + screw_min) / 2}"/>
  <xacro:property name="rod_length" value="${L3 + 0.5}"/>
  <xacro:property name="ram_length" value="${L0 + hi[2] + 0.15}"/>

  <material name="gantry_grey"><color rgba="0.55 0.57 0.60 1"/></material>
  <material name="screw_steel"><color rgba="0.80 0.80 0.82 1"/></material>
  <material name="nut_orange"><color rgba="0.95 0.50 0.10 1"/></material>
  <material name="block_yellow"><color rgba="0.95 0.85 0.15 1"/></material>
  <material name="rod_red"><color rgba="0.85 0.15 0.15 1"/></material>
  <material name="carriage_navy"><color rgba="0.15 0.20 0.45 1"/></material>
  <material name="turntable_blue"><color rgba="0.15 0.45 0.90 1"/></material>
  <material name="ram_green"><color rgba="0.20 0.70 0.30 1"/></material>
  <material name="wrist_purple"><color rgba="0.60 0.30 0.80 1"/></material>
  <material name="wrist_cyan"><color rgba="0.10 0.80 0.85 1"/></material>
  <material name="tool_black"><color rgba="0.10 0.10 0.10 1"/></material>

  <xacro:macro name="inertial_of" params="key">
    <xacro:property name="row" value="${inertial_table[key]}"/>
    <xacro:if value="${row[0] > 0}">
      <inertial>
        <origin xyz="${row[1]} ${row[2]} ${row[3]}" rpy="0 0 0"/>
        <mass value="${row[0]}"/>
        <inertia ixx="${row[4]}" ixy="${row[5]}" ixz="${row[6]}" iyy="${row[7]}" iyz="${row[8]}" izz="${row[9]}"/>
      </inertial>
    </xacro:if>
  </xacro:macro>

  <xacro:macro name="box_part" params="size xyz:='0 0 0' rpy:='0 0 0' material">
    <visual>
      <origin xyz="${xyz}" rpy="${rpy}"/>
      <geometry><box size="${size}"/></geometry>
      <material name="${material}"/>
    </visual>
    <collision>
      <origin xyz="${xyz}" rpy="${rpy}"/>
      <geometry><box size="${size}"/></geometry>
    </collision>
  </xacro:macro>

  <xacro:macro name="cylinder_part" params="radius length xyz:='0 0 0' rpy:='0 0 0' material">
    <visual>
      <origin xyz="${xyz}" rpy="${rpy}"/>
      <geometry><cylinder radius="${radius}" length="${length}"/></geometry>
      <material name="${material}"/>
    </visual>
    <collision>
      <origin xyz="${xyz}" rpy="${rpy}"/>
      <geometry><cylinder radius="${radius}" length="${length}"/></geometry>
    </collision>
  </xacro:macro>

  <!-- ===================== fixed structure: DH frame 0, gantry, screws ===================== -->
  <link name="base_link"/>

  <link name="gantry">
    <!-- side beams carrying the screws, cross beams and four posts to the floor -->
    <xacro:box_part size="0.08 ${rail_length} 0.10" xyz="${-L3/2 - 0.08} ${rail_centre} 0.07" material="gantry_grey"/>
    <xacro:box_part size="0.08 ${rail_length} 0.10" xyz="${L3/2 + 0.08} ${rail_centre} 0.07" material="gantry_grey"/>
    <xacro:box_part size="${L3 + 0.24} 0.10 0.10" xyz="0 ${rail_centre + rail_length/2} 0.07" material="gantry_grey"/>
    <xacro:box_part size="${L3 + 0.24} 0.10 0.10" xyz="0 ${rail_centre - rail_length/2} 0.07" material="gantry_grey"/>
    <xacro:box_part size="0.10 0.10 ${-floor_z}" xyz="${-L3/2 - 0.08} ${rail_centre + rail_length/2} ${floor_z/2}" material="gantry_grey"/>
    <xacro:box_part size="0.10 0.10 ${-floor_z}" xyz="${L3/2 + 0.08} ${rail_centre + rail_length/2} ${floor_z/2}" material="gantry_grey"/>
    <xacro:box_part size="0.10 0.10 ${-floor_z}" xyz="${-L3/2 - 0.08} ${rail_centre - rail_length/2} ${floor_z/2}" material="gantry_grey"/>
    <xacro:box_part size="0.10 0.10 ${-floor_z}" xyz="${L3/2 + 0.08} ${rail_centre - rail_length/2} ${floor_z/2}" material="gantry_grey"/>
  </link>
  <joint name="gantry_mount" type="fixed">
    <parent link="base_link"/><child link="gantry"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <xacro:macro name="screw" params="index x">
    <link name="screw_${index}">
      <xacro:cylinder_part radius="0.02" length="${screw_max - screw_min}" xyz="0 0 0" rpy="${pi/2} 0 0" material="screw_steel"/>
    </link>
    <joint name="screw_${index}_mount" type="fixed">
      <parent link="base_link"/><child link="screw_${index}"/>
      <origin xyz="${x} ${rail_centre} 0" rpy="0 0 0"/>
    </joint>
  </xacro:macro>
  <xacro:screw index="1" x="${-L3/2}"/>
  <xacro:screw index="2" x="${L3/2}"/>

  <!-- ===================== equivalent serial chain (DH frames 1..6) ===================== -->
  <link name="carriage">
    <xacro:inertial_of key="carriage"/>
    <xacro:box_part size="${L3 - 0.12} 0.03 0.24" xyz="0 0.09 0" material="carriage_navy"/>
  </link>
  <joint name="phi1" type="prismatic">
    <parent link="base_link"/><child link="carriage"/>
    <origin xyz="0 0 0" rpy="${pi/2} 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="${lo[0]}" upper="${hi[0]}" effort="${effort[0]}" velocity="${velocity[0]}"/>
  </joint>

  <link name="turntable">
    <!-- DH link 2: turntable with the swing rod (the rod is part of link 2) -->
    <xacro:inertial_of key="turntable"/>
    <xacro:cylinder_part radius="0.14" length="0.05" xyz="0 0 -0.04" material="turntable_blue"/>
    <xacro:box_part size="${rod_length} 0.03 0.03" material="rod_red"/>
  </link>
  <joint name="phi2" type="revolute">
    <parent link="carriage"/><child link="turntable"/>
    <origin xyz="0 0 0" rpy="${pi/2} 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="${lo[1]}" upper="${hi[1]}" effort="${effort[1]}" velocity="${velocity[1]}"/>
  </joint>

  <link name="ram">
    <!-- DH link 3: vertical ram (z3 points down) and the horizontal arm along x3 -->
    <xacro:inertial_of key="ram"/>
    <xacro:box_part size="0.12 0.12 ${ram_length}" xyz="0 0 ${-ram_length/2}" material="ram_green"/>
    <xacro:box_part size="${L1} 0.09 0.09" xyz="${L1/2} 0 0" material="ram_green"/>
  </link>
  <joint name="phi3" type="prismatic">
    <parent link="turntable"/><child link="ram"/>
    <origin xyz="0 0 ${L0}" rpy="0 0 ${pi/2}"/>
    <axis xyz="0 0 1"/>
    <limit lower="${lo[2]}" upper="${hi[2]}" effort="${effort[2]}" velocity="${velocity[2]}"/>
  </joint>

  <link name="wrist_4">
    <xacro:inertial_of key="wrist_4"/>
    <xacro:cylinder_part radius="0.06" length="0.10" xyz="0 0 -0.10" material="wrist_purple"/>
  </link>
  <joint name="phi4" type="revolute">
    <parent link="ram"/><child link="wrist_4"/>
    <origin xyz="${L1} 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="${lo[3]}" upper="${hi[3]}" effort="${effort[3]}" velocity="${velocity[3]}"/>
  </joint>

  <link name="wrist_5">
    <xacro:inertial_of key="wrist_5"/>
    <xacro:cylinder_part radius="0.045" length="0.12" xyz="0 0 -0.06" material="wrist_cyan"/>
  </link>
  <joint name="phi5" type="revolute">
    <parent link="wrist_4"/><child link="wrist_5"/>
    <origin xyz="0 0 0" rpy="${pi/4} 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="${lo[4]}" upper="${hi[4]}" effort="${effort[4]}" velocity="${velocity[4]}"/>
  </joint>

  <link name="tool">
    <!-- tool point = intersection of the phi4 and phi5 axes (DH frame 6) -->
    <xacro:cylinder_part radius="0.012" length="0.08" xyz="0 0 -0.04" material="tool_black"/>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.018"/></geometry>
      <material name="tool_black"/>
    </visual>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="wrist_5"/><child link="tool"/>
    <origin xyz="0 0 0" rpy="${-pi/4} 0 0"/>
  </joint>

  <!-- ===================== parallel pair: nuts, blocks, rod-in-block slides ===================== -->
  <!-- side +1 is screw S1 at x0 = -L3/2 (actuator X1), side 2 is S2 at x0 = +L3/2 (X2).
       X is measured along -y0 with the same zero as phi1. Block i turns about +z0 by
       beta_i (= -phi2 when closed); the slide runs along the block's x axis, from the pivot
       towards the turntable centre (direction sign[i]), s_i = L3 / (2 cos phi2) when closed. -->
  <xacro:macro name="leg" params="index x slide_sign">
    <link name="nut_${index}">
      <xacro:inertial_of key="nut_${index}"/>
      <xacro:box_part size="0.12 0.16 0.05" xyz="0 0 0.055" material="nut_orange"/>
    </link>
    <joint name="X${index}" type="prismatic">
      <parent link="base_link"/><child link="nut_${index}"/>
      <origin xyz="${x} 0 0" rpy="0 0 0"/>
      <axis xyz="0 -1 0"/>
      <limit lower="${screw_min}" upper="${screw_max}" effort="${effort[0]}" velocity="${velocity[0]}"/>
    </joint>
    <link name="block_${index}">
      <xacro:inertial_of key="block_${index}"/>
      <xacro:box_part size="$(arg block_size)" material="block_yellow"/>
    </link>
    <joint name="beta${index}" type="revolute">
      <parent link="nut_${index}"/><child link="block_${index}"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <axis xyz="0 0 1"/>
      <limit lower="${-block_limit}" upper="${block_limit}" effort="0" velocity="${velocity[1]}"/>
    </joint>
    <link name="slider_${index}"/>
    <joint name="s${index}" type="prismatic">
      <parent link="block_${index}"/><child link="slider_${index}"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <axis xyz="${slide_sign} 0 0"/>
      <limit lower="0" upper="${slide_max}" effort="0" velocity="${velocity[0]}"/>
    </joint>
    <link name="loop_${index}_nut_side"/>
    <joint name="loop_${index}_nut_side_mount" type="fixed">
      <parent link="slider_${index}"/><child link="loop_${index}_nut_side"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </joint>
    <!-- the matching marker on the rod: turntable frame turned by pi about x2 so z points up -->
    <link name="loop_${index}_rod_side"/>
    <joint name="loop_${index}_rod_side_mount" type="fixed">
      <parent link="turntable"/><child link="loop_${index}_rod_side"/>
      <origin xyz="0 0 0" rpy="${pi} 0 0"/>
    </joint>
  </xacro:macro>
  <xacro:leg index="1" x="${-L3/2}" slide_sign="1"/>
  <xacro:leg index="2" x="${L3/2}" slide_sign="-1"/>
</robot>
