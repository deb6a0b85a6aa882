<!-- A robotics lab (15 x 10 m) with a 9.5 x 5.5 m test area (x: -4.75..4.75, y: -2.75..2.75)
     fenced by dark net curtains; benches, shelves, chairs and equipment outside the net, a few
     boxes and a trolley inside, and a red fire extinguisher placed by seed (see profile.yaml). -->
<mujoco model="dingo_lab">
  <compiler angle="degree"/>
  <option timestep="0.005" cone="elliptic"/>
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.35 0.35 0.35" specular="0 0 0"/>
    <map znear="0.002" zfar="6"/>
  </visual>
  <asset>
    <texture name="tiles" type="2d" builtin="checker" rgb1="0.62 0.64 0.66" rgb2="0.58 0.6 0.62" mark="edge" markrgb="0.5 0.52 0.54" width="256" height="256"/>
    <material name="floor" texture="tiles" texrepeat="25 17" specular="0.15"/>
    <material name="wall" rgba="0.86 0.86 0.82 1"/>
    <material name="ceiling" rgba="0.7 0.7 0.7 1"/>
    <material name="lamp" rgba="1 1 0.95 1" emission="1"/>
    <texture name="net" type="2d" builtin="flat" rgb1="0.55 0.55 0.58" mark="edge" markrgb="0.02 0.02 0.02" width="32" height="32"/>
    <material name="net" texture="net" texuniform="true" texrepeat="14 14" rgba="1 1 1 0.45"/>
    <material name="rail" rgba="0.5 0.5 0.52 1"/>
    <material name="bench_top" rgba="0.92 0.92 0.9 1"/>
    <material name="bench_leg" rgba="0.4 0.42 0.45 1"/>
    <material name="monitor" rgba="0.05 0.05 0.06 1" specular="0.5"/>
    <material name="screen" rgba="0.15 0.3 0.55 1" emission="0.4"/>
    <material name="cabinet" rgba="0.55 0.6 0.68 1"/>
    <material name="shelf" rgba="0.35 0.38 0.42 1"/>
    <material name="bin_blue" rgba="0.15 0.35 0.75 1"/>
    <material name="bin_green" rgba="0.2 0.6 0.3 1"/>
    <material name="carton" rgba="0.7 0.52 0.3 1"/>
    <material name="carton_dark" rgba="0.55 0.4 0.24 1"/>
    <material name="chair" rgba="0.12 0.12 0.14 1"/>
    <material name="whiteboard" rgba="0.97 0.97 0.97 1"/>
    <material name="printer" rgba="0.85 0.85 0.85 1"/>
    <material name="orange" rgba="0.95 0.45 0.05 1"/>
    <material name="steel" rgba="0.6 0.62 0.65 1" specular="0.6"/>
    <material name="black" rgba="0.08 0.08 0.08 1"/>
    <material name="white" rgba="0.95 0.95 0.95 1"/>
    <material name="ext_red" rgba="0.85 0.04 0.04 1" specular="0.6" shininess="0.6"/>
    <material name="door" rgba="0.5 0.35 0.2 1"/>
  </asset>
  <default>
    <default class="deco"><geom contype="0" conaffinity="0"/></default>
    <default class="collider"><geom group="3" rgba="1 0 1 0.3"/></default>
  </default>

  <worldbody>
    <light name="sun1" directional="true" pos="0 0 3" dir="0.2 0.3 -1" diffuse="0.45 0.45 0.45" specular="0 0 0" castshadow="false"/>
    <light name="sun2" directional="true" pos="0 0 3" dir="-0.3 -0.2 -1" diffuse="0.25 0.25 0.25" specular="0 0 0" castshadow="false"/>
    <geom name="floor" type="plane" size="7.5 5 2" material="floor"/>

    <body name="room" childclass="deco">
      <geom type="box" size="7.6 0.1 1.6" pos="0 5.1 1.6" material="wall"/>
      <geom type="box" size="7.6 0.1 1.6" pos="0 -5.1 1.6" material="wall"/>
      <geom type="box" size="0.1 5 1.6" pos="7.6 0 1.6" material="wall"/>
      <geom type="box" size="0.1 5 1.6" pos="-7.6 0 1.6" material="wall"/>
      <geom type="box" size="7.6 5.1 0.05" pos="0 0 3.25" material="ceiling"/>
      <geom type="box" size="0.6 0.03 1.05" pos="5.5 -4.98 1.05" material="door"/>
      <geom type="box" size="1.5 0.02 0.6" pos="-2 4.98 1.5" material="whiteboard"/>
      <replicate count="3" offset="5 0 0">
        <replicate count="2" offset="0 5 0">
          <geom type="box" size="0.6 0.15 0.03" pos="-5 -2.5 3.18" material="lamp"/>
        </replicate>
      </replicate>
    </body>

    <!-- the net curtain around the test area, hanging from a rail at 2.4 m -->
    <body name="curtain">
      <geom class="deco" type="box" size="4.75 0.005 1.18" pos="0 2.75 1.2" material="net"/>
      <geom class="deco" type="box" size="4.75 0.005 1.18" pos="0 -2.75 1.2" material="net"/>
      <geom class="deco" type="box" size="0.005 2.75 1.18" pos="4.75 0 1.2" material="net"/>
      <geom class="deco" type="box" size="0.005 2.75 1.18" pos="-4.75 0 1.2" material="net"/>
      <geom class="deco" type="box" size="4.8 0.02 0.02" pos="0 2.75 2.4" material="rail"/>
      <geom class="deco" type="box" size="4.8 0.02 0.02" pos="0 -2.75 2.4" material="rail"/>
      <geom class="deco" type="box" size="0.02 2.8 0.02" pos="4.75 0 2.4" material="rail"/>
      <geom class="deco" type="box" size="0.02 2.8 0.02" pos="-4.75 0 2.4" material="rail"/>
      <geom class="collider" type="box" size="4.8 0.05 1.2" pos="0 2.8 1.2"/>
      <geom class="collider" type="box" size="4.8 0.05 1.2" pos="0 -2.8 1.2"/>
      <geom class="collider" type="box" size="0.05 2.8 1.2" pos="4.8 0 1.2"/>
      <geom class="collider" type="box" size="0.05 2.8 1.2" pos="-4.8 0 1.2"/>
    </body>

    <!-- outside the net: benches with monitors, shelves, cabinets, chairs, a 3D printer -->
    <replicate count="3" offset="3.4 0 0">
      <body name="bench_" pos="-3.4 4.3 0" childclass="deco">
        <geom type="box" size="1.5 0.4 0.025" pos="0 0 0.9" material="bench_top"/>
        <geom type="box" size="0.03 0.35 0.45" pos="1.4 0 0.45" material="bench_leg"/>
        <geom type="box" size="0.03 0.35 0.45" pos="-1.4 0 0.45" material="bench_leg"/>
        <geom type="box" size="0.3 0.03 0.2" pos="-0.6 0.1 1.2" material="monitor"/>
        <geom type="box" size="0.28 0.005 0.18" pos="-0.6 0.07 1.2" material="screen"/>
        <geom type="box" size="0.2 0.15 0.12" pos="0.6 0 1.05" material="printer"/>
        <geom type="box" size="0.15 0.1 0.1" pos="1.1 0.05 1.02" material="bin_blue"/>
      </body>
    </replicate>
    <replicate count="2" offset="0 -4.4 0">
      <body name="shelf_unit_" pos="6.6 2.2 0" childclass="deco">
        <geom type="box" size="0.4 1.0 0.02" pos="0 0 0.3" material="shelf"/>
        <geom type="box" size="0.4 1.0 0.02" pos="0 0 1.0" material="shelf"/>
        <geom type="box" size="0.4 1.0 0.02" pos="0 0 1.7" material="shelf"/>
        <geom type="box" size="0.02 0.02 0.95" pos="0.38 0.98 0.95" material="shelf"/>
        <geom type="box" size="0.02 0.02 0.95" pos="-0.38 0.98 0.95" material="shelf"/>
        <geom type="box" size="0.02 0.02 0.95" pos="0.38 -0.98 0.95" material="shelf"/>
        <geom type="box" size="0.02 0.02 0.95" pos="-0.38 -0.98 0.95" material="shelf"/>
        <geom type="box" size="0.3 0.4 0.15" pos="0 -0.45 0.47" material="bin_green"/>
        <geom type="box" size="0.3 0.4 0.15" pos="0 0.45 0.47" material="carton"/>
        <geom type="box" size="0.3 0.3 0.2" pos="0 0 1.22" material="carton_dark"/>
        <geom type="box" size="0.25 0.25 0.25" pos="0 0.6 1.97" material="bin_blue"/>
      </body>
    </replicate>
    <replicate count="4" offset="0 1.6 0">
      <body name="cabinet_" pos="-6.9 -2.4 0" childclass="deco">
        <geom type="box" size="0.3 0.7 0.55" pos="0 0 0.55" material="cabinet"/>
        <geom type="box" size="0.01 0.65 0.01" pos="0.31 0 0.7" material="steel"/>
      </body>
    </replicate>
    <replicate count="3" offset="3 0 0">
      <body name="chair_" pos="-3 3.4 0" childclass="deco">
        <geom type="box" size="0.23 0.23 0.03" pos="0 0 0.48" material="chair"/>
        <geom type="box" size="0.23 0.03 0.25" pos="0 0.22 0.78" material="chair"/>
        <geom type="cylinder" size="0.03 0.22" pos="0 0 0.24" material="steel"/>
        <geom type="box" size="0.28 0.03 0.02" pos="0 0 0.03" material="black"/>
        <geom type="box" size="0.03 0.28 0.02" pos="0 0 0.03" material="black"/>
      </body>
    </replicate>
    <body name="workstation" pos="0 -4.3 0" childclass="deco">
      <geom type="box" size="2.5 0.4 0.025" pos="0 0 0.9" material="bench_top"/>
      <geom type="box" size="0.03 0.35 0.45" pos="2.4 0 0.45" material="bench_leg"/>
      <geom type="box" size="0.03 0.35 0.45" pos="-2.4 0 0.45" material="bench_leg"/>
      <geom type="box" size="0.3 0.03 0.2" pos="-1 -0.1 1.2" material="monitor"/>
      <geom type="box" size="0.3 0.03 0.2" pos="1 -0.1 1.2" material="monitor"/>
      <geom type="box" size="0.25 0.2 0.2" pos="0 0 1.13" material="orange"/>
    </body>

    <!-- inside the net: cartons, a trolley, a tripod -->
    <body name="box_stack" pos="2.6 1.6 0" euler="0 0 20" childclass="deco">
      <geom class="collider" type="box" size="0.35 0.3 0.4" pos="0 0 0.4"/>
      <geom type="box" size="0.35 0.3 0.2" pos="0 0 0.2" material="carton"/>
      <geom type="box" size="0.3 0.25 0.18" pos="0.02 0 0.58" material="carton_dark"/>
    </body>
    <body name="box_single" pos="-2.2 -1.7 0" euler="0 0 -35" childclass="deco">
      <geom class="collider" type="box" size="0.3 0.25 0.22" pos="0 0 0.22"/>
      <geom type="box" size="0.3 0.25 0.22" pos="0 0 0.22" material="carton"/>
    </body>
    <body name="trolley" pos="-0.5 1.9 0" childclass="deco">
      <geom class="collider" type="box" size="0.45 0.3 0.5" pos="0 0 0.5"/>
      <geom type="box" size="0.45 0.3 0.015" pos="0 0 0.25" material="steel"/>
      <geom type="box" size="0.45 0.3 0.015" pos="0 0 0.85" material="steel"/>
      <geom type="cylinder" size="0.015 0.45" pos="0.43 0.28 0.5" material="steel"/>
      <geom type="cylinder" size="0.015 0.45" pos="-0.43 0.28 0.5" material="steel"/>
      <geom type="cylinder" size="0.015 0.45" pos="0.43 -0.28 0.5" material="steel"/>
      <geom type="cylinder" size="0.015 0.45" pos="-0.43 -0.28 0.5" material="steel"/>
      <geom type="box" size="0.2 0.15 0.1" pos="0.1 0 0.97" material="bin_blue"/>
      <geom type="sphere" size="0.04" pos="0.4 0.25 0.04" material="black"/>
      <geom type="sphere" size="0.04" pos="-0.4 0.25 0.04" material="black"/>
      <geom type="sphere" size="0.04" pos="0.4 -0.25 0.04" material="black"/>
      <geom type="sphere" size="0.04" pos="-0.4 -0.25 0.04" material="black"/>
    </body>
    <body name="tripod" pos="1.2 -1.9 0" childclass="deco">
      <geom class="collider" type="cylinder" size="0.3 0.7" pos="0 0 0.7"/>
      <geom type="capsule" size="0.015" fromto="0 0 1.3 0.3 0 0" material="black"/>
      <geom type="capsule" size="0.015" fromto="0 0 1.3 -0.15 0.26 0" material="black"/>
      <geom type="capsule" size="0.015" fromto="0 0 1.3 -0.15 -0.26 0" material="black"/>
      <geom type="box" size="0.08 0.06 0.05" pos="0 0 1.36" material="monitor"/>
    </body>

    <!-- the target: a red fire extinguisher on the floor (moved by seed) -->
    <body name="extinguisher" pos="-4.3 2.3 0" childclass="deco">
      <geom class="collider" type="cylinder" size="0.12 0.35" pos="0 0 0.35"/>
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
  <include file="dingo.xml"/>
</mujoco>
