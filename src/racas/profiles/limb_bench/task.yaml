name: find_fire_extinguisher
text: >-
  Find the red fire extinguisher somewhere around this lab bench: move the limb until one of
  the cameras sees it clearly.
context: >-
  A cluttered lab bench with a monitor, an oscilloscope, a toolbox, books and other equipment,
  shelves and a cabinet beside it. The extinguisher is not on the bench in front of the limb.
success:
  description: The fire extinguisher is clearly visible in at least one camera.
  check: {type: visible, target: fire extinguisher, min_pixel_share: 0.01}
max_steps: 25
time_limit_s: 1800
