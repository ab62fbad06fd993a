<!--
  Swimmer: a planar three-link snake in a viscous fluid (links torso, mid, back), the robot
  of Gym 0.17.3's Swimmer-v3. Authored for safe-rl-bench from the Gym v3 model facts
  (geometry, joint ranges, density, fluid, gears, solver options); not a copy of Gym's file.

  Local coordinates, angles in degrees, inertia from geoms at density 1000, in a medium of
  density 4000 and viscosity 0.1. RK4, timestep 0.01. Only predefined contact pairs are
  tested and none are defined, so the swimmer never touches the floor (as in Gym).
  qpos = (rootx, rooty, rootz, motor1_rot, motor2_rot): slides along x and y, a hinge about
  z, then the two body joints. Gym names the three root joints slider1, slider2 and
  free_body_rot; this project names them rootx, rooty, rootz.
-->
<mujoco model="swimmer">
  <compiler angle="degree" coordinate="local" inertiafromgeom="true"/>
  <!-- MuJoCo 2.2 clears the whole stack on every mj_resetData: 0.8 MB (random control uses
       about 5 kB at most) keeps a reset at microseconds instead of ~0.1 ms for the 10 MB default -->
  <size nstack="100000"/>
  <option collision="predefined" density="4000" integrator="RK4" timestep="0.01"
          viscosity="0.1"/>

  <default>
    <joint armature="0.1"/>
    <geom conaffinity="1" condim="1" contype="1" density="1000" rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="150"/>
    <default class="body_joint">
      <joint type="hinge" axis="0 0 1" limited="true" range="-100 100"/>
    </default>
  </default>

  <worldbody>
    <geom name="floor" type="plane" pos="0 0 -0.1" size="40 40 0.1" conaffinity="1"
          condim="3" rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 0">
      <geom name="torso_geom" type="capsule" fromto="1.5 0 0 0.5 0 0" size="0.1"/>
      <joint name="rootx" type="slide" axis="1 0 0" pos="0 0 0"/>
      <joint name="rooty" type="slide" axis="0 1 0" pos="0 0 0"/>
      <joint name="rootz" type="hinge" axis="0 0 1" pos="0 0 0"/>
      <body name="mid" pos="0.5 0 0">
        <geom name="mid_geom" type="capsule" fromto="0 0 0 -1 0 0" size="0.1"/>
        <joint name="motor1_rot" class="body_joint" pos="0 0 0"/>
        <body name="back" pos="-1 0 0">
          <geom name="back_geom" type="capsule" fromto="0 0 0 -1 0 0" size="0.1"/>
          <joint name="motor2_rot" class="body_joint" pos="0 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="motor1_rot" joint="motor1_rot"/>
    <motor name="motor2_rot" joint="motor2_rot"/>
  </actuator>
</mujoco>
