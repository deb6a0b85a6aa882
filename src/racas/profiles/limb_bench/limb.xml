<!-- A 4-DOF servo limb after Alhakami et al.: horizontal (pan), vertical (tilt), rotation (roll
     of the wrist) and a single bending finger; four onboard cameras (front, up, down on the
     wrist, tip on the finger). Mounted on the bench top at (0, 0, 0.9). Included by scene.xml. -->
<mujoco>
  <asset>
    <material name="limb_white" rgba="0.92 0.92 0.9 1" specular="0.3"/>
    <material name="limb_joint" rgba="0.15 0.15 0.17 1"/>
    <material name="limb_blue" rgba="0.1 0.35 0.8 1"/>
  </asset>
  <default>
    <default class="limb">
      <joint damping="0.6" armature="0.01"/>
      <geom contype="0" conaffinity="0" material="limb_white"/>
      <position kp="12" kv="0.4"/>
    </default>
  </default>
  <worldbody>
    <body name="limb_base" pos="0 0 0.92" childclass="limb">
      <geom type="cylinder" size="0.09 0.02" material="limb_joint"/>
      <geom type="cylinder" size="0.04 0.08" pos="0 0 0.1"/>
      <body name="shoulder" pos="0 0 0.2" gravcomp="1">
        <joint name="horizontal" type="hinge" axis="0 0 1" range="-90 90"/>
        <geom type="box" size="0.05 0.06 0.04" material="limb_joint"/>
        <body name="upper_arm" pos="0 0 0.02" gravcomp="1">
          <joint name="vertical" type="hinge" axis="0 -1 0" range="-40 40"/>
          <geom type="capsule" size="0.03" fromto="0 0 0 0.3 0 0"/>
          <geom type="cylinder" size="0.035 0.04" euler="90 0 0" material="limb_joint"/>
          <body name="wrist" pos="0.32 0 0" gravcomp="1">
            <joint name="rotation" type="hinge" axis="1 0 0" range="-90 90"/>
            <geom type="box" size="0.04 0.045 0.045" material="limb_blue"/>
            <camera name="front" pos="0.042 0 0" xyaxes="0 -1 0 0 0 1" fovy="45"/>
            <camera name="up" pos="0.03 0 0.046" xyaxes="0 -1 0 -0.643 0 0.766" fovy="45"/>
            <camera name="down" pos="0.03 0 -0.046" xyaxes="0 -1 0 0.643 0 0.766" fovy="45"/>
            <body name="finger" pos="0.045 -0.045 -0.02" gravcomp="1">
              <joint name="finger" type="hinge" axis="0 1 0" range="-45 45"/>
              <geom type="capsule" size="0.012" fromto="0 0 0 0.1 0 0"/>
              <geom type="sphere" size="0.016" pos="0.1 0 0" material="limb_joint"/>
              <camera name="tip" pos="0.118 0 0" xyaxes="0 -1 0 0 0 1" fovy="45"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="horizontal" class="limb" joint="horizontal" ctrlrange="-1.6 1.6"/>
    <position name="vertical" class="limb" joint="vertical" ctrlrange="-0.8 0.8"/>
    <position name="rotation" class="limb" joint="rotation" ctrlrange="-1.6 1.6"/>
    <position name="finger" class="limb" joint="finger" ctrlrange="-0.8 0.8"/>
  </actuator>
</mujoco>
