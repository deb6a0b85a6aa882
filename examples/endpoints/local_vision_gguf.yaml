# Fully offline with your own GGUF files: a text model for the Controller and the Curator and a
# vision GGUF with its multimodal projector (mmproj) for the Monitor, all in-process through
# llama-cpp-python. Paths are relative to the directory you run racas from ("~" works).
# Example files: a Qwen2.5 instruct GGUF; moondream2's text GGUF and its mmproj GGUF.
#   pip install 'racas[local]'
#   racas run examples/endpoints/local_vision_gguf.yaml
profile: ../../src/racas/profiles/fake_rover
task: ../../src/racas/profiles/fake_rover/task.yaml
models:
  controller:
    provider: local
    model: ~/models/qwen2.5-1.5b-instruct-q4_k_m.gguf
    max_tokens: 128
    options: {n_ctx: 8192, seed: 0}
  monitor:
    provider: local
    model: ~/models/moondream2-text-model-f16.gguf
    max_tokens: 96
    options:
      n_ctx: 2048
      clip_model_path: ~/models/moondream2-mmproj-f16.gguf
      chat_format: moondream                # the llama-cpp-python multimodal handler to use
  curator:
    provider: local
    model: ~/models/qwen2.5-1.5b-instruct-q4_k_m.gguf
    max_tokens: 256
    options: {n_ctx: 8192, seed: 0}
output: runs
