<!--
  Franka Emika Panda arm + Franka Hand, written for grasp_gym from published numbers only
  (sources of every number: README.md beside this file).
  Body frames of link1..link7 are the modified (Craig) DH frames:
    T_i = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(q_i) TransZ(d_i)
  so body pos = (a_{i-1}, -sin(alpha_{i-1}) d_i, cos(alpha_{i-1}) d_i), body quat = RotX(alpha_{i-1}),
  hinge axis = local z.  Collision: only the hand, fingers and pads (contype 1, conaffinity 0) touch
  things (cube, table); every arm geom is visual only (0/0).
-->
<mujoco model="panda">
  <default>
    <default class="panda">
      <!-- per-joint damping below = zero-velocity slope of Gaz et al.'s identified friction; armature = Franka reflected inertia (README) -->
      <joint type="hinge" axis="0 0 1" limited="true"/>
      <position ctrllimited="true" forcelimited="true"/>
      <geom contype="0" conaffinity="0" group="1" rgba="0.92 0.92 0.95 1"/>
      <default class="arm_visual">
        <geom type="capsule" contype="0" conaffinity="0" group="1"/>
        <default class="arm_dark">
          <geom rgba="0.25 0.25 0.28 1"/>
        </default>
      </default>
      <!-- the only robot geoms that collide: pushed against cube (1/1) and table (0/1) -->
      <default class="gripper">
        <geom type="box" contype="1" conaffinity="0" condim="3" friction="1.0 0.005 0.0001"
              group="1" rgba="0.25 0.25 0.28 1"/>
        <default class="pad">
          <!-- condim 4 adds torsional friction so a pinched cube cannot spin about the pinch axis -->
          <geom condim="4" friction="1.5 0.02 0.0001" rgba="0.1 0.1 0.1 1"/>
        </default>
      </default>
      <!-- finger: armature (reflected drive mass) keeps the stiff pad-cube contact stable at dt = 0.01;
           kp 1500 N/m pinches a 5 cm cube with ~34 N per finger (below the 70 N limit) -->
      <default class="finger">
        <joint type="slide" range="0 0.04" damping="30" armature="0.2"/>
        <position ctrlrange="0 0.04" forcerange="-70 70" kp="1500" kv="50"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="link0" childclass="panda">
      <!-- base: not identified by Gaz et al. (it never moves); a nominal mass keeps the tree valid -->
      <inertial pos="-0.04 0 0.05" mass="0.63" diaginertia="0.003 0.004 0.004"/>
      <geom class="arm_visual" fromto="0 0 0.02 0 0 0.22" size="0.07"/>

      <body name="link1" gravcomp="1" pos="0 0 0.333">
        <inertial pos="0.003875 0.002081 -0.175" mass="4.970684"
                  fullinertia="0.70337 0.70661 0.009117 -0.000139 0.006772 0.019169"/>
        <joint name="joint1" range="-2.8973 2.8973" damping="0.7" armature="0.6057"/>
        <geom class="arm_visual" fromto="0 0 -0.16 0 0 0" size="0.065"/>

        <body name="link2" gravcomp="1" quat="0.70710678 -0.70710678 0 0">
          <inertial pos="-0.003141 -0.02872 0.003495" mass="0.646926"
                    fullinertia="0.007962 0.02811 0.025995 -0.003925 0.010254 0.000704"/>
          <joint name="joint2" range="-1.7628 1.7628" damping="2.0" armature="0.6057"/>
          <geom class="arm_dark" fromto="0 0 -0.065 0 0 0.065" size="0.062"/>
          <geom class="arm_visual" fromto="0 0 0 0 -0.19 0" size="0.06"/>

          <body name="link3" gravcomp="1" pos="0 -0.316 0" quat="0.70710678 0.70710678 0 0">
            <inertial pos="0.027518 0.039252 -0.066502" mass="3.228604"
                      fullinertia="0.037242 0.036155 0.01083 -0.004761 -0.011396 -0.012805"/>
            <joint name="joint3" range="-2.8973 2.8973" damping="1.6" armature="0.4625"/>
            <geom class="arm_visual" fromto="0 0 -0.14 0 0 0" size="0.06"/>
            <geom class="arm_visual" fromto="0 0 0 0.0825 0 0" size="0.055"/>

            <body name="link4" gravcomp="1" pos="0.0825 0 0" quat="0.70710678 0.70710678 0 0">
              <inertial pos="-0.05317 0.104419 0.027454" mass="3.587895"
                        fullinertia="0.025853 0.019552 0.028323 0.007796 -0.001332 0.008641"/>
              <joint name="joint4" range="-3.0718 -0.0698" damping="1.8" armature="0.4625"/>
              <geom class="arm_dark" fromto="0 0 -0.06 0 0 0.06" size="0.06"/>
              <geom class="arm_visual" fromto="0 0 0 -0.0825 0 0" size="0.055"/>
              <geom class="arm_visual" fromto="-0.0825 0 0 -0.0825 0.16 0" size="0.055"/>

              <body name="link5" gravcomp="1" pos="-0.0825 0.384 0" quat="0.70710678 -0.70710678 0 0">
                <inertial pos="-0.011953 0.041065 -0.038437" mass="1.225946"
                          fullinertia="0.035549 0.029474 0.008627 -0.002117 -0.004037 0.000229"/>
                <joint name="joint5" range="-2.8973 2.8973" damping="1.75" armature="0.2055"/>
                <geom class="arm_visual" fromto="0 0 -0.24 0 0 0" size="0.05"/>

                <body name="link6" gravcomp="1" quat="0.70710678 0.70710678 0 0">
                  <inertial pos="0.060149 -0.014117 -0.010517" mass="1.666555"
                            fullinertia="0.001964 0.004354 0.005433 0.000109 -0.001158 0.000341"/>
                  <joint name="joint6" range="-0.0175 3.7525" damping="1.3" armature="0.2055"/>
                  <geom class="arm_dark" fromto="0 0 -0.045 0 0 0.045" size="0.05"/>
                  <geom class="arm_visual" fromto="0 0 0 0.088 0 0" size="0.045"/>

                  <body name="link7" gravcomp="1" pos="0.088 0 0" quat="0.70710678 0.70710678 0 0">
                    <inertial pos="0.010517 -0.004252 0.061597" mass="0.735522"
                              fullinertia="0.012516 0.010027 0.004815 -0.000428 -0.001196 -0.000741"/>
                    <joint name="joint7" range="-2.8973 2.8973" damping="1.45" armature="0.2055"/>
                    <geom class="arm_dark" fromto="0 0 -0.04 0 0 0.075" size="0.045"/>
                    <!-- DH flange frame: link7 translated d_F = 0.107 along z -->
                    <site name="flange_site" pos="0 0 0.107" size="0.01" group="4"/>

                    <!-- Franka Hand: on the flange, rotated -pi/4 about z (Franka docs: F_T_EE) -->
                    <body name="hand" gravcomp="1" pos="0 0 0.107" quat="0.92387953 0 0 -0.38268343">
                      <!-- Franka Hand manual: 0.73 kg total, CoM (-0.01,0,0.03) and inertia
                           diag(0.001,0.0025,0.0017) in the flange frame, here rotated into the hand frame;
                           0.03 kg of it goes to the two fingers -->
                      <inertial pos="-0.00707 -0.00707 0.03" mass="0.70"
                                fullinertia="0.00175 0.00175 0.0017 -0.00075 0 0"/>
                      <geom name="hand_geom" class="gripper" pos="0 0 0.029" size="0.025 0.095 0.029"
                            rgba="0.92 0.92 0.95 1"/>
                      <!-- TCP: 0.1034 from the flange, midway between the pads; z = approach direction -->
                      <site name="grip_site" pos="0 0 0.1034" size="0.006" rgba="1 0 0 1" group="4"/>

                      <!-- fingers: origin 0.0584 below the flange-side of the hand; opening q per finger,
                           pad inner faces at y = +q (left) and y = -q (right): gap = 2 q -->
                      <body name="left_finger" gravcomp="1" pos="0 0 0.0584">
                        <inertial pos="0 0.012 0.0275" mass="0.015" diaginertia="4.2e-6 4.3e-6 8e-7"/>
                        <joint name="finger_joint1" class="finger" axis="0 1 0"/>
                        <geom name="left_finger_geom" class="gripper" pos="0 0.012 0.0275" size="0.01 0.008 0.0275"/>
                        <geom name="left_pad" class="pad" pos="0 0.002 0.045" size="0.009 0.002 0.0095"/>
                        <site name="left_finger_site" pos="0 0.002 0.045" size="0.004" group="4"/>
                      </body>
                      <body name="right_finger" gravcomp="1" pos="0 0 0.0584">
                        <inertial pos="0 -0.012 0.0275" mass="0.015" diaginertia="4.2e-6 4.3e-6 8e-7"/>
                        <joint name="finger_joint2" class="finger" axis="0 -1 0"/>
                        <geom name="right_finger_geom" class="gripper" pos="0 -0.012 0.0275" size="0.01 0.008 0.0275"/>
                        <geom name="right_pad" class="pad" pos="0 -0.002 0.045" size="0.009 0.002 0.0095"/>
                        <site name="right_finger_site" pos="0 -0.002 0.045" size="0.004" group="4"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- ctrlrange = datasheet position limits, forcerange = datasheet torque limits -->
    <position class="panda" name="actuator1" joint="joint1" ctrlrange="-2.8973 2.8973" forcerange="-87 87" kp="2000" kv="120"/>
    <position class="panda" name="actuator2" joint="joint2" ctrlrange="-1.7628 1.7628" forcerange="-87 87" kp="2000" kv="120"/>
    <position class="panda" name="actuator3" joint="joint3" ctrlrange="-2.8973 2.8973" forcerange="-87 87" kp="2000" kv="100"/>
    <position class="panda" name="actuator4" joint="joint4" ctrlrange="-3.0718 -0.0698" forcerange="-87 87" kp="2000" kv="100"/>
    <position class="panda" name="actuator5" joint="joint5" ctrlrange="-2.8973 2.8973" forcerange="-12 12" kp="800" kv="30"/>
    <position class="panda" name="actuator6" joint="joint6" ctrlrange="-0.0175 3.7525" forcerange="-12 12" kp="800" kv="30"/>
    <position class="panda" name="actuator7" joint="joint7" ctrlrange="-2.8973 2.8973" forcerange="-12 12" kp="800" kv="30"/>
    <position class="finger" name="finger_actuator1" joint="finger_joint1"/>
    <position class="finger" name="finger_actuator2" joint="finger_joint2"/>
  </actuator>

  <custom>
    <!-- datasheet joint velocity limits (rad/s); MuJoCo has no such limit, the env clips with these -->
    <numeric name="joint_velocity_limits" data="2.175 2.175 2.175 2.175 2.61 2.61 2.61"/>
  </custom>
</mujoco>
