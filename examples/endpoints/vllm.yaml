# vLLM serving one vision-language model for all three roles; vLLM's guided decoding accepts
# OpenAI's json_schema response format.
#   vllm serve Qwen/Qwen2.5-VL-7B-Instruct --port 8000
#   racas run examples/endpoints/vllm.yaml
# If the server was started with --api-key, export it as VLLM_API_KEY.
profile: ../../src/racas/profiles/fake_rover
task: ../../src/racas/profiles/fake_rover/task.yaml
models:
  controller:
    provider: openai
    model: Qwen/Qwen2.5-VL-7B-Instruct
    base_url: http://localhost:8000/v1
    api_key_env: VLLM_API_KEY
    structured_output: json_schema
  monitor:
    provider: openai
    model: Qwen/Qwen2.5-VL-7B-Instruct
    base_url: http://localhost:8000/v1
    api_key_env: VLLM_API_KEY
  curator:
    provider: openai
    model: Qwen/Qwen2.5-VL-7B-Instruct
    base_url: http://localhost:8000/v1
    api_key_env: VLLM_API_KEY
output: runs
