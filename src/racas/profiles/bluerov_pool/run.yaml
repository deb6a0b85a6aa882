# Offline plumbing run: a scripted Controller (rules on what the Monitor reports) and oracle
# perception (answers from MuJoCo's segmentation ground truth: SIMULATION ONLY).
profile: .
task: task.yaml
seed: 0
models:
  controller:
    provider: scripted
    options:
      rules:
        - match: "visual question"
          reply: "Is a group of blue boxes visible? If so, where in the image (left, centre, right; top, bottom) and how far away? Answer 'not visible' rather than guess."
        - match: 'group of blue boxes visible at the \w+ center'
          reply: '{"reasoning": "The boxes are ahead.", "action": {"name": "surge_forward", "parameters": {}}}'
        - match: 'group of blue boxes visible at the \w+ left'
          reply: '{"reasoning": "The boxes are to the left.", "action": {"name": "yaw_left", "parameters": {}}}'
        - match: 'group of blue boxes visible at the \w+ right'
          reply: '{"reasoning": "The boxes are to the right.", "action": {"name": "yaw_right", "parameters": {}}}'
      replies:
        - '{"reasoning": "Go deeper to see the floor.", "action": {"name": "heave_down", "parameters": {}}}'
        - '{"reasoning": "Look around.", "action": {"name": "yaw_left", "parameters": {}}}'
        - '{"reasoning": "Look around.", "action": {"name": "yaw_left", "parameters": {}}}'
  monitor: oracle
memory:
  mode: append
  budget_tokens: 800
output: runs
