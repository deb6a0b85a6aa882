name: find_fire_extinguisher
text: >-
  Find the red fire extinguisher inside the fenced test area and drive up to it.
context: >-
  A test area of about 9.5 x 5.5 m inside a robotics lab, fenced by dark net curtains. Outside
  the net are lab benches, shelves, chairs and cabinets; inside are a few boxes, a trolley and
  a tripod. The extinguisher stands on the floor inside the net.
success:
  description: The robot is within 1 m of the fire extinguisher.
  check: {type: distance, body: base, target: fire extinguisher, threshold: 1.0, planar: true}
max_steps: 25
time_limit_s: 1800
