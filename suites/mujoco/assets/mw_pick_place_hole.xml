<!-- pick-place-hole (Meta-World's pick-out-of-hole): lift a peg out of a square hole at (0, 0.75) to a goal in the
     air. The hole is a square tube standing on the table; the goal is a mocap marker. -->
<mujoco model="osil-mw-pick-place-hole">
  <include file="mw_scene.xml"/>
  <worldbody>
    <include file="mw_gripper.xml"/>
    <body name="hole" pos="0 0.75 0">
      <geom class="static" type="box" pos=" 0.075 0 0.025" size="0.01 0.085 0.025"/>
      <geom class="static" type="box" pos="-0.075 0 0.025" size="0.01 0.085 0.025"/>
      <geom class="static" type="box" pos="0  0.075 0.025" size="0.065 0.01 0.025"/>
      <geom class="static" type="box" pos="0 -0.075 0.025" size="0.065 0.01 0.025"/>
    </body>
    <body name="object" pos="0 0.75 0.03">
      <freejoint name="object"/>
      <geom name="object" type="cylinder" size="0.018 0.03" mass="0.02" rgba="0.2 0.6 0.2 1"/>
    </body>
    <body name="goal" mocap="true" pos="0 0.55 0.2">
      <geom class="marker" type="sphere" size="0.02"/>
    </body>
  </worldbody>
  <include file="mw_actuators.xml"/>
</mujoco>
