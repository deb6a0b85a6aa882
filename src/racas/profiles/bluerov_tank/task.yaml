name: find_green_box
text: >-
  Find the green box in this water tank and bring the vehicle close to it.
context: >-
  A small, rectangular test tank with pale walls and 1.2 m of water. The vehicle starts at the
  surface. A green box lies somewhere on the floor; there are also a grey brick, an orange ring
  and a yellow float on a line.
success:
  description: The vehicle's centre is within 0.5 m of the green box's centre.
  check: {type: distance, body: rov, target: green box, threshold: 0.5}
max_steps: 25
time_limit_s: 1800
