<!-- osil-bench Reacher: a planar two-link arm reaching a target, written from the Gymnasium Reacher-v5
     description (field notes A3); units: metres, radians, seconds. nq = nv = 4 (2 arm hinges, 2 target slides),
     nu = 2 (motors, gear 200). -->
<mujoco model="osil-reacher">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4" gravity="0 0 -9.81"/>
  <default>
    <joint armature="1" damping="1" limited="true"/>
    <geom contype="0" conaffinity="0" friction="1 0.1 0.1" rgba="0.7 0.7 0 1"/>
  </default>
  <worldbody>
    <geom name="ground" type="plane" pos="0 0 0" size="1 1 10" rgba="0.9 0.9 0.9 1"/>
    <!-- arena border: four capsules along the edges of a 0.6 m square, decorative -->
    <geom name="border_n" type="capsule" fromto="-0.3  0.3 0.01  0.3  0.3 0.01" size="0.02" rgba="0.9 0.4 0.6 1"/>
    <geom name="border_s" type="capsule" fromto="-0.3 -0.3 0.01  0.3 -0.3 0.01" size="0.02" rgba="0.9 0.4 0.6 1"/>
    <geom name="border_e" type="capsule" fromto=" 0.3 -0.3 0.01  0.3  0.3 0.01" size="0.02" rgba="0.9 0.4 0.6 1"/>
    <geom name="border_w" type="capsule" fromto="-0.3 -0.3 0.01 -0.3  0.3 0.01" size="0.02" rgba="0.9 0.4 0.6 1"/>
    <geom name="root" type="cylinder" fromto="0 0 0 0 0 0.02" size="0.011" rgba="0.9 0.4 0.6 1"/>
    <body name="link0" pos="0 0 0.01">
      <joint name="joint0" type="hinge" axis="0 0 1" pos="0 0 0" limited="false"/>
      <geom name="link0" type="capsule" fromto="0 0 0 0.1 0 0" size="0.01" rgba="0 0.4 0.6 1"/>
      <body name="link1" pos="0.1 0 0">
        <joint name="joint1" type="hinge" axis="0 0 1" pos="0 0 0" range="-3.0 3.0"/>
        <geom name="link1" type="capsule" fromto="0 0 0 0.1 0 0" size="0.01" rgba="0 0.4 0.6 1"/>
        <body name="fingertip" pos="0.11 0 0">
          <geom name="fingertip" type="sphere" pos="0 0 0" size="0.01" rgba="0 0.8 0.6 1"/>
        </body>
      </body>
    </body>
    <!-- the target's slide positions equal its world x, y: ref = body offset -->
    <body name="target" pos="0.1 -0.1 0.01">
      <joint name="target_x" type="slide" axis="1 0 0" pos="0 0 0" ref="0.1" range="-0.27 0.27"
             armature="0" damping="0" stiffness="0"/>
      <joint name="target_y" type="slide" axis="0 1 0" pos="0 0 0" ref="-0.1" range="-0.27 0.27"
             armature="0" damping="0" stiffness="0"/>
      <geom name="target" type="sphere" pos="0 0 0" size="0.009" rgba="0.9 0.2 0.2 1"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="motor0" joint="joint0" ctrllimited="true" ctrlrange="-1 1" gear="200"/>
    <motor name="motor1" joint="joint1" ctrllimited="true" ctrlrange="-1 1" gear="200"/>
  </actuator>
</mujoco>
