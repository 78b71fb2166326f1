cookbot_recognizer: 1
name: water_boiling
encoder: openclip:ViT-B-32/openai
roi: [0.2, 0.3, 0.8, 0.9]
prompts:
- {text: boiling water in the pot, polarity: 1, weight: 0.75}
- {text: still water in the pot, polarity: -1, weight: 0.25}
window_seconds: 3.0
fps: 10.0
a_min: -0.01
a_max: 0.02
threshold: 0.8
fit: {alpha: 0.007, beta: 2190.0, alpha_per_second: 0.07, beta_seconds: 219.0, sigma: 0.07, E: 211.7}
calibration: {method: ga, source: opt.npz, date: 2026-12-14, frames: 3000, seconds: 10.6}
