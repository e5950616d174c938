<!-- The weld that drives the hand and the finger position servos (kp 400, as Meta-World's). -->
<mujoco>
  <equality>
    <weld body1="mocap" body2="hand" solref="0.01 1"/>
  </equality>
  <actuator>
    <position name="finger_l" joint="finger_l" kp="400" ctrllimited="true" ctrlrange="-0.01 0.08"/>
    <position name="finger_r" joint="finger_r" kp="400" ctrllimited="true" ctrlrange="-0.01 0.08"/>
  </actuator>
</mujoco>
