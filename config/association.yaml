# sig-association: streams from events, and association of streams (paper 1, 4.3; paper 2, 3.5).
# Numbers from the papers cite their place; the others say they are ours, and why.
node:
  name: association
  cycle_ms: 100                # both papers: "streams are synchronized every 100 msec"
  status_interval_ms: 1000     # ours
  deployment: deployment.yaml

association:
  short_term_memory_ms: 2000   # "events are stored in the short-term memory and kept only for 2 seconds"
  delay_ms: 200                # "events in world coordinates are obtained with 200 ms delay"
  sync_interval_ms: 100        # streams compared on a common 100 ms grid
  stream_keepalive_ms: 500     # "a stream is terminated if there is no event ... for more than 500 ms"
  # Body yaw at an event's capture time: interpolated from motor events by linear regression.
  stream_formation:
    sound_max_azimuth_diff_deg: 10   # "within the range of +-10 degree and with common F0"
    face_max_distance_m: 0.40        # same face ID within 40 cm ("human motion ... less than 4 m/sec")
    stereo_max_distance_m: 0.40      # paper 2: "within 40 cm"
  # Two streams are associated when close "for more than 50% of the 1 sec period".
  association_rules:
    window_ms: 1000
    min_close_fraction: 0.5
    sound_face_max_azimuth_diff_deg: 10     # paper 2: Sound - Face, +-10 degree
    face_stereo_max_distance_m: 0.10        # paper 2: Face - Stereo Vision, 10 cm
    stereo_sound_max_azimuth_diff_deg: 10   # paper 2: Stereo Vision - Sound, +-10 degree
  # Paper 1: deassociated when one side "has not been found for more than 3 sec", or when the
  # directions differ by "more than 30 degree for 3 sec".
  deassociation:
    missing_ms: 3000
    max_azimuth_diff_deg: 30
    diverged_ms: 3000
