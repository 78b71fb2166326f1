cookbot_recognizer: 1
name: water_boiling
encoder: openclip:cookbot-sim/sha256-7a93e356834a56b7
roi: null
look_at: pot
prompts:
- text: a boiled water
  polarity: 1
  weight: 0.0
- text: the boiled water
  polarity: 1
  weight: 0.013721040809295792
- text: this boiled water
  polarity: 1
  weight: 0.0016665352195369134
- text: boiled water
  polarity: 1
  weight: 0.060671955935897005
- text: a boiling water
  polarity: 1
  weight: 0.0
- text: the boiling water
  polarity: 1
  weight: 0.015286943557677965
- text: this boiling water
  polarity: 1
  weight: 0.0013647409282617057
- text: that boiling water
  polarity: 1
  weight: 1.408005213626486e-05
- text: a boiled water in the pot
  polarity: 1
  weight: 0.048495140332158786
- text: the boiled water in the pot
  polarity: 1
  weight: 0.042085219395097906
- text: this boiled water in the pot
  polarity: 1
  weight: 0.06982000176633642
- text: that boiled water in the pot
  polarity: 1
  weight: 0.0
- text: boiled water in the pot
  polarity: 1
  weight: 0.069821312042172
- text: the boiling water in the pot
  polarity: 1
  weight: 0.002069019405783974
- text: this boiling water in the pot
  polarity: 1
  weight: 0.007607124628484478
- text: that boiling water in the pot
  polarity: 1
  weight: 0.0
- text: boiling water in the pot
  polarity: 1
  weight: 0.06734418538638394
- text: the water that is boiled in the pot
  polarity: 1
  weight: 0.0006918175176509852
- text: this water that is boiled in the pot
  polarity: 1
  weight: 0.05455650530284358
- text: that water that is boiled in the pot
  polarity: 1
  weight: 0.0
- text: water that is boiled in the pot
  polarity: 1
  weight: 0.06735228668689919
- text: a water that is boiling in the pot
  polarity: 1
  weight: 0.0017676084508287295
- text: this water that is boiling in the pot
  polarity: 1
  weight: 0.0007750001664494646
- text: that water that is boiling in the pot
  polarity: 1
  weight: 0.0
- text: water that is boiling in the pot
  polarity: 1
  weight: 0.03949945358201473
- text: an unboiled water
  polarity: -1
  weight: 0.0
- text: the unboiled water
  polarity: -1
  weight: 0.07000908165440912
- text: this unboiled water
  polarity: -1
  weight: 0.023133134176901358
- text: unboiled water
  polarity: -1
  weight: 0.0
- text: a not boiling water
  polarity: -1
  weight: 0.06991668432636743
- text: the not boiling water
  polarity: -1
  weight: 0.07000908165440912
- text: this not boiling water
  polarity: -1
  weight: 0.030386287703813058
- text: that not boiling water
  polarity: -1
  weight: 0.07000908165440912
- text: an unboiled water in the pot
  polarity: -1
  weight: 0.0
- text: the unboiled water in the pot
  polarity: -1
  weight: 0.0
- text: this unboiled water in the pot
  polarity: -1
  weight: 0.026344325757703756
- text: that unboiled water in the pot
  polarity: -1
  weight: 0.0
- text: unboiled water in the pot
  polarity: -1
  weight: 0.0
- text: the not boiling water in the pot
  polarity: -1
  weight: 0.0
- text: this not boiling water in the pot
  polarity: -1
  weight: 0.01625599869368706
- text: that not boiling water in the pot
  polarity: -1
  weight: 0.000255269758610369
- text: not boiling water in the pot
  polarity: -1
  weight: 3.557294754215403e-06
- text: the water that is unboiled in the pot
  polarity: -1
  weight: 0.012048159397968007
- text: this water that is unboiled in the pot
  polarity: -1
  weight: 0.0
- text: that water that is unboiled in the pot
  polarity: -1
  weight: 0.0
- text: water that is unboiled in the pot
  polarity: -1
  weight: 0.0
- text: a water that is not boiling in the pot
  polarity: -1
  weight: 0.0
- text: this water that is not boiling in the pot
  polarity: -1
  weight: 0.015564920029276962
- text: that water that is not boiling in the pot
  polarity: -1
  weight: 0.03145444673178054
- text: water that is not boiling in the pot
  polarity: -1
  weight: 0.0
window_seconds: 3.0
fps: 10.0
a_min: -0.2209263294444505
a_max: 0.3051664955247532
baseline:
  seconds: 10.0
  level: -0.21996996958532306
  follow: 0.0
threshold: 0.7
fit:
  alpha: 0.005893594733920981
  beta: 4511.134704534244
  alpha_per_second: 0.0589359473392098
  beta_seconds: 451.01347045342436
  sigma: 0.03511012437852682
  E: 757.2402607297955
calibration:
  method: ga
  source: /tmp/water_boiling_0
  date: '2026-12-15T04:09:12+00:00'
  frames: 5772
  recordings:
  - source: /tmp/water_boiling_0
    frames: 5772
    E: 757.2402607297955
  - source: /tmp/water_boiling_1
    frames: 5635
    E: 762.4360166293342
  - source: /tmp/water_boiling_2
    frames: 9052
    E: 954.0979275415712
  - source: /tmp/water_boiling_3
    frames: 9972
    E: 758.1036862855407
  - source: /tmp/water_boiling_4
    frames: 6955
    E: 894.8132745000213
  seed: 0
  settings:
    population: 300.0
    generations: 300.0
    crossover_probability: 0.5
    blend_alpha: 0.5
    mutation_probability: 0.2
    mutation_sigma: 0.1
    gene_mutation_probability: 0.2
    tournament_size: 5.0
  seconds: 127.35089488800077
