<?xml version="1.0"?>
<!--
  A 7-joint Franka-Panda-like arm with a parallel gripper, written for placewise from the Panda's
  public kinematic parameters (joint origins, limits and velocities as published for
  franka_description; efforts from the datasheet). Collision geometry is a hand-made,
  conservative approximation of the real links by capsules (a <cylinder> whose <collision> is
  named "capsule_..."), boxes and cylinders; there are no meshes.

  Frames: panda_link0 is the base (z up, the arm's "front" is +x). panda_tcp is the tool centre
  point between the fingertips: its z axis is the approach direction (out of the hand, towards
  the fingers), its y axis the direction in which the fingers open. A top-down grasp is a TCP
  whose z axis points down.
-->
<robot name="panda">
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
    <limit lower="0" upper="0.04" velocity="0.2" effort="20"/>
  </joint>

  <joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" velocity="0.2" effort="20"/>
    <mimic joint="panda_finger_joint1"/>
  </joint>

  <joint name="panda_hand_tcp_joint" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>
</robot>
