# The paper's larger setting (used for the real Dingo and the BlueROV2 pool): GPT-4.1 for every
# role. Structured output uses OpenAI's strict json_schema mode (found by `auto`).
#   export OPENAI_API_KEY=sk-...
#   racas run examples/endpoints/openai_gpt41.yaml
profile: ../../src/racas/profiles/fake_rover
task: ../../src/racas/profiles/fake_rover/task.yaml
models:
  controller:
    provider: openai
    model: gpt-4.1
    temperature: 0.2
    structured_output: json_schema
  monitor:
    provider: openai
    model: gpt-4.1
    image: {max_side: 768, detail: high}
  curator:
    provider: openai
    model: gpt-4.1
output: runs
