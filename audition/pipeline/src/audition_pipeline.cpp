#include "sigtrack/audition/audition_pipeline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

#include "sigtrack/audition/direction_clusters.hpp"
#include "sigtrack/audition/f0_tracks.hpp"
#include "sigtrack/audition/localizer.hpp"
#include "sigtrack/audition/motor_noise_templates.hpp"
#include "sigtrack/audition/peaks.hpp"
#include "sigtrack/audition/separation.hpp"
#include "sigtrack/audition/stft.hpp"

namespace sigtrack::audition {

AuditionConfig load_audition_config(const config::Section& audition, double cycle_ms,
                                    const std::filesystem::path& /*config_dir*/) {
  AuditionConfig c;
  c.spectrum = load_spectrum_config(audition, cycle_ms);
  c.harmonics = load_harmonics_config(audition);
  c.localization = load_localization_config(audition);
  if (const auto m = audition.optional_section("motor_noise")) {
    c.motor_noise.moving_above_deg_s =
        m->get_in_range<double>("moving_above_deg_s", c.motor_noise.moving_above_deg_s, 0.0, 1e3);
    c.motor_noise.driven_above_pwm_duty = m->get_in_range<double>(
        "driven_above_pwm_duty", c.motor_noise.driven_above_pwm_duty, 0.0, 1.0);
    c.motor_noise.state_timeout_ms =
        m->get_in_range<double>("state_timeout_ms", c.motor_noise.state_timeout_ms, 1.0, 1e5);
    c.motor_noise.two_channel_margin_db = m->get_in_range<double>(
        "two_channel_margin_db", c.motor_noise.two_channel_margin_db, 0.0, 60.0);
    c.motor_noise.two_channel_time_constant_ms = m->get_in_range<double>(
        "two_channel_time_constant_ms", c.motor_noise.two_channel_time_constant_ms, 1.0, 1e5);
    c.motor_noise.two_channel_speed_band_deg_s = m->get_in_range<double>(
        "two_channel_speed_band_deg_s", c.motor_noise.two_channel_speed_band_deg_s, 0.0, 1e4);
    auto& nl = c.motor_noise.canceller;
    nl.taps = m->get_in_range<std::size_t>("nlms_taps", nl.taps, 1, 4096);
    nl.step = m->get_in_range<double>("nlms_step", nl.step, 1e-6, 1.999);
  }
  return c;
}

namespace {

struct MotorSample {
  clock::Nanos time_ns = 0;  // capture time of the motor state
  bool running = false;      // the motor makes noise
  double speed_deg_s = 0.0;  // |body yaw rate|
};

}  // namespace

struct AuditionPipeline::Impl {
  AuditionConfig config;
  sources::AudioFormat format;
  Stft stft;
  PeakDetector peaks;
  HarmonicTracker tracker;
  std::shared_ptr<const InterauralModel> model;  // built once: a sphere or SOFA table takes a while
  std::unique_ptr<Localizer> localizer;
  bool gcc_phat = false;
  // harmonic_srp.full_band_weight > 0: GCC-PHAT on the same head model, whose full-band steered
  // response is mixed into each group's comb response.
  std::unique_ptr<GccPhatLocalizer> full_band_localizer;
  GccPhatLocalizer::FixedBins full_band_table;  // the model at the full band's bins
  std::optional<MotorNoiseCanceller> canceller;
  std::optional<HarmonicSeparator> separator;
  AuditionStats stats;

  // Motor states: capture time, whether the motor runs, |velocity|; ascending; a few seconds kept.
  std::deque<MotorSample> motor;

  // Two-channel motor-noise suppression: the motor's spectrum per speed band.
  std::optional<MotorNoiseTemplates> motor_templates;  // 2 channels
  std::vector<double> ears_power;                      // of the frame, for the templates

  // GCC-PHAT baseline: the full-band cross-spectra of the recent frames, summed.
  int gcc_first_bin = 0, gcc_last_bin = -1;
  std::deque<std::vector<InterauralBin>> gcc_frames;
  // Per frame of gcc_frames, per bin: the direction (deg) of the peak whose main lobe holds the
  // bin, NaN for none or an undecided peak; empty where fewer than two directions were heard.
  std::deque<std::vector<float>> gcc_bin_direction_deg;
  std::vector<float> bin_direction_deg;                  // this frame's
  std::vector<int> bin_nearest_peak, bin_peak_distance;  // scratch of label_full_band_bins
  // This frame's full-band steered responses, per direction heard (NaN: the whole band).
  std::vector<std::pair<double, std::vector<double>>> full_band_responses;
  std::size_t gcc_window_frames = 1;

