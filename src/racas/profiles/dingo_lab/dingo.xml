<!-- Clearpath Dingo-D-like differential-drive base: two driven wheels, two frictionless casters,
     one forward camera (1280x800) on a small mast. Included by scene.xml. -->
<mujoco>
  <asset>
    <material name="dingo_body" rgba="0.95 0.75 0.1 1" specular="0.3"/>
    <material name="dingo_dark" rgba="0.12 0.12 0.12 1"/>
    <material name="dingo_tyre" rgba="0.05 0.05 0.05 1"/>
  </asset>
  <worldbody>
    <body name="base" pos="0 0 0.085">
      <freejoint name="base_free"/>
      <geom name="chassis" type="box" size="0.27 0.2 0.05" mass="11" material="dingo_body" pos="0.01 0 0"/>
      <geom name="deck" type="box" size="0.25 0.18 0.008" pos="0 0 0.056" material="dingo_dark" mass="0.3"/>
      <geom name="mast" type="cylinder" size="0.02 0.13" pos="0.15 0 0.19" material="dingo_dark" mass="0.3"/>
      <geom name="camera_head" type="box" size="0.05 0.13 0.035" pos="0.16 0 0.35" material="dingo_dark" mass="0.3"/>
      <geom name="caster_front" type="sphere" size="0.03" pos="0.21 0 -0.055" condim="1" material="dingo_dark" mass="0.1"/>
      <geom name="caster_back" type="sphere" size="0.03" pos="-0.21 0 -0.05" condim="1" material="dingo_dark" mass="0.1"/>
      <body name="left_wheel" pos="0 0.235 -0.035">
        <joint name="left_wheel" type="hinge" axis="0 1 0" damping="0.01"/>
        <geom type="sphere" size="0.05" material="dingo_tyre" friction="1.2 0.01 0.001" mass="0.5"/>
      </body>
      <body name="right_wheel" pos="0 -0.235 -0.035">
        <joint name="right_wheel" type="hinge" axis="0 1 0" damping="0.01"/>
        <geom type="sphere" size="0.05" material="dingo_tyre" friction="1.2 0.01 0.001" mass="0.5"/>
      </body>
      <camera name="front" pos="0.22 0 0.35" xyaxes="0 -1 0 0 0 1" fovy="55"/>
    </body>
  </worldbody>
  <actuator>
    <velocity name="left_wheel" joint="left_wheel" kv="2" ctrlrange="-20 20" forcerange="-1.5 1.5"/>
    <velocity name="right_wheel" joint="right_wheel" kv="2" ctrlrange="-20 20" forcerange="-1.5 1.5"/>
  </actuator>
</mujoco>
