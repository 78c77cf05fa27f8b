<!-- lfh blocks: the tabletop's arm, table and camera with ten small objects (five colours x
     cube / block, a block being a box as wide as 3.2 cm and 6 cm tall), a plate and a bowl
     (tasks/scenes/blocks.yaml). An episode places the objects its task's layout names; the others
     wait on two shelves beside the table, out of the camera's view and the arm's reach (the
     keyframe), so one model serves every composition. Cylinders were tried and left out: MuJoCo
     2.2's cylinder-box contacts launched them off the table under the scripted pushes and grasps.
     World frame: z up, the table top at z = 0, the robot base at x = -0.45 facing +x. -->
<mujoco model="lfh_blocks">
  <compiler angle="radian" autolimits="true"/>
  <!-- Grasps hold through friction: elliptic cones, a large impratio, condim 4 pads. -->
  <!-- Sparse constraint Jacobians: bare physics + render 1.42x faster than the dense default at nv = 46 in tabletop.xml
       (docs/PERFORMANCE.md, lfh-bench actor). -->
  <option timestep="0.002" cone="elliptic" impratio="10" noslip_iterations="3" jacobian="sparse"/>
  <!-- The bowl's wall boxes alone make ~50 contacts with the table. -->
  <size nconmax="500" njmax="3000"/>
  <visual>
    <global offwidth="256" offheight="256"/>
    <quality shadowsize="0" offsamples="0"/>
    <map znear="0.01" zfar="10"/>
    <headlight ambient="0.45 0.45 0.45" diffuse="0.5 0.5 0.5" specular="0 0 0"/>
  </visual>

  <default>
    <joint damping="0.5"/>
    <geom solref="0.004 1" solimp="0.95 0.99 0.001"/>
    <default class="arm">
      <joint axis="0 0 1" damping="20" armature="0.1"/>
    </default>
    <default class="link">
      <!-- contype 2 / conaffinity 1: the robot's own parts never collide with each other, and
           still collide with the table, the objects and the fixtures (contype 1). -->
      <geom type="capsule" rgba="0.92 0.92 0.92 1" contype="2" conaffinity="1" group="1" mass="1.5"/>
    </default>
    <default class="finger">
      <joint type="slide" range="0 0.04" damping="10" armature="0.01"/>
      <geom rgba="0.25 0.25 0.25 1" mass="0.05" contype="2" conaffinity="1" friction="1 0.005 0.0001"/>
    </default>
    <default class="pad">
      <geom condim="4" friction="1.5 0.05 0.001" rgba="0.15 0.15 0.15 1" mass="0.01" priority="1" contype="2" conaffinity="1"/>
    </default>
    <default class="object">
      <geom condim="4" friction="1 0.01 0.001" density="400"/>
    </default>
    <!-- A block is taller than wide: at the table's friction the scripted push (fingers 2.2 cm
         up, touching it up to 4.5 cm) tips it (mu h > w / 2: 1 x 0.045 > 0.016). Its own friction, 0.3, wins over the table's and the other
         objects' (priority 1); the finger pads (priority 1, 1.5) still hold it in a grasp. -->
    <default class="block">
      <geom condim="4" friction="0.3 0.01 0.001" density="400" priority="1"/>
    </default>
  </default>

  <asset>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.25 0.27 0.3" rgb2="0.3 0.32 0.35" width="64" height="64"/>
    <material name="floor" texture="floor" texrepeat="8 8"/>
  </asset>

  <worldbody>
    <light name="top" directional="true" pos="0 0 2" dir="0 0 -1" castshadow="false" diffuse="0.6 0.6 0.6"/>
    <geom name="floor" type="plane" pos="0 0 -0.75" size="3 3 0.1" material="floor" contype="0" conaffinity="0"/>
    <geom name="table" type="box" pos="0 0 -0.025" size="0.5 0.6 0.025" rgba="0.72 0.58 0.42 1" friction="1 0.005 0.0001"/>
    <!-- agentview: in front of the table looking back at the robot, as in LIBERO. -->
    <camera name="agentview" pos="0.7 0 0.85" xyaxes="0 1 0 -0.68 0 0.73" fovy="50"/>

    <body name="link0" pos="-0.45 0 0">
      <geom class="link" type="cylinder" size="0.07 0.05" pos="0 0 0.05"/>
      <body name="link1" pos="0 -0 0.333" quat="1 0 0 0">
        <joint name="joint1" class="arm" range="-2.9007 2.9007"/>
        <geom class="link" fromto="0 0 -0.06 0 0 0.06" size="0.055"/>
        <body name="link2" pos="0 -0 0" quat="0.707107 -0.707107 0 0">
          <joint name="joint2" class="arm" range="-1.8361 1.8361"/>
          <geom class="link" fromto="0 0 -0.06 0 0 0.06" size="0.055"/>
          <body name="link3" pos="0 -0.316 1.93494e-17" quat="0.707107 0.707107 0 0">
            <joint name="joint3" class="arm" range="-2.9007 2.9007"/>
            <geom class="link" fromto="0 0 -0.06 0 0 0.06" size="0.055"/>
            <body name="link4" pos="0.0825 0 0" quat="0.707107 0.707107 0 0">
              <joint name="joint4" class="arm" range="-3.077 -0.1169"/>
              <geom class="link" fromto="0 0 -0.06 0 0 0.06" size="0.055"/>
              <body name="link5" pos="-0.0825 0.384 2.35132e-17" quat="0.707107 -0.707107 0 0">
                <joint name="joint5" class="arm" range="-2.8763 2.8763"/>
                <geom class="link" fromto="0 0 -0.06 0 0 0.06" size="0.055"/>
                <body name="link6" pos="0 0 0" quat="0.707107 0.707107 0 0">
                  <joint name="joint6" class="arm" range="0.4398 4.6216"/>
                  <geom class="link" fromto="0 0 -0.06 0 0 0.06" size="0.055"/>
                  <body name="link7" pos="0.088 0 0" quat="0.707107 0.707107 0 0">
                    <joint name="joint7" class="arm" range="-3.0508 3.0508"/>
                    <geom class="link" fromto="0 0 -0.06 0 0 0.06" size="0.055"/>
                    <body name="hand" pos="0 0 0.107" quat="0.92388 0 0 -0.382683">
                      <geom class="link" type="box" size="0.02 0.1 0.025" pos="0 0 0.03" rgba="0.9 0.9 0.9 1"/>
                      <site name="grip" pos="0 0 0.1034" size="0.005" rgba="1 0 1 0"/>
                      <!-- The lab's wrist camera: on the hand, looking down past the fingers at the table. -->
                      <camera name="wrist" pos="-0.08 0 0" xyaxes="0 -1 0 -0.6 0 0.8" fovy="75"/>
                      <body name="finger_left" pos="0 0 0.0584">
                        <joint name="finger_left" class="finger" axis="0 1 0"/>
                        <geom class="finger" type="box" size="0.008 0.004 0.025" pos="0 0.004 0.025"/>
                        <geom name="pad_left" class="pad" type="box" size="0.008 0.002 0.012" pos="0 0.002 0.038"/>
                      </body>
                      <body name="finger_right" pos="0 0 0.0584">
                        <joint name="finger_right" class="finger" axis="0 -1 0"/>
                        <geom class="finger" type="box" size="0.008 0.004 0.025" pos="0 -0.004 0.025"/>
                        <geom name="pad_right" class="pad" type="box" size="0.008 0.002 0.012" pos="0 -0.002 0.038"/>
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

    <!-- The shelves where objects an episode does not use wait: beside the table, 30 cm out,
         outside the agentview camera's 50 degree field and beyond the arm's workspace. -->
    <geom name="shelf left" type="box" pos="0 0.9 -0.025" size="0.4 0.08 0.025" rgba="0.3 0.3 0.3 1"/>
    <geom name="shelf right" type="box" pos="0 -0.9 -0.025" size="0.4 0.08 0.025" rgba="0.3 0.3 0.3 1"/>

    <!-- Objects: generic names as the task grammar uses them; every start pose is a shelf. -->
    <body name="red cube" pos="-0.3 0.9 0.02">
      <freejoint name="red cube"/>
      <geom name="red cube" class="object" type="box" size="0.02 0.02 0.02" rgba="0.85 0.1 0.1 1"/>
    </body>
    <body name="red block" pos="-0.3 -0.9 0.03">
      <freejoint name="red block"/>
      <geom name="red block" class="block" type="box" size="0.016 0.016 0.03" rgba="0.85 0.1 0.1 1"/>
    </body>
    <body name="green cube" pos="-0.15 0.9 0.02">
      <freejoint name="green cube"/>
      <geom name="green cube" class="object" type="box" size="0.02 0.02 0.02" rgba="0.1 0.7 0.15 1"/>
    </body>
    <body name="green block" pos="-0.15 -0.9 0.03">
      <freejoint name="green block"/>
      <geom name="green block" class="block" type="box" size="0.016 0.016 0.03" rgba="0.1 0.7 0.15 1"/>
    </body>
    <body name="blue cube" pos="0.0 0.9 0.02">
      <freejoint name="blue cube"/>
      <geom name="blue cube" class="object" type="box" size="0.02 0.02 0.02" rgba="0.1 0.25 0.85 1"/>
    </body>
    <body name="blue block" pos="0.0 -0.9 0.03">
      <freejoint name="blue block"/>
      <geom name="blue block" class="block" type="box" size="0.016 0.016 0.03" rgba="0.1 0.25 0.85 1"/>
    </body>
    <body name="yellow cube" pos="0.15 0.9 0.02">
      <freejoint name="yellow cube"/>
      <geom name="yellow cube" class="object" type="box" size="0.02 0.02 0.02" rgba="0.95 0.8 0.1 1"/>
    </body>
    <body name="yellow block" pos="0.15 -0.9 0.03">
      <freejoint name="yellow block"/>
      <geom name="yellow block" class="block" type="box" size="0.016 0.016 0.03" rgba="0.95 0.8 0.1 1"/>
    </body>
    <body name="purple cube" pos="0.3 0.9 0.02">
      <freejoint name="purple cube"/>
      <geom name="purple cube" class="object" type="box" size="0.02 0.02 0.02" rgba="0.55 0.2 0.75 1"/>
    </body>
    <body name="purple block" pos="0.3 -0.9 0.03">
      <freejoint name="purple block"/>
      <geom name="purple block" class="block" type="box" size="0.016 0.016 0.03" rgba="0.55 0.2 0.75 1"/>
    </body>
    <body name="plate" pos="0.17 0.2 0.006">
      <freejoint name="plate"/>
      <geom name="plate" class="object" type="cylinder" size="0.075 0.006" rgba="0.95 0.95 0.9 1"/>
    </body>
    <body name="bowl" pos="0.17 -0.2 0.005">
      <freejoint name="bowl"/>
      <geom name="bowl" class="object" type="cylinder" size="0.072 0.005" rgba="0.85 0.75 0.3 1"/>
      <geom class="object" type="box" size="0.006 0.021 0.022" pos="0.0750 0.0000 0.022" quat="1.00000 0 0 0.00000" rgba="0.85 0.75 0.3 1"/>
      <geom class="object" type="box" size="0.006 0.021 0.022" pos="0.0650 0.0375 0.022" quat="0.96593 0 0 0.25882" rgba="0.85 0.75 0.3 1"/>
      <geom class="object" type="box" size="0.006 0.021 0.022" pos="0.0375 0.0650 0.022" quat="0.86603 0 0 0.50000" rgba="0.85 0.75 0.3 1"/>
      <geom class="object" type="box" size="0.006 0.021 0.022" pos="0.0000 0.0750 0.022" quat="0.70711 0 0 0.70711" rgba="0.85 0.75 0.3 1"/>
      <geom class="object" type="box" size="0.006 0.021 0.022" pos="-0.0375 0.0650 0.022" quat="0.50000 0 0 0.86603" rgba="0.85 0.75 0.3 1"/>
      <geom class="object" type="box" size="0.006 0.021 0.022" pos="-0.0650 0.0375 0.022" quat="0.25882 0 0 0.96593" rgba="0.85 0.75 0.3 1"/>
      <geom class="object" type="box" size="0.006 0.021 0.022" pos="-0.0750 0.0000 0.022" quat="0.00000 0 0 1.00000" rgba="0.85 0.75 0.3 1"/>
      <geom class="object" type="box" size="0.006 0.021 0.022" pos="-0.0650 -0.0375 0.022" quat="-0.25882 0 0 0.96593" rgba="0.85 0.75 0.3 1"/>
      <geom class="object" type="box" size="0.006 0.021 0.022" pos="-0.0375 -0.0650 0.022" quat="-0.50000 0 0 0.86603" rgba="0.85 0.75 0.3 1"/>
      <geom class="object" type="box" size="0.006 0.021 0.022" pos="-0.0000 -0.0750 0.022" quat="-0.70711 0 0 0.70711" rgba="0.85 0.75 0.3 1"/>
      <geom class="object" type="box" size="0.006 0.021 0.022" pos="0.0375 -0.0650 0.022" quat="-0.86603 0 0 0.50000" rgba="0.85 0.75 0.3 1"/>
      <geom class="object" type="box" size="0.006 0.021 0.022" pos="0.0650 -0.0375 0.022" quat="-0.96593 0 0 0.25882" rgba="0.85 0.75 0.3 1"/>
    </body>
  </worldbody>

  <contact>
    <exclude body1="link0" body2="link1"/>
    <exclude body1="hand" body2="finger_left"/>
    <exclude body1="hand" body2="finger_right"/>
  </contact>

  <equality>
    <joint joint1="finger_left" joint2="finger_right" polycoef="0 1 0 0 0"/>
  </equality>

  <actuator>
    <position name="joint1" joint="joint1" kp="4000" ctrlrange="-2.9007 2.9007"/>
    <position name="joint2" joint="joint2" kp="4000" ctrlrange="-1.8361 1.8361"/>
    <position name="joint3" joint="joint3" kp="3000" ctrlrange="-2.9007 2.9007"/>
    <position name="joint4" joint="joint4" kp="3000" ctrlrange="-3.0770 -0.1169"/>
    <position name="joint5" joint="joint5" kp="2000" ctrlrange="-2.8763 2.8763"/>
    <position name="joint6" joint="joint6" kp="2000" ctrlrange="0.4398 4.6216"/>
    <position name="joint7" joint="joint7" kp="1000" ctrlrange="-3.0508 3.0508"/>
    <position name="gripper" joint="finger_left" kp="300" ctrlrange="0 0.04" forcerange="-40 40"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 -0.785 0 -2.356 0 1.571 0.785 0.04 0.04
                           -0.3 0.9 0.02 1 0 0 0
                           -0.3 -0.9 0.03 1 0 0 0
                           -0.15 0.9 0.02 1 0 0 0
                           -0.15 -0.9 0.03 1 0 0 0
                           0.0 0.9 0.02 1 0 0 0
                           0.0 -0.9 0.03 1 0 0 0
                           0.15 0.9 0.02 1 0 0 0
                           0.15 -0.9 0.03 1 0 0 0
                           0.3 0.9 0.02 1 0 0 0
                           0.3 -0.9 0.03 1 0 0 0
                           0.17 0.2 0.006 1 0 0 0
                           0.17 -0.2 0.005 1 0 0 0"
         ctrl="0 -0.785 0 -2.356 0 1.571 0.785 0.04"/>
  </keyframe>
</mujoco>
