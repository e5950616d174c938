<!-- shelf-place: pick a 4 cm box from the table and put it on a shelf board. The shelf is a mocap body so each task
     variant places it without editing the shared model; its board top is 0.28 m above its base. -->
<mujoco model="osil-mw-shelf-place">
  <include file="mw_scene.xml"/>
  <worldbody>
    <include file="mw_gripper.xml"/>
    <body name="shelf" mocap="true" pos="0 0.85 0">
      <geom class="static" type="box" pos="0 0 0.27" size="0.12 0.06 0.01"/>
      <geom class="static" type="box" pos="0 0.07 0.2" size="0.12 0.01 0.2"/>
      <geom class="static" type="box" pos=" 0.13 0 0.2" size="0.01 0.07 0.2"/>
      <geom class="static" type="box" pos="-0.13 0 0.2" size="0.01 0.07 0.2"/>
    </body>
    <body name="object" pos="0 0.55 0.02">
      <freejoint name="object"/>
      <geom name="object" type="box" size="0.02 0.02 0.02" mass="0.01" rgba="0.2 0.3 0.8 1"/>
    </body>
    <body name="goal" mocap="true" pos="0 0.85 0.3">
      <geom class="marker" type="sphere" size="0.02"/>
    </body>
  </worldbody>
  <include file="mw_actuators.xml"/>
</mujoco>
