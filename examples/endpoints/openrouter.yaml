# OpenRouter: one key, many vendors' models, an OpenAI-compatible API.
#   export OPENROUTER_API_KEY=sk-or-...
#   racas run examples/endpoints/openrouter.yaml
profile: ../../src/racas/profiles/fake_rover
task: ../../src/racas/profiles/fake_rover/task.yaml
models:
  controller:
    provider: openai
    model: openai/gpt-4.1-mini
    base_url: https://openrouter.ai/api/v1
    api_key_env: OPENROUTER_API_KEY
  monitor:
    provider: openai
    model: google/gemini-2.5-flash
    base_url: https://openrouter.ai/api/v1
    api_key_env: OPENROUTER_API_KEY
  curator:
    provider: openai
    model: openai/gpt-4.1-mini
    base_url: https://openrouter.ai/api/v1
    api_key_env: OPENROUTER_API_KEY
output: runs
