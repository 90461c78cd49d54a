<?xml version="1.0"?>
<!-- Barrett BH8-280 with box links (the first bundled model, kept for comparison), authored by scripts/make_assets.py from FACTS.md (no file copied). Units m, rad. -->
<robot name="barrett_boxes">
  <link name="palm">
    <collision>
      <origin xyz="0 0 0.033" rpy="0 0 0"/>
      <geometry><box size="0.089 0.1095 0.066"/></geometry>
    </collision>
  </link>
  <link name="f1_knuckle">
    <collision>
      <origin xyz="0 0.05 0.0269" rpy="0 0 0"/>
      <geometry><box size="0.02 0.03 0.014"/></geometry>
    </collision>
  </link>
  <joint name="f1_spread_joint" type="revolute">
    <parent link="palm"/>
    <child link="f1_knuckle"/>
    <origin xyz="0.025 0 0.0415" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="3.141592654" effort="1" velocity="2"/>
  </joint>
  <link name="f2_knuckle">
    <collision>
      <origin xyz="0 0.05 0.0269" rpy="0 0 0"/>
      <geometry><box size="0.02 0.03 0.014"/></geometry>
    </collision>
  </link>
  <joint name="f2_spread_joint" type="revolute">
    <parent link="palm"/>
    <child link="f2_knuckle"/>
    <origin xyz="-0.025 0 0.0415" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="3.141592654" effort="1" velocity="2"/>
    <mimic joint="f1_spread_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="f1_prox_link">
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.02 0.018 0.07"/></geometry>
    </collision>
  </link>
  <link name="f1_dist_link">
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.018 0.016 0.05"/></geometry>
    </collision>
  </link>
  <link name="f1_tip">
  </link>
  <joint name="f1_prox_joint" type="revolute">
    <parent link="f1_knuckle"/>
    <child link="f1_prox_link"/>
    <origin xyz="0 0.05 0.0339" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.443460953" effort="2.4" velocity="2"/>
  </joint>
  <joint name="f1_dist_joint" type="revolute">
    <parent link="f1_prox_link"/>
    <child link="f1_dist_link"/>
    <origin xyz="0 0 0.07" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.837758041" effort="1" velocity="2"/>
    <mimic joint="f1_prox_joint" multiplier="0.333333333333" offset="0"/>
  </joint>
  <joint name="f1_tip_joint" type="fixed">
    <parent link="f1_dist_link"/>
    <child link="f1_tip"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
  </joint>
  <link name="f2_prox_link">
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.02 0.018 0.07"/></geometry>
    </collision>
  </link>
  <link name="f2_dist_link">
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.018 0.016 0.05"/></geometry>
    </collision>
  </link>
  <link name="f2_tip">
  </link>
  <joint name="f2_prox_joint" type="revolute">
    <parent link="f2_knuckle"/>
    <child link="f2_prox_link"/>
    <origin xyz="0 0.05 0.0339" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.443460953" effort="2.4" velocity="2"/>
  </joint>
  <joint name="f2_dist_joint" type="revolute">
    <parent link="f2_prox_link"/>
    <child link="f2_dist_link"/>
    <origin xyz="0 0 0.07" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.837758041" effort="1" velocity="2"/>
    <mimic joint="f2_prox_joint" multiplier="0.333333333333" offset="0"/>
  </joint>
  <joint name="f2_tip_joint" type="fixed">
    <parent link="f2_dist_link"/>
    <child link="f2_tip"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
  </joint>
  <link name="f3_prox_link">
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.02 0.018 0.07"/></geometry>
    </collision>
  </link>
  <link name="f3_dist_link">
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.018 0.016 0.05"/></geometry>
    </collision>
  </link>
  <link name="f3_tip">
  </link>
  <joint name="f3_prox_joint" type="revolute">
    <parent link="palm"/>
    <child link="f3_prox_link"/>
    <origin xyz="0 -0.05 0.0754" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="2.443460953" effort="2.4" velocity="2"/>
  </joint>
  <joint name="f3_dist_joint" type="revolute">
    <parent link="f3_prox_link"/>
    <child link="f3_dist_link"/>
    <origin xyz="0 0 0.07" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.837758041" effort="1" velocity="2"/>
    <mimic joint="f3_prox_joint" multiplier="0.333333333333" offset="0"/>
  </joint>
  <joint name="f3_tip_joint" type="fixed">
    <parent link="f3_dist_link"/>
    <child link="f3_tip"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
  </joint>
</robot>
