<!-- The floating gripper, included inside <worldbody> (by mw_gripper.xml with Meta-World's table, and by the
     manipulation suite's desk models). The hand follows the "mocap" body through a weld (Meta-World drives its Sawyer
     hand the same way). The hand frame's origin is the tool centre point between the finger pads; the fingers slide
     along the hand's y axis, closing travel 0..0.05 m each (closed, the two 2 cm pads meet and make a 4 cm paddle). -->
<mujoco>
  <body name="mocap" mocap="true" pos="0 0.6 0.2">
    <geom class="marker" type="sphere" size="0.005" rgba="0.1 0.1 0.9 0.3"/>
  </body>
  <body name="hand" pos="0 0.6 0.2">
    <freejoint name="hand"/>
    <geom name="palm" type="box" pos="0 0 0.045" size="0.03 0.065 0.01" mass="0.5" contype="0" conaffinity="0"
          rgba="0.3 0.3 0.35 1"/>
    <body name="finger_l" pos="0 0.05 0">
      <joint name="finger_l" type="slide" axis="0 -1 0" range="0 0.05" limited="true" damping="2" armature="0.01"/>
      <geom name="finger_l" type="box" pos="0 0.01 0.015" size="0.01 0.01 0.03" mass="0.05" friction="1 0.005 0.0001"
            rgba="0.2 0.2 0.25 1"/>
    </body>
    <body name="finger_r" pos="0 -0.05 0">
      <joint name="finger_r" type="slide" axis="0 1 0" range="0 0.05" limited="true" damping="2" armature="0.01"/>
      <geom name="finger_r" type="box" pos="0 -0.01 0.015" size="0.01 0.01 0.03" mass="0.05" friction="1 0.005 0.0001"
            rgba="0.2 0.2 0.25 1"/>
    </body>
  </body>
</mujoco>
