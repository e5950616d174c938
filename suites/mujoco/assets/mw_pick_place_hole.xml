<!-- pick-place-hole (Meta-World's pick-out-of-hole; "pick-place-hole-v2" is the authors' name): lift a cylinder out
     of a 30 x 30 cm recess in a raised tabletop to a goal in the air. As in Meta-World's table_hole: the tabletop
     stands 5.4 cm above the recess floor (the table, z = 0) and the object's top sits 1.4 cm below the rim. -->
<mujoco model="osil-mw-pick-place-hole">
  <include file="mw_scene.xml"/>
  <worldbody>
    <include file="mw_gripper.xml"/>
    <body name="hole" pos="0 0.75 0">
      <geom class="static" type="box" pos="-0.375 -0.15 0.027" size="0.225 0.45 0.027"/>
      <geom class="static" type="box" pos=" 0.375 -0.15 0.027" size="0.225 0.45 0.027"/>
      <geom class="static" type="box" pos="0 -0.375 0.027" size="0.15 0.225 0.027"/>
      <geom class="static" type="box" pos="0 0.225 0.027" size="0.15 0.075 0.027"/>
    </body>
    <body name="object" pos="0 0.75 0.02">
      <freejoint name="object"/>
      <geom name="object" type="cylinder" size="0.02 0.02" mass="0.01" rgba="0.2 0.6 0.2 1"/>
    </body>
    <body name="goal" mocap="true" pos="0 0.55 0.2">
      <geom class="marker" type="sphere" size="0.02"/>
    </body>
  </worldbody>
  <include file="mw_actuators.xml"/>
</mujoco>
