name: find_fire_extinguisher
text: >-
  Find the red fire extinguisher somewhere in this warehouse and drive up to it.
context: >-
  A warehouse about 20 x 30 m with long rows of blue-and-orange shelving, pallets with
  cartons, a forklift and some barrels. The extinguisher stands on the floor.
success:
  description: The robot is within 1 m of the fire extinguisher.
  check: {type: distance, body: base, target: fire extinguisher, threshold: 1.0, planar: true}
max_steps: 25
time_limit_s: 1800
