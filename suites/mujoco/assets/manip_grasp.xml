<!-- manipulation/grasp (DDT paper App. E.2, "grasp the blocked target object"): a 70 x 50 cm desk (top at z = 0),
     the floating gripper, the cyan target cube and three grey blockers (4 cm, 50 g each), and the goal point the
     target is carried to (a marker, not an obstacle). Placements are set per episode by the task. -->
<mujoco model="osil-manip-grasp">
  <include file="mw_scene.xml"/>
  <worldbody>
    <geom name="desk" class="static" type="box" pos="0 0 -0.02" size="0.35 0.25 0.02"/>
    <include file="mw_hand.xml"/>
    <body name="object0" pos="0 0 0.02">
      <freejoint name="object0"/>
      <geom name="object0" type="box" size="0.02 0.02 0.02" mass="0.05" rgba="0.1 0.8 0.85 1"/>
    </body>
    <body name="object1" pos="0.1 0 0.02">
      <freejoint name="object1"/>
      <geom name="object1" type="box" size="0.02 0.02 0.02" mass="0.05" rgba="0.45 0.45 0.45 1"/>
    </body>
    <body name="object2" pos="0.2 0 0.02">
      <freejoint name="object2"/>
      <geom name="object2" type="box" size="0.02 0.02 0.02" mass="0.05" rgba="0.45 0.45 0.45 1"/>
    </body>
    <body name="object3" pos="-0.1 0 0.02">
      <freejoint name="object3"/>
      <geom name="object3" type="box" size="0.02 0.02 0.02" mass="0.05" rgba="0.45 0.45 0.45 1"/>
    </body>
    <body name="goal" mocap="true" pos="0 0 0.15">
      <geom class="marker" type="sphere" size="0.02"/>
    </body>
  </worldbody>
  <include file="mw_actuators.xml"/>
</mujoco>
