<!-- peg-insert-side: pick a peg lying along x and push its head (the -x end) sideways into the hole of a block.
     The block is a mocap body 19 cm deep along x with a 6 x 6 cm through-hole centred 0.13 m above its base, its
     entrance face at x = +0.096 from the body origin (Meta-World v2's peg_block): the success target, 0.03 m in
     front of the origin, lies 6.6 cm inside the hole, so the success test needs the head at the entrance. -->
<mujoco model="osil-mw-peg-insert-side">
  <include file="mw_scene.xml"/>
  <worldbody>
    <include file="mw_gripper.xml"/>
    <body name="box" mocap="true" pos="-0.3 0.55 0">
      <geom class="static" type="box" pos="0.001 0 0.05" size="0.095 0.08 0.05"/>
      <geom class="static" type="box" pos="0.001 0 0.18" size="0.095 0.08 0.02"/>
      <geom class="static" type="box" pos="0.001  0.055 0.13" size="0.095 0.025 0.03"/>
      <geom class="static" type="box" pos="0.001 -0.055 0.13" size="0.095 0.025 0.03"/>
      <site name="hole_entrance" pos="0.096 0 0.13" size="0.005"/>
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
