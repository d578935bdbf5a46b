<!--
  Two-arm humanoid upper body at a table, a head camera, three objects, and a human demonstrator's
  arm and hand entering from the other side.  Template: the Python class fills the placeholders in braces
  (demonstrator pose and appearance, camera size).  World frame: origin on the table top at its
  centre, +x away from the robot, +z up; the robot sits at -x and looks along +x.
-->
<mujoco model="humanoid_mirroring">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="5"/>
  <visual>
    <quality shadowsize="{shadowsize}" offsamples="0"{quality}/>
    <global offwidth="{offwidth}" offheight="{offheight}"/>
    <headlight ambient="{head_ambient}" diffuse="{head_diffuse}" specular="0 0 0"/>
  </visual>
{assets}
  <default>
    <default class="link">
      <geom type="capsule" rgba="0.88 0.88 0.9 1" contype="1" conaffinity="1" friction="1 0.005 0.0001"/>
      <joint type="hinge" damping="2" armature="0.02"/>
    </default>
    <default class="finger">
      <geom type="box" rgba="0.88 0.88 0.9 1" friction="2 0.05 0.001" condim="4" solref="0.01 1"/>
      <joint type="slide" damping="5" armature="0.01" range="0 0.06"/>
    </default>
    <default class="hfinger">
      <geom type="box" rgba="{hand_rgba}" friction="2 0.05 0.001" condim="4" solref="0.01 1"/>
      <joint type="slide" damping="5" armature="0.01" range="0 0.07"/>
    </default>
    <default class="taxel">
      <site type="box" size="0.0085 0.012 0.021" rgba="0 0 0 0"/>
    </default>{person_defaults}
  </default>

  <worldbody>
    <light name="key" pos="0.1 0.0 1.4" dir="0 0 -1" diffuse="{key_diffuse}" specular="0 0 0" castshadow="false"/>
{lights}    <geom name="floor" type="plane" pos="0 0 -0.75" size="3 3 0.1" rgba="0.25 0.25 0.27 1"/>
    <geom name="table" type="box" pos="0 0 -0.02" size="0.45 0.5 0.02" rgba="0.47 0.33 0.22 1"
          friction="0.6 0.005 0.0001"{table_material}/>
{distractor}
    <!-- the robot: torso, head with camera, two arms -->
    <body name="robot" pos="-0.40 0 0">
      <geom name="torso" type="box" pos="-0.09 0 0.2" size="0.07 0.12 0.3" rgba="0.88 0.88 0.9 1"/>
      <body name="head" pos="{head_pos}">
        <geom name="head_geom" type="sphere" size="0.07" rgba="0.88 0.88 0.9 1" contype="0" conaffinity="0"/>
        <camera name="head_cam" pos="0.04 0 0.0" xyaxes="{cam_xyaxes}" fovy="{fovy}"/>
      </body>
      {robot_arms}
    </body>

    <!-- the demonstrator, on the other side of the table -->
{demonstrator}

    {objects}
  </worldbody>

  <actuator>
    {actuators}
  </actuator>

  <sensor>
    {sensors}
  </sensor>
</mujoco>
