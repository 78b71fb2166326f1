cookbot_recognizer: 1
name: water_boiling
encoder: openclip:cookbot-sim/sha256-7a93e356834a56b7
roi: null
look_at: pot
prompts:
- text: a boiled water
  polarity: 1
  weight: 0.02105053539934148
- text: the boiled water
  polarity: 1
  weight: 0.012901945046655528
- text: this boiled water
  polarity: 1
  weight: 0.015901518028054135
- text: boiled water
  polarity: 1
  weight: 0.06624093948191001
- text: a boiling water
  polarity: 1
  weight: 0.0
- text: the boiling water
  polarity: 1
  weight: 0.0
- text: this boiling water
  polarity: 1
  weight: 0.0016366484767184608
- text: that boiling water
  polarity: 1
  weight: 0.0002607126646223913
- text: a boiled water in the pot
  polarity: 1
  weight: 0.04221685701787828
- text: the boiled water in the pot
  polarity: 1
  weight: 0.013974599303633789
- text: this boiled water in the pot
  polarity: 1
  weight: 0.07564192457454358
- text: that boiled water in the pot
  polarity: 1
  weight: 0.0
- text: boiled water in the pot
  polarity: 1
  weight: 0.07575418485875551
- text: the boiling water in the pot
  polarity: 1
  weight: 0.006966570056294475
- text: this boiling water in the pot
  polarity: 1
  weight: 0.0
- text: that boiling water in the pot
  polarity: 1
  weight: 0.0
- text: boiling water in the pot
  polarity: 1
  weight: 0.07595790967429153
- text: the water that is boiled in the pot
  polarity: 1
  weight: 0.0
- text: this water that is boiled in the pot
  polarity: 1
  weight: 0.05178964038889925
- text: that water that is boiled in the pot
  polarity: 1
  weight: 0.0
- text: water that is boiled in the pot
  polarity: 1
  weight: 0.07595573982746961
- text: a water that is boiling in the pot
  polarity: 1
  weight: 0.000674004438162244
- text: this water that is boiling in the pot
  polarity: 1
  weight: 0.00018910853315560225
- text: that water that is boiling in the pot
  polarity: 1
  weight: 0.00013014208114543843
- text: water that is boiling in the pot
  polarity: 1
  weight: 0.02893906665589687
- text: an unboiled water
  polarity: -1
  weight: 0.00019671652772936912
- text: the unboiled water
  polarity: -1
  weight: 0.07595790967429153
- text: this unboiled water
  polarity: -1
  weight: 0.0003964707814932672
- text: unboiled water
  polarity: -1
  weight: 0.0
- text: a not boiling water
  polarity: -1
  weight: 0.07141315548405837
- text: the not boiling water
  polarity: -1
  weight: 0.07595790967429153
- text: this not boiling water
  polarity: -1
  weight: 0.032972025944063656
- text: that not boiling water
  polarity: -1
  weight: 0.07595651117131814
- text: an unboiled water in the pot
  polarity: -1
  weight: 0.0
- text: the unboiled water in the pot
  polarity: -1
  weight: 0.0039442963222874605
- text: this unboiled water in the pot
  polarity: -1
  weight: 0.028582861952278552
- text: that unboiled water in the pot
  polarity: -1
  weight: 0.0
- text: unboiled water in the pot
  polarity: -1
  weight: 0.0
- text: the not boiling water in the pot
  polarity: -1
  weight: 0.00036171767783596076
- text: this not boiling water in the pot
  polarity: -1
  weight: 0.02482723340963081
- text: that not boiling water in the pot
  polarity: -1
  weight: 0.007368377192508221
- text: not boiling water in the pot
  polarity: -1
  weight: 4.238323920869721e-06
- text: the water that is unboiled in the pot
  polarity: -1
  weight: 0.0
- text: this water that is unboiled in the pot
  polarity: -1
  weight: 0.00022800124005345574
- text: that water that is unboiled in the pot
  polarity: -1
  weight: 3.900038169479939e-05
- text: water that is unboiled in the pot
  polarity: -1
  weight: 6.770879896831026e-05
- text: a water that is not boiling in the pot
  polarity: -1
  weight: 0.00153685712903774
- text: this water that is not boiling in the pot
  polarity: -1
  weight: 0.0
- text: that water that is not boiling in the pot
  polarity: -1
  weight: 0.03400696180710983
- text: water that is not boiling in the pot
  polarity: -1
  weight: 0.0
window_seconds: 3.0
fps: 10.0
a_min: -0.22132433764857357
a_max: 0.3111234384981767
baseline:
  seconds: 10.0
  level: -0.22034368775227864
  follow: 0.0
threshold: 0.75
fit:
  alpha: 0.00551920902759879
  beta: 8040.184014133755
  alpha_per_second: 0.0551920902759879
  beta_seconds: 803.9184014133756
  sigma: 0.05857206727372515
  E: 757.6214782890015
calibration:
  method: ga
  source: /tmp/water_boiling_3
  date: '2026-12-20T05:23:27+00:00'
  frames: 9972
  recordings:
  - source: /tmp/water_boiling_0
    frames: 5772
    E: 757.7452475805541
  - source: /tmp/water_boiling_1
    frames: 5635
    E: 763.6362741474802
  - source: /tmp/water_boiling_2
    frames: 9052
    E: 954.395537496327
  - source: /tmp/water_boiling_3
    frames: 9972
    E: 757.6214782890015
  - source: /tmp/water_boiling_4
    frames: 6955
    E: 895.9857644614989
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
  seconds: 57.53005787499933
