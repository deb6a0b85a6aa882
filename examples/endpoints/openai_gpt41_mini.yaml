# The paper's default: OpenAI GPT-4.1-mini for every role (Controller and Curator as text-only
# LLM calls, the Monitor as a VLM call with the camera image).
#   export OPENAI_API_KEY=sk-...
#   racas run examples/endpoints/openai_gpt41_mini.yaml
# The key is read from the environment only; it never goes into a file or a run record.
profile: ../../src/racas/profiles/fake_rover
task: ../../src/racas/profiles/fake_rover/task.yaml
models:
  controller: openai:gpt-4.1-mini
  monitor: openai:gpt-4.1-mini
  curator: openai:gpt-4.1-mini
output: runs
