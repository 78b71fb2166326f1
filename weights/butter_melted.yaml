cookbot_recognizer: 1
name: butter_melted
encoder: openclip:cookbot-sim/sha256-7a93e356834a56b7
roi: null
look_at: pan
prompts:
- text: a melted butter
  polarity: 1
  weight: 2.9823455207877667e-05
- text: the melted butter
  polarity: 1
  weight: 0.0
- text: this melted butter
  polarity: 1
  weight: 0.1549711769255916
- text: that melted butter
  polarity: 1
  weight: 1.53356450896436e-08
- text: melted butter
  polarity: 1
  weight: 1.1332144696532605e-07
- text: a melted butter in the pan
  polarity: 1
  weight: 1.2085404234857013e-06
- text: the melted butter in the pan
  polarity: 1
  weight: 0.0
- text: this melted butter in the pan
  polarity: 1
  weight: 0.1569898156668362
- text: that melted butter in the pan
  polarity: 1
  weight: 0.0
- text: melted butter in the pan
  polarity: 1
  weight: 0.1571125739899457
- text: a butter that is melted in the pan
  polarity: 1
  weight: 1.7772398754585302e-05
- text: the butter that is melted in the pan
  polarity: 1
  weight: 8.76749821674605e-07
- text: this butter that is melted in the pan
  polarity: 1
  weight: 0.1571125739899457
- text: that butter that is melted in the pan
  polarity: 1
  weight: 0.0
- text: butter that is melted in the pan
  polarity: 1
  weight: 0.14505054411390975
- text: a not melted butter
  polarity: -1
  weight: 0.11474376577738661
- text: the not melted butter
  polarity: -1
  weight: 0.11345500132837748
- text: this not melted butter
  polarity: -1
  weight: 4.0432486452870034e-11
- text: that not melted butter
  polarity: -1
  weight: 0.0
- text: not melted butter
  polarity: -1
  weight: 0.0
- text: a solid butter
  polarity: -1
  weight: 4.715229536558871e-07
- text: the solid butter
  polarity: -1
  weight: 3.8176551768190096e-07
- text: this solid butter
  polarity: -1
  weight: 8.019667297520885e-06
- text: that solid butter
  polarity: -1
  weight: 1.3368937347201209e-05
- text: solid butter
  polarity: -1
  weight: 5.153237910858818e-09
- text: a not melted butter in the pan
  polarity: -1
  weight: 0.0002088781811989822
- text: the not melted butter in the pan
  polarity: -1
  weight: 2.054228789947248e-05
- text: this not melted butter in the pan
  polarity: -1
  weight: 3.242853182094866e-08
- text: that not melted butter in the pan
  polarity: -1
  weight: 2.0714118925648885e-05
- text: not melted butter in the pan
  polarity: -1
  weight: 9.989230620965283e-05
- text: a solid butter in the pan
  polarity: -1
  weight: 0.0
- text: the solid butter in the pan
  polarity: -1
  weight: 9.261787452868118e-06
- text: this solid butter in the pan
  polarity: -1
  weight: 6.268476735772402e-08
- text: that solid butter in the pan
  polarity: -1
  weight: 1.6998511393137285e-05
- text: solid butter in the pan
  polarity: -1
  weight: 5.882405510416787e-10
- text: a butter that is not melted in the pan
  polarity: -1
  weight: 3.9381420353772103e-07
- text: the butter that is not melted in the pan
  polarity: -1
  weight: 3.788783318097184e-05
- text: this butter that is not melted in the pan
  polarity: -1
  weight: 0.0
- text: that butter that is not melted in the pan
  polarity: -1
  weight: 0.0
- text: butter that is not melted in the pan
  polarity: -1
  weight: 1.24340559379326e-05
- text: a butter that is solid in the pan
  polarity: -1
  weight: 3.4688021354501086e-06
- text: the butter that is solid in the pan
  polarity: -1
  weight: 6.190621619804616e-05
- text: this butter that is solid in the pan
  polarity: -1
  weight: 1.7703645420898672e-08
- text: that butter that is solid in the pan
  polarity: -1
  weight: 0.0
- text: butter that is solid in the pan
  polarity: -1
  weight: 0.0
window_seconds: 3.0
fps: 10.0
a_min: 0.014998906644796504
a_max: 0.44503341223714027
baseline: null
threshold: 0.8
fit:
  alpha: 0.022672394634603587
  beta: 491.77265444779823
  alpha_per_second: 0.22672394634603585
  beta_seconds: 49.077265444779826
  sigma: 0.072391868400476
  E: 154.0181782637028
calibration:
  method: ga
  source: /tmp/butter_melting_3
  date: '2026-12-20T05:38:50+00:00'
  frames: 679
  recordings:
  - source: /tmp/butter_melting_0
    frames: 533
    E: 604.6588234766639
  - source: /tmp/butter_melting_1
    frames: 606
    E: 412.12307203272866
  - source: /tmp/butter_melting_2
    frames: 581
    E: 154.01986700193416
  - source: /tmp/butter_melting_3
    frames: 679
    E: 154.0181782637028
  - source: /tmp/butter_melting_4
    frames: 496
    E: 521.2279638943476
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
  seconds: 26.843894331001138
