name: find_blue_boxes
text: >-
  Find the group of blue boxes in this pool and bring the vehicle close to them.
context: >-
  A large tiled pool with dark blue lane lines on the floor, a ladder, a lane rope at the
  surface and a few objects on the floor. The vehicle starts at the surface. The blue boxes
  stand together in one corner of the pool.
success:
  description: The vehicle's centre is within 2 m of the centre of the group of blue boxes.
  check: {type: distance, body: rov, target: group of blue boxes, threshold: 2.0}
max_steps: 25
time_limit_s: 1800
