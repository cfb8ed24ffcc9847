// The calibration file: an interaural table in YAML (format in measured_tables.hpp).
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include "sigtrack/audition/measured_tables.hpp"
#include "sigtrack/config/config.hpp"

namespace sigtrack::audition {
namespace {

constexpr int kFormatVersion = 1;
// Azimuths in the file must be evenly spaced to this tolerance (degrees; they are decimal text).
constexpr double kAzimuthSpacingTolerance_deg = 1e-6;
// Digits written for each value: enough to read back the same double.
constexpr int kDigits = 17;

}  // namespace

InterauralTable read_calibration_file(const std::filesystem::path& path) {
  const config::ConfigDocument doc = config::ConfigDocument::from_file(path);
  const config::Section cal = doc.root().section("interaural_calibration");
  cal.required_in_range<int>("format_version", kFormatVersion, kFormatVersion);
  InterauralTable t;
  t.description = cal.get("description", ("calibration file " + path.string()).c_str());
  t.frequency_step_hz = cal.required_in_range<double>("frequency_step_hz", 1e-6, 1e6);
  t.frequency_count = cal.required_in_range<int>("frequency_count", 2, 1 << 24);
  const std::vector<config::Section> directions = cal.section_list("directions");
  if (directions.empty()) throw cal.error("directions", "needs at least one direction");
  t.azimuth_count = static_cast<int>(directions.size());
  t.ipd_rad.reserve(t.index(t.azimuth_count, 0));
  t.iid_db.reserve(t.ipd_rad.size());
  for (std::size_t i = 0; i < directions.size(); ++i) {
    const config::Section& d = directions[i];
    const double az = d.required_in_range<double>("azimuth_deg", -180.0, 180.0);
    if (i == 0) {
      t.azimuth_min_deg = az;
    } else if (i == 1) {
      t.azimuth_step_deg = az - t.azimuth_min_deg;
      if (!(t.azimuth_step_deg > 0.0)) {
        throw d.error("azimuth_deg", "azimuths must increase");
      }
    } else if (std::abs(az - t.azimuth_deg(static_cast<int>(i))) > kAzimuthSpacingTolerance_deg) {
      throw d.error("azimuth_deg", "azimuths must be evenly spaced: expected " +
                                       std::to_string(t.azimuth_deg(static_cast<int>(i))));
    }
    for (const char* key : {"ipd_rad", "iid_db"}) {
      const auto values = d.required<std::vector<double>>(key);
      if (values.size() != static_cast<std::size_t>(t.frequency_count)) {
        throw d.error(key, "expected frequency_count = " + std::to_string(t.frequency_count) +
                               " values, got " + std::to_string(values.size()));
      }
      auto& into = std::string(key) == "ipd_rad" ? t.ipd_rad : t.iid_db;
      into.insert(into.end(), values.begin(), values.end());
    }
  }
  doc.check_all_keys_used();
  t.validate();
  return t;
}

void write_calibration_file(const std::filesystem::path& path, const InterauralTable& table) {
  table.validate();
  YAML::Emitter out;
  out.SetDoublePrecision(kDigits);
  out << YAML::Comment(
      "sigtrack interaural calibration table: IPD = arg(X_L conj(X_R)) unwrapped along "
      "frequency, IID = 10 log10(P_L / P_R); column k is k * frequency_step_hz; azimuth + = "
      "left");
  out << YAML::BeginMap << YAML::Key << "interaural_calibration" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "format_version" << YAML::Value << kFormatVersion;
  out << YAML::Key << "description" << YAML::Value << YAML::DoubleQuoted << table.description;
  out << YAML::Key << "frequency_step_hz" << YAML::Value << table.frequency_step_hz;
  out << YAML::Key << "frequency_count" << YAML::Value << table.frequency_count;
  out << YAML::Key << "directions" << YAML::Value << YAML::BeginSeq;
  for (int i = 0; i < table.azimuth_count; ++i) {
    const auto first = table.ipd_rad.begin() + static_cast<std::ptrdiff_t>(table.index(i, 0));
    const auto first_iid = table.iid_db.begin() + static_cast<std::ptrdiff_t>(table.index(i, 0));
    const std::vector<double> ipd(first, first + table.frequency_count);
    const std::vector<double> iid(first_iid, first_iid + table.frequency_count);
    out << YAML::BeginMap << YAML::Key << "azimuth_deg" << YAML::Value << table.azimuth_deg(i);
    out << YAML::Key << "ipd_rad" << YAML::Value << YAML::Flow << ipd;
    out << YAML::Key << "iid_db" << YAML::Value << YAML::Flow << iid << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap << YAML::EndMap;
  if (!out.good()) {
    throw std::runtime_error("cannot format the calibration table: " + out.GetLastError());
  }
  std::ofstream file(path);
  file << out.c_str() << '\n';
  file.close();
  if (!file) throw std::runtime_error("cannot write the calibration file '" + path.string() + "'");
}

}  // namespace sigtrack::audition
