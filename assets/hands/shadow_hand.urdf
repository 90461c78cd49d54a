<?xml version="1.0"?>
<!-- Shadow Dexterous Hand (E series), authored by scripts/make_assets.py from FACTS.md (no file copied). Units m, rad. -->
<robot name="shadow_hand">
  <link name="forearm">
    <collision>
      <origin xyz="0 0 0.09" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.18"/></geometry>
    </collision>
  </link>
  <link name="wrist">
    <collision>
      <origin xyz="0 0 0.015" rpy="0 1.570796327 0"/>
      <geometry><capsule radius="0.015" length="0.02"/></geometry>
    </collision>
  </link>
  <link name="palm">
    <collision>
      <origin xyz="0 0 0.044" rpy="0 0 0"/>
      <geometry><box size="0.084 0.024 0.088"/></geometry>
    </collision>
  </link>
  <joint name="WRJ2" type="revolute">
    <parent link="forearm"/>
    <child link="wrist"/>
    <origin xyz="0 -0.01 0.213" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5235987756" upper="0.1745329252" effort="10" velocity="2"/>
  </joint>
  <joint name="WRJ1" type="revolute">
    <parent link="wrist"/>
    <child link="palm"/>
    <origin xyz="0 0 0.034" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6981317008" upper="0.4886921906" effort="30" velocity="2"/>
  </joint>
  <link name="ffknuckle">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.007"/></geometry>
    </collision>
  </link>
  <link name="ffproximal">
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.027"/></geometry>
    </collision>
  </link>
  <link name="ffmiddle">
    <collision>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><capsule radius="0.008" length="0.009"/></geometry>
    </collision>
  </link>
  <link name="ffdistal">
    <collision>
      <origin xyz="0 0 0.013" rpy="0 0 0"/>
      <geometry><capsule radius="0.007" length="0.012"/></geometry>
    </collision>
  </link>
  <link name="fftip">
  </link>
  <joint name="FFJ4" type="revolute">
    <parent link="palm"/>
    <child link="ffknuckle"/>
    <origin xyz="0.033 0 0.095" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3490658504" upper="0.3490658504" effort="2" velocity="2"/>
  </joint>
  <joint name="FFJ3" type="revolute">
    <parent link="ffknuckle"/>
    <child link="ffproximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2617993878" upper="1.570796327" effort="2" velocity="2"/>
  </joint>
  <joint name="FFJ2" type="revolute">
    <parent link="ffproximal"/>
    <child link="ffmiddle"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.570796327" effort="2" velocity="2"/>
  </joint>
  <joint name="FFJ1" type="revolute">
    <parent link="ffmiddle"/>
    <child link="ffdistal"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.570796327" effort="2" velocity="2"/>
    <mimic joint="FFJ2" multiplier="1" offset="0"/>
  </joint>
  <joint name="FFtip" type="fixed">
    <parent link="ffdistal"/>
    <child link="fftip"/>
    <origin xyz="0 0 0.026" rpy="0 0 0"/>
  </joint>
  <link name="mfknuckle">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.007"/></geometry>
    </collision>
  </link>
  <link name="mfproximal">
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.027"/></geometry>
    </collision>
  </link>
  <link name="mfmiddle">
    <collision>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><capsule radius="0.008" length="0.009"/></geometry>
    </collision>
  </link>
  <link name="mfdistal">
    <collision>
      <origin xyz="0 0 0.013" rpy="0 0 0"/>
      <geometry><capsule radius="0.007" length="0.012"/></geometry>
    </collision>
  </link>
  <link name="mftip">
  </link>
  <joint name="MFJ4" type="revolute">
    <parent link="palm"/>
    <child link="mfknuckle"/>
    <origin xyz="0.011 0 0.099" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3490658504" upper="0.3490658504" effort="2" velocity="2"/>
  </joint>
  <joint name="MFJ3" type="revolute">
    <parent link="mfknuckle"/>
    <child link="mfproximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2617993878" upper="1.570796327" effort="2" velocity="2"/>
  </joint>
  <joint name="MFJ2" type="revolute">
    <parent link="mfproximal"/>
    <child link="mfmiddle"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.570796327" effort="2" velocity="2"/>
  </joint>
  <joint name="MFJ1" type="revolute">
    <parent link="mfmiddle"/>
    <child link="mfdistal"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.570796327" effort="2" velocity="2"/>
    <mimic joint="MFJ2" multiplier="1" offset="0"/>
  </joint>
  <joint name="MFtip" type="fixed">
    <parent link="mfdistal"/>
    <child link="mftip"/>
    <origin xyz="0 0 0.026" rpy="0 0 0"/>
  </joint>
  <link name="rfknuckle">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.007"/></geometry>
    </collision>
  </link>
  <link name="rfproximal">
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.027"/></geometry>
    </collision>
  </link>
  <link name="rfmiddle">
    <collision>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><capsule radius="0.008" length="0.009"/></geometry>
    </collision>
  </link>
  <link name="rfdistal">
    <collision>
      <origin xyz="0 0 0.013" rpy="0 0 0"/>
      <geometry><capsule radius="0.007" length="0.012"/></geometry>
    </collision>
  </link>
  <link name="rftip">
  </link>
  <joint name="RFJ4" type="revolute">
    <parent link="palm"/>
    <child link="rfknuckle"/>
    <origin xyz="-0.011 0 0.095" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.3490658504" upper="0.3490658504" effort="2" velocity="2"/>
  </joint>
  <joint name="RFJ3" type="revolute">
    <parent link="rfknuckle"/>
    <child link="rfproximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2617993878" upper="1.570796327" effort="2" velocity="2"/>
  </joint>
  <joint name="RFJ2" type="revolute">
    <parent link="rfproximal"/>
    <child link="rfmiddle"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.570796327" effort="2" velocity="2"/>
  </joint>
  <joint name="RFJ1" type="revolute">
    <parent link="rfmiddle"/>
    <child link="rfdistal"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.570796327" effort="2" velocity="2"/>
    <mimic joint="RFJ2" multiplier="1" offset="0"/>
  </joint>
  <joint name="RFtip" type="fixed">
    <parent link="rfdistal"/>
    <child link="rftip"/>
    <origin xyz="0 0 0.026" rpy="0 0 0"/>
  </joint>
  <link name="lfmetacarpal">
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.06"/></geometry>
    </collision>
  </link>
  <joint name="LFJ5" type="revolute">
    <parent link="palm"/>
    <child link="lfmetacarpal"/>
    <origin xyz="-0.033 0 0.0207" rpy="0 0 0"/>
    <axis xyz="0.574 0 0.819"/>
    <limit lower="0" upper="0.7853981634" effort="2" velocity="2"/>
  </joint>
  <link name="lfknuckle">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.007"/></geometry>
    </collision>
  </link>
  <link name="lfproximal">
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.027"/></geometry>
    </collision>
  </link>
  <link name="lfmiddle">
    <collision>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><capsule radius="0.008" length="0.009"/></geometry>
    </collision>
  </link>
  <link name="lfdistal">
    <collision>
      <origin xyz="0 0 0.013" rpy="0 0 0"/>
      <geometry><capsule radius="0.007" length="0.012"/></geometry>
    </collision>
  </link>
  <link name="lftip">
  </link>
  <joint name="LFJ4" type="revolute">
    <parent link="lfmetacarpal"/>
    <child link="lfknuckle"/>
    <origin xyz="0 0 0.0658" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.3490658504" upper="0.3490658504" effort="2" velocity="2"/>
  </joint>
  <joint name="LFJ3" type="revolute">
    <parent link="lfknuckle"/>
    <child link="lfproximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2617993878" upper="1.570796327" effort="2" velocity="2"/>
  </joint>
  <joint name="LFJ2" type="revolute">
    <parent link="lfproximal"/>
    <child link="lfmiddle"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.570796327" effort="2" velocity="2"/>
  </joint>
  <joint name="LFJ1" type="revolute">
    <parent link="lfmiddle"/>
    <child link="lfdistal"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.570796327" effort="2" velocity="2"/>
    <mimic joint="LFJ2" multiplier="1" offset="0"/>
  </joint>
  <joint name="LFtip" type="fixed">
    <parent link="lfdistal"/>
    <child link="lftip"/>
    <origin xyz="0 0 0.026" rpy="0 0 0"/>
  </joint>
  <link name="thbase">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.006"/></geometry>
    </collision>
  </link>
  <link name="thproximal">
    <collision>
      <origin xyz="0 0 0.019" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.02"/></geometry>
    </collision>
  </link>
  <link name="thhub">
  </link>
  <link name="thmiddle">
    <collision>
      <origin xyz="0 0 0.016" rpy="0 0 0"/>
      <geometry><capsule radius="0.0085" length="0.015"/></geometry>
    </collision>
  </link>
  <link name="thdistal">
    <collision>
      <origin xyz="0 0 0.01375" rpy="0 0 0"/>
      <geometry><capsule radius="0.008" length="0.0115"/></geometry>
    </collision>
  </link>
  <link name="thtip">
  </link>
  <joint name="THJ5" type="revolute">
    <parent link="palm"/>
    <child link="thbase"/>
    <origin xyz="0.034 -0.0086 0.029" rpy="0 0.7853981634 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.047197551" upper="1.047197551" effort="2" velocity="2"/>
  </joint>
  <joint name="THJ4" type="revolute">
    <parent link="thbase"/>
    <child link="thproximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.221730476" effort="2" velocity="2"/>
  </joint>
  <joint name="THJ3" type="revolute">
    <parent link="thproximal"/>
    <child link="thhub"/>
    <origin xyz="0 0 0.038" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2094395102" upper="0.2094395102" effort="2" velocity="2"/>
  </joint>
  <joint name="THJ2" type="revolute">
    <parent link="thhub"/>
    <child link="thmiddle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6981317008" upper="0.6981317008" effort="2" velocity="2"/>
  </joint>
  <joint name="THJ1" type="revolute">
    <parent link="thmiddle"/>
    <child link="thdistal"/>
    <origin xyz="0 0 0.032" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.2617993878" upper="1.570796327" effort="2" velocity="2"/>
  </joint>
  <joint name="THtip" type="fixed">
    <parent link="thdistal"/>
    <child link="thtip"/>
    <origin xyz="0 0 0.0275" rpy="0 0 0"/>
  </joint>
</robot>
