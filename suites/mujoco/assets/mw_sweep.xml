<!-- sweep (Meta-World v2's sweep-v2): move a 4 cm cube along +x to a goal near the table's +x edge (x = 0.5 m, the
     cube's own y; the table ends at 0.6 m). The cube is free (Meta-World's block.xml, 100 g); Meta-World's scripted
     policy grasps it and carries it, as the expert here does. -->
<mujoco model="osil-mw-sweep">
  <include file="mw_scene.xml"/>
  <worldbody>
    <include file="mw_gripper.xml"/>
    <body name="object" pos="0 0.65 0.02">
      <freejoint name="object"/>
      <geom name="object" type="box" size="0.02 0.02 0.02" mass="0.1" rgba="0.2 0.2 0.2 1"/>
    </body>
    <body name="goal" mocap="true" pos="0.5 0.65 0.01">
      <geom class="marker" type="cylinder" size="0.03 0.001"/>
    </body>
  </worldbody>
  <include file="mw_actuators.xml"/>
</mujoco>
