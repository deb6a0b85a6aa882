# Ollama on this machine (its OpenAI-compatible API): a text model for the Controller and the
# Curator, a vision model for the Monitor. No key is needed for a local server.
#   ollama pull qwen2.5:7b && ollama pull qwen2.5vl:7b && ollama serve
#   racas doctor examples/endpoints/ollama.yaml     # checks that the server answers
#   racas run examples/endpoints/ollama.yaml
profile: ../../src/racas/profiles/fake_rover
task: ../../src/racas/profiles/fake_rover/task.yaml
models:
  controller:
    provider: openai                       # any OpenAI-compatible server
    model: qwen2.5:7b
    base_url: http://localhost:11434/v1
    structured_output: auto                # probes json_schema, json_object, tools, prompt
    timeout_s: 180                         # the first call loads the model
  monitor:
    provider: openai
    model: qwen2.5vl:7b
    base_url: http://localhost:11434/v1
    timeout_s: 180
  curator:
    provider: openai
    model: qwen2.5:7b
    base_url: http://localhost:11434/v1
    timeout_s: 180
output: runs
