<!--
  Fingertip on a servoed six-degree-of-freedom wrist, touching objects (by default two lying
  aluminium-like cones with a 3 degree generatrix).  The dollar placeholders are filled in by
  bodyschema.embodiments.fingertip.Fingertip: cone meshes and geoms, extra objects, the pad's
  ellipsoid semi-axes and the contact softness of the elastomer.

  Frames: world z is up; the cones lie along world x.  The wrist chain is
  x (slide) -> y (slide) -> z (slide) -> gamma (hinge about z) -> theta (hinge about the finger's
  lateral axis x_f) -> alpha (hinge about the finger's major axis y_f); all joints pivot on the lowest
  point of the undeformed pad, so rotations turn the pad about its contact point.
-->
<mujoco model="fingertip">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="$timestep" integrator="implicitfast" gravity="0 0 -9.81"/>
  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <global offwidth="320" offheight="240"/>
  </visual>

  <asset>
    <material name="aluminium" rgba="0.78 0.80 0.84 1" specular="0.6" shininess="0.6"/>
    <material name="elastomer" rgba="0.85 0.55 0.35 1"/>
    <material name="steel" rgba="0.35 0.37 0.40 1"/>
$cone_assets
  </asset>

  <default>
    <default class="link">
      <joint armature="0.01" damping="0"/>
    </default>
    <default class="object">
      <geom group="0" contype="1" conaffinity="1" material="aluminium" friction="0.6 0.005 0.0001"/>
    </default>
  </default>

  <worldbody>
    <light name="top" pos="0 0 0.6" dir="0 0 -1" directional="true"/>
    <geom name="table" type="plane" size="0.3 0.3 0.01" pos="0 0 0" rgba="0.25 0.25 0.28 1"
          contype="0" conaffinity="0" group="2"/>
    <camera name="side" pos="0.0 -0.32 0.16" xyaxes="1 0 0 0 0.35 0.94"/>
$cone_geoms
$objects
    <body name="wrist_x" pos="0 0 0" childclass="link">
      <joint name="x" type="slide" axis="1 0 0" range="-0.2 0.2"/>
      <inertial pos="0 0 0" mass="0.5" diaginertia="1e-3 1e-3 1e-3"/>
      <body name="wrist_y">
        <joint name="y" type="slide" axis="0 1 0" range="-0.2 0.2"/>
        <inertial pos="0 0 0" mass="0.5" diaginertia="1e-3 1e-3 1e-3"/>
        <body name="wrist_z">
          <joint name="z" type="slide" axis="0 0 1" range="0 0.3"/>
          <inertial pos="0 0 0" mass="0.5" diaginertia="1e-3 1e-3 1e-3"/>
          <body name="wrist_gamma">
            <joint name="gamma" type="hinge" axis="0 0 1" range="-0.8 0.8"/>
            <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>
            <body name="wrist_theta">
              <joint name="theta" type="hinge" axis="1 0 0" range="-0.8 0.8"/>
              <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>
              <body name="wrist_alpha">
                <joint name="alpha" type="hinge" axis="0 1 0" range="-0.8 0.8"/>
                <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>
                <body name="finger">
                  <site name="ft_sensor" pos="0 0 0.035" size="0.004" rgba="0.2 0.2 0.9 1"/>
                  <geom name="pad" type="ellipsoid" size="$pad_size" pos="0 0 $pad_az" mass="0.02"
                        group="3" contype="1" conaffinity="1" priority="1" material="elastomer"
                        solref="$pad_solref" solimp="$pad_solimp" friction="0.8 0.005 0.0001"/>
                  <geom name="core" type="box" size="0.012 0.028 0.008" pos="0 0 0.027" mass="0.03"
                        group="3" contype="0" conaffinity="0" material="steel"/>
                  <geom name="shaft" type="cylinder" size="0.006 0.03" pos="0 0 0.065" mass="0.0"
                        group="3" contype="0" conaffinity="0" material="steel"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="x" joint="x" kp="$kp_lin" dampratio="1"/>
    <position name="y" joint="y" kp="$kp_lin" dampratio="1"/>
    <position name="z" joint="z" kp="$kp_lin" dampratio="1"/>
    <position name="gamma" joint="gamma" kp="$kp_rot" dampratio="1"/>
    <position name="theta" joint="theta" kp="$kp_rot" dampratio="1"/>
    <position name="alpha" joint="alpha" kp="$kp_rot" dampratio="1"/>
  </actuator>

  <sensor>
    <force name="wrist_force" site="ft_sensor"/>
    <torque name="wrist_torque" site="ft_sensor"/>
  </sensor>
</mujoco>
