# sig-sound: sound source localisation by harmonic structure (paper 1, 4.1; paper 2, 3.1).
# Numbers from the papers cite their place; the others say they are ours, and why.
# Any key can be overridden on the command line: sig-sound --audition.peaks.min_hz 80
node:
  name: sound
  cycle_ms: 30                 # paper 2, Table 2: a sound event every 30 ms (paper 1: 40 ms)
  status_interval_ms: 1000     # ours: how often the node reports its health
  deployment: deployment.yaml  # relative to this file

audition:
  sample_rate_hz: 48000        # both papers: "48 KHz and 16-bit quantization"
  sample_bits: 16
  # Peaks: local maxima of the spectrum "between 90 Hz and 3 KHz" above a threshold that is
  # "automatically determined by the stable auditory conditions of the room" (an adaptive floor).
  peaks:
    min_hz: 90
    max_hz: 3000
  # F_n is an overtone of F0 when |F_n/F0 - floor(F_n/F0)| <= 0.06, "determined by trial and error".
  harmonicity_tolerance: 0.06
  # Direction candidates: "every 5 degree discrete value in the range of +-90 degree";
  # 0 = straight ahead, positive = to the robot's left (DESIGN.md, "Coordinates").
  azimuth:
    min_deg: -90
    max_deg: 90
    step_deg: 5
  # IPD is ambiguous above 1.5 kHz (paper 2, Eq. 1; paper 1 uses 1200 Hz): IPD distance below it.
  ipd:
    max_hz: 1500
  # IID decides the side only: I = sum of the IID over 1.5-3 kHz (paper 1: 1.2-3 kHz).
  # Belief of Table 1 (both papers), in our sign convention: the louder ear's side gets 0.65, the
  # other side 0.35, the centre band (+-30 degree) 0.5.
  iid:
    min_hz: 1500
    max_hz: 3000
    centre_half_width_deg: 30
    belief_centre: 0.5
    belief_louder_side: 0.65
    belief_quieter_side: 0.35
  # "a list of 20-best directions with reliability factor ... for each harmonics"
  n_best_directions: 20
