cookbot_recognizer: 1
name: butter_melted
encoder: openclip:cookbot-sim/sha256-7a93e356834a56b7
roi: null
look_at: pan
prompts:
- text: a melted butter
  polarity: 1
  weight: 8.066808833800761e-09
- text: the melted butter
  polarity: 1
  weight: 3.154810039582403e-08
- text: this melted butter
  polarity: 1
  weight: 1.5536313691558132e-09
- text: that melted butter
  polarity: 1
  weight: 1.0486878899841106e-09
- text: melted butter
  polarity: 1
  weight: 1.9405252536948382e-09
- text: a melted butter in the pan
  polarity: 1
  weight: 0.43042325075626886
- text: the melted butter in the pan
  polarity: 1
  weight: 6.2410883425936435e-09
- text: this melted butter in the pan
  polarity: 1
  weight: 0.1462380374628754
- text: that melted butter in the pan
  polarity: 1
  weight: 0.423338609329035
- text: melted butter in the pan
  polarity: 1
  weight: 2.2122689532809564e-09
- text: a butter that is melted in the pan
  polarity: 1
  weight: 0.0
- text: the butter that is melted in the pan
  polarity: 1
  weight: 5.868549335460541e-11
- text: this butter that is melted in the pan
  polarity: 1
  weight: 2.941633517542637e-10
- text: that butter that is melted in the pan
  polarity: 1
  weight: 1.326375318599201e-08
- text: butter that is melted in the pan
  polarity: 1
  weight: 7.48452197597737e-09
- text: a not melted butter
  polarity: -1
  weight: 5.880054861453093e-10
- text: the not melted butter
  polarity: -1
  weight: 6.658976800902675e-09
- text: this not melted butter
  polarity: -1
  weight: 7.437979343057116e-10
- text: that not melted butter
  polarity: -1
  weight: 7.180219869322816e-10
- text: not melted butter
  polarity: -1
  weight: 2.3462858969074063e-09
- text: a solid butter
  polarity: -1
  weight: 0.0
- text: the solid butter
  polarity: -1
  weight: 1.3438734210326338e-10
- text: this solid butter
  polarity: -1
  weight: 7.954861720042923e-10
- text: that solid butter
  polarity: -1
  weight: 9.835974178164676e-10
- text: solid butter
  polarity: -1
  weight: 3.796554619944312e-12
- text: a not melted butter in the pan
  polarity: -1
  weight: 2.461218983599041e-09
- text: the not melted butter in the pan
  polarity: -1
  weight: 5.914355092091605e-10
- text: this not melted butter in the pan
  polarity: -1
  weight: 0.0
- text: that not melted butter in the pan
  polarity: -1
  weight: 2.1281976797258283e-10
- text: not melted butter in the pan
  polarity: -1
  weight: 1.0813917981502115e-10
- text: a solid butter in the pan
  polarity: -1
  weight: 5.4758288422582406e-11
- text: the solid butter in the pan
  polarity: -1
  weight: 3.105218658441904e-10
- text: this solid butter in the pan
  polarity: -1
  weight: 1.9283386532205013e-10
- text: that solid butter in the pan
  polarity: -1
  weight: 3.9800932859054486e-09
- text: solid butter in the pan
  polarity: -1
  weight: 5.380553677142944e-10
- text: a butter that is not melted in the pan
  polarity: -1
  weight: 1.3749420760896103e-09
- text: the butter that is not melted in the pan
  polarity: -1
  weight: 8.214458633974926e-11
- text: this butter that is not melted in the pan
  polarity: -1
  weight: 1.1319304361952463e-10
- text: that butter that is not melted in the pan
  polarity: -1
  weight: 2.6891328222943674e-09
- text: butter that is not melted in the pan
  polarity: -1
  weight: 1.4030488484850357e-09
- text: a butter that is solid in the pan
  polarity: -1
  weight: 6.16603753651358e-10
- text: the butter that is solid in the pan
  polarity: -1
  weight: 5.593983083778319e-10
- text: this butter that is solid in the pan
  polarity: -1
  weight: 3.857527479765668e-10
- text: that butter that is solid in the pan
  polarity: -1
  weight: 9.31379816744426e-11
- text: butter that is solid in the pan
  polarity: -1
  weight: 0.0
window_seconds: 3.0
fps: 10.0
a_min: 0.3105268379556117
a_max: 0.7500635702587912
threshold: 0.8
fit:
  alpha: 0.05217985463658666
  beta: 353.8478792790974
  alpha_per_second: 0.5217985463658666
  beta_seconds: 35.28478792790974
  sigma: 0.005710325098541766
  E: 3233.3939986994455
calibration:
  method: ga
  source: /tmp/butter_melting_0
  date: '2026-12-14T16:41:17+00:00'
  frames: 533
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
  seconds: 1.819687839999915
