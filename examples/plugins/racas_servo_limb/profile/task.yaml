# The paper's object localisation on the limb: find the fire extinguisher with any camera.
name: find_extinguisher
text: Find the red fire extinguisher on the cluttered lab bench with any of your cameras.
success:
  description: The fire extinguisher is visible in at least one camera image.
  check: {type: target_visible}
max_steps: 25
time_limit_s: 600
