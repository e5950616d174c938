<!-- peg-insert-side: pick a peg lying along x and push its head (the -x end) sideways into the hole of a block.
     The block is a mocap body with a square through-hole along x, centred 0.13 m above its base. -->
<mujoco model="osil-mw-peg-insert-side">
  <include file="mw_scene.xml"/>
  <worldbody>
    <include file="mw_gripper.xml"/>
    <body name="box" mocap="true" pos="-0.3 0.55 0">
      <geom class="static" type="box" pos="0 0 0.0525" size="0.05 0.08 0.0525"/>
      <geom class="static" type="box" pos="0 0 0.1775" size="0.05 0.08 0.0225"/>
      <geom class="static" type="box" pos="0  0.0525 0.13" size="0.05 0.0275 0.025"/>
      <geom class="static" type="box" pos="0 -0.0525 0.13" size="0.05 0.0275 0.025"/>
    </body>
    <body name="object" pos="0.1 0.6 0.015">
      <freejoint name="object"/>
      <geom name="object" type="box" size="0.07 0.015 0.015" mass="0.02" rgba="0.8 0.5 0.2 1"/>
      <site name="peg_head" pos="-0.07 0 0" size="0.005"/>
    </body>
    <body name="goal" mocap="true" pos="-0.27 0.55 0.13">
      <geom class="marker" type="sphere" size="0.01"/>
    </body>
  </worldbody>
  <include file="mw_actuators.xml"/>
</mujoco>
