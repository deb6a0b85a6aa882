<!-- A cluttered lab bench (2.0 x 1.0 m top at 0.9 m) in a 5 x 5 m room, with the limb mounted
     at the back edge facing +x; monitors, instruments, boxes and tools on the bench, shelves
     and cabinets beside it, and a red fire extinguisher placed by seed (see profile.yaml). -->
<mujoco model="limb_bench">
  <compiler angle="degree"/>
  <option timestep="0.005"/>
  <visual>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.35 0.35 0.35" specular="0 0 0"/>
    <map znear="0.004" zfar="5"/>
  </visual>
  <asset>
    <texture name="tiles" type="2d" builtin="checker" rgb1="0.55 0.57 0.6" rgb2="0.5 0.52 0.55" width="128" height="128"/>
    <material name="floor" texture="tiles" texrepeat="8 8"/>
    <material name="wall" rgba="0.85 0.85 0.8 1"/>
    <texture name="wood" type="2d" builtin="flat" rgb1="0.75 0.62 0.45" mark="random" random="0.1" markrgb="0.65 0.52 0.36" width="128" height="128"/>
    <material name="bench_top" texture="wood" texrepeat="3 2"/>
    <material name="metal" rgba="0.45 0.47 0.5 1" specular="0.5"/>
    <material name="black" rgba="0.07 0.07 0.08 1"/>
    <material name="screen" rgba="0.12 0.35 0.6 1" emission="0.5"/>
    <material name="scope" rgba="0.7 0.72 0.74 1"/>
    <material name="scope_screen" rgba="0.1 0.6 0.3 1" emission="0.5"/>
    <material name="blue" rgba="0.12 0.3 0.75 1"/>
    <material name="orange" rgba="0.95 0.5 0.08 1"/>
    <material name="yellow" rgba="0.95 0.8 0.1 1"/>
    <material name="green" rgba="0.2 0.6 0.3 1"/>
    <material name="carton" rgba="0.7 0.52 0.3 1"/>
    <material name="mug" rgba="0.95 0.95 0.92 1"/>
    <material name="book1" rgba="0.2 0.25 0.6 1"/>
    <material name="book2" rgba="0.6 0.55 0.2 1"/>
    <material name="book3" rgba="0.3 0.5 0.35 1"/>
    <material name="cabinet" rgba="0.55 0.6 0.68 1"/>
    <material name="shelf" rgba="0.35 0.38 0.42 1"/>
    <material name="whiteboard" rgba="0.97 0.97 0.97 1"/>
    <material name="white" rgba="0.95 0.95 0.95 1"/>
    <material name="steel" rgba="0.6 0.62 0.65 1" specular="0.6"/>
    <material name="ext_red" rgba="0.85 0.04 0.04 1" specular="0.6" shininess="0.6"/>
  </asset>
  <default>
    <default class="deco"><geom contype="0" conaffinity="0"/></default>
  </default>

  <worldbody>
    <light name="sun1" directional="true" pos="0 0 3" dir="0.3 0.2 -1" diffuse="0.45 0.45 0.45" specular="0 0 0" castshadow="false"/>
    <light name="sun2" directional="true" pos="0 0 3" dir="-0.2 -0.3 -1" diffuse="0.2 0.2 0.2" specular="0 0 0" castshadow="false"/>
    <geom name="floor" type="plane" size="2.5 2.5 1" pos="1 0 0" material="floor"/>

    <body name="room" childclass="deco">
      <geom type="box" size="0.05 2.5 1.5" pos="-1.5 0 1.5" material="wall"/>
      <geom type="box" size="0.05 2.5 1.5" pos="3.5 0 1.5" material="wall"/>
      <geom type="box" size="2.5 0.05 1.5" pos="1 2.5 1.5" material="wall"/>
      <geom type="box" size="2.5 0.05 1.5" pos="1 -2.5 1.5" material="wall"/>
      <geom type="box" size="2.5 2.5 0.05" pos="1 0 3.0" material="wall"/>
      <geom type="box" size="0.02 1.0 0.55" pos="3.44 0.3 1.5" material="whiteboard"/>
    </body>

    <body name="bench" childclass="deco">
      <geom type="box" size="1.0 0.5 0.02" pos="0.45 0 0.9" material="bench_top"/>
      <geom type="box" size="0.03 0.03 0.44" pos="1.4 0.45 0.44" material="metal"/>
      <geom type="box" size="0.03 0.03 0.44" pos="1.4 -0.45 0.44" material="metal"/>
      <geom type="box" size="0.03 0.03 0.44" pos="-0.5 0.45 0.44" material="metal"/>
      <geom type="box" size="0.03 0.03 0.44" pos="-0.5 -0.45 0.44" material="metal"/>
      <geom type="box" size="0.95 0.02 0.03" pos="0.45 0.45 0.2" material="metal"/>
      <geom type="box" size="0.95 0.02 0.03" pos="0.45 -0.45 0.2" material="metal"/>
    </body>

    <!-- clutter on the bench -->
    <body name="monitor" pos="0.1 0.38 0.92" euler="0 0 -20" childclass="deco">
      <geom type="box" size="0.08 0.08 0.01" pos="0 0 0.01" material="black"/>
      <geom type="box" size="0.015 0.02 0.12" pos="0 0 0.12" material="black"/>
      <geom type="box" size="0.02 0.26 0.16" pos="0 0 0.32" material="black"/>
      <geom type="box" size="0.005 0.24 0.14" pos="0.021 0 0.32" material="screen"/>
    </body>
    <body name="keyboard" pos="0.35 0.3 0.92" euler="0 0 -20" childclass="deco">
      <geom type="box" size="0.07 0.22 0.012" pos="0 0 0.012" material="black"/>
    </body>
    <body name="oscilloscope" pos="0.9 -0.3 0.92" euler="0 0 150" childclass="deco">
      <geom type="box" size="0.12 0.18 0.1" pos="0 0 0.1" material="scope"/>
      <geom type="box" size="0.005 0.08 0.06" pos="0.122 -0.05 0.12" material="scope_screen"/>
      <geom type="cylinder" size="0.012 0.006" pos="0.124 0.08 0.14" euler="0 90 0" material="black"/>
      <geom type="cylinder" size="0.012 0.006" pos="0.124 0.12 0.14" euler="0 90 0" material="black"/>
    </body>
    <body name="toolbox" pos="1.15 0.25 0.92" euler="0 0 10" childclass="deco">
      <geom type="box" size="0.12 0.22 0.09" pos="0 0 0.09" material="blue"/>
      <geom type="box" size="0.02 0.12 0.015" pos="0 0 0.2" material="black"/>
    </body>
    <body name="parts_drawers" pos="-0.25 -0.35 0.92" childclass="deco">
      <geom type="box" size="0.1 0.12 0.14" pos="0 0 0.14" material="orange"/>
      <geom type="box" size="0.005 0.1 0.02" pos="0.1 0 0.06" material="white"/>
      <geom type="box" size="0.005 0.1 0.02" pos="0.1 0 0.14" material="white"/>
      <geom type="box" size="0.005 0.1 0.02" pos="0.1 0 0.22" material="white"/>
    </body>
    <body name="books" pos="1.3 -0.35 0.92" euler="0 0 25" childclass="deco">
      <geom type="box" size="0.11 0.15 0.02" pos="0 0 0.02" material="book1"/>
      <geom type="box" size="0.1 0.14 0.02" pos="0 0 0.06" material="book2"/>
      <geom type="box" size="0.11 0.15 0.025" pos="0 0 0.105" material="book3"/>
    </body>
    <body name="mug" pos="0.6 -0.05 0.92" childclass="deco">
      <geom type="cylinder" size="0.04 0.05" pos="0 0 0.05" material="mug"/>
    </body>
    <body name="cable_spool" pos="0.55 -0.4 0.92" childclass="deco">
      <geom type="cylinder" size="0.07 0.04" pos="0 0 0.04" material="yellow"/>
    </body>
    <body name="small_box" pos="0.85 0.3 0.92" euler="0 0 30" childclass="deco">
      <geom type="box" size="0.09 0.07 0.06" pos="0 0 0.06" material="carton"/>
    </body>
    <body name="soldering_station" pos="-0.3 0.1 0.92" childclass="deco">
      <geom type="box" size="0.07 0.09 0.05" pos="0 0 0.05" material="black"/>
      <geom type="capsule" size="0.01" fromto="0.05 0.05 0.12 0.1 0.1 0.2" material="steel"/>
    </body>

    <!-- beside the bench -->
    <body name="shelf_left" pos="0.3 2.2 0" childclass="deco">
      <geom type="box" size="0.8 0.25 0.02" pos="0 0 0.4" material="shelf"/>
      <geom type="box" size="0.8 0.25 0.02" pos="0 0 1.1" material="shelf"/>
      <geom type="box" size="0.8 0.25 0.02" pos="0 0 1.8" material="shelf"/>
      <geom type="box" size="0.02 0.25 0.95" pos="0.78 0 0.95" material="shelf"/>
      <geom type="box" size="0.02 0.25 0.95" pos="-0.78 0 0.95" material="shelf"/>
      <geom type="box" size="0.25 0.18 0.15" pos="-0.4 0 0.57" material="green"/>
      <geom type="box" size="0.2 0.18 0.2" pos="0.35 0 1.32" material="carton"/>
      <geom type="box" size="0.3 0.18 0.12" pos="0.2 0 1.94" material="blue"/>
    </body>
    <body name="cabinet_right" pos="0.3 -2.1 0" childclass="deco">
      <geom type="box" size="0.6 0.35 0.5" pos="0 0 0.5" material="cabinet"/>
      <geom type="box" size="0.55 0.005 0.01" pos="0 0.355 0.8" material="steel"/>
      <geom type="box" size="0.55 0.005 0.01" pos="0 0.355 0.4" material="steel"/>
    </body>
    <body name="floor_box" pos="2.2 -1.3 0" euler="0 0 15" childclass="deco">
      <geom type="box" size="0.25 0.2 0.2" pos="0 0 0.2" material="carton"/>
    </body>
    <body name="stool" pos="1.9 1.0 0" childclass="deco">
      <geom type="cylinder" size="0.18 0.02" pos="0 0 0.62" material="black"/>
      <geom type="cylinder" size="0.025 0.3" pos="0 0 0.31" material="steel"/>
      <geom type="cylinder" size="0.2 0.015" pos="0 0 0.015" material="steel"/>
    </body>

    <!-- the target: a red fire extinguisher (moved by seed) -->
    <body name="extinguisher" pos="0.3 1.5 0" childclass="deco">
      <geom name="ext_body" type="cylinder" size="0.09 0.24" pos="0 0 0.28" material="ext_red"/>
      <geom name="ext_shoulder" type="sphere" size="0.09" pos="0 0 0.52" material="ext_red"/>
      <geom name="ext_label" type="cylinder" size="0.092 0.07" pos="0 0 0.3" material="white"/>
      <geom name="ext_base" type="cylinder" size="0.095 0.02" pos="0 0 0.03" material="black"/>
      <geom name="ext_valve" type="cylinder" size="0.025 0.04" pos="0 0 0.62" material="steel"/>
      <geom name="ext_handle" type="box" size="0.09 0.015 0.01" pos="0.04 0 0.67" euler="0 -12 0" material="black"/>
      <geom name="ext_lever" type="box" size="0.08 0.015 0.01" pos="0.04 0 0.63" material="black"/>
      <geom name="ext_hose" type="capsule" size="0.015" fromto="-0.03 0 0.62 -0.11 0 0.45" material="black"/>
      <geom name="ext_hose2" type="capsule" size="0.015" fromto="-0.11 0 0.45 -0.11 0 0.25" material="black"/>
      <geom name="ext_nozzle" type="cylinder" size="0.022 0.04" pos="-0.11 0 0.22" material="black"/>
    </body>
  </worldbody>
  <include file="limb.xml"/>
</mujoco>
