# BlueROV2 in the paper's large pool (15 x 15 m, up to 3.8 m deep): ArduSub over MAVLink,
# one forward camera streamed by BlueOS as RTP/H.264 on UDP port 5600, full frame (no crop).
#
# REAL HARDWARE: every run needs --real (or `real: true` in the run file). Arming is a second,
# separate opt-in: `adapter.arm: true`. Read docs/mavlink.md before the first dive.
name: bluerov_pool_real
cameras:
  - name: front
    description: forward-facing camera behind the front dome, looking straight ahead
    resolution: [1920, 1080]
    source: udp://0.0.0.0:5600          # BlueOS's default stream endpoint (QGroundControl uses it too)
    settings:
      frame_timeout_s: 5                # wait this long for a frame newer than the last action
      latency_s: 0.3                    # a frame must arrive this long after the action to count
adapter:
  type: mavlink
  real_hardware: true
  connection: udpin:0.0.0.0:14550       # BlueOS sends MAVLink to the topside computer's port 14550
  heartbeat_timeout_s: 10
  mode: ALT_HOLD                        # ArduSub's depth hold: neutral z keeps the depth
  arm: false                            # true: racas arms before its first action, disarms on stop (needs --real)
  control_rate_hz: 10
  idle_neutral_hz: 2
  max_thrust: 600                       # paper: thrust 300-600 on a 0-1000 scale; nothing above 600
  actions:                              # x/r: -1000..1000; z: 0..1000 with 500 = no vertical thrust
    surge_forward:  {x: 600, duration_s: 2}
    surge_backward: {x: -600, duration_s: 2}
    yaw_left:       {r: -400, duration_s: 2}
    yaw_right:      {r: 400, duration_s: 2}
    heave_up:       {z: 700, duration_s: 2}     # +200 on z's half-size scale = 40 % vertical thrust
    heave_down:     {z: 300, duration_s: 2}
safety:
  max_action_duration_s: 4
  speed_cap: 1.0
  link_timeout_s: 3                     # no vehicle heartbeat this long: neutral, disarm, end the run
safe_action: null
