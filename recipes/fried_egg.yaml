name: Fried egg
description: Heat the pan, have the egg put in, fry until the white has set, stove off.
encoder: openclip:cookbot-sim        # the small sim-trained model; a CLIP model on a real robot
recognizers:
  egg_white_set: ../weights/egg_white_set.yaml
needs: [pan, egg]                     # the sim sets out a pan with an egg in it
params:
  heat: {type: string, default: medium, description: the burner's power while frying}
  most: {type: duration, default: 15min, description: the longest the egg may take}
steps:
  - stove: {burner: front_right, power: $heat}
  - wait: 1min                        # the pan heats
  - confirm: {message: "Crack the egg into the pan", timeout: 5min}
  - wait_until: {recognizer: egg_white_set, timeout: $most}
  - stove: {burner: front_right, power: off}
  - wait: 30s                         # off the heat, the egg rests on the hot pan before it is served
