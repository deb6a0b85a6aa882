name: find_green_box
text: Find the green box in the tank and move close to it, with the box in the centre of the camera view.
context: >-
  The box is not visible from the starting position. It may be on the tank floor or near a wall.
success:
  description: The green box fills a large part of the centre of the camera image.
  check: null            # real hardware: no automatic check; the Controller reports completion
allow_task_complete: true
max_steps: 25
time_limit_s: 1200
