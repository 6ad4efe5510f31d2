<!--
  grasp_gym cube-grasping scene: Panda (panda.xml) at the world origin, on the plane of a table top (z = 0),
  a 5 cm cube on the table.  Contact bits (README.md): gripper 1/0, cube 1/1, table 0/1, all else 0/0,
  so only gripper-cube, gripper-table and cube-table pairs can collide.
-->
<mujoco model="panda_grasp_scene">
  <compiler angle="radian" autolimits="true"/>
  <!-- implicitfast: actuator kv and joint damping integrated implicitly (stable stiff PD at 5-10 ms);
       elliptic cone + impratio 10: stiffer friction, so the pinched cube does not creep -->
  <option timestep="0.005" integrator="implicitfast" cone="elliptic" impratio="10"
          solver="Newton" iterations="20" ls_iterations="20" gravity="0 0 -9.81"/>
  <size memory="2M"/>

  <visual>
    <global offwidth="1280" offheight="720"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.5 0.5 0.5"/>
  </visual>

  <asset>
    <texture name="grid" type="2d" builtin="checker" width="256" height="256"
             rgb1="0.35 0.38 0.42" rgb2="0.3 0.32 0.36"/>
    <material name="floor_mat" texture="grid" texrepeat="8 8"/>
  </asset>

  <include file="panda.xml"/>

  <worldbody>
    <light name="top" pos="0.5 0 2.0" dir="0 0 -1" directional="true" diffuse="0.6 0.6 0.6"/>
    <!-- overview: front-right of the table, looking at (0.4, 0, 0.25) -->
    <camera name="overview" pos="1.5 -1.05 0.9" xyaxes="0.6905 0.7234 0 -0.2843 0.2714 0.9195" fovy="50"/>
    <!-- workspace: closer, front-right of the cube region, looking at (0.5, 0, 0.13): a pick's goal stays legible -->
    <camera name="workspace" pos="0.75 -0.85 0.55" xyaxes="0.9594 0.2822 -0.0000 -0.1209 0.4109 0.9036" fovy="60"/>

    <!-- floor: visual only -->
    <geom name="floor" type="plane" pos="0 0 -0.75" size="2 2 0.05" material="floor_mat"
          contype="0" conaffinity="0"/>
    <!-- robot pedestal under link0 (visual only): the base stands on the table-top plane -->
    <geom name="pedestal" type="box" pos="0 0 -0.375" size="0.12 0.12 0.375" rgba="0.2 0.2 0.22 1"
          contype="0" conaffinity="0"/>

    <!-- table: top at z = 0, x in [0.2, 0.9], y in [-0.45, 0.45]; it only receives contacts -->
    <body name="table" pos="0.55 0 -0.375">
      <geom name="table" type="box" size="0.35 0.45 0.375" rgba="0.55 0.42 0.3 1"
            contype="0" conaffinity="1" condim="3" friction="1.0 0.005 0.0001"/>
    </body>

    <!-- cube: 5 cm edge, 0.1 kg -->
    <body name="cube" pos="0.5 0 0.025">
      <freejoint name="cube_joint"/>
      <geom name="cube_geom" type="box" size="0.025 0.025 0.025" mass="0.1" rgba="0.85 0.2 0.2 1"
            contype="1" conaffinity="1" condim="3" friction="1.0 0.005 0.0001"/>
      <site name="cube_site" size="0.005" group="4"/>
    </body>
  </worldbody>

  <keyframe>
    <!-- arm at Franka's "ready" pose, fingers open, cube at rest on the table (z = resting height) -->
    <key name="home"
         qpos="0 -0.785 0 -2.356 0 1.571 0.785  0.04 0.04  0.5 0 0.024892 1 0 0 0"
         ctrl="0 -0.785 0 -2.356 0 1.571 0.785  0.04 0.04"/>
  </keyframe>
</mujoco>
