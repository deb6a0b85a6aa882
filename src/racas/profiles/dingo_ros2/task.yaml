# The paper's real-world target approach: reach the fire extinguisher inside the curtained area.
# No automatic check on the real robot (odometry cannot see the extinguisher): the Controller
# declares completion and the operator confirms it from the record.
name: approach_extinguisher
text: Find the red fire extinguisher in the area and drive up to it, stopping within about 1 m of it without touching it.
context: The area is about 9.5 m by 5.5 m, bounded by net-like curtains. The robot starts somewhere inside, facing an unknown direction.
success:
  description: The robot is within 1 m of the fire extinguisher and the extinguisher fills a large part of the forward camera image.
  check: null
allow_task_complete: true
max_steps: 40
time_limit_s: 1200
