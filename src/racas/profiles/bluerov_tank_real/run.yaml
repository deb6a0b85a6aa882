# The paper's small-tank run: GPT-4.1-mini for every role (OPENAI_API_KEY from the environment).
#   racas run src/racas/profiles/bluerov_tank_real/run.yaml --real
# Without --real (or the line below uncommented) racas refuses to start: this drives real thrusters.
profile: .
task: task.yaml
models:
  controller: openai:gpt-4.1-mini
  monitor: openai:gpt-4.1-mini
  curator: openai:gpt-4.1-mini
memory:
  mode: curated
output: runs
# real: true
