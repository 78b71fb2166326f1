cookbot_recognizer: 1
name: egg_white_set
encoder: openclip:cookbot-sim/sha256-7a93e356834a56b7
roi: null
look_at: pan
prompts:
- text: a fried egg
  polarity: 1
  weight: 0.5622485574386056
- text: the fried egg
  polarity: 1
  weight: 4.297589368382477e-08
- text: this fried egg
  polarity: 1
  weight: 1.7776329472590975e-06
- text: fried egg
  polarity: 1
  weight: 2.37675152880584e-07
- text: a cooked egg
  polarity: 1
  weight: 1.1732639998721354e-06
- text: the cooked egg
  polarity: 1
  weight: 2.3233954949082786e-07
- text: this cooked egg
  polarity: 1
  weight: 3.028011290149144e-07
- text: that cooked egg
  polarity: 1
  weight: 2.445250493784649e-08
- text: a fried egg in the pan
  polarity: 1
  weight: 0.0
- text: the fried egg in the pan
  polarity: 1
  weight: 8.244289726063555e-08
- text: this fried egg in the pan
  polarity: 1
  weight: 0.0
- text: that fried egg in the pan
  polarity: 1
  weight: 8.787346945940463e-07
- text: fried egg in the pan
  polarity: 1
  weight: 8.629009770651981e-07
- text: the cooked egg in the pan
  polarity: 1
  weight: 9.568160167505105e-08
- text: this cooked egg in the pan
  polarity: 1
  weight: 2.234394971089459e-07
- text: that cooked egg in the pan
  polarity: 1
  weight: 0.0
- text: cooked egg in the pan
  polarity: 1
  weight: 7.275279131986889e-09
- text: the egg that is fried in the pan
  polarity: 1
  weight: 4.6156384594858e-11
- text: this egg that is fried in the pan
  polarity: 1
  weight: 2.2091464691511205e-06
- text: that egg that is fried in the pan
  polarity: 1
  weight: 5.242379661608683e-07
- text: egg that is fried in the pan
  polarity: 1
  weight: 2.685226281777143e-07
- text: an egg that is cooked in the pan
  polarity: 1
  weight: 7.002216051146771e-11
- text: this egg that is cooked in the pan
  polarity: 1
  weight: 3.997552552009371e-06
- text: that egg that is cooked in the pan
  polarity: 1
  weight: 4.016012096379414e-07
- text: egg that is cooked in the pan
  polarity: 1
  weight: 6.757911510161111e-08
- text: a raw egg
  polarity: -1
  weight: 8.93289904902652e-07
- text: the raw egg
  polarity: -1
  weight: 0.0
- text: this raw egg
  polarity: -1
  weight: 1.0547076960268075e-05
- text: raw egg
  polarity: -1
  weight: 1.4670280602403196e-08
- text: an uncooked egg
  polarity: -1
  weight: 1.3746823372633035e-06
- text: the uncooked egg
  polarity: -1
  weight: 7.805759932922406e-07
- text: this uncooked egg
  polarity: -1
  weight: 4.535024261607537e-07
- text: that uncooked egg
  polarity: -1
  weight: 4.458873408636381e-06
- text: a raw egg in the pan
  polarity: -1
  weight: 1.0319313618517704e-06
- text: the raw egg in the pan
  polarity: -1
  weight: 1.2719511556829237e-06
- text: this raw egg in the pan
  polarity: -1
  weight: 4.5293010068509286e-07
- text: that raw egg in the pan
  polarity: -1
  weight: 1.0560064346762662e-06
- text: raw egg in the pan
  polarity: -1
  weight: 1.1603928920675293e-06
- text: the uncooked egg in the pan
  polarity: -1
  weight: 1.317509811782634e-07
- text: this uncooked egg in the pan
  polarity: -1
  weight: 0.0
- text: that uncooked egg in the pan
  polarity: -1
  weight: 6.906104227465735e-07
- text: uncooked egg in the pan
  polarity: -1
  weight: 3.1670062206115224e-07
- text: the egg that is raw in the pan
  polarity: -1
  weight: 1.0842924439777834e-07
- text: this egg that is raw in the pan
  polarity: -1
  weight: 0.0
- text: that egg that is raw in the pan
  polarity: -1
  weight: 0.31617254103989273
- text: egg that is raw in the pan
  polarity: -1
  weight: 4.176174814835534e-08
- text: an egg that is uncooked in the pan
  polarity: -1
  weight: 3.1969814476523765e-07
- text: this egg that is uncooked in the pan
  polarity: -1
  weight: 0.12154033521668162
- text: that egg that is uncooked in the pan
  polarity: -1
  weight: 0.0
- text: egg that is uncooked in the pan
  polarity: -1
  weight: 5.1098157893191133e-08
window_seconds: 3.0
fps: 10.0
a_min: -0.26392309903413175
a_max: 0.29853105444796685
threshold: 0.8
fit:
  alpha: 0.09735301496325924
  beta: 314.4349021699192
  alpha_per_second: 0.9735301496325923
  beta_seconds: 31.343490216991924
  sigma: 0.0037450071294709594
  E: 8173.8658105688055
calibration:
  method: ga
  source: /tmp/rec/egg_frying_0
  date: '2026-12-15T00:36:38+00:00'
  frames: 449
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
  seconds: 2.171274758000436
