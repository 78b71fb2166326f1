cookbot_recognizer: 1
name: onion_cooked
encoder: openclip:cookbot-sim/sha256-7a93e356834a56b7
roi: null
look_at: pan
prompts:
- text: a cooked onion
  polarity: 1
  weight: 0.0013745816095193442
- text: the cooked onion
  polarity: 1
  weight: 4.004494327062088e-06
- text: this cooked onion
  polarity: 1
  weight: 0.00023969210384566753
- text: cooked onion
  polarity: 1
  weight: 3.537089050437153e-05
- text: a fried onion
  polarity: 1
  weight: 0.02870481297886079
- text: the fried onion
  polarity: 1
  weight: 0.0
- text: this fried onion
  polarity: 1
  weight: 0.05095770570705335
- text: that fried onion
  polarity: 1
  weight: 1.8582667212810845e-05
- text: a cooked onion in the pan
  polarity: 1
  weight: 0.005927579157773701
- text: the cooked onion in the pan
  polarity: 1
  weight: 0.002039473037438951
- text: this cooked onion in the pan
  polarity: 1
  weight: 0.00020673819622973142
- text: that cooked onion in the pan
  polarity: 1
  weight: 0.011898954222736268
- text: cooked onion in the pan
  polarity: 1
  weight: 0.00023235571093561922
- text: the fried onion in the pan
  polarity: 1
  weight: 2.567543159682323e-09
- text: this fried onion in the pan
  polarity: 1
  weight: 0.0317017798502315
- text: that fried onion in the pan
  polarity: 1
  weight: 0.025882719708407994
- text: fried onion in the pan
  polarity: 1
  weight: 0.009110878457260772
- text: the onion that is cooked in the pan
  polarity: 1
  weight: 0.003991090810360517
- text: this onion that is cooked in the pan
  polarity: 1
  weight: 0.0002497353866781068
- text: that onion that is cooked in the pan
  polarity: 1
  weight: 0.0034116018595427133
- text: onion that is cooked in the pan
  polarity: 1
  weight: 0.03304792416963264
- text: an onion that is fried in the pan
  polarity: 1
  weight: 0.00010361534169937428
- text: this onion that is fried in the pan
  polarity: 1
  weight: 9.905252049315186e-05
- text: that onion that is fried in the pan
  polarity: 1
  weight: 0.03275691297856703
- text: onion that is fried in the pan
  polarity: 1
  weight: 0.08570342497483852
- text: a raw onion
  polarity: -1
  weight: 3.175986126557466e-06
- text: the raw onion
  polarity: -1
  weight: 0.0002535333734835531
- text: this raw onion
  polarity: -1
  weight: 0.00342406089392947
- text: raw onion
  polarity: -1
  weight: 0.0
- text: a not cooked onion
  polarity: -1
  weight: 0.05115492472669981
- text: the not cooked onion
  polarity: -1
  weight: 0.12102581765803849
- text: this not cooked onion
  polarity: -1
  weight: 0.09560082552076199
- text: that not cooked onion
  polarity: -1
  weight: 0.10596627083743494
- text: a raw onion in the pan
  polarity: -1
  weight: 0.00286293444109036
- text: the raw onion in the pan
  polarity: -1
  weight: 0.00029018645734136584
- text: this raw onion in the pan
  polarity: -1
  weight: 0.0
- text: that raw onion in the pan
  polarity: -1
  weight: 0.00024894307416723356
- text: raw onion in the pan
  polarity: -1
  weight: 0.12248162921655795
- text: the not cooked onion in the pan
  polarity: -1
  weight: 0.0007151003478064996
- text: this not cooked onion in the pan
  polarity: -1
  weight: 0.00017823264309400064
- text: that not cooked onion in the pan
  polarity: -1
  weight: 0.0002109118877057742
- text: not cooked onion in the pan
  polarity: -1
  weight: 0.030335275518005335
- text: the onion that is raw in the pan
  polarity: -1
  weight: 0.011672185550610567
- text: this onion that is raw in the pan
  polarity: -1
  weight: 0.0
- text: that onion that is raw in the pan
  polarity: -1
  weight: 0.0
- text: onion that is raw in the pan
  polarity: -1
  weight: 0.00015027727997955152
- text: an onion that is not cooked in the pan
  polarity: -1
  weight: 0.12283338556280259
- text: this onion that is not cooked in the pan
  polarity: -1
  weight: 0.0
- text: that onion that is not cooked in the pan
  polarity: -1
  weight: 0.0028937396226708027
- text: onion that is not cooked in the pan
  polarity: -1
  weight: 0.0
window_seconds: 0.0
fps: null
a_min: -0.34687583131933203
a_max: 0.20964208694339204
threshold: 0.8
fit:
  alpha: 0.04729894123710283
  beta: 128.72906440852177
  alpha_per_second: 0.011611649193750465
  beta_seconds: 520.2921144896779
  sigma: 0.07009960785959697
  E: 86.85852373327245
calibration:
  method: ga
  source: /tmp/rec/onion_stir_frying_0
  date: '2026-12-15T00:36:44+00:00'
  frames: 189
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
  seconds: 1.83397431999947
