cookbot_recognizer: 1
name: water_boiling
encoder: openclip:cookbot-sim/sha256-7a93e356834a56b7
roi: null
look_at: pot
prompts:
- text: a boiled water
  polarity: 1
  weight: 3.620011126280151e-09
- text: the boiled water
  polarity: 1
  weight: 1.220822159929975e-09
- text: this boiled water
  polarity: 1
  weight: 1.3906532585327273e-08
- text: boiled water
  polarity: 1
  weight: 5.120734533711473e-10
- text: a boiling water
  polarity: 1
  weight: 5.551549108218797e-10
- text: the boiling water
  polarity: 1
  weight: 1.1303967247879054e-09
- text: this boiling water
  polarity: 1
  weight: 2.853566339117473e-10
- text: that boiling water
  polarity: 1
  weight: 2.229855343428738e-11
- text: a boiled water in the pot
  polarity: 1
  weight: 6.278911859580302e-10
- text: the boiled water in the pot
  polarity: 1
  weight: 2.2495785642953303e-09
- text: this boiled water in the pot
  polarity: 1
  weight: 5.014183614003049e-10
- text: that boiled water in the pot
  polarity: 1
  weight: 2.4090308045424166e-09
- text: boiled water in the pot
  polarity: 1
  weight: 0.0
- text: the boiling water in the pot
  polarity: 1
  weight: 5.875957480570623e-09
- text: this boiling water in the pot
  polarity: 1
  weight: 1.1690355762464677e-09
- text: that boiling water in the pot
  polarity: 1
  weight: 1.1678440760712268e-09
- text: boiling water in the pot
  polarity: 1
  weight: 1.1652570093569335e-10
- text: the water that is boiled in the pot
  polarity: 1
  weight: 2.234726267921295e-11
- text: this water that is boiled in the pot
  polarity: 1
  weight: 6.355833848052903e-10
- text: that water that is boiled in the pot
  polarity: 1
  weight: 7.330245228293906e-10
- text: water that is boiled in the pot
  polarity: 1
  weight: 0.999999948411118
- text: a water that is boiling in the pot
  polarity: 1
  weight: 0.0
- text: this water that is boiling in the pot
  polarity: 1
  weight: 4.946749928052507e-10
- text: that water that is boiling in the pot
  polarity: 1
  weight: 1.1389927345214273e-09
- text: water that is boiling in the pot
  polarity: 1
  weight: 6.123051184592798e-10
- text: an unboiled water
  polarity: -1
  weight: 3.860890606888266e-10
- text: the unboiled water
  polarity: -1
  weight: 0.0
- text: this unboiled water
  polarity: -1
  weight: 5.512419977683862e-10
- text: unboiled water
  polarity: -1
  weight: 4.681810852140771e-10
- text: a not boiling water
  polarity: -1
  weight: 2.9229746608983015e-11
- text: the not boiling water
  polarity: -1
  weight: 6.120043465416105e-15
- text: this not boiling water
  polarity: -1
  weight: 2.0175062987621952e-10
- text: that not boiling water
  polarity: -1
  weight: 0.0
- text: an unboiled water in the pot
  polarity: -1
  weight: 2.9218517118435918e-09
- text: the unboiled water in the pot
  polarity: -1
  weight: 1.5406125498031506e-10
- text: this unboiled water in the pot
  polarity: -1
  weight: 9.614173264253527e-11
- text: that unboiled water in the pot
  polarity: -1
  weight: 3.2992241905136933e-10
- text: unboiled water in the pot
  polarity: -1
  weight: 2.694549194104643e-10
- text: the not boiling water in the pot
  polarity: -1
  weight: 2.8788763996468943e-12
- text: this not boiling water in the pot
  polarity: -1
  weight: 1.0616803159306829e-09
- text: that not boiling water in the pot
  polarity: -1
  weight: 9.597406805928444e-11
- text: not boiling water in the pot
  polarity: -1
  weight: 2.768551992885734e-10
- text: the water that is unboiled in the pot
  polarity: -1
  weight: 4.669714490489977e-10
- text: this water that is unboiled in the pot
  polarity: -1
  weight: 6.810017170617316e-10
- text: that water that is unboiled in the pot
  polarity: -1
  weight: 2.1134779392127883e-10
- text: water that is unboiled in the pot
  polarity: -1
  weight: 2.9527183513791984e-09
- text: a water that is not boiling in the pot
  polarity: -1
  weight: 1.4244937678544082e-09
- text: this water that is not boiling in the pot
  polarity: -1
  weight: 1.7394868765275435e-13
- text: that water that is not boiling in the pot
  polarity: -1
  weight: 0.0
- text: water that is not boiling in the pot
  polarity: -1
  weight: 0.0
window_seconds: 3.0
fps: 10.0
a_min: 0.44769222626787736
a_max: 0.7579468077018942
threshold: 0.8
fit:
  alpha: 0.006372411203305748
  beta: 4375.068548472275
  alpha_per_second: 0.06372411203305747
  beta_seconds: 437.4068548472276
  sigma: 0.024958366451433713
  E: 1117.0497030631511
calibration:
  method: ga
  source: /tmp/water_boiling_0
  date: '2026-12-14T16:41:05+00:00'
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
  seconds: 5.698490905000199
