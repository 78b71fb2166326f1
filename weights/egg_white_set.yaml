cookbot_recognizer: 1
name: egg_white_set
encoder: openclip:cookbot-sim/sha256-7a93e356834a56b7
roi: null
look_at: pan
prompts:
- text: a fried egg
  polarity: 1
  weight: 0.5598164411639678
- text: the fried egg
  polarity: 1
  weight: 1.9372330619942546e-07
- text: this fried egg
  polarity: 1
  weight: 6.979006124346981e-07
- text: fried egg
  polarity: 1
  weight: 2.8843442039922107e-09
- text: a cooked egg
  polarity: 1
  weight: 0.0
- text: the cooked egg
  polarity: 1
  weight: 8.608493721652289e-08
- text: this cooked egg
  polarity: 1
  weight: 2.725438537521738e-07
- text: that cooked egg
  polarity: 1
  weight: 5.777928870333326e-08
- text: a fried egg in the pan
  polarity: 1
  weight: 6.361380149029179e-07
- text: the fried egg in the pan
  polarity: 1
  weight: 3.2214776389426556e-07
- text: this fried egg in the pan
  polarity: 1
  weight: 4.897869620887451e-07
- text: that fried egg in the pan
  polarity: 1
  weight: 1.5801807750243784e-06
- text: fried egg in the pan
  polarity: 1
  weight: 8.753187181538206e-07
- text: the cooked egg in the pan
  polarity: 1
  weight: 6.349165358120392e-07
- text: this cooked egg in the pan
  polarity: 1
  weight: 5.569900677806628e-07
- text: that cooked egg in the pan
  polarity: 1
  weight: 9.156002625164998e-07
- text: cooked egg in the pan
  polarity: 1
  weight: 1.935904565904027e-09
- text: the egg that is fried in the pan
  polarity: 1
  weight: 6.96291743832877e-10
- text: this egg that is fried in the pan
  polarity: 1
  weight: 1.964723692666634e-06
- text: that egg that is fried in the pan
  polarity: 1
  weight: 3.893420713982281e-07
- text: egg that is fried in the pan
  polarity: 1
  weight: 2.935206715234551e-07
- text: an egg that is cooked in the pan
  polarity: 1
  weight: 4.602779647196982e-08
- text: this egg that is cooked in the pan
  polarity: 1
  weight: 3.959439521949006e-06
- text: that egg that is cooked in the pan
  polarity: 1
  weight: 1.5931599877221078e-07
- text: egg that is cooked in the pan
  polarity: 1
  weight: 3.896191373545434e-08
- text: a raw egg
  polarity: -1
  weight: 1.2687222891419948e-06
- text: the raw egg
  polarity: -1
  weight: 0.0
- text: this raw egg
  polarity: -1
  weight: 1.0366899504867821e-05
- text: raw egg
  polarity: -1
  weight: 7.745871001532396e-09
- text: an uncooked egg
  polarity: -1
  weight: 0.0
- text: the uncooked egg
  polarity: -1
  weight: 4.646350489939409e-07
- text: this uncooked egg
  polarity: -1
  weight: 4.812304957625628e-07
- text: that uncooked egg
  polarity: -1
  weight: 5.5386214306101295e-06
- text: a raw egg in the pan
  polarity: -1
  weight: 7.6287920834251e-07
- text: the raw egg in the pan
  polarity: -1
  weight: 3.2910830131898152e-06
- text: this raw egg in the pan
  polarity: -1
  weight: 2.0583652304577505e-06
- text: that raw egg in the pan
  polarity: -1
  weight: 2.215642736623151e-07
- text: raw egg in the pan
  polarity: -1
  weight: 7.838485112875904e-07
- text: the uncooked egg in the pan
  polarity: -1
  weight: 5.804519897577968e-07
- text: this uncooked egg in the pan
  polarity: -1
  weight: 2.5216361613155734e-07
- text: that uncooked egg in the pan
  polarity: -1
  weight: 9.551138280794774e-06
- text: uncooked egg in the pan
  polarity: -1
  weight: 2.4278484043855484e-07
- text: the egg that is raw in the pan
  polarity: -1
  weight: 2.580609978820422e-07
- text: this egg that is raw in the pan
  polarity: -1
  weight: 3.8568898849840995e-07
- text: that egg that is raw in the pan
  polarity: -1
  weight: 0.3146533004069744
- text: egg that is raw in the pan
  polarity: -1
  weight: 1.0171931494235678e-07
- text: an egg that is uncooked in the pan
  polarity: -1
  weight: 1.1738968895279846e-06
- text: this egg that is uncooked in the pan
  polarity: -1
  weight: 0.12547827694092975
- text: that egg that is uncooked in the pan
  polarity: -1
  weight: 0.0
- text: egg that is uncooked in the pan
  polarity: -1
  weight: 1.4029027293144913e-08
window_seconds: 3.0
fps: 10.0
a_min: -0.2637222943712875
a_max: 0.2954087752988061
baseline: null
threshold: 0.8
fit:
  alpha: 0.09736382465655513
  beta: 314.4376861080119
  alpha_per_second: 0.9736382465655513
  beta_seconds: 31.34376861080119
  sigma: 0.003745470522326648
  E: 8173.834382927077
calibration:
  method: ga
  source: /tmp/egg_frying_0
  date: '2026-12-20T06:05:07+00:00'
  frames: 449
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
  seconds: 2.9830991630005883
