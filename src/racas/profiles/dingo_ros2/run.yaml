# The paper's real-world Dingo run: GPT-4.1 for every role (the paper used the larger model here).
# Drives REAL hardware: racas refuses unless you opt in:
#   racas run src/racas/profiles/dingo_ros2/run.yaml --real            (add --approve for a first run)
# Needs OPENAI_API_KEY in the environment. Try the messages first without moving: --dry-run
profile: .
task: task.yaml
seed: 0
models:
  controller: openai:gpt-4.1
  monitor: openai:gpt-4.1
  curator: openai:gpt-4.1
memory:
  mode: curated
  budget_tokens: 1500
step_timeout_s: 120
output: runs
