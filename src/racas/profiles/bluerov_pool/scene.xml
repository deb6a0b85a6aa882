<!-- A 15 x 15 m pool (x, y: -7.5..7.5), water surface at z = 3.8: a shallow end 2.2 m deep
     (x < -2.5), a slope, and a deep end 3.8 m deep (x > 2.5). Tiled walls and floor with lane
     lines, a ladder, a lane rope, a drain; a group of blue boxes in one corner (placed by
     seed). Underwater look: blue fog; objects beyond ~9 m count as unseen (render.visibility_m). -->
<mujoco model="bluerov_pool">
  <compiler angle="degree"/>
  <option timestep="0.005" density="1000" viscosity="0.0009"/>
  <statistic extent="10" center="0 0 2"/>
  <visual>
    <headlight ambient="0.45 0.5 0.55" diffuse="0.35 0.35 0.35" specular="0 0 0"/>
    <!-- distances are in units of the extent (10 m): fog from 1 m to 10 m (opaque) -->
    <map znear="0.001" zfar="4" fogstart="0.1" fogend="1.0"/>
    <rgba fog="0.1 0.38 0.55 1"/>
  </visual>
  <asset>
    <texture name="pool_tiles" type="2d" builtin="flat" rgb1="0.75 0.88 0.95" mark="edge" markrgb="0.55 0.7 0.8" width="64" height="64"/>
    <material name="pool_tiles" texture="pool_tiles" texuniform="true" texrepeat="4 4"/>
    <material name="lane" rgba="0.05 0.15 0.45 1"/>
    <material name="coping" rgba="0.85 0.83 0.78 1"/>
    <material name="water_surface" rgba="0.55 0.8 0.9 0.45" emission="0.25"/>
    <material name="hall" rgba="0.8 0.8 0.82 1"/>
    <material name="steel" rgba="0.75 0.77 0.8 1" specular="0.7"/>
    <material name="rope_red" rgba="0.85 0.1 0.1 1"/>
    <material name="rope_white" rgba="0.95 0.95 0.95 1"/>
    <material name="drain" rgba="0.2 0.22 0.25 1"/>
    <material name="blue_box" rgba="0.08 0.25 0.85 1" specular="0.4"/>
    <material name="blue_box_dark" rgba="0.05 0.15 0.6 1" specular="0.4"/>
    <material name="tyre" rgba="0.06 0.06 0.06 1"/>
    <material name="cone" rgba="1 0.45 0.05 1"/>
  </asset>
  <default>
    <default class="deco"><geom contype="0" conaffinity="0"/></default>
  </default>
  <worldbody>
    <light name="top" directional="true" pos="0 0 8" dir="0.1 0.2 -1" diffuse="0.55 0.55 0.55" specular="0 0 0" castshadow="false"/>
    <light name="side" directional="true" pos="0 0 8" dir="-0.3 -0.2 -1" diffuse="0.2 0.2 0.2" specular="0 0 0" castshadow="false"/>

    <body name="pool">
      <geom name="floor_shallow" type="box" size="2.5 7.5 0.8" pos="-5 0 0.8" material="pool_tiles"/>
      <geom name="floor_slope" type="box" size="2.66 7.5 0.1" pos="0 0 0.7" euler="0 17.75 0" material="pool_tiles"/>
      <geom name="floor_deep" type="box" size="2.5 7.5 0.1" pos="5 0 -0.1" material="pool_tiles"/>
      <geom type="box" size="0.2 7.9 2.1" pos="7.7 0 1.9" material="pool_tiles"/>
      <geom type="box" size="0.2 7.9 2.1" pos="-7.7 0 1.9" material="pool_tiles"/>
      <geom type="box" size="7.5 0.2 2.1" pos="0 7.7 1.9" material="pool_tiles"/>
      <geom type="box" size="7.5 0.2 2.1" pos="0 -7.7 1.9" material="pool_tiles"/>
      <geom class="deco" type="box" size="8.2 0.5 0.05" pos="0 8.2 4.05" material="coping"/>
      <geom class="deco" type="box" size="8.2 0.5 0.05" pos="0 -8.2 4.05" material="coping"/>
      <geom class="deco" type="box" size="0.5 7.7 0.05" pos="8.2 0 4.05" material="coping"/>
      <geom class="deco" type="box" size="0.5 7.7 0.05" pos="-8.2 0 4.05" material="coping"/>
    </body>
    <!-- lane lines on the floor -->
    <replicate count="5" offset="0 3 0">
      <body name="lane_" pos="0 -6 0" childclass="deco">
        <geom type="box" size="2.3 0.12 0.005" pos="-5 0 1.605" material="lane"/>
        <geom type="box" size="2.6 0.12 0.005" pos="0 0 0.805" euler="0 17.75 0" material="lane"/>
        <geom type="box" size="2.3 0.12 0.005" pos="5 0 0.005" material="lane"/>
      </body>
    </replicate>
    <body name="water_surface"><geom class="deco" type="box" size="7.5 7.5 0.002" pos="0 0 3.8" material="water_surface"/></body>
    <body name="hall" childclass="deco">
      <geom type="box" size="12 12 0.1" pos="0 0 9" material="hall"/>
    </body>

    <!-- fittings and distractors -->
    <body name="ladder" pos="-7.45 3 0" childclass="deco">
      <geom type="capsule" size="0.025" fromto="0.05 -0.3 1.6 0.05 -0.3 4.5" material="steel"/>
      <geom type="capsule" size="0.025" fromto="0.05 0.3 1.6 0.05 0.3 4.5" material="steel"/>
      <geom type="capsule" size="0.02" fromto="0.1 -0.3 2.4 0.1 0.3 2.4" material="steel"/>
      <geom type="capsule" size="0.02" fromto="0.1 -0.3 2.9 0.1 0.3 2.9" material="steel"/>
      <geom type="capsule" size="0.02" fromto="0.1 -0.3 3.4 0.1 0.3 3.4" material="steel"/>
    </body>
    <body name="lane_rope" pos="0 0 3.8" childclass="deco">
      <replicate count="30" offset="0.5 0 0">
        <geom type="sphere" size="0.06" pos="-7.25 1.5 0" material="rope_red"/>
      </replicate>
      <replicate count="30" offset="0.5 0 0">
        <geom type="sphere" size="0.05" pos="-7.0 1.5 0" material="rope_white"/>
      </replicate>
    </body>
    <body name="drain" pos="6.2 0 0" childclass="deco">
      <geom type="box" size="0.3 0.3 0.01" pos="0 0 0.01" material="drain"/>
    </body>
    <body name="tyre" pos="-4.5 -4 1.6">
      <geom type="cylinder" size="0.35 0.12" pos="0 0 0.12" material="tyre"/>
    </body>
    <body name="cone" pos="-3.5 5 1.6">
      <geom type="box" size="0.2 0.2 0.02" pos="0 0 0.02" material="cone"/>
      <geom class="deco" type="cylinder" size="0.12 0.22" pos="0 0 0.26" material="cone"/>
    </body>

    <!-- the target: a group of blue boxes in a corner of the deep end (moved by seed) -->
    <body name="blue_boxes" pos="6.8 6.8 0">
      <geom type="box" size="0.25 0.25 0.25" pos="0 0 0.25" material="blue_box"/>
      <geom type="box" size="0.25 0.25 0.25" pos="-0.55 0 0.25" euler="0 0 15" material="blue_box_dark"/>
      <geom type="box" size="0.25 0.25 0.25" pos="0 -0.55 0.25" euler="0 0 -10" material="blue_box"/>
      <geom type="box" size="0.22 0.22 0.22" pos="-0.1 -0.15 0.72" euler="0 0 30" material="blue_box_dark"/>
    </body>
  </worldbody>
  <include file="bluerov.xml"/>
</mujoco>
