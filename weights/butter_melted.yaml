cookbot_recognizer: 1
name: butter_melted
encoder: openclip:cookbot-sim/sha256-7a93e356834a56b7
roi: null
prompts:
- text: a melted butter
  polarity: 1
  weight: 2.491060254102232e-09
- text: the melted butter
  polarity: 1
  weight: 6.948234734195836e-10
- text: this melted butter
  polarity: 1
  weight: 0.0
- text: that melted butter
  polarity: 1
  weight: 6.642462150014703e-09
- text: melted butter
  polarity: 1
  weight: 2.3671474887117003e-09
- text: a melted butter in the pan
  polarity: 1
  weight: 0.4295605683999121
- text: the melted butter in the pan
  polarity: 1
  weight: 4.621779289320702e-09
- text: this melted butter in the pan
  polarity: 1
  weight: 0.14681348073142633
- text: that melted butter in the pan
  polarity: 1
  weight: 0.42362588317577876
- text: melted butter in the pan
  polarity: 1
  weight: 5.239808908580206e-09
- text: a butter that is melted in the pan
  polarity: 1
  weight: 3.845888318291493e-09
- text: the butter that is melted in the pan
  polarity: 1
  weight: 2.6587760812476606e-10
- text: this butter that is melted in the pan
  polarity: 1
  weight: 3.1224215570793878e-09
- text: that butter that is melted in the pan
  polarity: 1
  weight: 1.8054016200514518e-09
- text: butter that is melted in the pan
  polarity: 1
  weight: 2.740588955027889e-09
- text: a not melted butter
  polarity: -1
  weight: 1.1376966369493912e-09
- text: the not melted butter
  polarity: -1
  weight: 8.158335481612327e-10
- text: this not melted butter
  polarity: -1
  weight: 1.0288572279406265e-09
- text: that not melted butter
  polarity: -1
  weight: 0.0
- text: not melted butter
  polarity: -1
  weight: 7.807266008761835e-10
- text: a solid butter
  polarity: -1
  weight: 5.56950111857337e-10
- text: the solid butter
  polarity: -1
  weight: 1.6716405405015526e-09
- text: this solid butter
  polarity: -1
  weight: 7.320767645311338e-11
- text: that solid butter
  polarity: -1
  weight: 0.0
- text: solid butter
  polarity: -1
  weight: 1.3459152322368516e-09
- text: a not melted butter in the pan
  polarity: -1
  weight: 6.337085876931074e-13
- text: the not melted butter in the pan
  polarity: -1
  weight: 0.0
- text: this not melted butter in the pan
  polarity: -1
  weight: 1.4411006247379454e-09
- text: that not melted butter in the pan
  polarity: -1
  weight: 0.0
- text: not melted butter in the pan
  polarity: -1
  weight: 1.272326845041404e-09
- text: a solid butter in the pan
  polarity: -1
  weight: 1.3406468923258269e-09
- text: the solid butter in the pan
  polarity: -1
  weight: 2.0176395284608876e-09
- text: this solid butter in the pan
  polarity: -1
  weight: 4.1041022957511395e-10
- text: that solid butter in the pan
  polarity: -1
  weight: 8.115177525606754e-09
- text: solid butter in the pan
  polarity: -1
  weight: 2.0308891371018616e-09
- text: a butter that is not melted in the pan
  polarity: -1
  weight: 7.61078524996568e-10
- text: the butter that is not melted in the pan
  polarity: -1
  weight: 2.142307234338423e-10
- text: this butter that is not melted in the pan
  polarity: -1
  weight: 1.2146325088358463e-10
- text: that butter that is not melted in the pan
  polarity: -1
  weight: 3.8576428038700375e-10
- text: butter that is not melted in the pan
  polarity: -1
  weight: 0.0
- text: a butter that is solid in the pan
  polarity: -1
  weight: 6.490430280768342e-09
- text: the butter that is solid in the pan
  polarity: -1
  weight: 4.5277253085860384e-10
- text: this butter that is solid in the pan
  polarity: -1
  weight: 6.176444129239783e-10
- text: that butter that is solid in the pan
  polarity: -1
  weight: 7.72587081499314e-10
- text: butter that is solid in the pan
  polarity: -1
  weight: 0.0
window_seconds: 3.0
fps: 10.0
a_min: 0.31051075858297184
a_max: 0.7500537047799501
threshold: 0.8
fit:
  alpha: 0.052179575097935894
  beta: 353.8486397124552
  alpha_per_second: 0.5217957509793589
  beta_seconds: 35.28486397124552
  sigma: 0.005710307500087034
  E: 3233.3935902571106
calibration:
  method: ga
  source: /tmp/butter_melting_0
  date: '2026-12-14T05:49:22+00:00'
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
  seconds: 3.3789907660002427
