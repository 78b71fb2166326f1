cookbot_recognizer: 1
name: butter_melted
encoder: openclip:cookbot-sim/sha256-7a93e356834a56b7
roi: null
look_at: pan
prompts:
- text: a melted butter
  polarity: 1
  weight: 1.2609662541293085e-06
- text: the melted butter
  polarity: 1
  weight: 2.1629775076271674e-05
- text: this melted butter
  polarity: 1
  weight: 0.15344106306193703
- text: that melted butter
  polarity: 1
  weight: 0.0
- text: melted butter
  polarity: 1
  weight: 3.153858859321455e-06
- text: a melted butter in the pan
  polarity: 1
  weight: 0.0
- text: the melted butter in the pan
  polarity: 1
  weight: 8.529617968095886e-07
- text: this melted butter in the pan
  polarity: 1
  weight: 0.1539406337944654
- text: that melted butter in the pan
  polarity: 1
  weight: 0.0
- text: melted butter in the pan
  polarity: 1
  weight: 0.15434118589759072
- text: a butter that is melted in the pan
  polarity: 1
  weight: 4.1622576091173105e-06
- text: the butter that is melted in the pan
  polarity: 1
  weight: 0.0
- text: this butter that is melted in the pan
  polarity: 1
  weight: 0.15433644079889902
- text: that butter that is melted in the pan
  polarity: 1
  weight: 7.332777938974956e-06
- text: butter that is melted in the pan
  polarity: 1
  weight: 0.15378786733813082
- text: a not melted butter
  polarity: -1
  weight: 0.11135707188634483
- text: the not melted butter
  polarity: -1
  weight: 0.11574423639827248
- text: this not melted butter
  polarity: -1
  weight: 1.1554671854316794e-05
- text: that not melted butter
  polarity: -1
  weight: 1.788460729929547e-05
- text: not melted butter
  polarity: -1
  weight: 3.1257691881232784e-07
- text: a solid butter
  polarity: -1
  weight: 0.0
- text: the solid butter
  polarity: -1
  weight: 2.2886573920807797e-05
- text: this solid butter
  polarity: -1
  weight: 5.266453880269564e-06
- text: that solid butter
  polarity: -1
  weight: 9.532925374846714e-06
- text: solid butter
  polarity: -1
  weight: 2.6197034637740786e-07
- text: a not melted butter in the pan
  polarity: -1
  weight: 0.0028196624968714443
- text: the not melted butter in the pan
  polarity: -1
  weight: 8.912427565901208e-06
- text: this not melted butter in the pan
  polarity: -1
  weight: 3.0134778602144723e-06
- text: that not melted butter in the pan
  polarity: -1
  weight: 7.525007683111461e-07
- text: not melted butter in the pan
  polarity: -1
  weight: 3.089967906892625e-05
- text: a solid butter in the pan
  polarity: -1
  weight: 7.290284959885275e-07
- text: the solid butter in the pan
  polarity: -1
  weight: 7.281378082748244e-06
- text: this solid butter in the pan
  polarity: -1
  weight: 4.067385554854733e-08
- text: that solid butter in the pan
  polarity: -1
  weight: 2.237113896432165e-08
- text: solid butter in the pan
  polarity: -1
  weight: 7.546171795164818e-08
- text: a butter that is not melted in the pan
  polarity: -1
  weight: 2.3227018883368153e-06
- text: the butter that is not melted in the pan
  polarity: -1
  weight: 3.157556238460753e-07
- text: this butter that is not melted in the pan
  polarity: -1
  weight: 6.020866800005751e-07
- text: that butter that is not melted in the pan
  polarity: -1
  weight: 3.5162607336209596e-05
- text: butter that is not melted in the pan
  polarity: -1
  weight: 2.0445990407394343e-05
- text: a butter that is solid in the pan
  polarity: -1
  weight: 4.185278696222925e-06
- text: the butter that is solid in the pan
  polarity: -1
  weight: 6.240614018709851e-06
- text: this butter that is solid in the pan
  polarity: -1
  weight: 1.8903928448300587e-08
- text: that butter that is solid in the pan
  polarity: -1
  weight: 3.091860983836111e-06
- text: butter that is solid in the pan
  polarity: -1
  weight: 1.6331522415733091e-06
window_seconds: 3.0
fps: 10.0
a_min: 0.012960141439186241
a_max: 0.44310793551920125
baseline: null
threshold: 0.8
fit:
  alpha: 0.0368207773838153
  beta: 418.1284626452716
  alpha_per_second: 0.36820777383815295
  beta_seconds: 41.712846264527165
  sigma: 0.10003238061888314
  E: 153.90831394441696
calibration:
  method: ga
  source: /tmp/butter_melting_2
  date: '2026-12-15T03:39:24+00:00'
  frames: 581
  recordings:
  - source: /tmp/butter_melting_0
    frames: 533
    E: 605.5424215641567
  - source: /tmp/butter_melting_1
    frames: 606
    E: 412.04697097537576
  - source: /tmp/butter_melting_2
    frames: 581
    E: 153.90831394441696
  - source: /tmp/butter_melting_3
    frames: 679
    E: 153.90833431240063
  - source: /tmp/butter_melting_4
    frames: 496
    E: 526.7329746103264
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
  seconds: 39.82202905200029
