# Blackjack-42: the paper's Memory Curator test (appendix "Memory Curator Test").
# A Gymnasium card game whose hidden target is 42, not 21; the agent is told only that the
# target lies in [12, 100] and must infer it from the outcomes kept in memory across hands.
# The generic gymnasium adapter runs it: no game-specific Python outside racas.sim.blackjack42.
name: blackjack42
cameras:
  - name: table
    description: the card table from above; the dealer's cards at the top, yours below
    resolution: [600, 500]
adapter:
  type: gymnasium
  env_id: "racas.sim.blackjack42:racas/Blackjack42-v0"   # 'module:id' imports the registering module
  action_map: {hit: 1, stick: 0}
  camera: table
  success: {type: reward_above, threshold: 0}             # a won hand
  describe: "racas.sim.blackjack42:describe"              # ground truth for oracle perception
  proprioception: "Actions taken this hand: {step}. Last reward {last_reward:+g}; reward this hand {total_reward:+g}."
safe_action: null   # a game has nothing to stop; an invalid reply twice ends the step without acting
