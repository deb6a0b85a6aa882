<!-- A BlueROV2-like vehicle (0.46 x 0.34 x 0.25 m, 11.5 kg) held level as with ArduSub's
     stabilisation: surge/sway/heave slides and a yaw hinge. Neutrally buoyant (buoyancy as
     MuJoCo's gravity compensation, gravcomp="1"), with drag from MuJoCo's inertia-based fluid
     model (option density/viscosity of water) plus a little joint damping. Thrust: surge, yaw
     and heave actuators on a site at the centre. One forward camera, tilted 15 deg down. Included by scene.xml. -->
<mujoco>
  <asset>
    <material name="rov_frame" rgba="0.08 0.08 0.09 1" specular="0.3"/>
    <material name="rov_foam" rgba="0.1 0.3 0.75 1"/>
    <material name="rov_tube" rgba="0.75 0.8 0.85 1" specular="0.7"/>
    <material name="rov_thruster" rgba="0.15 0.15 0.15 1"/>
  </asset>
  <default>
    <default class="rov_part"><geom contype="0" conaffinity="0"/></default>
  </default>
  <worldbody>
    <body name="rov" pos="0 0 3.0" gravcomp="1">
      <joint name="rov_x" type="slide" axis="1 0 0" damping="15"/>
      <joint name="rov_y" type="slide" axis="0 1 0" damping="15"/>
      <!-- z range: up to the surface (z 3.65 = hull top just under the water at 3.8) -->
      <joint name="rov_z" type="slide" axis="0 0 1" damping="15" range="-3.0 0.65"/>
      <joint name="rov_yaw" type="hinge" axis="0 0 1" damping="1.0"/>
      <!-- equivalent inertia box 0.30 x 0.22 x 0.175 m (the open frame): its area sets the drag -->
      <inertial pos="0 0 0" mass="11.55" diaginertia="0.0761 0.1161 0.1332"/>
      <geom name="rov_hull" type="box" size="0.23 0.17 0.125" group="3"/>
      <geom class="rov_part" type="box" size="0.22 0.012 0.11" pos="0 0.16 0" material="rov_frame"/>
      <geom class="rov_part" type="box" size="0.22 0.012 0.11" pos="0 -0.16 0" material="rov_frame"/>
      <geom class="rov_part" type="box" size="0.2 0.15 0.04" pos="0 0 0.085" material="rov_foam"/>
      <geom class="rov_part" type="cylinder" size="0.05 0.15" pos="0.02 0 -0.01" euler="0 90 0" material="rov_tube"/>
      <geom class="rov_part" type="cylinder" size="0.045 0.05" pos="-0.13 0 -0.08" euler="0 90 0" material="rov_tube"/>
      <geom class="rov_part" type="cylinder" size="0.04 0.03" pos="0.17 0.12 -0.06" euler="0 90 30" material="rov_thruster"/>
      <geom class="rov_part" type="cylinder" size="0.04 0.03" pos="0.17 -0.12 -0.06" euler="0 90 -30" material="rov_thruster"/>
      <geom class="rov_part" type="cylinder" size="0.04 0.03" pos="-0.17 0.12 -0.06" euler="0 90 -30" material="rov_thruster"/>
      <geom class="rov_part" type="cylinder" size="0.04 0.03" pos="-0.17 -0.12 -0.06" euler="0 90 30" material="rov_thruster"/>
      <geom class="rov_part" type="cylinder" size="0.045 0.025" pos="0.1 0.12 0.05" material="rov_thruster"/>
      <geom class="rov_part" type="cylinder" size="0.045 0.025" pos="0.1 -0.12 0.05" material="rov_thruster"/>
      <geom class="rov_part" type="cylinder" size="0.045 0.025" pos="-0.1 0.12 0.05" material="rov_thruster"/>
      <geom class="rov_part" type="cylinder" size="0.045 0.025" pos="-0.1 -0.12 0.05" material="rov_thruster"/>
      <site name="thrust" pos="0 0 0"/>
      <!-- forward camera on its tilt mount, 15 deg down; 16:9, about 80 x 50 deg -->
      <camera name="front" pos="0.175 0 -0.01" xyaxes="0 -1 0 0.259 0 0.966" fovy="50"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="surge" site="thrust" gear="1 0 0 0 0 0" ctrlrange="-40 40"/>
    <motor name="heave" site="thrust" gear="0 0 1 0 0 0" ctrlrange="-40 40"/>
    <motor name="yaw" site="thrust" gear="0 0 0 0 0 1" ctrlrange="-10 10"/>
  </actuator>
</mujoco>
