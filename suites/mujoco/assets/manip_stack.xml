<!-- manipulation/stack (DDT paper App. E.2, "stack three blocks placed anywhere"): a 70 x 50 cm desk (top at
     z = 0), the floating gripper and three 4 cm, 50 g cubes. Placements and the stacking order are set per episode
     by the task. -->
<mujoco model="osil-manip-stack">
  <include file="mw_scene.xml"/>
  <worldbody>
    <geom name="desk" class="static" type="box" pos="0 0 -0.02" size="0.35 0.25 0.02"/>
    <include file="mw_hand.xml"/>
    <body name="object0" pos="0 0 0.02">
      <freejoint name="object0"/>
      <geom name="object0" type="box" size="0.02 0.02 0.02" mass="0.05" rgba="0.85 0.2 0.2 1"/>
    </body>
    <body name="object1" pos="0.1 0 0.02">
      <freejoint name="object1"/>
      <geom name="object1" type="box" size="0.02 0.02 0.02" mass="0.05" rgba="0.2 0.7 0.2 1"/>
    </body>
    <body name="object2" pos="0.2 0 0.02">
      <freejoint name="object2"/>
      <geom name="object2" type="box" size="0.02 0.02 0.02" mass="0.05" rgba="0.2 0.3 0.85 1"/>
    </body>
  </worldbody>
  <include file="mw_actuators.xml"/>
</mujoco>