  // Harmonic steered response on the comb: per F0 track, per frame of the evidence window, the
  // cross-spectra at the multiples of the group's F0 (index = harmonic number - 1).
  bool comb = false;
  struct CombFrame {
    std::uint64_t frame_index;
    std::vector<InterauralBin> harmonics;
    double source_azimuth_deg;  // the group's direction cluster; NaN for none
  };
  std::map<std::uint64_t, std::deque<CombFrame>> comb_tracks;
  // harmonic_srp.comb_skip_foreign_peaks: per bin of the frame, the group (index into the
  // frame's updates) whose harmonic the peak there is, kUnclaimedPeak, or kNoPeak.
  static constexpr int kNoPeak = -2;
  static constexpr int kUnclaimedPeak = -1;
  std::vector<int> peak_owner;
  bool skip_foreign = false;  // this frame
  std::vector<double> peak_hz;
  std::vector<int> peak_direction;  // per bin: the peak's direction (PeakSources), -1 none
  // The ears' power per bin of the last frames (newest last), for the precedence weight.
  std::deque<std::vector<double>> past_power;
  std::size_t onset_lookback_frames = 1;

  // Voicing hold-back: per track, its frames not yet voiced (at most hold_back_frames old).
  struct HeldFrame {
    F0TrackUpdate update;
    bool moving;
  };
  std::map<std::uint64_t, std::deque<HeldFrame>> held;
  std::uint64_t hold_back_frames = 0;

  // localization.direction_clusters: where each peak comes from, for the grouping.
  std::optional<DirectionClusters> clusters;
  std::vector<InterauralBin> peak_bins;
  PeakSources peak_sources;

  PeakFrame peak_frame;
  std::vector<float> ears;
  std::vector<SeparatedTrack> finished_tracks;
  std::map<std::uint64_t, SeparatedTrack> open_tracks;

  Impl(const AuditionConfig& c, const sources::AudioFormat& f)
      : config(with_channels(c)),
        format(f),
        stft(config.spectrum.stft),
        peaks(config.spectrum),
        tracker(config.harmonics, stft.frame_period_s()),
        model(make_interaural_model(config.localization)),
        localizer(make_localizer(config.localization, model)),
        gcc_phat(config.localization.method == LocalizationMethod::kGccPhat),
        comb(config.localization.method == LocalizationMethod::kHarmonicSrp &&
             config.localization.harmonic_srp.comb) {
    if (comb && config.localization.harmonic_srp.full_band_weight > 0.0) {
      LocalizationConfig full_band = config.localization;
      full_band.method = LocalizationMethod::kGccPhat;
      full_band_localizer = std::make_unique<GccPhatLocalizer>(full_band, model);
    }
    if (f.channels != 2 && f.channels != 4)
      throw std::invalid_argument(fmt::format(
          "sig-sound takes 2 channels (left, right ear) or 4 (ears + inner body microphones), "
          "not {}",
          f.channels));
    if (f.sample_rate_hz != config.spectrum.stft.sample_rate_hz)
      throw std::invalid_argument(fmt::format(
          "the input is at {} Hz; audition.sample_rate_hz expects {} Hz (resample the recording, "
          "or set --audition.sample_rate_hz {})",
          f.sample_rate_hz, config.spectrum.stft.sample_rate_hz, f.sample_rate_hz));
    if (f.channels == 4) canceller.emplace(config.motor_noise.canceller);
    if (config.localization.direction_clusters.enabled) {
      clusters.emplace(config.localization.direction_clusters, model,
                       config.localization.azimuth.azimuths_deg(), stft.frame_period_s());
    }
    const double hop_s = stft.frame_period_s();
    if (f.channels == 2) {
      MotorNoiseTemplatesConfig t;
      t.margin_db = config.motor_noise.two_channel_margin_db;
      t.time_constant_ms = config.motor_noise.two_channel_time_constant_ms;
      t.band_deg_s = config.motor_noise.two_channel_speed_band_deg_s;
      motor_templates.emplace(t, hop_s);
    }
    const double bin_hz = stft.bin_hz();
    gcc_first_bin =
        std::max(1, static_cast<int>(std::ceil(config.localization.gcc_phat_min_hz / bin_hz)));
    gcc_last_bin =
        std::min(stft.bins() - 1,
                 static_cast<int>(std::floor(config.localization.gcc_phat_max_hz / bin_hz)));
    if (full_band_localizer) {
      std::vector<double> frequencies_hz;
      for (int k = gcc_first_bin; k <= gcc_last_bin; ++k) frequencies_hz.push_back(k * bin_hz);
      full_band_table = full_band_localizer->fixed_bins(std::move(frequencies_hz));
    }
    onset_lookback_frames = std::max<std::size_t>(
        1, static_cast<std::size_t>(
               std::lround(config.localization.harmonic_srp.onset_lookback_ms / (hop_s * 1e3))));
    // The whole frames that fit in voicing.hold_back_ms (100 ms at 30 ms hops: 3).
    hold_back_frames = static_cast<std::uint64_t>(
        std::floor(config.harmonics.voicing.hold_back_ms / (hop_s * 1e3) + 1e-9));
    gcc_window_frames = std::max<std::size_t>(
        1, static_cast<std::size_t>(
               std::lround(config.harmonics.tracking.evidence_window_ms / (hop_s * 1e3))));
  }

