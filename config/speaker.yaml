# sig-speaker: speaker identification with one GMM per enrolled speaker (paper 2, 3.3).
# Numbers from the papers cite their place; the others say they are ours, and why.
node:
  name: speaker
  cycle_ms: 200                # paper 2, Table 2: a speaker event every 200 ms
  status_interval_ms: 1000     # ours
  deployment: deployment.yaml

speaker:
  sample_rate_hz: 48000        # the same microphones as sig-sound (paper 2, 3.1)
  # M Gaussians per speaker model (paper 2, Eq. 7). The paper leaves M open; 32 is ours, a usual
  # size for text-independent speaker identification.
  gmm_components: 32
  # "a list of 5-best speakers with reliability factor"; one speaker at a time ("Speaker does not
  # support simultaneous speeches").
  n_best_speakers: 5
