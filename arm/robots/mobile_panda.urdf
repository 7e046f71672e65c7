<?xml version="1.0"?>
<!--
  placewise's default robot: the shipped Panda arm (panda.urdf, unchanged below the mount)
  on a mobile base with a torso lift, in the proportions of a PAL Tiago: a round base 0.54 m
  across and 0.30 m high, a torso column, a lift of 0.35 m, the arm mounted at the front of the
  torso. Written for placewise from those public dimensions; collision geometry only. The
  fingers open 0.14 m in all (0.07 m each, a Robotiq 2F-140-class stroke) instead of the
  Panda's 0.08 m, so that the catalog's cans and boxes up to 13 cm across can be grasped; the
  hand's 0.2 m wide body holds them at full opening.

  Frames: base_footprint is the floor under the base's centre (z up, the base's front is +x).
  base_x_joint, base_y_joint and base_yaw_joint are the planar base (x, y and yaw on the floor),
  torso_lift_joint the lift; together they are the mount, which the executor sets for each pick
  and place (RobotModel::mount_joints) and never plans through. panda_link0, the arm's base,
  stands on the torso's top plate 0.20 m in front of the base's centre, 0.76 m above the floor
  at the lowest lift. The table top is 0.75 m above the floor (ExecutorOptions::table_height).
-->
<robot name="mobile_panda">
  <link name="base_footprint"/>
  <link name="base_x_link"/>
  <link name="base_y_link"/>
  <joint name="base_x_joint" type="prismatic">
    <parent link="base_footprint"/><child link="base_x_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-20" upper="20" velocity="0.5" effort="100"/>
  </joint>
  <joint name="base_y_joint" type="prismatic">
    <parent link="base_x_link"/><child link="base_y_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-20" upper="20" velocity="0.5" effort="100"/>
  </joint>
  <joint name="base_yaw_joint" type="continuous">
    <parent link="base_y_link"/><child link="mobile_base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit velocity="1.0" effort="100"/>
  </joint>

  <link name="mobile_base_link">
    <collision name="base">
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.27" length="0.30"/></geometry>
    </collision>
  </link>
  <joint name="torso_fixed_joint" type="fixed">
    <parent link="mobile_base_link"/><child link="torso_fixed_link"/>
    <origin xyz="-0.06 0 0.30" rpy="0 0 0"/>
  </joint>
  <link name="torso_fixed_link">
    <collision name="column">
      <origin xyz="0 0 0.23" rpy="0 0 0"/>
      <geometry><box size="0.26 0.30 0.46"/></geometry>
    </collision>
  </link>
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="torso_fixed_link"/><child link="torso_lift_link"/>
    <origin xyz="0 0 0.46" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.35" velocity="0.07" effort="2000"/>
  </joint>
  <link name="torso_lift_link">
    <collision name="lift_column">
      <origin xyz="0 0 -0.20" rpy="0 0 0"/>
      <geometry><box size="0.22 0.26 0.40"/></geometry>
    </collision>
    <collision name="top_plate">
      <origin xyz="0.12 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.40 0.26 0.06"/></geometry>
    </collision>
  </link>
  <joint name="arm_mount_joint" type="fixed">
    <parent link="torso_lift_link"/><child link="panda_link0"/>
    <origin xyz="0.26 0 0" rpy="0 0 0"/>
  </joint>
  <link name="panda_link0">
    <collision name="base">
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.085" length="0.15"/></geometry>
    </collision>
    <collision name="base_connector">
      <origin xyz="-0.1 0 0.045" rpy="0 0 0"/>
      <geometry><box size="0.11 0.12 0.09"/></geometry>
    </collision>
  </link>

  <link name="panda_link1">
    <collision name="capsule_link1">
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.16"/></geometry>
    </collision>
  </link>

  <link name="panda_link2">
    <collision name="capsule_link2">
      <origin xyz="0 -0.07 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.07" length="0.14"/></geometry>
    </collision>
  </link>

  <link name="panda_link3">
    <collision name="capsule_link3_arm">
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.1"/></geometry>
    </collision>
    <collision name="capsule_link3_elbow">
      <origin xyz="0.0825 0.03 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.06"/></geometry>
    </collision>
  </link>

  <link name="panda_link4">
    <collision name="capsule_link4_elbow">
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.06"/></geometry>
    </collision>
    <collision name="capsule_link4_arm">
      <origin xyz="-0.0825 0.06 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
  </link>

  <link name="panda_link5">
    <collision name="capsule_link5_arm">
      <origin xyz="0 0 -0.21" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
    </collision>
    <collision name="capsule_link5_wrist">
      <origin xyz="0 0.075 -0.09" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
    </collision>
    <collision name="capsule_link5_joint6">
      <origin xyz="0 0.04 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.08"/></geometry>
    </collision>
  </link>

  <link name="panda_link6">
    <collision name="capsule_link6">
      <origin xyz="0.044 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.055" length="0.088"/></geometry>
    </collision>
  </link>

  <link name="panda_link7">
    <collision name="capsule_link7">
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.05"/></geometry>
    </collision>
  </link>

  <!-- The flange. -->
  <link name="panda_link8"/>

  <!-- The hand's body ends where the fingers are mounted (z 0.0584), so a grasp can reach
       0.045 m (the fingers' length up to the TCP) over an object before the hand touches it. -->
  <link name="panda_hand">
    <collision name="hand">
      <origin xyz="0 0 0.0292" rpy="0 0 0"/>
      <geometry><box size="0.06 0.2 0.0584"/></geometry>
    </collision>
  </link>

  <!-- Each finger's inner face is at its joint's origin: the fingers touch at zero opening. -->
  <link name="panda_leftfinger">
    <collision name="leftfinger">
      <origin xyz="0 0.009 0.027" rpy="0 0 0"/>
      <geometry><box size="0.02 0.018 0.054"/></geometry>
    </collision>
  </link>

  <link name="panda_rightfinger">
    <collision name="rightfinger">
      <origin xyz="0 -0.009 0.027" rpy="0 0 0"/>
      <geometry><box size="0.02 0.018 0.054"/></geometry>
    </collision>
  </link>

  <link name="panda_tcp"/>

  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>

  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.175" effort="87"/>
  </joint>

  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>

  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.175" effort="87"/>
  </joint>

  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>

  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.61" effort="12"/>
  </joint>

  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>

  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>

  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/>
  </joint>

  <joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.07" velocity="0.2" effort="20"/>
  </joint>

  <joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.07" velocity="0.2" effort="20"/>
    <mimic joint="panda_finger_joint1"/>
  </joint>

  <joint name="panda_hand_tcp_joint" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>
</robot>