  static AuditionConfig with_channels(AuditionConfig c) {
    c.spectrum.stft.channels = 2;  // the STFT sees the ears (cleaned, with 4 channels)
    return c;
  }

  // The first motor state after t.
  std::deque<MotorSample>::const_iterator state_after(clock::Nanos t) const {
    return std::upper_bound(motor.begin(), motor.end(), t,
                            [](clock::Nanos v, const MotorSample& s) { return v < s.time_ns; });
  }

  bool moving_at(clock::Nanos t) const {
    // The newest motor state at or before t, if recent enough, says whether the body turns.
    const auto timeout = static_cast<clock::Nanos>(config.motor_noise.state_timeout_ms * 1e6);
    const auto it = state_after(t);
    if (it == motor.begin()) {
      // No state before t: a state shortly after still tells (the network delivers late).
      if (it != motor.end() && it->time_ns - t <= timeout) return it->running;
      return false;
    }
    const auto& s = *std::prev(it);
    if (t - s.time_ns > timeout) return false;
    bool moving = s.running;
    // A body that starts or stops between two states: count the frame as moving if either is.
    if (it != motor.end() && it->time_ns - t <= timeout) moving = moving || it->running;
    return moving;
  }

  // The body's |yaw rate| at t: interpolated between the states around it (the nearest one
  // outside them), 0 without any.
  double speed_at(clock::Nanos t) const {
    if (motor.empty()) return 0.0;
    const auto it = state_after(t);
    if (it == motor.begin()) return it->speed_deg_s;
    if (it == motor.end()) return motor.back().speed_deg_s;
    const auto& a = *std::prev(it);
    const double w =
        static_cast<double>(t - a.time_ns) / static_cast<double>(it->time_ns - a.time_ns);
    return a.speed_deg_s + w * (it->speed_deg_s - a.speed_deg_s);
  }

  // Two channels: while the body turns, learn the motor's spectrum at its speed and drop the
  // peaks it explains (issue 4, step 6: "suppress the bins/frames it dominates").
  void suppress_motor_peaks(const StftFrame& frame, double speed_deg_s) {
    const auto bins = static_cast<std::size_t>(frame.bins);
    const auto l = frame.channel(0);
    const auto r = frame.channel(1);
    ears_power.resize(bins);
    for (std::size_t k = 0; k < bins; ++k)
      ears_power[k] = 0.5 * (std::norm(l[k]) + std::norm(r[k]));
    motor_templates->learn(ears_power, speed_deg_s);
    std::erase_if(peak_frame.peaks, [&](const SpectralPeak& pk) {
      return motor_templates->explains(pk.bin, pk.power, speed_deg_s);
    });
    // What stays is judged against the motor's noise, not the room's far lower floor.
    for (SpectralPeak& pk : peak_frame.peaks) {
      const double motor_floor = motor_templates->power(pk.bin, speed_deg_s);
      if (motor_floor > pk.floor_power) {
        pk.floor_power = motor_floor;
        pk.snr_db = 10.0 * std::log10(pk.power / motor_floor);
      }
    }
  }

  // Which direction each full-band bin's nearest peak (within a Hann main lobe, +-2 bins) was
  // heard from, where two or more directions are heard.
  void label_full_band_bins(const PeakSources* sources) {
    bin_direction_deg.clear();
    if (sources == nullptr || sources->count() < 2 ||
        sources->of_peak.size() != peak_frame.peaks.size())
      return;
    constexpr int kLobeBins = 2;  // as the tracker's split (HarmonicTracker::estimate_by_source)
    const auto nan = std::numeric_limits<float>::quiet_NaN();
    bin_nearest_peak.resize(static_cast<std::size_t>(gcc_last_bin - gcc_first_bin + 1));
    nearest_peaks(peak_frame.peaks, gcc_first_bin, kLobeBins, bin_nearest_peak, bin_peak_distance);
    bin_direction_deg.assign(bin_nearest_peak.size(), nan);
    for (std::size_t i = 0; i < bin_nearest_peak.size(); ++i) {
      if (bin_nearest_peak[i] < 0) continue;
      const int of = sources->of_peak[static_cast<std::size_t>(bin_nearest_peak[i])];
      if (of >= 0)
        bin_direction_deg[i] =
            static_cast<float>(sources->azimuth_deg[static_cast<std::size_t>(of)]);
    }
  }

