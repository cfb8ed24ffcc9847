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
  # Localization (issue 4, Processing step 5): which method scores the hypotheses above and
  # which head model predicts their interaural phase.
  localization:
    # paper: Eqs. (1)-(3) and Table 1 (both papers). gcc_phat (ours, the well-known baseline the
    # issue asks for): steered response of the phase-transformed cross-spectrum over the same
    # hypotheses with the same head model.
    method: paper
    # The IPD P_h(theta, f) of each hypothesis. epipolar: the papers' auditory epipolar geometry,
    # path difference r(theta + sin theta) (real heads delay low frequencies about 1.5 x more,
    # Kuhn 1977); free_field: d sin theta; sphere (ours): exact rigid-sphere scattering (Duda &
    # Martens 1998), phase and level per frequency; sofa (ours): measured HRTFs; calibration (ours):
    # a table measured on the robot from a source at known directions.
    head_model: epipolar
    head_radius_m: 0.09          # ours: KEMAR's measured delays fit 9 cm (DATA.md)
    speed_of_sound_m_s: 343      # air at about 20 C
    microphone_distance_m: 0.18  # free_field only: the ears 2 x head_radius_m apart
    # Eq. (2) divides by sqrt(s/n) (paper): several hypotheses saturate at belief 1 and the
    # ranking falls back on d(theta). standard_deviation (ours) divides by sqrt(s): graded beliefs.
    ipd_belief_spread: standard_error
    # Eq. (1) averages the harmonics with weight 1/n (paper: equal). cross_magnitude (ours)
    # weights each harmonic by the magnitude of its summed cross-spectrum (its energy).
    ipd_weighting: equal
    gcc_phat:
      min_hz: 90                 # ours: the paper's peak band, so both methods see the same band
      max_hz: 3000
    sphere:
      source_distance_m: 0       # ours: 0 = plane wave (far source), else a point source there
      frequency_step_hz: 10      # ours: table step; linear interpolation errs < 1e-4 rad
    sofa:
      path: /usr/share/libmysofa/MIT_KEMAR_normal_pinna.sofa  # Debian libmysofa1 (DATA.md)
      elevation_deg: 0           # the horizontal plane the hypotheses lie in
      fft_size: 4096             # ours: 11.7 Hz bins at 48 kHz, longer than the 557-tap HRIRs
    calibration:
      path: ~                    # ours: a table file (format in measured_tables.hpp)
