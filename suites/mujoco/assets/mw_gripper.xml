<!-- Meta-World's table and the floating gripper (mw_hand.xml), included inside <worldbody> by every mw_*.xml. -->
<mujoco>
  <geom name="table" class="static" type="box" pos="0 0.6 -0.02" size="0.6 0.45 0.02"/>
  <include file="mw_hand.xml"/>
</mujoco>
