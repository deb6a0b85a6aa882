name: find_blue_boxes
text: Find the group of blue boxes in the pool and move close to them, with the boxes in the centre of the camera view.
context: >-
  The boxes are not visible from the starting position. They are somewhere near the pool's edges.
success:
  description: The blue boxes fill a large part of the centre of the camera image.
  check: null            # real hardware: no automatic check; the Controller reports completion
allow_task_complete: true
max_steps: 30
time_limit_s: 1800
