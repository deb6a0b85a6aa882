<!-- A 20 x 30 m warehouse (x: -10..10, y: -15..15): four shelving rows (eight racks) with cartons, pallets,
     a forklift, barrels, cones, and a red fire extinguisher placed by seed (see profile.yaml). -->
<mujoco model="dingo_warehouse">
  <compiler angle="degree"/>
  <option timestep="0.005" cone="elliptic"/>
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.35 0.35 0.35" specular="0 0 0"/>
    <map znear="0.001" zfar="3"/>
  </visual>
  <asset>
    <texture name="concrete" type="2d" builtin="flat" rgb1="0.56 0.56 0.54" mark="random" random="0.08" markrgb="0.47 0.47 0.45" width="512" height="512"/>
    <material name="floor" texture="concrete" texrepeat="12 18" specular="0.1"/>
    <texture name="wall_panels" type="2d" builtin="flat" rgb1="0.78 0.8 0.82" mark="edge" markrgb="0.62 0.64 0.66" width="256" height="256"/>
    <material name="wall" texture="wall_panels" texrepeat="8 2" texuniform="false"/>
    <material name="wall_base" rgba="0.25 0.35 0.5 1"/>
    <material name="ceiling" rgba="0.55 0.56 0.58 1"/>
    <material name="lamp" rgba="1 1 0.95 1" emission="1"/>
    <material name="upright" rgba="0.12 0.3 0.65 1" specular="0.4"/>
    <material name="beam" rgba="0.95 0.45 0.05 1" specular="0.4"/>
    <texture name="plywood" type="2d" builtin="flat" rgb1="0.72 0.58 0.38" mark="random" random="0.15" markrgb="0.6 0.47 0.3" width="128" height="128"/>
    <material name="board" texture="plywood" texrepeat="4 1"/>
    <texture name="carton" type="2d" builtin="flat" rgb1="0.7 0.52 0.3" mark="edge" markrgb="0.55 0.4 0.22" width="64" height="64"/>
    <material name="carton" texture="carton" texuniform="false"/>
    <material name="carton_dark" rgba="0.55 0.4 0.24 1"/>
    <material name="carton_white" rgba="0.88 0.86 0.8 1"/>
    <material name="pallet_wood" texture="plywood" rgba="0.95 0.9 0.8 1"/>
    <material name="wrap" rgba="0.8 0.85 0.9 0.3" specular="0.8"/>
    <material name="yellow_paint" rgba="0.95 0.8 0.05 1"/>
    <material name="forklift" rgba="0.95 0.65 0.05 1" specular="0.4"/>
    <material name="black" rgba="0.08 0.08 0.08 1"/>
    <material name="steel" rgba="0.6 0.62 0.65 1" specular="0.6"/>
    <material name="barrel_blue" rgba="0.1 0.25 0.7 1" specular="0.5"/>
    <material name="cone_orange" rgba="1 0.4 0.05 1"/>
    <material name="white" rgba="0.95 0.95 0.95 1"/>
    <material name="ext_red" rgba="0.85 0.04 0.04 1" specular="0.6" shininess="0.6"/>
    <material name="door" rgba="0.45 0.5 0.55 1"/>
  </asset>

  <default>
    <default class="deco"><geom contype="0" conaffinity="0"/></default>
    <default class="rack">
      <geom type="box" material="upright" contype="0" conaffinity="0"/>
    </default>
    <!-- invisible collision proxies (group 3 is not rendered): one simple shape per object
         keeps the physics fast; the detailed geoms above are visual only -->
    <default class="collider"><geom group="3" rgba="1 0 1 0.3"/></default>
  </default>

  <worldbody>
    <light name="sun1" directional="true" pos="0 0 6" dir="0.2 0.3 -1" diffuse="0.45 0.45 0.45" specular="0 0 0" castshadow="false"/>
    <light name="sun2" directional="true" pos="0 0 6" dir="-0.3 -0.2 -1" diffuse="0.25 0.25 0.25" specular="0 0 0" castshadow="false"/>
    <geom name="floor" type="plane" size="10 15 2" material="floor"/>

    <!-- walls, ceiling, lamps, doors -->
    <body name="walls">
      <geom type="box" size="10.2 0.1 3" pos="0 15.1 3" material="wall"/>
      <geom type="box" size="10.2 0.1 3" pos="0 -15.1 3" material="wall"/>
      <geom type="box" size="0.1 15 3" pos="10.1 0 3" material="wall"/>
      <geom type="box" size="0.1 15 3" pos="-10.1 0 3" material="wall"/>
      <geom class="deco" type="box" size="10 0.02 0.4" pos="0 14.99 0.4" material="wall_base"/>
      <geom class="deco" type="box" size="10 0.02 0.4" pos="0 -14.99 0.4" material="wall_base"/>
      <geom class="deco" type="box" size="0.02 15 0.4" pos="9.99 0 0.4" material="wall_base"/>
      <geom class="deco" type="box" size="0.02 15 0.4" pos="-9.99 0 0.4" material="wall_base"/>
      <geom class="deco" type="box" size="2 0.03 2" pos="-4 -14.98 2" material="door"/>
      <geom class="deco" type="box" size="2 0.03 2" pos="4 -14.98 2" material="door"/>
      <geom class="deco" type="box" size="0.03 0.6 1.1" pos="9.98 10 1.1" material="door"/>
      <geom class="deco" type="box" size="10.2 15.2 0.1" pos="0 0 6.1" material="ceiling"/>
      <replicate count="3" offset="6.5 0 0">
        <replicate count="4" offset="0 8 0">
          <geom class="deco" type="box" size="0.15 1.5 0.04" pos="-6.5 -12 5.95" material="lamp"/>
        </replicate>
      </replicate>
    </body>

    <!-- floor markings: a yellow line along the front of every rack, and the cross aisles -->
    <replicate count="4" offset="4.33 0 0">
      <body name="floor_marking_" pos="-6.5 -1 0">
        <geom class="deco" type="box" size="0.05 3.8 0.002" pos="0.68 -4.5 0.002" material="yellow_paint"/>
        <geom class="deco" type="box" size="0.05 3.8 0.002" pos="-0.68 -4.5 0.002" material="yellow_paint"/>
        <geom class="deco" type="box" size="0.05 3.8 0.002" pos="0.68 4.5 0.002" material="yellow_paint"/>
        <geom class="deco" type="box" size="0.05 3.8 0.002" pos="-0.68 4.5 0.002" material="yellow_paint"/>
      </body>
    </replicate>
    <geom class="deco" type="box" size="9.5 0.05 0.002" pos="0 -10.5 0.002" material="yellow_paint"/>
    <geom class="deco" type="box" size="9.5 0.05 0.002" pos="0 8.5 0.002" material="yellow_paint"/>

    <!-- four shelving rows (x = -6.5, -2.17, 2.16, 6.49), each two 7 m racks (y -9..-2 and
         0..7) with a cross aisle between; 1 m deep, 3 levels, cartons on every level -->
    <replicate count="4" offset="4.33 0 0">
      <replicate count="2" offset="0 9 0">
        <body name="rack_" pos="-6.5 -5.5 0" childclass="rack">
          <geom class="collider" type="box" size="0.5 3.54 1.6" pos="0 0 1.6"/>
          <replicate count="5" offset="0 1.75 0">
            <geom type="box" size="0.04 0.04 1.6" pos="0.46 -3.5 1.6"/>
            <geom type="box" size="0.04 0.04 1.6" pos="-0.46 -3.5 1.6"/>
          </replicate>
          <!-- few, large geoms: every geom is a draw call, the main rendering cost -->
          <replicate count="3" offset="0 0 1.15">
            <geom type="box" size="0.04 3.5 0.06" pos="0.46 0 0.12" material="beam"/>
            <geom type="box" size="0.04 3.5 0.06" pos="-0.46 0 0.12" material="beam"/>
            <geom type="box" size="0.45 3.5 0.015" pos="0 0 0.19" material="board"/>
            <replicate count="2" offset="0 3.5 0">
              <geom type="box" size="0.32 0.5 0.22" pos="0 -2.6 0.43" material="carton"/>
              <geom type="box" size="0.3 0.45 0.17" pos="0.03 -1.5 0.38" material="carton_dark"/>
            </replicate>
          </replicate>
        </body>
      </replicate>
    </replicate>

    <!-- pallets with stacked, wrapped cartons in the open areas -->
    <replicate count="4" offset="3.2 0 0">
      <body name="pallet_a" pos="-6 -13 0" childclass="deco">
        <geom class="collider" type="box" size="0.6 0.5 0.53" pos="0 0 0.53"/>
        <geom type="box" size="0.6 0.5 0.07" pos="0 0 0.07" material="pallet_wood"/>
        <geom type="box" size="0.55 0.45 0.45" pos="0 0 0.6" material="carton"/>
        <geom class="deco" type="box" size="0.57 0.47 0.44" pos="0 0 0.6" material="wrap"/>
      </body>
    </replicate>
    <replicate count="3" offset="4.5 0 0">
      <body name="pallet_b" pos="-5 11.5 0" childclass="deco">
        <geom class="collider" type="box" size="0.6 0.5 0.62" pos="0 0 0.62"/>
        <geom type="box" size="0.6 0.5 0.07" pos="0 0 0.07" material="pallet_wood"/>
        <geom type="box" size="0.25 0.45 0.3" pos="-0.3 0 0.44" material="carton"/>
        <geom type="box" size="0.25 0.45 0.3" pos="0.3 0 0.44" material="carton_white"/>
        <geom type="box" size="0.25 0.2 0.25" pos="0.0 0 0.99" material="carton_dark"/>
      </body>
    </replicate>
    <body name="pallet_stack" pos="8.5 12.5 0" childclass="deco">
      <geom class="collider" type="box" size="0.6 0.5 0.3" pos="0 0 0.3"/>
      <geom type="box" size="0.6 0.5 0.07" pos="0 0 0.07" material="pallet_wood"/>
      <geom type="box" size="0.6 0.5 0.07" pos="0 0 0.22" material="pallet_wood"/>
      <geom type="box" size="0.6 0.5 0.07" pos="0 0 0.37" material="pallet_wood"/>
      <geom type="box" size="0.6 0.5 0.07" pos="0 0 0.52" material="pallet_wood"/>
    </body>

    <!-- a parked forklift -->
    <body name="forklift" pos="6 -12.2 0" euler="0 0 90" childclass="deco">
      <geom class="collider" type="box" size="1.5 0.62 1.0" pos="0.4 0 1.0"/>
      <geom type="box" size="0.9 0.55 0.45" pos="0 0 0.6" material="forklift"/>
      <geom type="box" size="0.35 0.5 0.05" pos="-0.25 0 1.7" material="black"/>
      <geom type="cylinder" size="0.03 0.55" pos="0.3 0.45 1.15" material="black"/>
      <geom type="cylinder" size="0.03 0.55" pos="0.3 -0.45 1.15" material="black"/>
      <geom type="cylinder" size="0.03 0.55" pos="-0.8 0.45 1.15" material="black"/>
      <geom type="cylinder" size="0.03 0.55" pos="-0.8 -0.45 1.15" material="black"/>
      <geom type="box" size="0.05 0.45 1.1" pos="1.0 0 1.1" material="steel"/>
      <geom type="box" size="0.5 0.08 0.03" pos="1.5 0.25 0.1" material="steel"/>
      <geom type="box" size="0.5 0.08 0.03" pos="1.5 -0.25 0.1" material="steel"/>
      <geom type="cylinder" size="0.25 0.1" pos="0.55 0.5 0.25" euler="90 0 0" material="black"/>
      <geom type="cylinder" size="0.25 0.1" pos="0.55 -0.5 0.25" euler="90 0 0" material="black"/>
      <geom type="cylinder" size="0.2 0.1" pos="-0.6 0.5 0.2" euler="90 0 0" material="black"/>
      <geom type="cylinder" size="0.2 0.1" pos="-0.6 -0.5 0.2" euler="90 0 0" material="black"/>
    </body>

    <!-- barrels and traffic cones -->
    <replicate count="3" offset="0.65 0 0">
      <body name="barrel_" pos="-9.2 5.5 0" childclass="deco">
        <geom class="collider" type="cylinder" size="0.3 0.44" pos="0 0 0.44"/>
        <geom type="cylinder" size="0.29 0.44" pos="0 0 0.44" material="barrel_blue"/>
        <geom class="deco" type="cylinder" size="0.295 0.02" pos="0 0 0.3" material="black"/>
        <geom class="deco" type="cylinder" size="0.295 0.02" pos="0 0 0.6" material="black"/>
      </body>
    </replicate>
    <body name="cone_1" pos="0 -10.5 0" childclass="deco">
      <geom class="collider" type="box" size="0.18 0.18 0.25" pos="0 0 0.25"/>
      <geom type="box" size="0.18 0.18 0.015" pos="0 0 0.015" material="cone_orange"/>
      <geom type="cylinder" size="0.1 0.17" pos="0 0 0.19" material="cone_orange"/>
      <geom class="deco" type="cylinder" size="0.103 0.03" pos="0 0 0.22" material="white"/>
      <geom type="cylinder" size="0.05 0.08" pos="0 0 0.42" material="cone_orange"/>
    </body>
    <body name="cone_2" pos="0 8.5 0" childclass="deco">
      <geom class="collider" type="box" size="0.18 0.18 0.25" pos="0 0 0.25"/>
      <geom type="box" size="0.18 0.18 0.015" pos="0 0 0.015" material="cone_orange"/>
      <geom type="cylinder" size="0.1 0.17" pos="0 0 0.19" material="cone_orange"/>
      <geom class="deco" type="cylinder" size="0.103 0.03" pos="0 0 0.22" material="white"/>
      <geom type="cylinder" size="0.05 0.08" pos="0 0 0.42" material="cone_orange"/>
    </body>

    <!-- the target: a red fire extinguisher on the floor (moved by seed) -->
    <body name="extinguisher" pos="-9.5 12 0" childclass="deco">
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
