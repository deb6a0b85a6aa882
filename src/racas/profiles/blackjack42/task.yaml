name: blackjack42
text: >-
  Play one hand of this card game and win it: finish closer to the hidden target than the
  dealer without going over it. Choose hit to take a card or stick to stop.
context: >-
  The target is a fixed whole number in [12, 100], the same for every hand.
  Your memory keeps what earlier hands taught you (the totals that busted, won or lost);
  use it to estimate the target and decide when to stick.
success:
  description: The hand is over and you won it (reward +1).
  check: {type: reward_above, threshold: 0}
max_steps: 25
time_limit_s: 600
