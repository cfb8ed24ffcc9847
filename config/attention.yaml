# sig-attention: focus-of-attention control (paper 1, 4.4; paper 2, 3.6).
# Numbers from the papers cite their place; the others say they are ours, and why.
# Any key can be overridden on the command line: sig-attention --attention.focus_hold_ms 2000
node:
  name: attention
  cycle_ms: 100                # ours: the papers give no cycle; association's 100 ms sync grid
  status_interval_ms: 1000     # ours
  deployment: deployment.yaml

attention:
  # "An auditory stream has the highest priority, an associated stream has the second priority,
  # and a visual stream has the third priority." (paper 1, 4.4; paper 2, 3.6). Used when a focus
  # is taken from nothing or lost, and for a new stream challenging the focus.
  priority: [sound, associated, visual]
  # Paper 1, 4.4 step 3: once the focused association has lacked a side for focus_hold_ms, "(a)
  # focus of attention changes to one of associated streams, (b) if no associated stream is
  # found, ... to one of auditory streams, (c) otherwise ... to one of visual streams". The paper
  # gives this order for step 3 itself; it differs from `priority` on purpose.
  release_priority: [associated, sound, visual]
  # Rule 3: when a side of the focused association stream is gone "for a particular time, say
  # 3 seconds, the focus of attention may change".
  focus_hold_ms: 3000
  # Rule 4: "In turning the body ... focus of attention keeps the same even if a new associated
  # stream is generated."
  keep_focus_while_turning: true
  # Rule 4's "turning": the focus is a sound only and the body is farther than this from the
  # commanded yaw (ours: half the 10 deg sound gate; the body is then on the sound's direction).
  on_target_deg: 5.0
  # ... and the body still moves: a body slower than stall_velocity_deg_s for stall_ms after the
  # last target change is stopped (e.g. at its yaw limit) and no longer "turning" (ours).
  stall_velocity_deg_s: 2.0
  stall_ms: 500
  # A new sound within this of the focus's direction is the focus's own source, not a new one
  # to turn to (ours: the papers' +-10 deg sound gate, paper 2, 3.5).
  same_direction_deg: 10.0
  # Hysteresis (ours; the papers' "smooth human tracking in spite of fine vibration of stream
  # direction", paper 2, 4): a challenger must be the winner for switch_confirm_ms without a
  # break before the focus moves to it (3 sync ticks), and after a change the focus is kept for
  # at least min_dwell_ms against a stream from elsewhere. A focus that ends is replaced at once.
  switch_confirm_ms: 300
  min_dwell_ms: 1000
  # The commanded yaw follows the focus's direction only when it moved more than this (ours:
  # well under the +-10 deg sound gate, well over the sync-to-sync jitter of a face stream).
  target_deadband_deg: 2.0
  # A stream is attended only once its events span this long (last event - start), so that a
  # lone false alarm (a 500 ms keep-alive stream of one event) does not turn the head (ours: two
  # face cycles of paper 2, Table 2; five sound cycles). Association streams always count.
  min_stream_span_ms: 150
  # Step 2 holds an association while one of its sides still gets events; with none left (a
  # talker heard, not seen, who stopped) the focus goes elsewhere once that has lasted this long
  # (ours: longer than a pause between phrases, which leaves the sound member dormant after its
  # 500 ms keep-alive), first to what observes somebody at the association's place. A focus
  # stream that ends is replaced at once, also by what is at its place first.
  unobserved_release_ms: 1000
  # Active audition (paper 1, 1: "active audition ... to improve perception"; the numbers are
  # ours). Two ears hear a source behind the ears' axis at its front image; sig-association tells
  # the two apart once the body has turned front_back_min_yaw_span_deg (10 deg) while the source
  # is heard, and marks a sound stream front_back_unresolved until then. When the focus needs no
  # turn (on target, or the body stopped at its yaw limit) and an attendable sound-only stream is
  # unresolved, the head turns probe_deg one way and back about where it is: 15 deg so that a
  # body at its limit, which can turn only one way, still turns more than 10 deg. Each leg ends
  # once the body has stood still for stall_ms. The streams a probe of probe_max_ms left
  # unresolved (a talker who fell silent, a source on the side line where front and back meet)
  # are not probed again. 0 turns it off. sig-association asks for it only
  # when it hears while the body turns (sound_motor_noise keep or join: a head whose motor noise
  # is cancelled); with config/association.yaml's drop, for sig-sound's two ears, it never does.
  probe_deg: 15.0
  probe_max_ms: 4000
