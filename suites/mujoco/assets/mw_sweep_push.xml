<!-- sweep, push style (sweep:style=push): push a puck across the table to a goal near its +x edge (x = 0.5 m; the table ends at 0.6 m). The puck
     moves in the table plane (x, y slides and a yaw hinge): a free puck tipped under the pads and was crushed into
     the table by the weld, which a sweep of a flat puck should not model. -->
<mujoco model="osil-mw-sweep-push">
  <include file="mw_scene.xml"/>
  <worldbody>
    <include file="mw_gripper.xml"/>
    <body name="object" pos="0 0 0.01">
      <joint name="object" type="slide" axis="1 0 0" damping="0.05"/>
      <joint name="object_y" type="slide" axis="0 1 0" damping="0.05"/>
      <joint name="object_yaw" type="hinge" axis="0 0 1" damping="0.001"/>
      <geom name="object" type="cylinder" size="0.02 0.01" mass="0.02" friction="0.5 0.005 0.0001"
            rgba="0.2 0.2 0.2 1"/>
    </body>
    <body name="goal" mocap="true" pos="0.5 0.65 0.01">
      <geom class="marker" type="cylinder" size="0.03 0.001"/>
    </body>
  </worldbody>
  <include file="mw_actuators.xml"/>
</mujoco>
