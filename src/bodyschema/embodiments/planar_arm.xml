<!--
  Planar two-link table-top arm with a compliant palm module (two touch switches), a removable
  stick, a mocap target, colour markers and an overhead camera.

  This is a template: dollar-sign placeholders are filled by bodyschema.embodiments.planar_arm from a
  PlanarArmConfig (lengths in m, angles in rad, forces in N).  Body frame = world frame: origin at the
  shoulder axis on the table, x parallel to the torso (to the robot's right), y forward, z up.

  Contact bits (contype / conaffinity):
    1  effector surfaces (fingertip, stick) <-> target
    2  switch pads (forearm)                 <-> switch lever (palm)
    4  arm links                             <-> target
  filterparent is disabled so the palm (child of the forearm) can press the forearm's pads.
-->
<mujoco model="planar_arm">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="$timestep" integrator="implicitfast" gravity="0 0 -9.81">
    <flag filterparent="disable"/>
  </option>

  <visual>
    <quality shadowsize="$shadowsize" offsamples="0" numslices="12" numstacks="6"/>
    <headlight ambient="$head_ambient" diffuse="$head_diffuse" specular="0 0 0"/>
    <global offwidth="$cam_width" offheight="$cam_height"/>
  </visual>

  <default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1"/>
    </default>
    <default class="marker">
      <geom type="cylinder" contype="0" conaffinity="0" group="2" material="$marker_material"/>
    </default>
    <default class="link">
      <geom type="box" contype="4" conaffinity="0" group="0" rgba="0.55 0.55 0.6 1" density="600"/>
    </default>
  </default>

  <asset>
    <material name="flat" specular="0" shininess="0" reflectance="0" emission="1"/>
    <!-- the lit scene: matte paint (no emission) lit by the lamp, a printed board, a cloth-grain table -->
    <material name="paint" specular="0.15" shininess="0.2" reflectance="0" emission="0"/>
    <material name="board_print" texture="checker" texrepeat="4 3" specular="0.05" reflectance="0"/>
    <texture name="cloth" type="2d" builtin="flat" rgb1="0.80 0.79 0.76" rgb2="0.72 0.71 0.68"
             mark="random" random="0.1" width="256" height="256"/>
    <material name="table_cloth" texture="cloth" texrepeat="4 4" specular="0" reflectance="0"/>
    <!-- the calibration checkerboard: 4 x 3 repeats of a 2 x 2 checker = 8 x 6 squares -->
    <texture name="checker" type="2d" builtin="checker" rgb1="1 1 1" rgb2="0 0 0" width="64" height="64"/>
    <material name="board" texture="checker" texrepeat="4 3" specular="0" reflectance="0" emission="1"/>
    <material name="table" rgba="0.82 0.82 0.80 1" specular="0" reflectance="0"/>
  </asset>

  <worldbody>
    <geom name="table" class="visual" type="box" size="0.6 0.5 0.01" pos="0 0.15 -0.01"
          material="$table_material"/>
    <geom name="torso" class="visual" type="box" size="0.10 0.05 0.0075" pos="0 -0.11 0.0075"
          rgba="0.35 0.35 0.4 1"/>
$lights    <camera name="overhead" mode="fixed" pos="$cam_x $cam_y $cam_z" xyaxes="1 0 0 0 1 0"
            fovy="$cam_fovy"/>

    <body name="upper_arm" pos="0 0 $arm_z">
      <joint name="shoulder" type="hinge" axis="0 0 1" range="$shoulder_lo $shoulder_hi"
             damping="$joint_damping" armature="$armature"/>
      <geom name="shoulder_hub" class="visual" type="cylinder" size="0.018 0.012"
            rgba="0.3 0.3 0.35 1"/>
      <geom name="upper_arm_link" class="link" pos="$l1_half 0 0" size="$l1_half 0.009 0.008"/>
      <body name="forearm" pos="$l1 0 0">
        <joint name="elbow" type="hinge" axis="0 0 1" range="$elbow_lo $elbow_hi"
               damping="$joint_damping" armature="$armature"/>
        <geom name="elbow_hub" class="visual" type="cylinder" size="0.014 0.012"
              rgba="0.3 0.3 0.35 1"/>
        <geom name="forearm_link" class="link" pos="$fl_half 0 0" size="$fl_half 0.008 0.008"/>
        <!-- switch pads: both on the right of the lever (-y local), A behind the wrist pivot, B in
             front of it, so a counter-clockwise turn of the palm presses A and a clockwise turn B
             (staggered along the link so that neither pad's contact normal crosses the other's
             touch site) -->
        <geom name="pad_a" type="box" pos="$pad_a_x -$pad_y 0" size="0.003 $pad_half_w 0.006"
              contype="2" conaffinity="0" rgba="0.9 0.9 0.2 1" group="3"/>
        <geom name="pad_b" type="box" pos="$pad_b_x -$pad_y 0" size="0.003 $pad_half_w 0.006"
              contype="2" conaffinity="0" rgba="0.9 0.9 0.2 1" group="3"/>
        <site name="switch_a" type="box" pos="$pad_a_x -$pad_y 0" size="0.0045 0.004 0.007"
              rgba="1 1 0 0.3" group="4"/>
        <site name="switch_b" type="box" pos="$pad_b_x -$pad_y 0" size="0.0045 0.004 0.007"
              rgba="1 1 0 0.3" group="4"/>

        <!-- palm module: hangs on the forearm through a stiff spring hinge of small range -->
        <body name="palm" pos="$pivot_x 0 0">
          <joint name="wrist_spring" type="hinge" axis="0 0 1" range="-$wrist_range $wrist_range"
                 stiffness="$wrist_stiffness" springref="0" damping="$wrist_damping"
                 armature="0.000002"/>
          <geom name="lever" type="box" pos="0 0 0" size="$lever_half $lever_w 0.004"
                contype="0" conaffinity="2" rgba="0.2 0.2 0.2 1" density="300" group="3"/>
          <geom name="palm_plate" class="visual" type="box" pos="$palm_half 0 0"
                size="$palm_half 0.007 0.006" rgba="0.5 0.5 0.55 1" density="300"/>
          <geom name="fingertip" type="cylinder" pos="$palm_len 0 0" size="$hand_radius 0.012"
                contype="1" conaffinity="1" rgba="0.6 0.6 0.65 1" density="300"
                friction="$friction 0.005 0.0001"/>
          <site name="hand" pos="$palm_len 0 0" size="0.002"/>
          <geom name="hand_marker" class="marker" pos="$palm_len 0 $marker_dz"
                size="$hand_marker_radius 0.0005" rgba="$hand_rgba"/>

          <!-- the tool (tool_shape): a straight stick collinear with the forearm, a stick bent
               part-way, or a rake (a shaft with a crossbar head); its working end is the site
               stick_tip and carries the tip marker (a disc; on the rake a bar along its crossbar) -->
$tool_geoms
          <site name="stick_tip" pos="$tip_x $tip_y 0" size="0.002"/>
          <geom name="tip_marker" class="marker" pos="$tip_x $tip_y $marker_dz"
                $tip_marker_shape rgba="$tip_rgba"/>
        </body>
      </body>
    </body>

    <body name="target" mocap="true" pos="$target_x $target_y $target_z">
      <geom name="target_body" type="cylinder" size="$target_radius $target_half_height"
            contype="1" conaffinity="5" rgba="0.92 0.92 0.92 1"
            friction="$friction 0.005 0.0001"/>
      <geom name="target_marker" class="marker" pos="0 0 $target_marker_dz"
            size="$target_marker_radius 0.0005" rgba="$target_rgba"/>
    </body>

    <!-- held in front of the camera only while the lens is calibrated; below the table otherwise -->
    <body name="board" mocap="true" pos="0 0 -1">
      <geom name="board" class="visual" type="box" size="$board_half_x $board_half_y 0.001"
            material="$board_material"/>
    </body>

    <body name="calibration" mocap="true" pos="0 0 -1">
      <geom name="calibration_marker" class="marker" pos="0 0 0"
            size="$calib_marker_radius 0.0005" rgba="$calib_rgba"/>
    </body>
  </worldbody>

  <actuator>
    <position name="shoulder_servo" joint="shoulder" kp="$kp" kv="$kv"
              ctrlrange="$shoulder_servo_lo $shoulder_servo_hi"
              forcerange="-$max_torque $max_torque"/>
    <position name="elbow_servo" joint="elbow" kp="$kp" kv="$kv"
              ctrlrange="$elbow_servo_lo $elbow_servo_hi"
              forcerange="-$max_torque $max_torque"/>
  </actuator>

  <sensor>
    <touch name="touch_a" site="switch_a"/>
    <touch name="touch_b" site="switch_b"/>
    <jointpos name="shoulder_pos" joint="shoulder"/>
    <jointpos name="elbow_pos" joint="elbow"/>
    <jointpos name="wrist_pos" joint="wrist_spring"/>
    <framepos name="hand_pos" objtype="site" objname="hand"/>
    <framepos name="tip_pos" objtype="site" objname="stick_tip"/>
  </sensor>
</mujoco>
