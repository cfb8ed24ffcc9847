#include "sigtrack/association/association_config.hpp"

namespace sigtrack::association {

AssociationSettings load_association_settings(const config::Section& a) {
  AssociationSettings s;
  auto& in = s.intake;
  auto& f = s.formation;
  auto& r = s.association;
  auto& d = s.deassociation;
  in.short_term_memory_ms =
      a.get_in_range<double>("short_term_memory_ms", in.short_term_memory_ms, 1.0, 6e5);
  in.delay_ms = a.get_in_range<double>("delay_ms", in.delay_ms, 0.0, 6e5);
  if (in.delay_ms >= in.short_term_memory_ms)
    throw a.error("delay_ms", "the processing delay must be shorter than short_term_memory_ms (" +
                                  std::to_string(in.short_term_memory_ms) + ")");
  r.sync_interval_ms = a.get_in_range<double>("sync_interval_ms", r.sync_interval_ms, 1.0, 1e5);
  f.stream_keepalive_ms =
      a.get_in_range<double>("stream_keepalive_ms", f.stream_keepalive_ms, 0.0, 6e5);
  f.active_max_gap_ms = a.get_in_range<double>("active_max_gap_ms", f.active_max_gap_ms, 0.0, 6e5);
  s.publish_tentative_streams =
      a.get<bool>("publish_tentative_streams", s.publish_tentative_streams);
  if (const auto y = a.optional_section("body_yaw")) {
    in.motor.regression_states_each_side = y->get_in_range<int>(
        "regression_states_each_side", in.motor.regression_states_each_side, 1, 50);
    in.motor.max_extrapolation_ms =
        y->get_in_range<double>("max_extrapolation_ms", in.motor.max_extrapolation_ms, 0.0, 6e5);
  }
  if (const auto sf = a.optional_section("stream_formation")) {
    f.sound_max_azimuth_diff_deg = sf->get_in_range<double>(
        "sound_max_azimuth_diff_deg", f.sound_max_azimuth_diff_deg, 0.0, 180.0);
    in.sound_refine_window_deg =
        sf->get_in_range<double>("sound_refine_window_deg", in.sound_refine_window_deg, 0.0, 180.0);
    using MotorNoiseSound = IntakeSettings::MotorNoiseSound;
    if (sf->has("sound_drop_motor_noise"))
      throw sf->error("sound_drop_motor_noise",
                      "renamed: sound_motor_noise: drop (was true), keep (was false) or join");
    const char* const current = in.sound_motor_noise == MotorNoiseSound::kDrop   ? "drop"
                                : in.sound_motor_noise == MotorNoiseSound::kJoin ? "join"
                                                                                 : "keep";
    const std::string motor_noise =
        sf->get_choice("sound_motor_noise", current, {"keep", "join", "drop"});
    in.sound_motor_noise = motor_noise == "drop"   ? MotorNoiseSound::kDrop
                           : motor_noise == "join" ? MotorNoiseSound::kJoin
                                                   : MotorNoiseSound::kKeep;
    f.harmonic_tolerance =
        sf->get_in_range<double>("harmonic_tolerance", f.harmonic_tolerance, 0.0, 0.5);
    f.max_harmonic_number =
        sf->get_in_range<int>("max_harmonic_number", f.max_harmonic_number, 1, 32);
    f.face_max_distance_m =
        sf->get_in_range<double>("face_max_distance_m", f.face_max_distance_m, 0.0, 100.0);
    f.face_id_max_rank = sf->get_in_range<int>("face_id_max_rank", f.face_id_max_rank, 1, 100);
    f.face_unknown_matches_any =
        sf->get<bool>("face_unknown_matches_any", f.face_unknown_matches_any);
    f.speaker_established_events =
        sf->get_in_range<int>("speaker_established_events", f.speaker_established_events, 1, 1000);
    f.speaker_clear_vote_ratio =
        sf->get_in_range<double>("speaker_clear_vote_ratio", f.speaker_clear_vote_ratio, 0.0, 1e6);
    f.speaker_wakes_on_best_name =
        sf->get<bool>("speaker_wakes_on_best_name", f.speaker_wakes_on_best_name);
    f.face_range_tolerance_rel =
        sf->get_in_range<double>("face_range_tolerance_rel", f.face_range_tolerance_rel, 0.0, 10.0);
    f.stereo_max_distance_m =
        sf->get_in_range<double>("stereo_max_distance_m", f.stereo_max_distance_m, 0.0, 100.0);
    if (const auto c = sf->optional_section("confirm_events")) {
      f.sound_confirm_events = c->get_in_range<int>("sound", f.sound_confirm_events, 1, 1000);
      f.face_confirm_events = c->get_in_range<int>("face", f.face_confirm_events, 1, 1000);
      f.speaker_confirm_events = c->get_in_range<int>("speaker", f.speaker_confirm_events, 1, 1000);
      f.stereo_confirm_events = c->get_in_range<int>("stereo", f.stereo_confirm_events, 1, 1000);
    }
    f.position_fit_ms = sf->get_in_range<double>("position_fit_ms", f.position_fit_ms, 0.0, 6e4);
    f.min_slope_span_ms =
        sf->get_in_range<double>("min_slope_span_ms", f.min_slope_span_ms, 0.0, 6e4);
    f.max_extrapolation_ms =
        sf->get_in_range<double>("max_extrapolation_ms", f.max_extrapolation_ms, 0.0, 6e4);
    f.label_recency_gain_per_s =
        sf->get_in_range<double>("label_recency_gain_per_s", f.label_recency_gain_per_s, 0.0, 1e3);
    f.merge_duplicates = sf->get<bool>("merge_duplicates", f.merge_duplicates);
    f.absorb_tentative_duplicates =
        sf->get<bool>("absorb_tentative_duplicates", f.absorb_tentative_duplicates);
    f.sound_slope_prior = sf->get<bool>("sound_slope_prior", f.sound_slope_prior);
    f.duplicate_quick_ticks =
        sf->get_in_range<int>("duplicate_quick_ticks", f.duplicate_quick_ticks, 0, 1000);
    f.sound_streams_by_place = sf->get<bool>("sound_streams_by_place", f.sound_streams_by_place);
    f.duplicate_gate_factor =
        sf->get_in_range<double>("duplicate_gate_factor", f.duplicate_gate_factor, 1.0, 10.0);
    f.reliability_age_ms =
        sf->get_in_range<double>("reliability_age_ms", f.reliability_age_ms, 0.0, 6e5);
    if (const auto fb = sf->optional_section("front_back")) {
      f.resolve_front_back = fb->get<bool>("resolve", f.resolve_front_back);
      f.front_back_window_ms =
          fb->get_in_range<double>("window_ms", f.front_back_window_ms, 0.0, 6e4);
      f.front_back_min_yaw_span_deg =
          fb->get_in_range<double>("min_yaw_span_deg", f.front_back_min_yaw_span_deg, 0.0, 360.0);
      f.front_back_direction_sd_deg =
          fb->get_in_range<double>("direction_sd_deg", f.front_back_direction_sd_deg, 0.01, 90.0);
      f.front_back_walker_speed_sd_deg_s = fb->get_in_range<double>(
          "walker_speed_sd_deg_s", f.front_back_walker_speed_sd_deg_s, 0.01, 1000.0);
      f.front_back_decision_margin =
          fb->get_in_range<double>("decision_margin", f.front_back_decision_margin, 0.0, 1e6);
      f.front_back_memory_ms =
          fb->get_in_range<double>("memory_ms", f.front_back_memory_ms, 0.0, 6e5);
    }
  }
  if (const auto ar = a.optional_section("association_rules")) {
    r.window_ms = ar->get_in_range<double>("window_ms", r.window_ms, 1.0, 6e5);
    if (r.window_ms < r.sync_interval_ms)
      throw ar->error("window_ms", "the association window must hold at least one sync tick (" +
                                       std::to_string(r.sync_interval_ms) + " ms)");
    r.min_close_fraction =
        ar->get_in_range<double>("min_close_fraction", r.min_close_fraction, 0.0, 1.0);
    r.sound_face_max_azimuth_diff_deg = ar->get_in_range<double>(
        "sound_face_max_azimuth_diff_deg", r.sound_face_max_azimuth_diff_deg, 0.0, 180.0);
    r.face_stereo_max_distance_m = ar->get_in_range<double>(
        "face_stereo_max_distance_m", r.face_stereo_max_distance_m, 0.0, 100.0);
    r.stereo_sound_max_azimuth_diff_deg = ar->get_in_range<double>(
        "stereo_sound_max_azimuth_diff_deg", r.stereo_sound_max_azimuth_diff_deg, 0.0, 180.0);
    r.check_location_on_name_association =
        ar->get<bool>("check_location_on_name_association", r.check_location_on_name_association);
    r.publish_joining = ar->get<bool>("publish_joining", r.publish_joining);
    r.merge_coinciding = ar->get<bool>("merge_coinciding", r.merge_coinciding);
    r.voice_memory = ar->get<bool>("voice_memory", r.voice_memory);
    r.speaker_follows_live_sound =
        ar->get<bool>("speaker_follows_live_sound", r.speaker_follows_live_sound);
    r.speaker_follows_sound_near_seen_place = ar->get<bool>(
        "speaker_follows_sound_near_seen_place", r.speaker_follows_sound_near_seen_place);
    r.live_member_replaces_dormant =
        ar->get<bool>("live_member_replaces_dormant", r.live_member_replaces_dormant);
    r.identity_memory_ms =
        ar->get_in_range<double>("identity_memory_ms", r.identity_memory_ms, 0.0, 8.64e7);
    r.identity_min_vote_ratio =
        ar->get_in_range<double>("identity_min_vote_ratio", r.identity_min_vote_ratio, 1.0, 1e6);
    r.identity_from_speaker = ar->get<bool>("identity_from_speaker", r.identity_from_speaker);
    r.identity_speaker_min_events = ar->get_in_range<int>("identity_speaker_min_events",
                                                          r.identity_speaker_min_events, 1, 1000);
    r.identity_by_place = ar->get<bool>("identity_by_place", r.identity_by_place);
    r.identity_by_place_unheard =
        ar->get<bool>("identity_by_place_unheard", r.identity_by_place_unheard);
  }
  if (const auto de = a.optional_section("deassociation")) {
    d.missing_ms = de->get_in_range<double>("missing_ms", d.missing_ms, 0.0, 6e5);
    d.max_azimuth_diff_deg =
        de->get_in_range<double>("max_azimuth_diff_deg", d.max_azimuth_diff_deg, 0.0, 180.0);
    d.diverged_ms = de->get_in_range<double>("diverged_ms", d.diverged_ms, 0.0, 6e5);
  }
  return s;
}

}  // namespace sigtrack::association