  // The window's full band for a group heard from `azimuth_deg` (NaN: every bin). From a frame
  // where two or more directions were heard only the bins of the peaks heard from this one:
  // there the bins between the peaks and those of undecided peaks are mostly the louder voice's
  // (measured: with them the quieter talker's groups were pulled to the louder one, both
  // talkers reported less often on test_two_talkers' held-out pairs).
  std::vector<InterauralBin> full_band_for(double azimuth_deg) const {
    const double apart = config.localization.direction_clusters.min_separation_deg;
    std::vector<InterauralBin> sum(gcc_frames.empty() ? 0 : gcc_frames.front().size());
    for (std::size_t f = 0; f < gcc_frames.size(); ++f) {
      const std::vector<float>& direction = gcc_bin_direction_deg[f];
      for (std::size_t i = 0; i < sum.size(); ++i) {
        if (!direction.empty() && !std::isnan(azimuth_deg) &&
            (std::isnan(direction[i]) || std::abs(direction[i] - azimuth_deg) > apart))
          continue;
        accumulate(sum[i], gcc_frames[f][i]);
      }
    }
    return sum;
  }

  // harmonic_srp.full_band_weight: the group's comb response mixed with the full band's (the
  // bins of its own direction where two or more are heard).
  LocalizationResult localize_with_full_band(const std::vector<InterauralBin>& comb_evidence,
                                             const F0TrackUpdate& u, const PeakSources* sources) {
    const bool has_direction = sources != nullptr && sources->count() >= 2 && u.group.source >= 0 &&
                               static_cast<std::size_t>(u.group.source) < sources->count();
    const double azimuth_deg = has_direction
                                   ? sources->azimuth_deg[static_cast<std::size_t>(u.group.source)]
                                   : std::numeric_limits<double>::quiet_NaN();
    // One steered response per frame and direction: the groups of a direction share it.
    auto it =
        std::find_if(full_band_responses.begin(), full_band_responses.end(), [&](const auto& r) {
          return r.first == azimuth_deg || (std::isnan(r.first) && std::isnan(azimuth_deg));
        });
    if (it == full_band_responses.end()) {
      full_band_responses.emplace_back(
          azimuth_deg,
          full_band_localizer->steered_response(full_band_table, full_band_for(azimuth_deg)));
      it = std::prev(full_band_responses.end());
    }
    return static_cast<const HarmonicSrpLocalizer&>(*localizer)
        .localize_mixed(comb_evidence, it->second,
                        config.localization.harmonic_srp.full_band_weight);
  }

  // The frame's full-band cross-spectra join the window (gcc_frames).
  void push_full_band(const StftFrame& frame) {
    std::vector<InterauralBin> now;
    now.reserve(static_cast<std::size_t>(gcc_last_bin - gcc_first_bin + 1));
    const auto l = frame.channel(0);
    const auto r = frame.channel(1);
    for (int k = gcc_first_bin; k <= gcc_last_bin; ++k) {
      const std::complex<double> xl = l[static_cast<std::size_t>(k)];
      const std::complex<double> xr = r[static_cast<std::size_t>(k)];
      InterauralBin b;
      b.frequency_hz = k * stft.bin_hz();
      b.cross = xl * std::conj(xr);
      b.power_left = std::norm(xl);
      b.power_right = std::norm(xr);
      b.frames = 1;
      now.push_back(b);
    }
    gcc_frames.push_back(std::move(now));
    while (gcc_frames.size() > gcc_window_frames) gcc_frames.pop_front();
    gcc_bin_direction_deg.push_back(bin_direction_deg);
    while (gcc_bin_direction_deg.size() > gcc_window_frames) gcc_bin_direction_deg.pop_front();
    full_band_responses.clear();
  }

  std::vector<InterauralBin> gcc_bins(const StftFrame& frame) {
    push_full_band(frame);
    return full_band_for(std::numeric_limits<double>::quiet_NaN());
  }

