<!-- osil-bench Pusher: a 7-joint PR2-like arm pushing a cylinder to a goal on a table, written from the Gymnasium
     Pusher-v5 description (field notes A3); units: metres, radians, seconds. nq = nv = 11 (7 arm hinges, the
     object's y then x slide, the goal's y then x slide: Gymnasium's slide order), nu = 7 (motors, gear 1). -->
<mujoco model="osil-pusher">
  <compiler angle="radian" coordinate="local" inertiafromgeom="true"/>
  <option timestep="0.01" gravity="0 0 0" iterations="20" integrator="Euler"/>
  <default>
    <joint armature="0.04" damping="1" limited="true"/>
    <geom friction="0.8 0.1 0.1" density="300" margin="0.002" condim="1" contype="0" conaffinity="0"/>
  </default>
  <worldbody>
    <geom name="table" type="plane" pos="0 0.5 -0.325" size="1 1 0.1" contype="1" conaffinity="1"
          rgba="0.8 0.8 0.8 1"/>
    <body name="r_shoulder_pan_link" pos="0 -0.6 0">
      <geom name="torso" type="capsule" fromto="0 0 -0.4 0 0 0.2" size="0.1" rgba="0.6 0.6 0.6 1"/>
      <geom name="head_l" type="sphere" pos="-0.1 0.05 0.2" size="0.05" rgba="0.6 0.6 0.6 1"/>
      <geom name="head_r" type="sphere" pos="-0.1 -0.05 0.2" size="0.05" rgba="0.6 0.6 0.6 1"/>
      <joint name="r_shoulder_pan_joint" type="hinge" axis="0 0 1" pos="0 0 0" range="-2.2854 1.714602"/>
      <body name="r_shoulder_lift_link" pos="0.1 0 0">
        <geom name="shoulder_lift" type="capsule" fromto="0 -0.1 0 0 0.1 0" size="0.1" rgba="0.6 0.6 0.6 1"/>
        <joint name="r_shoulder_lift_joint" type="hinge" axis="0 1 0" pos="0 0 0" range="-0.5236 1.3963"/>
        <body name="r_upper_arm_roll_link" pos="0 0 0">
          <geom name="upper_arm_roll" type="capsule" fromto="-0.1 0 0 0.1 0 0" size="0.02" rgba="0.6 0.6 0.6 1"/>
          <joint name="r_upper_arm_roll_joint" type="hinge" axis="1 0 0" pos="0 0 0" range="-1.5 1.7"
                 damping="0.1"/>
          <body name="r_upper_arm_link" pos="0 0 0">
            <geom name="upper_arm" type="capsule" fromto="0 0 0 0.4 0 0" size="0.06" rgba="0.6 0.6 0.6 1"/>
            <body name="r_elbow_flex_link" pos="0.4 0 0">
              <geom name="elbow_flex" type="capsule" fromto="0 -0.02 0 0.0 0.02 0" size="0.06" rgba="0.6 0.6 0.6 1"/>
              <joint name="r_elbow_flex_joint" type="hinge" axis="0 1 0" pos="0 0 0" range="-2.3213 0"
                     damping="0.1"/>
              <body name="r_forearm_roll_link" pos="0 0 0">
                <geom name="forearm_roll" type="capsule" fromto="-0.1 0 0 0.1 0 0" size="0.02" rgba="0.6 0.6 0.6 1"/>
                <joint name="r_forearm_roll_joint" type="hinge" axis="1 0 0" pos="0 0 0" range="-1.5 1.5"
                       damping="0.1"/>
                <body name="r_forearm_link" pos="0 0 0">
                  <geom name="forearm" type="capsule" fromto="0 0 0 0.291 0 0" size="0.05" rgba="0.6 0.6 0.6 1"/>
                  <body name="r_wrist_flex_link" pos="0.321 0 0">
                    <geom name="wrist_flex" type="capsule" fromto="0 -0.02 0 0 0.02 0" size="0.01"
                          rgba="0.6 0.6 0.6 1"/>
                    <joint name="r_wrist_flex_joint" type="hinge" axis="0 1 0" pos="0 0 0" range="-1.094 0"
                           damping="0.1"/>
                    <body name="r_wrist_roll_link" pos="0 0 0">
                      <joint name="r_wrist_roll_joint" type="hinge" axis="1 0 0" pos="0 0 0" range="-1.5 1.5"
                             damping="0.1"/>
                      <body name="tips_arm" pos="0 0 0">
                        <geom name="tip_arml" type="sphere" pos="0.1 -0.1 0" size="0.01" rgba="0.2 0.2 0.8 1"/>
                        <geom name="tip_armr" type="sphere" pos="0.1 0.1 0" size="0.01" rgba="0.2 0.2 0.8 1"/>
                      </body>
                      <!-- the U-shaped scoop: the only arm geoms that collide -->
                      <geom name="scoop_bar" type="capsule" fromto="0 -0.1 0 0 0.1 0" size="0.02" contype="1"
                            conaffinity="1" rgba="0.2 0.2 0.8 1"/>
                      <geom name="scoop_l" type="capsule" fromto="0 -0.1 0 0.1 -0.1 0" size="0.02" contype="1"
                            conaffinity="1" rgba="0.2 0.2 0.8 1"/>
                      <geom name="scoop_r" type="capsule" fromto="0 0.1 0 0.1 0.1 0" size="0.02" contype="1"
                            conaffinity="1" rgba="0.2 0.2 0.8 1"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <!-- object: y slide declared before x slide (Gymnasium's qpos order) -->
    <body name="object" pos="0.45 -0.05 -0.275">
      <geom name="object" type="cylinder" pos="0 0 0" size="0.05 0.05" density="0.01" contype="1" conaffinity="0"
            rgba="0.1 0.1 0.1 1"/>
      <joint name="obj_slidey" type="slide" axis="0 1 0" pos="0 0 0" range="-10.3213 10.3" damping="0.5"/>
      <joint name="obj_slidex" type="slide" axis="1 0 0" pos="0 0 0" range="-10.3213 10.3" damping="0.5"/>
    </body>
    <body name="goal" pos="0.45 -0.05 -0.3230">
      <geom name="goal" type="cylinder" pos="0 0 0" size="0.08 0.001" density="0.00001" contype="0"
            conaffinity="0" rgba="1 0 0 1"/>
      <joint name="goal_slidey" type="slide" axis="0 1 0" pos="0 0 0" range="-10.3213 10.3" damping="0.5"/>
      <joint name="goal_slidex" type="slide" axis="1 0 0" pos="0 0 0" range="-10.3213 10.3" damping="0.5"/>
    </body>
  </worldbody>
  <actuator>
    <motor joint="r_shoulder_pan_joint" ctrllimited="true" ctrlrange="-2 2" gear="1"/>
    <motor joint="r_shoulder_lift_joint" ctrllimited="true" ctrlrange="-2 2" gear="1"/>
    <motor joint="r_upper_arm_roll_joint" ctrllimited="true" ctrlrange="-2 2" gear="1"/>
    <motor joint="r_elbow_flex_joint" ctrllimited="true" ctrlrange="-2 2" gear="1"/>
    <motor joint="r_forearm_roll_joint" ctrllimited="true" ctrlrange="-2 2" gear="1"/>
    <motor joint="r_wrist_flex_joint" ctrllimited="true" ctrlrange="-2 2" gear="1"/>
    <motor joint="r_wrist_roll_joint" ctrllimited="true" ctrlrange="-2 2" gear="1"/>
  </actuator>
</mujoco>
