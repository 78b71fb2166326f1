cookbot_recognizer: 1
name: water_boiling
encoder: openclip:cookbot-sim/sha256-7a93e356834a56b7
roi: null
prompts:
- text: a boiled water
  polarity: 1
  weight: 1.2419884248193413e-10
- text: the boiled water
  polarity: 1
  weight: 0.0
- text: this boiled water
  polarity: 1
  weight: 6.086046779722878e-11
- text: boiled water
  polarity: 1
  weight: 1.5460141796789041e-09
- text: a boiling water
  polarity: 1
  weight: 6.422425641565949e-09
- text: the boiling water
  polarity: 1
  weight: 8.372844986938353e-10
- text: this boiling water
  polarity: 1
  weight: 5.672083592956253e-10
- text: that boiling water
  polarity: 1
  weight: 2.265787864976408e-09
- text: a boiled water in the pot
  polarity: 1
  weight: 3.1632289358429054e-10
- text: the boiled water in the pot
  polarity: 1
  weight: 1.0708358306229382e-09
- text: this boiled water in the pot
  polarity: 1
  weight: 1.3834483922254867e-09
- text: that boiled water in the pot
  polarity: 1
  weight: 2.0446703167342036e-09
- text: boiled water in the pot
  polarity: 1
  weight: 0.0
- text: the boiling water in the pot
  polarity: 1
  weight: 8.502116687630934e-12
- text: this boiling water in the pot
  polarity: 1
  weight: 5.852733071180502e-09
- text: that boiling water in the pot
  polarity: 1
  weight: 4.981486762746069e-10
- text: boiling water in the pot
  polarity: 1
  weight: 3.539956756251659e-09
- text: the water that is boiled in the pot
  polarity: 1
  weight: 0.0
- text: this water that is boiled in the pot
  polarity: 1
  weight: 1.3388591528953515e-10
- text: that water that is boiled in the pot
  polarity: 1
  weight: 4.69201107796462e-11
- text: water that is boiled in the pot
  polarity: 1
  weight: 0.9999999623724933
- text: a water that is boiling in the pot
  polarity: 1
  weight: 6.77075040660312e-10
- text: this water that is boiling in the pot
  polarity: 1
  weight: 1.3183889031628732e-10
- text: that water that is boiling in the pot
  polarity: 1
  weight: 2.819656906966506e-10
- text: water that is boiling in the pot
  polarity: 1
  weight: 1.6066410898900344e-09
- text: an unboiled water
  polarity: -1
  weight: 3.888814360740352e-10
- text: the unboiled water
  polarity: -1
  weight: 0.0
- text: this unboiled water
  polarity: -1
  weight: 1.391225597144774e-10
- text: unboiled water
  polarity: -1
  weight: 0.0
- text: a not boiling water
  polarity: -1
  weight: 2.8876633105302625e-11
- text: the not boiling water
  polarity: -1
  weight: 0.0
- text: this not boiling water
  polarity: -1
  weight: 2.0089817229101985e-10
- text: that not boiling water
  polarity: -1
  weight: 4.915628952542065e-09
- text: an unboiled water in the pot
  polarity: -1
  weight: 4.9001776728027387e-11
- text: the unboiled water in the pot
  polarity: -1
  weight: 5.1140466145667134e-11
- text: this unboiled water in the pot
  polarity: -1
  weight: 3.544988026620156e-10
- text: that unboiled water in the pot
  polarity: -1
  weight: 1.2046525379662168e-12
- text: unboiled water in the pot
  polarity: -1
  weight: 5.538078127215909e-10
- text: the not boiling water in the pot
  polarity: -1
  weight: 2.4615996549693865e-11
- text: this not boiling water in the pot
  polarity: -1
  weight: 0.0
- text: that not boiling water in the pot
  polarity: -1
  weight: 6.99801227467257e-11
- text: not boiling water in the pot
  polarity: -1
  weight: 5.340112249164003e-10
- text: the water that is unboiled in the pot
  polarity: -1
  weight: 3.011295101157566e-11
- text: this water that is unboiled in the pot
  polarity: -1
  weight: 0.0
- text: that water that is unboiled in the pot
  polarity: -1
  weight: 1.9680557742839474e-10
- text: water that is unboiled in the pot
  polarity: -1
  weight: 1.8717257058929408e-10
- text: a water that is not boiling in the pot
  polarity: -1
  weight: 1.309277293347424e-10
- text: this water that is not boiling in the pot
  polarity: -1
  weight: 1.7092021636316254e-10
- text: that water that is not boiling in the pot
  polarity: -1
  weight: 1.8317451026122747e-10
- text: water that is not boiling in the pot
  polarity: -1
  weight: 0.0
window_seconds: 3.0
fps: 10.0
a_min: 0.44769223233211936
a_max: 0.7579468126451038
threshold: 0.8
fit:
  alpha: 0.006372411227924168
  beta: 4375.068546323139
  alpha_per_second: 0.06372411227924167
  beta_seconds: 437.406854632314
  sigma: 0.024958366277381117
  E: 1117.049714619897
calibration:
  method: ga
  source: /tmp/water_boiling_0
  date: '2026-12-14T05:48:35+00:00'
  frames: 5772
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
  seconds: 14.804111809999995