  // The track's comb evidence after this frame: the bins nearest n F0 (n = 1, 2, ... within the
  // steered band), summed harmonic by harmonic over the track's frames in the evidence window.
  // `motor_speed_deg_s`: while the motor runs (2 channels), the body's speed: a comb bin its
  // template explains is left out, as its peaks are (the motor's phase would steer the response
  // to the motor's own apparent direction).
  std::vector<InterauralBin> comb_bins(const StftFrame& frame, const F0TrackUpdate& u, int group,
                                       const PeakSources* sources,
                                       std::optional<double> motor_speed_deg_s) {
    const auto& c = config.localization.harmonic_srp;
    const double f0 = u.group.f0_hz;
    const double bin_hz = stft.bin_hz();
    const auto l = frame.channel(0);
    const auto r = frame.channel(1);
    const double source_azimuth_deg =
        sources != nullptr && u.group.source >= 0 &&
                static_cast<std::size_t>(u.group.source) < sources->count()
            ? sources->azimuth_deg[static_cast<std::size_t>(u.group.source)]
            : std::numeric_limits<double>::quiet_NaN();
    CombFrame now{frame.index, {}, source_azimuth_deg};
    if (f0 > 0.0) {
      for (int n = 1; n * f0 <= c.max_hz; ++n) {
        const double f = n * f0;
        const int centre = static_cast<int>(std::lround(f / bin_hz));
        int best = -1;
        double best_power = -1.0;
        for (int k = centre - c.comb_search_bins; k <= centre + c.comb_search_bins; ++k) {
          if (k < 1 || k >= frame.bins) continue;
          const double p =
              std::norm(l[static_cast<std::size_t>(k)]) + std::norm(r[static_cast<std::size_t>(k)]);
          if (p > best_power) best_power = p, best = k;
        }
        InterauralBin b;
        b.frequency_hz = f;
        const bool motor_bin =
            best >= 0 && motor_speed_deg_s &&
            motor_templates->explains(best, 0.5 * best_power, *motor_speed_deg_s);
        if (best >= 0 && f >= c.min_hz && !motor_bin &&
            !(skip_foreign && foreign_peak_near(best, f, f0, group, u.group.source, frame.bins))) {
          const std::complex<double> xl = l[static_cast<std::size_t>(best)];
          const std::complex<double> xr = r[static_cast<std::size_t>(best)];
          // Precedence: a frame whose harmonic rose over the lookback holds the direct sound.
          double w = 1.0;
          if (c.onset_floor < 1.0) {
            const double before = past_power.size() >= onset_lookback_frames
                                      ? past_power.front()[static_cast<std::size_t>(best)]
                                      : 0.0;
            w = std::max(c.onset_floor, best_power > 0.0 ? 1.0 - before / best_power : 0.0);
          }
          b.cross = w * xl * std::conj(xr);
          b.power_left = w * std::norm(xl);
          b.power_right = w * std::norm(xr);
          // The rest of the partial's main lobe (comb_lobe_bins each side of its bin).
          for (int k = best - c.comb_lobe_bins; k <= best + c.comb_lobe_bins; ++k) {
            if (k == best || k < 1 || k >= frame.bins) continue;
            const std::complex<double> yl = l[static_cast<std::size_t>(k)];
            const std::complex<double> yr = r[static_cast<std::size_t>(k)];
            b.cross += w * yl * std::conj(yr);
            b.power_left += w * std::norm(yl);
            b.power_right += w * std::norm(yr);
          }
          b.frames = 1;
        }
        now.harmonics.push_back(b);
      }
    }
    auto& window = comb_tracks[u.track_id];
    window.push_back(std::move(now));
    while (!window.empty() && window.front().frame_index + gcc_window_frames <= frame.index)
      window.pop_front();
    std::vector<InterauralBin> sum;
    // A track may pass from one talker's voice to another's of nearly the same F0: frames
    // heard from another direction cluster are not summed into this one's evidence.
    const double same_place_deg = config.localization.direction_clusters.min_separation_deg;
    for (const CombFrame& cf : window) {
      if (std::abs(cf.source_azimuth_deg - source_azimuth_deg) > same_place_deg) continue;
      if (sum.size() < cf.harmonics.size()) sum.resize(cf.harmonics.size());
      for (std::size_t i = 0; i < cf.harmonics.size(); ++i) {
        if (cf.harmonics[i].frames > 0) accumulate(sum[i], cf.harmonics[i]);
      }
    }
    std::erase_if(sum, [](const InterauralBin& b) { return b.frames == 0; });
    return sum;
  }

  // Whether the lobe around `bin` holds a peak that is not group `group`'s harmonic at f_hz.
  bool foreign_peak_near(int bin, double f_hz, double f0_hz, int group, int group_source,
                         int bins) const {
    const int lobe = config.localization.harmonic_srp.comb_lobe_bins;
    const double tolerance_hz = config.harmonics.grouping.harmonicity_tolerance * f0_hz;
    for (int k = std::max(1, bin - lobe); k <= std::min(bins - 1, bin + lobe); ++k) {
      const int owner = peak_owner[static_cast<std::size_t>(k)];
      if (owner == kNoPeak || owner == group) continue;
      const int direction = peak_direction[static_cast<std::size_t>(k)];
      if (group_source >= 0 && direction >= 0 && direction != group_source) return true;
      if (owner >= 0 || std::abs(peak_hz[static_cast<std::size_t>(k)] - f_hz) > tolerance_hz)
        return true;
    }
    return false;
  }

