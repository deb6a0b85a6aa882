# The paper's large-pool run: GPT-4.1 for every role (OPENAI_API_KEY from the environment).
#   racas run src/racas/profiles/bluerov_pool_real/run.yaml --real
# Without --real (or the line below uncommented) racas refuses to start: this drives real thrusters.
profile: .
task: task.yaml
models:
  controller: openai:gpt-4.1
  monitor: openai:gpt-4.1
  curator: openai:gpt-4.1
memory:
  mode: curated
output: runs
# real: true
