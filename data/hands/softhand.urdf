<?xml version="1.0"?>
<!--
  basin: the Pisa/IIT SoftHand, right hand, as rigid links and revolute joints.

  Written by the basin project from the numbers of the hand's public description
  (CentroEPiaggio/pisa-iit-soft-hand, BSD-3-Clause; its meshes are CC BY 4.0 and are
  not used here). Lengths in metres, angles in radians.

  Frames
    wrist  the flange where the arm attaches (the frame the description's macro is
           placed at); the coupler, clamp and hand base are collision geometry of this
           link. z points from the arm into the hand.
    palm   the palm frame: fingers extend along +z and curl towards +x; the thumb is
           on +y (right hand). wrist_T_palm = translation (0.002, 0.00695, 0.0905).

  Joints: 19 independent coordinates (thumb abduction, inner, outer; for each of
  index, middle, ring, little: abduction, inner, middle, outer). Each flexion joint
  is a rolling joint: two parallel hinges 13 mm apart, each turning by the same
  angle. It is modelled exactly: the first hinge (X_joint, 0..pi/4) is the
  coordinate, the second (X_joint_mimic) follows it through a URDF <mimic> with
  multiplier 1, so the total flexion of a rolling joint is 0..pi/2. The frame
  between the two hinges is the link X_roll (no geometry, 1 g).

  Collision geometry: one box per link, the axis-aligned bounding box (in the link
  frame) of the original collision mesh; the wrist's coupler is a cylinder (its
  collision origin in the source, z = 0.031, disagrees with its visual, z = 0.0115;
  the visual is used, which puts the cylinder between the flange and the clamp).

  Inertia: masses are the physical ones (the source's values divided by 10; its
  unit conversion makes them 10x too large, as a comment there admits, for Gazebo
  stability); centres of mass are the source's; each inertia tensor is that of a
  solid box (the link's collision box, with the link's mass) about its own centre,
  placed at the centre of mass (the source's tensors carry a unit error). The
  roll frames get 1 g and a tiny isotropic inertia (the source gives them the
  same mass as a fingertip). The wrist has no <inertial>: the arm drives it.
-->
<robot name="pisa_iit_softhand_right">
  <link name="wrist">
    <!-- arm coupler (cylinder), clamp and hand base (boxes) -->
    <collision name="coupler">
      <origin xyz="0 0 0.0115" rpy="0 0 0"/>
      <geometry><cylinder radius="0.033" length="0.023"/></geometry>
    </collision>
    <collision name="clamp">
      <origin xyz="0 0 0.033" rpy="0 0 0"/>
      <geometry><box size="0.066 0.0725 0.0256"/></geometry>
    </collision>
    <collision name="base">
      <origin xyz="0 0 0.068" rpy="0 0 0"/>
      <geometry><box size="0.066 0.066 0.062"/></geometry>
    </collision>
  </link>

  <joint name="palm_joint" type="fixed">
    <parent link="wrist"/>
    <child link="palm"/>
    <origin xyz="0.002 0.00695 0.0905" rpy="0 0 0"/>
  </joint>
  <link name="palm">
    <inertial>
      <origin xyz="-0.004568758 -0.006808116 0.027653328" rpy="0 0 0"/>
      <mass value="0.228"/>
      <inertia ixx="0.000444726" ixy="0" ixz="0" iyy="0.000324182" iyz="0" izz="0.000176402"/>
    </inertial>
    <collision>
      <origin xyz="-0.00758 -0.0048005 0.0509345" rpy="0 0 0"/>
      <geometry><box size="0.03834 0.088399 0.124869"/></geometry>
    </collision>
  </link>

  <!-- thumb: abduction, then two rolling joints (inner, outer) -->

  <joint name="thumb_abd_joint" type="revolute">
    <parent link="palm"/>
    <child link="thumb_knuckle"/>
    <origin xyz="0.00566972 0.029616 0.055314" rpy="0 -0.38397275793662144 1.5707963267948966"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="1.570796327" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="thumb_knuckle">
    <inertial>
      <origin xyz="0.013608098 -0.000532174 -0.000216691" rpy="0 0 0"/>
      <mass value="0.009"/>
      <inertia ixx="6.41998e-07" ixy="0" ixz="0" iyy="1.51637e-06" iyz="0" izz="1.43659e-06"/>
    </inertial>
    <collision>
      <origin xyz="0.0136255 -0.003674 0.000426" rpy="0 0 0"/>
      <geometry><box size="0.039251 0.01936 0.021936"/></geometry>
    </collision>
  </link>

  <joint name="thumb_inner_joint" type="revolute">
    <parent link="thumb_knuckle"/>
    <child link="thumb_inner_roll"/>
    <origin xyz="0.0225 -0.0033 0" rpy="0.42662757656587236 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="thumb_inner_roll">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>

  <joint name="thumb_inner_joint_mimic" type="revolute">
    <parent link="thumb_inner_roll"/>
    <child link="thumb_proximal"/>
    <origin xyz="0.013 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
    <mimic joint="thumb_inner_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="thumb_proximal">
    <inertial>
      <origin xyz="0.005074337 -4.524e-06 -0.000262953" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.13742e-07" ixy="0" ixz="0" iyy="3.99932e-07" iyz="0" izz="3.38065e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.00521 0 0.000354" rpy="0 0 0"/>
      <geometry><box size="0.025082 0.0135 0.018186"/></geometry>
    </collision>
  </link>

  <joint name="thumb_outer_joint" type="revolute">
    <parent link="thumb_proximal"/>
    <child link="thumb_outer_roll"/>
    <origin xyz="0.009 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="thumb_outer_roll">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>

  <joint name="thumb_outer_joint_mimic" type="revolute">
    <parent link="thumb_outer_roll"/>
    <child link="thumb_distal"/>
    <origin xyz="0.013 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
    <mimic joint="thumb_outer_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="thumb_distal">
    <inertial>
      <origin xyz="0.009849094 5.6e-07 0.000820286" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="4.59972e-07" ixy="0" ixz="0" iyy="1.09115e-06" iyz="0" izz="9.34931e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.007996 0 0.000875" rpy="0 0 0"/>
      <geometry><box size="0.030654 0.0135 0.019228"/></geometry>
    </collision>
  </link>

  <!-- index: abduction, then three rolling joints (inner, middle, outer) -->

  <joint name="index_abd_joint" type="revolute">
    <parent link="palm"/>
    <child link="index_knuckle"/>
    <origin xyz="-0.0033 0.0195 0.0936994" rpy="1.5707963267948966 -1.4835299330931884 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.523598776" upper="0.523598776" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="index_knuckle">
    <inertial>
      <origin xyz="0.001285644 -9.58e-07 0.000425011" rpy="0 0 0"/>
      <mass value="0.009"/>
      <inertia ixx="5.91591e-07" ixy="0" ixz="0" iyy="9.81711e-07" iyz="0" izz="6.63494e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.0044995 0 0.000575" rpy="0 0 0"/>
      <geometry><box size="0.026503 0.0135 0.024628"/></geometry>
    </collision>
  </link>

  <joint name="index_inner_joint" type="revolute">
    <parent link="index_knuckle"/>
    <child link="index_inner_roll"/>
    <origin xyz="0.009 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="index_inner_roll">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>

  <joint name="index_inner_joint_mimic" type="revolute">
    <parent link="index_inner_roll"/>
    <child link="index_proximal"/>
    <origin xyz="0.013 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
    <mimic joint="index_inner_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="index_proximal">
    <inertial>
      <origin xyz="0.005074337 -4.524e-06 -0.000262953" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.13742e-07" ixy="0" ixz="0" iyy="3.99932e-07" iyz="0" izz="3.38065e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.00521 0 0.000354" rpy="0 0 0"/>
      <geometry><box size="0.025082 0.0135 0.018186"/></geometry>
    </collision>
  </link>

  <joint name="index_middle_joint" type="revolute">
    <parent link="index_proximal"/>
    <child link="index_middle_roll"/>
    <origin xyz="0.009 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="index_middle_roll">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>

  <joint name="index_middle_joint_mimic" type="revolute">
    <parent link="index_middle_roll"/>
    <child link="index_middle"/>
    <origin xyz="0.013 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
    <mimic joint="index_middle_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="index_middle">
    <inertial>
      <origin xyz="0.005074337 -4.524e-06 -0.000262953" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.13742e-07" ixy="0" ixz="0" iyy="3.99932e-07" iyz="0" izz="3.38065e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.00521 0 0.000354" rpy="0 0 0"/>
      <geometry><box size="0.025082 0.0135 0.018186"/></geometry>
    </collision>
  </link>

  <joint name="index_outer_joint" type="revolute">
    <parent link="index_middle"/>
    <child link="index_outer_roll"/>
    <origin xyz="0.009 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="index_outer_roll">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>

  <joint name="index_outer_joint_mimic" type="revolute">
    <parent link="index_outer_roll"/>
    <child link="index_distal"/>
    <origin xyz="0.013 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
    <mimic joint="index_outer_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="index_distal">
    <inertial>
      <origin xyz="0.009849094 5.6e-07 0.000820286" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="4.59972e-07" ixy="0" ixz="0" iyy="1.09115e-06" iyz="0" izz="9.34931e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.007996 0 0.000875" rpy="0 0 0"/>
      <geometry><box size="0.030654 0.0135 0.019228"/></geometry>
    </collision>
  </link>

  <!-- middle: abduction, then three rolling joints (inner, middle, outer) -->

  <joint name="middle_abd_joint" type="revolute">
    <parent link="palm"/>
    <child link="middle_knuckle"/>
    <origin xyz="-0.0033 0 0.100699" rpy="3.141592 -1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.523598776" upper="0.523598776" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="middle_knuckle">
    <inertial>
      <origin xyz="0.001285644 -9.58e-07 0.000425011" rpy="0 0 0"/>
      <mass value="0.009"/>
      <inertia ixx="5.91591e-07" ixy="0" ixz="0" iyy="9.81711e-07" iyz="0" izz="6.63494e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.0044995 0 0.000575" rpy="0 0 0"/>
      <geometry><box size="0.026503 0.0135 0.024628"/></geometry>
    </collision>
  </link>

  <joint name="middle_inner_joint" type="revolute">
    <parent link="middle_knuckle"/>
    <child link="middle_inner_roll"/>
    <origin xyz="0.009 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="middle_inner_roll">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>

  <joint name="middle_inner_joint_mimic" type="revolute">
    <parent link="middle_inner_roll"/>
    <child link="middle_proximal"/>
    <origin xyz="0.013 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
    <mimic joint="middle_inner_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="middle_proximal">
    <inertial>
      <origin xyz="0.005074337 -4.524e-06 -0.000262953" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.13742e-07" ixy="0" ixz="0" iyy="3.99932e-07" iyz="0" izz="3.38065e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.00521 0 0.000354" rpy="0 0 0"/>
      <geometry><box size="0.025082 0.0135 0.018186"/></geometry>
    </collision>
  </link>

  <joint name="middle_middle_joint" type="revolute">
    <parent link="middle_proximal"/>
    <child link="middle_middle_roll"/>
    <origin xyz="0.009 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="middle_middle_roll">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>

  <joint name="middle_middle_joint_mimic" type="revolute">
    <parent link="middle_middle_roll"/>
    <child link="middle_middle"/>
    <origin xyz="0.013 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
    <mimic joint="middle_middle_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="middle_middle">
    <inertial>
      <origin xyz="0.005074337 -4.524e-06 -0.000262953" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.13742e-07" ixy="0" ixz="0" iyy="3.99932e-07" iyz="0" izz="3.38065e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.00521 0 0.000354" rpy="0 0 0"/>
      <geometry><box size="0.025082 0.0135 0.018186"/></geometry>
    </collision>
  </link>

  <joint name="middle_outer_joint" type="revolute">
    <parent link="middle_middle"/>
    <child link="middle_outer_roll"/>
    <origin xyz="0.009 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="middle_outer_roll">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>

  <joint name="middle_outer_joint_mimic" type="revolute">
    <parent link="middle_outer_roll"/>
    <child link="middle_distal"/>
    <origin xyz="0.013 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
    <mimic joint="middle_outer_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="middle_distal">
    <inertial>
      <origin xyz="0.009849094 5.6e-07 0.000820286" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="4.59972e-07" ixy="0" ixz="0" iyy="1.09115e-06" iyz="0" izz="9.34931e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.007996 0 0.000875" rpy="0 0 0"/>
      <geometry><box size="0.030654 0.0135 0.019228"/></geometry>
    </collision>
  </link>

  <!-- ring: abduction, then three rolling joints (inner, middle, outer) -->

  <joint name="ring_abd_joint" type="revolute">
    <parent link="palm"/>
    <child link="ring_knuckle"/>
    <origin xyz="-0.0033 -0.0195 0.0936994" rpy="-1.5707963267948966 -1.5184364298870514 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.523598776" upper="0.523598776" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="ring_knuckle">
    <inertial>
      <origin xyz="0.001285644 -9.58e-07 0.000425011" rpy="0 0 0"/>
      <mass value="0.009"/>
      <inertia ixx="5.91591e-07" ixy="0" ixz="0" iyy="9.81711e-07" iyz="0" izz="6.63494e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.0044995 0 0.000575" rpy="0 0 0"/>
      <geometry><box size="0.026503 0.0135 0.024628"/></geometry>
    </collision>
  </link>

  <joint name="ring_inner_joint" type="revolute">
    <parent link="ring_knuckle"/>
    <child link="ring_inner_roll"/>
    <origin xyz="0.009 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="ring_inner_roll">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>

  <joint name="ring_inner_joint_mimic" type="revolute">
    <parent link="ring_inner_roll"/>
    <child link="ring_proximal"/>
    <origin xyz="0.013 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
    <mimic joint="ring_inner_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="ring_proximal">
    <inertial>
      <origin xyz="0.005074337 -4.524e-06 -0.000262953" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.13742e-07" ixy="0" ixz="0" iyy="3.99932e-07" iyz="0" izz="3.38065e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.00521 0 0.000354" rpy="0 0 0"/>
      <geometry><box size="0.025082 0.0135 0.018186"/></geometry>
    </collision>
  </link>

  <joint name="ring_middle_joint" type="revolute">
    <parent link="ring_proximal"/>
    <child link="ring_middle_roll"/>
    <origin xyz="0.009 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="ring_middle_roll">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>

  <joint name="ring_middle_joint_mimic" type="revolute">
    <parent link="ring_middle_roll"/>
    <child link="ring_middle"/>
    <origin xyz="0.013 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
    <mimic joint="ring_middle_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="ring_middle">
    <inertial>
      <origin xyz="0.005074337 -4.524e-06 -0.000262953" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.13742e-07" ixy="0" ixz="0" iyy="3.99932e-07" iyz="0" izz="3.38065e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.00521 0 0.000354" rpy="0 0 0"/>
      <geometry><box size="0.025082 0.0135 0.018186"/></geometry>
    </collision>
  </link>

  <joint name="ring_outer_joint" type="revolute">
    <parent link="ring_middle"/>
    <child link="ring_outer_roll"/>
    <origin xyz="0.009 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="ring_outer_roll">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>

  <joint name="ring_outer_joint_mimic" type="revolute">
    <parent link="ring_outer_roll"/>
    <child link="ring_distal"/>
    <origin xyz="0.013 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
    <mimic joint="ring_outer_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="ring_distal">
    <inertial>
      <origin xyz="0.009849094 5.6e-07 0.000820286" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="4.59972e-07" ixy="0" ixz="0" iyy="1.09115e-06" iyz="0" izz="9.34931e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.007996 0 0.000875" rpy="0 0 0"/>
      <geometry><box size="0.030654 0.0135 0.019228"/></geometry>
    </collision>
  </link>

  <!-- little: abduction, then three rolling joints (inner, middle, outer) -->

  <joint name="little_abd_joint" type="revolute">
    <parent link="palm"/>
    <child link="little_knuckle"/>
    <origin xyz="-0.0033 -0.039 0.0836994" rpy="-1.5707963267948966 -1.4835299330931884 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.523598776" upper="0.523598776" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="little_knuckle">
    <inertial>
      <origin xyz="0.001285644 -9.58e-07 0.000425011" rpy="0 0 0"/>
      <mass value="0.009"/>
      <inertia ixx="5.91591e-07" ixy="0" ixz="0" iyy="9.81711e-07" iyz="0" izz="6.63494e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.0044995 0 0.000575" rpy="0 0 0"/>
      <geometry><box size="0.026503 0.0135 0.024628"/></geometry>
    </collision>
  </link>

  <joint name="little_inner_joint" type="revolute">
    <parent link="little_knuckle"/>
    <child link="little_inner_roll"/>
    <origin xyz="0.009 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="little_inner_roll">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>

  <joint name="little_inner_joint_mimic" type="revolute">
    <parent link="little_inner_roll"/>
    <child link="little_proximal"/>
    <origin xyz="0.013 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
    <mimic joint="little_inner_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="little_proximal">
    <inertial>
      <origin xyz="0.005074337 -4.524e-06 -0.000262953" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.13742e-07" ixy="0" ixz="0" iyy="3.99932e-07" iyz="0" izz="3.38065e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.00521 0 0.000354" rpy="0 0 0"/>
      <geometry><box size="0.025082 0.0135 0.018186"/></geometry>
    </collision>
  </link>

  <joint name="little_middle_joint" type="revolute">
    <parent link="little_proximal"/>
    <child link="little_middle_roll"/>
    <origin xyz="0.009 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="little_middle_roll">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>

  <joint name="little_middle_joint_mimic" type="revolute">
    <parent link="little_middle_roll"/>
    <child link="little_middle"/>
    <origin xyz="0.013 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
    <mimic joint="little_middle_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="little_middle">
    <inertial>
      <origin xyz="0.005074337 -4.524e-06 -0.000262953" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.13742e-07" ixy="0" ixz="0" iyy="3.99932e-07" iyz="0" izz="3.38065e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.00521 0 0.000354" rpy="0 0 0"/>
      <geometry><box size="0.025082 0.0135 0.018186"/></geometry>
    </collision>
  </link>

  <joint name="little_outer_joint" type="revolute">
    <parent link="little_middle"/>
    <child link="little_outer_roll"/>
    <origin xyz="0.009 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="little_outer_roll">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>

  <joint name="little_outer_joint_mimic" type="revolute">
    <parent link="little_outer_roll"/>
    <child link="little_distal"/>
    <origin xyz="0.013 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.785398163" effort="100" velocity="100"/>
    <dynamics damping="0" friction="0"/>
    <mimic joint="little_outer_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="little_distal">
    <inertial>
      <origin xyz="0.009849094 5.6e-07 0.000820286" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="4.59972e-07" ixy="0" ixz="0" iyy="1.09115e-06" iyz="0" izz="9.34931e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.007996 0 0.000875" rpy="0 0 0"/>
      <geometry><box size="0.030654 0.0135 0.019228"/></geometry>
    </collision>
  </link>
</robot>