  void claim_peaks(const StftFrame& frame, const std::vector<F0TrackUpdate>& updates,
                   const PeakSources* sources) {
    peak_owner.assign(static_cast<std::size_t>(frame.bins), kNoPeak);
    peak_hz.assign(static_cast<std::size_t>(frame.bins), 0.0);
    peak_direction.assign(static_cast<std::size_t>(frame.bins), -1);
    for (std::size_t i = 0; i < peak_frame.peaks.size(); ++i) {
      const SpectralPeak& pk = peak_frame.peaks[i];
      peak_owner[static_cast<std::size_t>(pk.bin)] = kUnclaimedPeak;
      peak_hz[static_cast<std::size_t>(pk.bin)] = pk.frequency_hz;
      if (sources != nullptr && sources->count() >= 2)
        peak_direction[static_cast<std::size_t>(pk.bin)] = sources->of_peak[i];
    }
    for (std::size_t g = 0; g < updates.size(); ++g)
      for (const GroupedPeak& h : updates[g].group.harmonics)
        peak_owner[static_cast<std::size_t>(h.peak.bin)] = static_cast<int>(g);
  }

  void forget_old_comb_tracks(std::uint64_t frame_index) {
    std::erase_if(comb_tracks, [&](const auto& kv) {
      return kv.second.empty() || kv.second.back().frame_index + gcc_window_frames <= frame_index;
    });
  }

  v1::SoundEvent make_event(const F0TrackUpdate& u, const LocalizationResult& loc, bool moving,
                            std::uint32_t group_index) const {
    v1::SoundEvent e;
    auto* h = e.mutable_header();
    // Stamped with the capture time of the frame's first sample (the issue: "stamped with the
    // capture time of its frame"); the node turns it into the master time base.
    h->set_capture_time_ns(u.capture_time_ns);
    h->set_local_capture_time_ns(u.capture_time_ns);
    e.set_f0_hz(u.group.f0_hz);
    for (const auto& g : u.group.harmonics) {
      auto* p = e.add_peaks();
      p->set_frequency_hz(g.peak.frequency_hz);
      p->set_power_db(10.0 * std::log10(std::max(g.peak.power, 1e-30)));
      p->set_ipd_rad(std::arg(g.peak.left * std::conj(g.peak.right)));
      p->set_iid_db(10.0 * std::log10(std::max(std::norm(g.peak.left), 1e-30) /
                                      std::max(std::norm(g.peak.right), 1e-30)));
      p->set_harmonic_number(static_cast<std::uint32_t>(g.harmonic_number));
    }
    for (const auto& d : loc.n_best) {
      auto* c = e.add_candidates();
      c->set_azimuth_deg(d.azimuth_deg);
      c->set_belief(d.belief);
    }
    e.set_group_id(group_index);
    e.set_frame_duration_ms(1e3 * config.spectrum.stft.frame_size / format.sample_rate_hz);
    e.set_power_db(10.0 * std::log10(std::max(u.group.power, 1e-30)));
    e.set_motor_noise(moving);
    e.set_track_id(u.track_id);
    e.set_snr_db(u.snr_db);
    e.set_onset_time_ns(u.onset_time_ns);
    return e;
  }

  // Held-back frames of tracks that ended (or waited too long) are never emitted.
  void forget_old_held_frames(std::uint64_t frame_index) {
    for (auto it = held.begin(); it != held.end();) {
      auto& frames = it->second;
      while (!frames.empty() && frame_index - frames.front().update.frame_index > hold_back_frames)
        frames.pop_front();
      it = frames.empty() ? held.erase(it) : std::next(it);
    }
  }

