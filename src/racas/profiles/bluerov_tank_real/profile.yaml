# BlueROV2 in the paper's small tank (2.00 x 1.10 x 1.50 m, filled to 80 %): ArduSub over
# MAVLink, one forward camera streamed by BlueOS as RTP/H.264 on UDP port 5600.
# As in the paper, the Monitor sees only a 512x512 crop from the top of the 1920x1080 frame,
# so the tank floor stays out of view from the surface.
#
# REAL HARDWARE: every run needs --real (or `real: true` in the run file). Arming is a second,
# separate opt-in: `adapter.arm: true`. Read docs/mavlink.md before the first dive.
name: bluerov_tank_real
cameras:
  - name: front
    description: forward-facing camera behind the front dome, looking straight ahead
    resolution: [1920, 1080]
    source: udp://0.0.0.0:5600          # BlueOS's default stream endpoint (QGroundControl uses it too)
    crop: {x: 704, y: 0, width: 512, height: 512}   # centred, from the top of the frame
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
  control_rate_hz: 10                   # MANUAL_CONTROL rate during an action (reference code: 10 Hz)
  idle_neutral_hz: 2                    # neutral between actions keeps ArduSub's pilot-input failsafe quiet
  max_thrust: 600                       # paper: thrust 300-600 on a 0-1000 scale; nothing above 600
  actions:                              # x/r: -1000..1000; z: 0..1000 with 500 = no vertical thrust
    surge_forward:  {x: 300, duration_s: 2}
    surge_backward: {x: -300, duration_s: 2}
    yaw_left:       {r: -300, duration_s: 2}
    yaw_right:      {r: 300, duration_s: 2}
    heave_up:       {z: 650, duration_s: 2}     # +150 on z's half-size scale = 30 % vertical thrust
    heave_down:     {z: 350, duration_s: 2}
safety:
  max_action_duration_s: 4              # no single thrust command lasts longer
  speed_cap: 1.0                        # lower it (e.g. 0.5) for a first, gentle session
  link_timeout_s: 3                     # no vehicle heartbeat this long: neutral, disarm, end the run
safe_action: null                       # an invalid reply twice: neutral only, no thrust
