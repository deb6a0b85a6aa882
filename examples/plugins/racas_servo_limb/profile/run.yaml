# Plumbing demo of the plugin: a scripted Controller sweeping the axes (moves past a limit are
# refused by the adapter, and the refusal reaches the record), oracle perception from the fake
# scene (SIMULATION ONLY). For a real model: --controller openai:gpt-4.1-mini --monitor openai:gpt-4.1-mini
#   racas run examples/plugins/racas_servo_limb/profile/run.yaml
profile: .
task: task.yaml
seed: 0
models:
  controller:
    provider: scripted
    options:
      rules:
        - match: "visual question"
          reply: "Is a red fire extinguisher visible? If so, where in the image?"
      replies:
        - '{"reasoning": "Sweep right.", "action": {"name": "move_right", "parameters": {}}}'
        - '{"reasoning": "Further right.", "action": {"name": "move_right", "parameters": {}}}'
        - '{"reasoning": "Turn.", "action": {"name": "rotate_clockwise", "parameters": {}}}'
        - '{"reasoning": "Look higher.", "action": {"name": "move_up", "parameters": {}}}'
        - '{"reasoning": "Sweep back left.", "action": {"name": "move_left", "parameters": {}}}'
        - '{"reasoning": "Further left.", "action": {"name": "move_left", "parameters": {}}}'
        - '{"reasoning": "Turn the other way.", "action": {"name": "rotate_counterclockwise", "parameters": {}}}'
        - '{"reasoning": "Turn the other way.", "action": {"name": "rotate_counterclockwise", "parameters": {}}}'
        - '{"reasoning": "Look lower.", "action": {"name": "move_down", "parameters": {}}}'
        - '{"reasoning": "Lower.", "action": {"name": "move_down", "parameters": {}}}'
        - '{"reasoning": "Start over.", "action": {"name": "reset", "parameters": {}}}'
  monitor: oracle
  curator: scripted
memory:
  mode: append
  budget_tokens: 800
output: runs