  void on_frame(const StftFrame& frame, std::vector<v1::SoundEvent>& events) {
    ++stats.frames;
    peaks.process(frame, peak_frame);
    const bool moving = moving_at(frame.centre_time_ns);
    std::optional<double> motor_speed;  // 2 channels, while the motor runs
    if (moving) {
      ++stats.motor_frames;
      if (!canceller) {
        motor_speed = speed_at(frame.centre_time_ns);
        suppress_motor_peaks(frame, *motor_speed);
      }
    }
    const PeakSources* sources = nullptr;
    // The directions are the body's: while it turns they move, so the votes start again after.
    if (clusters && moving) clusters->reset();
    if (clusters && !moving) {
      peak_bins.resize(peak_frame.peaks.size());
      for (std::size_t i = 0; i < peak_frame.peaks.size(); ++i) {
        const SpectralPeak& pk = peak_frame.peaks[i];
        peak_bins[i] = {pk.frequency_hz, pk.left * std::conj(pk.right), std::norm(pk.left),
                        std::norm(pk.right), 1};
      }
      clusters->update(peak_bins, peak_sources.of_peak);
      peak_sources.azimuth_deg = clusters->directions_deg();
      sources = &peak_sources;
    }
    const auto updates = tracker.process(peak_frame, sources);
    std::vector<InterauralBin> full_band;
    if (gcc_phat && !updates.empty()) full_band = gcc_bins(frame);
    // harmonic_srp.full_band_weight: every still frame joins the window (no gaps); a turn empties
    // it, its frames hold the motor's noise in every bin.
    const bool mix_full_band = full_band_localizer != nullptr && !moving;
    if (full_band_localizer != nullptr && moving) {
      gcc_frames.clear();
      gcc_bin_direction_deg.clear();
    }
    if (mix_full_band) {
      label_full_band_bins(sources);
      push_full_band(frame);
    }
    std::vector<F0TrackUpdate> voiced;
    std::uint32_t group_index = 0;
    if (comb) forget_old_comb_tracks(frame.index);
    forget_old_held_frames(frame.index);
    if (comb && config.localization.harmonic_srp.onset_floor < 1.0 && past_power.empty()) {
      past_power.emplace_back(static_cast<std::size_t>(frame.bins), 0.0);
    }
    // Only where two or more directions are heard (measured: on one talker, skipping slots
    // leaves a few harmonics that point anywhere).
    skip_foreign = comb && config.localization.harmonic_srp.comb_skip_foreign_peaks &&
                   sources != nullptr && sources->count() >= 2;
    if (skip_foreign) claim_peaks(frame, updates, sources);
    for (std::size_t g = 0; g < updates.size(); ++g) {
      const F0TrackUpdate& u = updates[g];
      ++stats.groups;
      // The comb follows every frame of a track, voiced or not yet, as its peak evidence does.
      std::vector<InterauralBin> comb_evidence;
      if (comb) comb_evidence = comb_bins(frame, u, static_cast<int>(g), sources, motor_speed);
      if (!u.voiced) {
        ++stats.rejected_groups;
        if (hold_back_frames > 0) held[u.track_id].push_back({u, moving});
        continue;
      }
      voiced.push_back(u);
      const LocalizationResult loc = gcc_phat ? localizer->localize(full_band)
                                     : mix_full_band
                                         ? localize_with_full_band(comb_evidence, u, sources)
                                     : comb ? localizer->localize(comb_evidence)
                                            : localizer->localize(u.evidence);
      if (loc.n_best.empty()) continue;
      // The frames this track held back before it passed the gate, oldest first, each with its
      // own capture time, F0, peaks and power. Their direction is the track's as scored now: the
      // evidence window (tracks.evidence_window_ms) already sums those frames, and it is one
      // F0 track, one talker.
      if (const auto it = held.find(u.track_id); it != held.end()) {
        for (const HeldFrame& h : it->second) {
          if (frame.index - h.update.frame_index > hold_back_frames) continue;
          events.push_back(make_event(h.update, loc, h.moving, group_index++));
          ++stats.events;
          ++stats.held_back_events;
        }
        held.erase(it);
      }
      events.push_back(make_event(u, loc, moving, group_index++));
      ++stats.events;
    }
    if (comb && config.localization.harmonic_srp.onset_floor < 1.0) remember_power(frame);
    if (separator) {
      for (auto& chunk : separator->process(frame, voiced)) add_chunk(std::move(chunk));
    }
  }

  void remember_power(const StftFrame& frame) {
    std::vector<double> p(static_cast<std::size_t>(frame.bins));
    const auto l = frame.channel(0);
    const auto r = frame.channel(1);
    for (std::size_t k = 0; k < p.size(); ++k) p[k] = std::norm(l[k]) + std::norm(r[k]);
    past_power.push_back(std::move(p));
    while (past_power.size() > onset_lookback_frames) past_power.pop_front();
  }

