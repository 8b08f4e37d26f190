<?xml version="1.0" ?>
<robot name="turtlebot">
  <link name="base_link">
    <collision><geometry><cylinder length="0.10938" radius="0.176"/></geometry><origin rpy="0 0 0" xyz="0.0 0 0.05949"/></collision>
    <inertial><mass value="2.4"/><origin xyz="0 0 0"/><inertia ixx="0.0001" ixy="0.0" ixz="0.0" iyy="0.0001" iyz="0.0" izz="0.0001"/></inertial>
  </link>
  <joint name="wheel_left_joint" type="continuous"><parent link="base_link"/><child link="wheel_left_link"/><origin rpy="-1.57079632679 0 0" xyz="0.00 0.115 0.0250"/><axis xyz="0 0 1"/></joint>
  <link name="wheel_left_link">
    <collision><geometry><cylinder length="0.0206" radius="0.0352"/></geometry><origin rpy="0 0 0" xyz="0 0 0"/></collision>
    <inertial><mass value="0.1"/><origin xyz="0 0 0"/><inertia ixx="0.01" ixy="0.0" ixz="0.0" iyy="0.01" iyz="0.0" izz="0.01"/></inertial>
    <contact><lateral_friction value="1.0"/><rolling_friction value="0.0"/><stiffness value="30000"/><damping value="1000"/></contact>
  </link>
  <joint name="wheel_right_joint" type="continuous"><parent link="base_link"/><child link="wheel_right_link"/><origin rpy="-1.57079632679 0 0" xyz="0.00 -0.115 0.0250"/><axis xyz="0 0 1"/></joint>
  <link name="wheel_right_link">
    <collision><geometry><cylinder length="0.0206" radius="0.0350"/></geometry><origin rpy="0 0 0" xyz="0 0 0"/></collision>
    <inertial><mass value="0.1"/><origin xyz="0 0 0"/><inertia ixx="0.01" ixy="0.0" ixz="0.0" iyy="0.01" iyz="0.0" izz="0.01"/></inertial>
    <contact><lateral_friction value="1.0"/><rolling_friction value="0.0"/><stiffness value="30000"/><damping value="10000"/></contact>
  </link>
  <joint name="caster_front_joint" type="fixed"><parent link="base_link"/><child link="caster_front_link"/><origin rpy="-1.57079632679 0 0" xyz="0.115 0.0 0.007"/></joint>
  <link name="caster_front_link">
    <collision><geometry><cylinder length="0.0176" radius="0.017"/></geometry><origin rpy="0 0 0" xyz="0 0 0"/></collision>
    <inertial><mass value="0.01"/><origin xyz="0 0 0"/><inertia ixx="0.001" ixy="0.0" ixz="0.0" iyy="0.001" iyz="0.0" izz="0.001"/></inertial>
    <contact><lateral_friction value="0.0"/><rolling_friction value="0.0"/><stiffness value="30000"/><damping value="10000"/></contact>
  </link>
  <joint name="caster_back_joint" type="fixed"><parent link="base_link"/><child link="caster_back_link"/><origin rpy="-1.57079632679 0 0" xyz="-0.135 0.0 0.009"/></joint>
  <link name="caster_back_link">
    <collision><geometry><cylinder length="0.0176" radius="0.017"/></geometry><origin rpy="0 0 0" xyz="0 0 0"/></collision>
    <inertial><mass value="0.01"/><origin xyz="0 0 0"/><inertia ixx="0.001" ixy="0.0" ixz="0.0" iyy="0.001" iyz="0.0" izz="0.001"/></inertial>
    <contact><lateral_friction value="0.0"/><rolling_friction value="0.0"/><stiffness value="30000"/><damping value="1000"/></contact>
  </link>
</robot>
