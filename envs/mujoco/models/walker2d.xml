<!--
  Walker2d: a planar biped (torso, and two legs of thigh, leg and foot), the robot of
  Gym 0.17.3's Walker2d-v3. Authored for safe-rl-bench from the Gym v3 model facts
  (geometry, joint ranges, densities, gears, solver options); not a copy of Gym's file.

  Global coordinates, angles in degrees, inertia from geoms at density 1000.
  qpos = (rootx, rootz, rooty, thigh, leg, foot, thigh_left, leg_left, foot_left);
  rootz has ref 1.25, so qpos0[1] = 1.25 is the torso height.
  Note: MuJoCo 2.x computes capsule masses exactly (cylinder + sphere); Gym's numbers from
  MuJoCo 1.50 (torso 3.534 kg, ...) used an approximate capsule volume and are a little lower.
-->
<mujoco model="walker2d">
  <compiler angle="degree" coordinate="global" inertiafromgeom="true"/>
  <!-- MuJoCo 2.2 clears the whole stack on every mj_resetData: 0.8 MB (random control uses
       about 5 kB at most) keeps a reset at microseconds instead of ~0.1 ms for the 10 MB default -->
  <size nstack="100000"/>
  <option integrator="RK4" timestep="0.002"/>

  <default>
    <joint armature="0.01" damping="0.1" limited="true"/>
    <geom conaffinity="0" condim="3" contype="1" density="1000" friction="0.7 0.1 0.1"
          rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="100"/>
    <default class="root">
      <joint armature="0" damping="0" limited="false" stiffness="0"/>
    </default>
    <default class="left">
      <geom rgba="0.7 0.3 0.6 1"/>
    </default>
  </default>

  <worldbody>
    <geom name="floor" type="plane" pos="0 0 0" size="40 40 40" conaffinity="1" condim="3"
          rgba="0.8 0.9 0.8 1"/>
    <body name="torso">
      <joint name="rootx" class="root" type="slide" axis="1 0 0" pos="0 0 0"/>
      <joint name="rootz" class="root" type="slide" axis="0 0 1" pos="0 0 0" ref="1.25"/>
      <joint name="rooty" class="root" type="hinge" axis="0 1 0" pos="0 0 1.25"/>
      <geom name="torso_geom" type="capsule" fromto="0 0 1.45 0 0 1.05" size="0.05"
            friction="0.9"/>

      <!-- right leg -->
      <body name="thigh">
        <joint name="thigh_joint" type="hinge" axis="0 -1 0" pos="0 0 1.05" range="-150 0"/>
        <geom name="thigh_geom" type="capsule" fromto="0 0 1.05 0 0 0.6" size="0.05"
              friction="0.9"/>
        <body name="leg">
          <joint name="leg_joint" type="hinge" axis="0 -1 0" pos="0 0 0.6" range="-150 0"/>
          <geom name="leg_geom" type="capsule" fromto="0 0 0.6 0 0 0.1" size="0.04"
                friction="0.9"/>
          <body name="foot">
            <joint name="foot_joint" type="hinge" axis="0 -1 0" pos="0 0 0.1" range="-45 45"/>
            <geom name="foot_geom" type="capsule" fromto="0 0 0.1 0.2 0 0.1" size="0.06"
                  friction="0.9"/>
          </body>
        </body>
      </body>

      <!-- left leg: same geometry; Gym gives its foot a friction of 1.9 -->
      <body name="thigh_left" childclass="left">
        <joint name="thigh_left_joint" type="hinge" axis="0 -1 0" pos="0 0 1.05"
               range="-150 0"/>
        <geom name="thigh_left_geom" type="capsule" fromto="0 0 1.05 0 0 0.6" size="0.05"
              friction="0.9"/>
        <body name="leg_left">
          <joint name="leg_left_joint" type="hinge" axis="0 -1 0" pos="0 0 0.6" range="-150 0"/>
          <geom name="leg_left_geom" type="capsule" fromto="0 0 0.6 0 0 0.1" size="0.04"
                friction="0.9"/>
          <body name="foot_left">
            <joint name="foot_left_joint" type="hinge" axis="0 -1 0" pos="0 0 0.1"
                   range="-45 45"/>
            <geom name="foot_left_geom" type="capsule" fromto="0 0 0.1 0.2 0 0.1" size="0.06"
                  friction="1.9"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="thigh_joint" joint="thigh_joint"/>
    <motor name="leg_joint" joint="leg_joint"/>
    <motor name="foot_joint" joint="foot_joint"/>
    <motor name="thigh_left_joint" joint="thigh_left_joint"/>
    <motor name="leg_left_joint" joint="leg_left_joint"/>
    <motor name="foot_left_joint" joint="foot_left_joint"/>
  </actuator>
</mujoco>
