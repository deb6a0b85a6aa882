# Plumbing demo: a scripted Controller (rules on what the Monitor says) and oracle
# perception (answers from the fake robot's ground truth: SIMULATION ONLY).
profile: .
task: task.yaml
seed: 0
models:
  controller:
    provider: scripted
    options:
      rules:
        - match: "visual question"
          reply: "Is the red ball visible? If so, where in the image (left, centre, right) and how far away?"
        - match: "red ball visible at the middle center"
          reply: '{"reasoning": "The ball is straight ahead.", "action": {"name": "move_forward", "parameters": {"distance_m": 1.0}}}'
        - match: "red ball visible at the middle left"
          reply: '{"reasoning": "The ball is to the left.", "action": {"name": "rotate_left", "parameters": {"angle_deg": 20}}}'
        - match: "red ball visible at the middle right"
          reply: '{"reasoning": "The ball is to the right.", "action": {"name": "rotate_right", "parameters": {"angle_deg": 20}}}'
      default: '{"reasoning": "No ball in view; keep scanning.", "action": {"name": "rotate_left", "parameters": {"angle_deg": 45}}}'
  monitor: oracle
  curator: scripted
memory:
  mode: append
  budget_tokens: 800
output: runs
