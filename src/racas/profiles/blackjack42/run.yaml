# Plumbing demo of the Memory Curator test: a scripted Controller that hits below 36 and
# sticks otherwise, oracle perception (answers from the game's own state: SIMULATION ONLY),
# and a memory file that persists across hands. For the real test, replace the controller
# (and curator) with a model, e.g. `controller: openai:gpt-4.1-mini`, and run many hands:
#   racas run src/racas/profiles/blackjack42/run.yaml --seed N   (once per hand)
profile: .
task: task.yaml
seed: 0
models:
  controller:
    provider: scripted
    options:
      rules:
        - match: "visual question"
          reply: "Which cards do I hold, and which card does the dealer show? Read every card's rank."
        - match: "\\(sum ([0-9]|[12][0-9]|3[0-5])\\b"   # the total with aces as 1
          reply: '{"reasoning": "My total is below 36: take a card.", "action": {"name": "hit", "parameters": {}}}'
      default: '{"reasoning": "My total is 36 or more: stop here.", "action": {"name": "stick", "parameters": {}}}'
  monitor: oracle
  curator:
    provider: scripted
    options:
      default: "Scripted curator (plumbing demo): a real model would record here what each hand's outcome says about the hidden target."
memory:
  mode: curated
  persist: memory.md
output: runs
