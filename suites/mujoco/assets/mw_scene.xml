<!-- osil-bench Meta-World-like scene, included by every mw_*.xml task model: options, defaults and materials.
     Written from the Meta-World v2 description (field notes A4); units: metres, kilograms, seconds. -->
<mujoco>
  <compiler angle="radian" inertiafromgeom="true"/>
  <!-- Meta-World's scene: 2.5 ms steps, Newton solver with 50 iterations, elliptic cones. -->
  <option timestep="0.0025" solver="Newton" iterations="50" tolerance="1e-10" cone="elliptic" jacobian="dense"
          gravity="0 0 -9.81"/>
  <size nconmax="200" njmax="600"/>
  <default>
    <geom contype="1" conaffinity="1" condim="4" friction="1 0.005 0.0001" solref="0.01 1" rgba="0.6 0.6 0.6 1"/>
    <joint damping="0" armature="0" solreflimit="0.005 1"/>
    <default class="static">
      <geom rgba="0.55 0.45 0.35 1"/>
    </default>
    <default class="marker">
      <geom contype="0" conaffinity="0" group="1" rgba="0.9 0.1 0.1 0.4"/>
    </default>
  </default>
</mujoco>
