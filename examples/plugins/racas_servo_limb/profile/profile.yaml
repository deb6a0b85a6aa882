# The paper's Alhakami et al. limb as a racas plugin profile. Needs the plugin:
#   pip install -e examples/plugins/racas_servo_limb      (registers adapter type servo_limb)
# The bus here is the plugin's FakeServoBus, which also draws the camera images; a lab with
# the real boards sets `bus: my_sdk.boards:ServoBus` and reads its cameras in the adapter.
name: servo_limb
description_file: robot.md
actions_file: actions.json
cameras:                          # 4 of the limb's 6 onboard cameras (the paper disabled the side pair)
  - name: forward
    description: at the tip, looking along the arm
    resolution: [100, 100]
    source: forward                 # the fake scene's camera id
    resize: [768, 768]              # the paper upscales to 768x768 (Swin2SR); lanczos needs no extra install
    upscale: lanczos
  - name: down
    description: at the tip, looking 50 degrees below the arm
    resolution: [100, 100]
    source: down
    resize: [768, 768]
    upscale: lanczos
  - name: up
    description: at the tip, looking 50 degrees above the arm
    resolution: [100, 100]
    source: up
    resize: [768, 768]
    upscale: lanczos
  - name: rear
    description: on the base, looking backwards
    resolution: [100, 100]
    source: rear
    resize: [768, 768]
    upscale: lanczos
adapter:
  type: servo_limb
  bus: fake
  axes:                           # servo board id and channel per axis, pulse widths at -1 and +1
    horizontal: {board: 1, channel: 0, min_position: 500, max_position: 2500}
    vertical:   {board: 1, channel: 1, min_position: 700, max_position: 2300}
    rotation:   {board: 2, channel: 0, min_position: 500, max_position: 2500}
    finger:     {board: 2, channel: 1, min_position: 1000, max_position: 2000}
  step_fraction: 0.5              # each action moves one servo by half its range
  move_time_s: 0.5
safe_action: null
safety:
  max_action_duration_s: 2.0
  speed_cap: 1.0
  link_timeout_s: 2.0