  void add_chunk(SeparatedChunk chunk) {
    auto [it, fresh] = open_tracks.try_emplace(chunk.track_id);
    auto& t = it->second;
    if (fresh) {
      t.track_id = chunk.track_id;
      t.start_time_ns = chunk.capture_time_ns;
    }
    t.samples.insert(t.samples.end(), chunk.samples.begin(), chunk.samples.end());
    if (chunk.last) {
      finished_tracks.push_back(std::move(t));
      open_tracks.erase(it);
    }
  }
};

AuditionPipeline::AuditionPipeline(const AuditionConfig& config, const sources::AudioFormat& format)
    : impl_(std::make_unique<Impl>(config, format)) {}

AuditionPipeline::~AuditionPipeline() = default;

namespace {

void add_motor_sample(std::deque<MotorSample>& m, const MotorSample& s) {
  if (m.empty() || m.back().time_ns <= s.time_ns)
    m.push_back(s);
  else
    m.insert(std::upper_bound(m.begin(), m.end(), s,
                              [](const auto& a, const auto& b) { return a.time_ns < b.time_ns; }),
             s);
  // Keep what the frames still to come can ask about: a few seconds behind the newest.
  const auto keep = static_cast<clock::Nanos>(5e9);
  while (m.size() > 2 && m.back().time_ns - m.front().time_ns > keep) m.pop_front();
}

}  // namespace

void AuditionPipeline::on_motor_state(clock::Nanos capture_time_ns, double velocity_deg_s) {
  add_motor_sample(
      impl_->motor,
      {capture_time_ns, std::abs(velocity_deg_s) > impl_->config.motor_noise.moving_above_deg_s,
       std::abs(velocity_deg_s)});
}

void AuditionPipeline::on_motor_state(const v1::MotorState& state) {
  const auto& c = impl_->config.motor_noise;
  bool running = false;
  switch (state.mode()) {
    case v1::MOTOR_IDLE:
    case v1::MOTOR_TRACKING:
    case v1::MOTOR_HOLDING:
      // The drive is what makes the noise: at rest a potentiometer's velocity reads noise.
      running = std::abs(state.pwm_duty()) > c.driven_above_pwm_duty;
      break;
    case v1::MOTOR_ERROR:
      running = false;  // "sensor lost or out of range: PWM off" (sigtrack.proto)
      break;
    default:  // MOTOR_REPLAY, unspecified: a recorded yaw, no drive
      running = std::abs(state.velocity_deg_s()) > c.moving_above_deg_s;
      break;
  }
  add_motor_sample(impl_->motor,
                   {state.header().capture_time_ns(), running, std::abs(state.velocity_deg_s())});
}

bool AuditionPipeline::motor_running_at(clock::Nanos capture_time_ns) const {
  return impl_->moving_at(capture_time_ns);
}

void AuditionPipeline::process(const sources::AudioBlock& block,
                               std::vector<v1::SoundEvent>& events) {
  auto& d = *impl_;
  if (block.format != d.format)
    throw std::invalid_argument(fmt::format(
        "audio block of {} Hz, {} channels; the pipeline was made for {} Hz, {} channels",
        block.format.sample_rate_hz, block.format.channels, d.format.sample_rate_hz,
        d.format.channels));
  const std::size_t frames = block.frames();
  std::span<const float> ears(block.samples);
  if (d.canceller) {
    // Adapt while the body turns (at the block's middle; blocks are one hop long).
    const auto mid =
        block.capture_time_ns + sources::frame_offset_ns(frames / 2, block.format.sample_rate_hz);
    d.ears.resize(2 * frames);
    d.canceller->process(block.samples.data(), frames, d.moving_at(mid), d.ears.data());
    ears = d.ears;
  }
  d.stft.push(block.capture_time_ns, ears,
              [&](const StftFrame& frame) { d.on_frame(frame, events); });
}

void AuditionPipeline::enable_separation(bool on) {
  if (on && !impl_->separator)
    impl_->separator.emplace(impl_->stft, impl_->config.harmonics.separation);
  if (!on) impl_->separator.reset();
}

std::vector<AuditionPipeline::SeparatedTrack> AuditionPipeline::take_separated(bool all) {
  auto& d = *impl_;
  if (all && d.separator) {
    for (auto& chunk : d.separator->flush()) d.add_chunk(std::move(chunk));
    for (auto& [id, t] : d.open_tracks) d.finished_tracks.push_back(std::move(t));
    d.open_tracks.clear();
  }
  std::vector<SeparatedTrack> out;
  out.swap(d.finished_tracks);
  return out;
}

const AuditionStats& AuditionPipeline::stats() const { return impl_->stats; }
int AuditionPipeline::frame_samples() const { return impl_->config.spectrum.stft.frame_size; }
int AuditionPipeline::hop_samples() const { return impl_->config.spectrum.stft.hop_size; }

std::string AuditionPipeline::describe() const {
  const auto& c = impl_->config;
  return fmt::format(
      "frame {} samples, hop {} ({:.1f} ms), {} localizer, head model {}, {} channels{}",
      c.spectrum.stft.frame_size, c.spectrum.stft.hop_size,
      1e3 * c.spectrum.stft.hop_size / c.spectrum.stft.sample_rate_hz,
      c.localization.method == LocalizationMethod::kGccPhat ? "GCC-PHAT"
      : c.localization.method == LocalizationMethod::kHarmonicSrp
          ? "harmonic steered response (coherence-weighted PHAT)"
          : "paper (IPD+IID, Dempster-Shafer)",
      impl_->model->describe(), impl_->format.channels,
      impl_->canceller ? ", NLMS motor-noise cancellation"
                       : ", two-channel motor-noise suppression");
}

}  // namespace sigtrack::audition
