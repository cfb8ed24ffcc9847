# sig-sound: sound source localisation by harmonic structure (paper 1, 4.1; paper 2, 3.1).
# Numbers from the papers cite their place; the others say they are ours, and why.
# Any key can be overridden on the command line: sig-sound --audition.peaks.min_hz 80
node:
  name: sound
  cycle_ms: 30                 # paper 2, Table 2: a sound event every 30 ms (paper 1: 40 ms)
  status_interval_ms: 1000     # ours: how often the node reports its health
  deployment: deployment.yaml  # relative to this file

# Where the sound comes from (`--input` on the command line wins over source.input).
source:
  # input: alsa:sigtrack_mics:CARD=1   # see config/alsa/asoundrc-dsnoop; or file:x.wav, sim:scene.yaml
  channels: 2                  # 2 = the ears; 4 = ears + SIG's two inner body mics (motor-noise NLMS)
  capture:                     # live ALSA capture only (common/include/sigtrack/sources/capture_config.hpp)
    sample_bits: 16            # both papers: 16-bit; 32 for 24-bit converters
    channel_map: [0, 1]        # device channels -> left ear, right ear[, inner left, inner right]
    period_frames: 480         # ours: 10 ms periods
    buffer_frames: 9600        # ours: 200 ms of slack before an overrun
    read_timeout_ms: 1000      # ours: a silent device stops the node with an error, not a hang

