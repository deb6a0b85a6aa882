# The built-in fake robot: a wheeled rover on a plane looking for a red ball.
# No simulator needed: images are drawn with Pillow. Used by the tests and `racas demo`.
name: fake_rover
description_file: robot.md      # natural-language description (the paper's D)
actions_file: actions.json      # action definitions (the paper's A)
cameras:
  - name: front
    description: forward-facing camera at the front of the rover
    resolution: [320, 240]
adapter:
  type: fake
  arena_m: 8.0
  field_of_view_deg: 70
  camera_yaw_deg: {front: 0}
safe_action: stop               # taken when the Controller's reply is invalid twice
