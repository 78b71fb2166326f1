# Blanched broccoli with butter: the paper's cooking experiment.
#
# Boil water, blanch the broccoli for three minutes, melt butter in the pan,
# then stir-fry the broccoli in it. The two wait_until steps fire when the
# recognizers below say the water boils and the butter has melted.
name: Blanched broccoli with butter
# The encoder the recognizers were calibrated with; a recognizer made with
# another encoder is refused. openclip:cookbot-sim is the small model cookbot
# trained on simulator images (weights/README.md): it runs offline, in the sim
# only. With a real robot, set a CLIP model here (e.g.
# openclip:ViT-B-32/laion2b_s34b_b79k), calibrate your own recognizers with it
# (docs/recognition.md) and point the paths below at them.
encoder: openclip:cookbot-sim
recognizers:
  water_boiling: ../weights/water_boiling.yaml
  butter_melted: ../weights/butter_melted.yaml
steps:
  - stove: {burner: front_left, power: high}
  - wait_until: {recognizer: water_boiling, timeout: 20min, on_timeout: abort}
  - robot: {do: pick, object: broccoli_sieve}
  - robot: {do: place, object: broccoli_sieve, into: pot}
  - wait: 3min
  - robot: {do: pick, object: broccoli_sieve}
  - stove: {burner: front_left, power: off}
  - stove: {burner: front_right, power: medium}
  - wait_until: {recognizer: butter_melted, timeout: 10min}
  - robot: {do: pour, object: broccoli_sieve, into: pan}
  - robot: {do: pick, object: spatula, arm: left}
  - robot: {do: stir, target: pan, times: 8, arm: left}
  - stove: {burner: all, power: off}