audition:
  sample_rate_hz: 48000        # both papers: "48 KHz and 16-bit quantization"
  # Peaks: local maxima of the spectrum "between 90 Hz and 3 KHz" above a threshold that is
  # "automatically determined by the stable auditory conditions of the room" (an adaptive floor).
  peaks:
    min_hz: 90
    max_hz: 3000
    min_snr_db: 8              # ours: "more than the threshold", 8 dB over the adaptive floor
    neighbourhood_bins: 1      # ours: a local maximum over +-1 bin
    max_peaks: 80              # ours: the strongest per frame (bounds the grouping's cost)
    onset_lookback_ms: 90      # ours: a peak's rise is against its bin this long before
  # STFT (paper 1 §6: "we prefer frequency resolution over the time resolution"). Ours: 4096
  # points = 85 ms frames, 11.7 Hz bins at 48 kHz. The hop is node.cycle_ms.
  stft:
    frame_size: 4096
    window: hann               # hann | blackman
  # The room's floor. Ours: the mean of noise-like frames (Hirsch & Ehrlicher 1995), a slow rise
  # otherwise, capped at the 1.5 s minimum (Martin 2001) + 6 dB, so that it does not creep up into
  # two people talking without a pause (audition/spectrum/noise_floor.hpp).
  noise_floor:
    time_constant_ms: 300
    update_below_db: 7
    rise_db_per_s: 5
    min_window_ms: 1500
    min_sub_windows: 5
    min_smoothing_ms: 75
    cap_above_min_db: 6
    min_power: 1.0e-14
  # The papers print |F_n/F0 - floor(F_n/F0)| <= 0.06 ("determined by trial and error"); we measure
  # the distance to the NEAREST integer, since floor() rejects overtones just below a multiple.
  harmonicity_tolerance: 0.06
  # Harmonic grouping (ours, audition/harmonics/harmonics.hpp): speech F0 range, a group needs 3
  # harmonics, several groups (talkers) per frame. masked_slots_not_missing: whether a slot that
  # holds another group's peak is spared the missing penalty (off; harmonics_config.hpp says why).
  harmonics:
    f0_min_hz: 80
    f0_max_hz: 400
    min_harmonics: 3
    max_harmonic_number: 40
    max_subharmonic: 3
    missing_harmonic_penalty: 0.5
    masked_slots_not_missing: false
    prior_bonus: 1.0
    prior_tolerance: 0.15
    min_score: 2.0
    max_lowest_harmonic: 3
    min_f0_separation: 0.15
    max_groups: 4
    # ours: where two or more directions are heard (localization.direction_clusters), the
    # estimator seeks at most this many F0s in each direction's part of the spectrum
    max_f0s_per_direction: 2
    # Where the F0 candidates come from: peaks (each free peak / 1..max_subharmonic, the best
    # comb greedily) or salience: first the F0s a multi-F0 estimator finds on the spectrum above
    # the floor (Klapuri 2006, audition/harmonics/multi_f0.hpp), then the peak search on the
    # peaks they left. salience: its groups' F0 is the voice's more often in a room.
    f0_candidates: salience
    salience:
      alpha_hz: 27             # Klapuri 2006, Eq. (4), for 93 ms frames (ours are 85 ms)
      beta_hz: 320
      whitening_nu: 0.33       # §2.1
      cancellation: 0.89       # d, §2.3
      polyphony_gamma: 0.70    # §2.4
      tau_step_samples: 0.5    # §2.2
  # F0 tracks (ours): a group continues a track within 15 % of its F0; the interaural evidence
  # sums the track's last 240 ms (integrating over time, issue 4 step 5).
  tracks:
    continuity_tolerance: 0.15
    max_gap_frames: 2
    evidence_window_ms: 240
  # The voiced-speech gate (ours): 3 frames, 12 dB over the floor, a 3 dB onset rise.
  voicing:
    min_track_frames: 3
    min_snr_db: 12
    onset_min_rise_db: 3
    onset_frames: 3
    # ours: when a track passes the gate, its frames held back before it (no older than this)
    # are emitted too, each with its own capture time: the first 60 ms of every voiced run. Kept
    # well inside the association's 200 ms delay window (config/association.yaml delay_ms).
    hold_back_ms: 100
  separation:
    half_width_bins: 2         # ours: a Hann main lobe, > 99 % of each partial's energy
  # Active audition (issue 4 step 6): while the body turns the motor is loud in the mics.
  motor_noise:
    moving_above_deg_s: 1      # ours: a slower body makes no audible motor noise
    # ours: a motor that reports its drive (sig-motor) runs while |pwm_duty| is above this; its
    # velocity at rest is potentiometer noise. Below the 0.085 duty that overcomes the gearbox's
    # friction (config/motor.yaml ks_duty) the body does not turn; replayed yaws use the velocity.
    driven_above_pwm_duty: 0.05
    state_timeout_ms: 500      # ours: 5 motor cycles (100 ms, both papers) without a state
    nlms_taps: 32              # ours, 4 channels: NLMS per ear on the two inner mics
    nlms_step: 0.02            # ours: ~70 ms time constant; misadjustment ~1 %
    two_channel_margin_db: 6   # ours, 2 channels: a peak must beat the motor's spectrum by this
    two_channel_time_constant_ms: 300
    # ours, 2 channels: the motor's spectrum is kept per band of the body's speed this wide
    # (deg/s; 0 = one for every speed): its whine and level follow the speed, and a body that
    # speeds up and slows down within a second would never let one spectrum learn it
    # (audition/pipeline/motor_noise_templates.hpp)
    two_channel_speed_band_deg_s: 20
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
    # hypotheses with the same head model. harmonic_srp (ours): each harmonic group's own
    # steered response (harmonic_srp below), robust in reverberation where Eq. (1) is not.
    # The default is harmonic_srp: a robot hears people in rooms, and there it is far better than
    # Eq. (1) (RT60 0.2 s: more blocks within +-10 deg, half the mean error; the RT60 0.4 s demo
    # scene: 2.5 x the events within +-10 deg); it errs about 1 deg more on average than Eq. (1)
    # only in a nearly dead room (RT60 0.1 s). Figures: tests/audition/app/test_accuracy_one_talker.
    # `paper` is the method as printed.
    method: harmonic_srp
    # The IPD P_h(theta, f) of each hypothesis. epipolar: the papers' auditory epipolar geometry,
    # path difference r(theta + sin theta) (real heads delay low frequencies about 1.5 x more,
    # Kuhn 1977); free_field: d sin theta; sphere (ours): exact rigid-sphere scattering (Duda &
    # Martens 1998), phase and level per frequency; sofa (ours): measured HRTFs; calibration (ours):
    # a table measured on the robot from a source at known directions. sphere by default (ours):
    # it predicts real heads' low-frequency delays and their level differences, which harmonic_srp
    # steers too (the demo scene: 56 % of events within +-10 deg against 55 % with epipolar).
    head_model: sphere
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
    # Direction clusters (ours, audition/localization/direction_clusters.hpp): each spectral
    # peak is steered on its own (the harmonic_srp steered power, one bin) and votes for its
    # directions; the largest vote sums of the last time_constant_ms, min_separation_deg apart,
    # with min_share of the first's votes, are the directions heard. With two or more, each peak
    # belongs to the one it fits by margin better than any other, the multi-F0 estimator runs on
    # each direction's part of the spectrum, each F0 collects its direction's peaks, and a
    # track's comb evidence sums only its frames from one direction: two people talking at once
    # are grouped and located apart. While the body turns the directions move: no split, and
    # the votes start again when it stops. Ours: measured on the two-talker scenes of
    # tests/audition/app/test_two_talkers.cpp (audition/README.md).
    direction_clusters:
      enabled: true
      time_constant_ms: 240      # ours: the F0 tracks' evidence window
      min_separation_deg: 20     # ours: two talkers are >= 40 deg apart in the issue's test
      min_share: 0.3
      margin: 0.2                # ours: steered power lies in [-1, 1]
      max_directions: 3
      # ours: only peaks below the IPD band's top (ipd.max_hz, paper 2) vote; above it a
      # partial's phase fits several directions, and one talker's votes made a second direction
      vote_max_hz: 1500
      # ours: a peak votes only where a direction's steered power reaches this (1 = the model
      # exactly); measured 0.8-0.95 (below 0.95 one talker alone made a second direction)
      vote_min_power: 0.95
    # ours: score(theta) = sum_h w_h s_h(theta) / sum_h w_h over the group's harmonics h, s_h the
    # normalised steered power of the head model's two-ear response at f_h against harmonic h's
    # 2 x 2 spectral matrix summed over the F0 track (evidence_window_ms), w_h = coherence^k.
    harmonic_srp:
      min_hz: 90                 # ours: the paper's peak band
      max_hz: 3000               # no phase unwrapping: harmonics above the IPD limit count too
      # coherence: w = (|sum C| / sqrt(sum P_L sum P_R))^k, the direct sound keeps a harmonic's
      # interaural phase steady over the track, reverberation and other voices make it wander;
      # equal: the plain phase transform. No 1/f weight (it favours the least telling harmonics).
      weighting: coherence
      coherence_exponent: 2      # ours: 1-2 measured alike; 4 and more trust too few harmonics
      # comb: the STFT bins at every multiple n F0 of the group's F0 (the strongest within
      # +-comb_search_bins), so harmonics the peak picker missed still count; peaks: only those
      # the peak picker found.
      evidence: comb
      comb_search_bins: 1        # ours: 1 bin (11.7 Hz) absorbs a 0.4 % F0 error at 3 kHz
      # ours: each harmonic sums its bin +-2 bins, the main lobe of the Hann window (stft.window):
      # a steady partial has one interaural phase over its lobe, so the lobe adds its energy
      # against noise and room, not another direction (0 = the bin alone)
      comb_lobe_bins: 2
      # ours: where two or more directions are heard (direction_clusters), a comb slot whose lobe
      # holds a spectral peak that is not this group's harmonic there (another group's, another
      # direction's, or one off n F0 by more than the harmonicity tolerance) is left out of that
      # frame: the other voice's partial steers the group to the other talker.
      comb_skip_foreign_peaks: true
      # Steer the head model's interaural level too (its IID, from the same sphere / SOFA /
      # calibration table; 0 for epipolar and free field), not only its phase: tells the sides
      # apart where few harmonics leave phase-only lobes.
      interaural_level: true
      # Precedence (comb only): a frame's harmonic counts with max(onset_floor, 1 - P(lookback
      # ago) / P(now)), so that rising (direct) sound outweighs the steady or decaying room.
      # Ours, off (floor 1): floors 0.02-0.3 measured no better on the RT60 0.4 s demo scene.
      onset_lookback_ms: 90      # ours: the peaks' onset lookback
      onset_floor: 1
      # Ours: each group's response is (comb + w x full band) / (1 + w), the full band being
      # GCC-PHAT's evidence (every bin of gcc_phat.min_hz..max_hz over the evidence window, the
      # same head model); from frames where two or more directions are heard only the bins of
      # the peaks heard from the group's; not while the body turns. In a room a steady partial
      # keeps a stable but wrong interaural phase (direct sound plus the walls' reflections)
      # that its coherence cannot show; over the whole band those errors differ bin by bin and
      # average out. 1: both count alike (not fitted). Measured 2026-12-15, comb alone -> w = 1,
      # events within +-10 deg of a talker (sig-scene renders, KEMAR head, sphere model): one
      # talker at 0..+-90 deg in a 6 x 5 m room, RT60 0.4 s 58 -> 64 %, 0.2 s 71 -> 75 %; two
      # talkers at once there 65 -> 82 % (0.4 s), 89 -> 95 % (0.2 s); the paper-2 demo scene
      # 63 -> 68 %; paper 1's three scenes 83 -> 86, 89 -> 91, 91 -> 98 %. Both talkers reported
      # in a block, tests/audition/app/test_two_talkers: 6 of 8 conditions up (the held-out
      # pairs' sphere scenes at 20 dB 51 -> 43 %), false sources 83 -> 23; the one-talker MAE
      # within -0.8..+0.4 deg of before (test_accuracy_one_talker has the figures).
      full_band_weight: 1
    sphere:
      source_distance_m: 0       # ours: 0 = plane wave (far source), else a point source there
      frequency_step_hz: 10      # ours: table step; linear interpolation errs < 1e-4 rad
    sofa:
      path: /usr/share/libmysofa/MIT_KEMAR_normal_pinna.sofa  # Debian libmysofa1 (DATA.md)
      elevation_deg: 0           # the horizontal plane the hypotheses lie in
      fft_size: 4096             # ours: 11.7 Hz bins at 48 kHz, longer than the 557-tap HRIRs
    calibration:
      path: ~                    # ours: a table file (format in measured_tables.hpp)
