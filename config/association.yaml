# sig-association: streams from events, and association of streams (paper 1, 4.3; paper 2, 3.5).
# Numbers from the papers cite their place; the others say they are ours, and why.
# Every key is read by association/engine/association_config.cpp; an unknown key is an error.
node:
  name: association
  cycle_ms: 100                # both papers: "streams are synchronized every 100 msec"
  status_interval_ms: 1000     # ours
  deployment: deployment.yaml

association:
  short_term_memory_ms: 2000   # "events are stored in the short-term memory and kept only for 2 seconds"
  # "events in world coordinates are obtained with 200 ms delay" (paper 2 3.5). Per deployment it
  # must cover the slowest sensor's latency plus the network's delay and jitter; later events are
  # dropped and counted (too_late_events in every snapshot).
  delay_ms: 200
  sync_interval_ms: 100        # streams compared on a common 100 ms grid; one snapshot per tick
  stream_keepalive_ms: 500     # "a stream is terminated if there is no event ... for more than 500 ms"
  active_max_gap_ms: 250       # ours: state ACTIVE while the last event is this recent (slowest cycle 200 ms)
  publish_tentative_streams: false  # ours: streams with fewer than confirm_events events stay internal

  # Body yaw at an event's capture time: interpolated from motor events by linear regression.
  body_yaw:
    regression_states_each_side: 1   # ours: the line through the bracketing states (clean potentiometer)
    max_extrapolation_ms: 200        # ours: two motor cycles past the last state, then flagged

  stream_formation:
    sound_max_azimuth_diff_deg: 10   # "within the range of +-10 degree and with common F0"
    sound_refine_window_deg: 5       # ours: peak interpolated with the best's 5-degree grid neighbours
    sound_motor_noise: drop          # ours: sound heard while the motor ran: keep | join | drop
                                     # (join: it may continue a confirmed stream, never start one).
                                     # With two ears much of it is the motor itself (types.hpp has
                                     # the figures); the library keeps it, for a sensor that hears
                                     # as well then (e.g. sig-sound's 4-channel cancellation: join)
    harmonic_tolerance: 0.06         # the audition's harmonicity tolerance (DESIGN.md)
    max_harmonic_number: 4           # ours: F0s related as n:1 for n <= 4 count as "common F0"
    face_max_distance_m: 0.40        # same face ID within 40 cm ("human motion ... less than 4 m/sec")
    face_id_max_rank: 2              # ours: the stream's ID may be the event's runner-up (an ID error)
    # Ours: an unrecognised face ("unknown") joins the face stream at its place, and a stream of
    # unknown faces a named one (types.hpp): sig-face names a face in some frames and not in
    # others. Offline, 43 closed-loop recordings: mean MOTA 0.387 -> 0.447 (up in 27, down in 1).
    face_unknown_matches_any: true
    speaker_established_events: 4    # ours: a speaker stream with 4 events keeps to its speaker
    speaker_clear_vote_ratio: 2      # ours: ...unless its best name has < 2x its runner-up's votes
    # Ours: a dormant speaker stream (its speaker fell silent) is woken only by an event naming it
    # best, not as runner-up (types.hpp). Event-level replays, 32 draws: ID switches 35 -> 17,
    # mean MOTA 0.9455 -> 0.9479 (5 degree sound); 66 -> 48, 0.9142 -> 0.9162 (7 degree); 16
    # closed-loop recordings: one changes (0.524 -> 0.514).
    speaker_wakes_on_best_name: true
    face_range_tolerance_rel: 0.2    # ours: face gates widen along the line of sight by 20 % of the distance
    stereo_max_distance_m: 0.40      # paper 2: "within 40 cm"
    confirm_events:                  # ours: events before a stream stands for a person
      sound: 6                       #   (a false alarm is one event; an outlier tail a few)
      face: 2
      speaker: 1                     #   one speaker at a time: no false alarms to fear
      stereo: 3
    position_fit_ms: 500             # ours: regression line over the last 0.5 s of a stream's events
    min_slope_span_ms: 300           # ours: shorter spans give the mean, not a line
    max_extrapolation_ms: 100        # ours: follow the line one sync cycle past the last event
    # Ours: a sound stream's line has the walker's speed prior on its slope (front_back's
    # direction_sd_deg and walker_speed_sd_deg_s; types.hpp): least squares over a young stream's
    # few events swings it 10-20 degrees off a still talker. Event-level replays, 32 draws, mean
    # MOTA 0.9457 -> 0.9455 (5 degree sound), 0.9040 -> 0.9142 (7 degree); 16 closed-loop
    # recordings 0.434 -> 0.430 (association/README.md).
    sound_slope_prior: true
    label_recency_gain_per_s: 0.5    # ours: "a later connected event has higher belief" (paper 2)
    merge_duplicates: true           # ours: sound/face streams side by side > 50 % of 1 s are one
    duplicate_gate_factor: 1.5       # ours: "side by side" = within 1.5 x the formation gates
    duplicate_quick_ticks: 2         # ours: one voice (F0 1:1) side by side 2 ticks in a row: at once
    # Ours: when a sound stream is confirmed, the tentative streams of its voice (F0 1:1) within
    # the duplicate gate are its events too (types.hpp): a voice's first +-5 degree events may start
    # two streams one gate apart that split them. Event-level replays: four-in-turn 0.917 / 0.950 /
    # 2 switches -> 0.930 / 0.964 / 0; 32 draws, mean MOTA 0.9450 -> 0.9457 (5 degree sound),
    # 0.8995 -> 0.9040 (7 degree).
    absorb_tentative_duplicates: true
    sound_streams_by_place: true     # ours: a frame's extra groups beside its stream's event are
                                     # absorbed; side by side is one source whatever the F0s (real
                                     # grouping splits one voice into groups of unrelated F0s)
    reliability_age_ms: 1000         # ours: "the most reliable candidate": older streams, up to 1 s
    # Ours: two ears hear a sound at body azimuth t and at its mirror +-180 - t alike. While the
    # body turns, the two world tracks differ (the wrong one runs at twice the turn's speed past a
    # still source); the one a walker explains better wins by decision_margin (types.hpp). A track
    # puts each event on its candidate nearer the track, so a source carried across +-90 stays on it.
    front_back:
      resolve: true
      window_ms: 3000              # ours: the papers' 3 s (de-association): a whole turn and its ends
      min_yaw_span_deg: 10         # ours: two 5-degree grid steps of turning in the window
      direction_sd_deg: 5          # ours: the papers' +-10 degree for sound as two sd
      walker_speed_sd_deg_s: 20    # ours: 0.7 m/s across the line of sight at 2 m
      decision_margin: 9           # ours: a likelihood ratio of e^4.5 (about 90:1)
      # A voice back where it was: a new sound stream whose mirror (not its front reading) is
      # where a stream of the same voice found behind ended within memory_ms starts behind
      # (ours: a pause between turns of a conversation; 0: off).
      memory_ms: 10000

  # Two streams are associated when close "for more than 50% of the 1 sec period".
  association_rules:
    window_ms: 1000
    min_close_fraction: 0.5
    sound_face_max_azimuth_diff_deg: 10     # paper 2: Sound - Face, +-10 degree
    face_stereo_max_distance_m: 0.10        # paper 2: Face - Stereo Vision, 10 cm
    stereo_sound_max_azimuth_diff_deg: 10   # paper 2: Stereo Vision - Sound, +-10 degree
    check_location_on_name_association: true  # ours: no name association across > 30 degrees
    # Ours: a young stream within the gate of an older one it may be associated with is published
    # as joining it (joining_id: the same person, not a second one) while the 50 %-of-1 s rule
    # accumulates, for at most window_ms from its first such tick; then it is its own track again.
    publish_joining: true
    # Ours: two association streams of one person side by side (types.hpp) are merged: a stale
    # face or a voice's second sound stream kept them apart in the closed loop.
    merge_coinciding: true
    # Ours: no memory of a departed sound member's F0 (types.hpp): one voice's groups carry F0s
    # 2-4x the voice's on real grouping, so the memory kept the person's next voice stream out.
    voice_memory: false
    # Ours: a live speaker stream whose association has only dormant located members takes the
    # live sound stream in its dormant sound member's place (types.hpp): the voice heard now is
    # the live one. Offline, 43 closed-loop recordings of the bundled scenes: mean MOTA 0.301 ->
    # 0.345 (up in 29, down in 9); the event-level replays do not change.
    speaker_follows_live_sound: true
    # Ours: ... but where the association holds a dormant face or stereo member, only a sound
    # stream within deassociation.max_azimuth_diff_deg of that seen place (types.hpp). 32
    # event-level draws: ID switches 13 -> 11 (5 deg sound), the aim met on 27 -> 28; 28
    # closed-loop recordings: switches 269 -> 252, IDF1 0.563 -> 0.567, MOTA 0.443 -> 0.440.
    speaker_follows_sound_near_seen_place: true
    # Ours: when the lower-level rule associates two live streams whose associations both hold a
    # member of one type, live on one side and dormant on the other, the dormant one leaves
    # (types.hpp). Offline, the same 43 recordings: mean MOTA 0.345 -> 0.387 (up in 33, down in 4).
    live_member_replaces_dormant: true
    # Ours: a new track named by the face an ended track carried up to this long ago takes the
    # ended track's id (re-identification of a person who was silent and out of sight; 0: off).
    identity_memory_ms: 60000
    identity_min_vote_ratio: 2     # ours: a face names a track when its name has 2x the runner-up's votes
    identity_from_speaker: true    # ours: a speaker stream names a track no face names (same ratio)
    identity_speaker_min_events: 2 # ours: ...once it has 2 events (one speaker-ID event misleads)
    # Ours: before a name tells, a new track takes the id of the one ended named track whose last
    # position is within the sound-face gate and whose voice (F0 1:1) or face ID it has.
    identity_by_place: true
    # Ours: ...and a new voice the id of such a track never heard (seen only) at its place
    # (types.hpp). Event-level replays, 32 draws: ID switches 17 -> 13 (5 degree sound), 48 -> 44
    # (7 degree); 16 closed-loop recordings: 152 -> 144, mean IDF1 0.547 -> 0.554.
    identity_by_place_unheard: true

  # Paper 1: deassociated when one side "has not been found for more than 3 sec", or when the
  # directions differ by "more than 30 degree for 3 sec".
  deassociation:
    missing_ms: 3000
    max_azimuth_diff_deg: 30
    diverged_ms: 3000
