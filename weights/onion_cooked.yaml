cookbot_recognizer: 1
name: onion_cooked
encoder: openclip:cookbot-sim/sha256-7a93e356834a56b7
roi: null
look_at: pan
prompts:
- text: a cooked onion
  polarity: 1
  weight: 0.0
- text: the cooked onion
  polarity: 1
  weight: 1.3925483860213945e-05
- text: this cooked onion
  polarity: 1
  weight: 0.00023395260361378086
- text: cooked onion
  polarity: 1
  weight: 3.53121404797833e-05
- text: a fried onion
  polarity: 1
  weight: 0.02900200609466382
- text: the fried onion
  polarity: 1
  weight: 0.0
- text: this fried onion
  polarity: 1
  weight: 0.05090684485725946
- text: that fried onion
  polarity: 1
  weight: 1.9985445833829112e-07
- text: a cooked onion in the pan
  polarity: 1
  weight: 0.008466432502744222
- text: the cooked onion in the pan
  polarity: 1
  weight: 0.001354886994865012
- text: this cooked onion in the pan
  polarity: 1
  weight: 0.00015631874104665632
- text: that cooked onion in the pan
  polarity: 1
  weight: 0.011878802723143993
- text: cooked onion in the pan
  polarity: 1
  weight: 0.00023198866574940908
- text: the fried onion in the pan
  polarity: 1
  weight: 3.272027280821663e-06
- text: this fried onion in the pan
  polarity: 1
  weight: 0.03179110922805065
- text: that fried onion in the pan
  polarity: 1
  weight: 0.025847921279345314
- text: fried onion in the pan
  polarity: 1
  weight: 0.009043784603658591
- text: the onion that is cooked in the pan
  polarity: 1
  weight: 0.003986704986941423
- text: this onion that is cooked in the pan
  polarity: 1
  weight: 0.00026644520989351926
- text: that onion that is cooked in the pan
  polarity: 1
  weight: 0.0034057461312962177
- text: onion that is cooked in the pan
  polarity: 1
  weight: 0.03134143688004337
- text: an onion that is fried in the pan
  polarity: 1
  weight: 0.0016459236978251263
- text: this onion that is fried in the pan
  polarity: 1
  weight: 9.881784435374481e-05
- text: that onion that is fried in the pan
  polarity: 1
  weight: 0.03270339068214682
- text: onion that is fried in the pan
  polarity: 1
  weight: 0.08579919224622957
- text: a raw onion
  polarity: -1
  weight: 3.241245803812788e-06
- text: the raw onion
  polarity: -1
  weight: 0.0002530260554862292
- text: this raw onion
  polarity: -1
  weight: 0.003400309744679196
- text: raw onion
  polarity: -1
  weight: 0.0
- text: a not cooked onion
  polarity: -1
  weight: 0.051075237937319246
- text: the not cooked onion
  polarity: -1
  weight: 0.12084006246692702
- text: this not cooked onion
  polarity: -1
  weight: 0.09585078486929226
- text: that not cooked onion
  polarity: -1
  weight: 0.10613423122578666
- text: a raw onion in the pan
  polarity: -1
  weight: 0.0020136504425640406
- text: the raw onion in the pan
  polarity: -1
  weight: 0.0002559454743108069
- text: this raw onion in the pan
  polarity: -1
  weight: 0.0
- text: that raw onion in the pan
  polarity: -1
  weight: 0.0002490478932834545
- text: raw onion in the pan
  polarity: -1
  weight: 0.12230670312944042
- text: the not cooked onion in the pan
  polarity: -1
  weight: 0.0007136525929774467
- text: this not cooked onion in the pan
  polarity: -1
  weight: 0.00017612608277628566
- text: that not cooked onion in the pan
  polarity: -1
  weight: 0.0002104031835847079
- text: not cooked onion in the pan
  polarity: -1
  weight: 0.030248586852803926
- text: the onion that is raw in the pan
  polarity: -1
  weight: 0.012362233770906466
- text: this onion that is raw in the pan
  polarity: -1
  weight: 0.0
- text: that onion that is raw in the pan
  polarity: -1
  weight: 0.0
- text: onion that is raw in the pan
  polarity: -1
  weight: 0.00015930476016968418
- text: an onion that is not cooked in the pan
  polarity: -1
  weight: 0.12264238154934588
- text: this onion that is not cooked in the pan
  polarity: -1
  weight: 0.0
- text: that onion that is not cooked in the pan
  polarity: -1
  weight: 0.002890655243592486
- text: onion that is not cooked in the pan
  polarity: -1
  weight: 0.0
window_seconds: 0.0
fps: null
a_min: -0.3474870292311496
a_max: 0.21007111458284375
baseline: null
threshold: 0.8
fit:
  alpha: 0.04728962876128743
  beta: 128.69721378920298
  alpha_per_second: 0.011609363028363556
  beta_seconds: 520.1623740414102
  sigma: 0.07007749294794802
  E: 86.84733438201087
calibration:
  method: ga
  source: /tmp/onion_stir_frying_0
  date: '2026-12-20T06:05:18+00:00'
  frames: 189
  recordings: null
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
  seconds: 2.495978418002778
