#pragma once
// OpenCV's sample data from the Debian package opencv-doc (DATA.md, "Stereo and video"):
// /usr/share/doc/opencv-doc/examples/data/, or $SIGTRACK_OPENCV_DATA_DIR. Debian may ship a file
// gzipped (x.jpg.gz): it is then unpacked into a temporary folder. A missing file throws a message
// naming the package, so a test never passes without its data. Links ZLIB::ZLIB.

#include <unistd.h>
#include <zlib.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace sigtrack::stereo::testing {

inline std::filesystem::path opencv_data_dir() {
  if (const char* dir = std::getenv("SIGTRACK_OPENCV_DATA_DIR"); dir != nullptr && *dir != '\0')
    return dir;
  return "/usr/share/doc/opencv-doc/examples/data";
}

// The path of `name` in OpenCV's sample data, unpacking `name.gz` when only that exists.
inline std::filesystem::path opencv_data_file(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = opencv_data_dir();
  if (fs::is_regular_file(dir / name)) return dir / name;
  const fs::path gz = dir / (name + ".gz");
  if (!fs::is_regular_file(gz))
    throw std::runtime_error("OpenCV sample file " + (dir / name).string() +
                             " (or .gz) is missing: install the Debian package opencv-doc "
                             "(scripts/setup.sh) or set SIGTRACK_OPENCV_DATA_DIR");
  const fs::path out_dir =
      fs::temp_directory_path() / ("sigtrack-opencv-data-" + std::to_string(::getuid()));
  fs::create_directories(out_dir);
  const fs::path out = out_dir / name;
  if (fs::is_regular_file(out)) return out;
  gzFile in = gzopen(gz.c_str(), "rb");
  if (in == nullptr) throw std::runtime_error("cannot open " + gz.string());
  const fs::path tmp = out.string() + ".tmp-" + std::to_string(::getpid());
  std::ofstream o(tmp, std::ios::binary);
  char buf[1 << 16];
  int n = 0;
  while ((n = gzread(in, buf, sizeof buf)) > 0) o.write(buf, n);
  const bool ok = n == 0;
  gzclose(in);
  o.close();
  if (!ok || !o) throw std::runtime_error("cannot unpack " + gz.string());
  fs::rename(tmp, out);
  return out;
}

}  // namespace sigtrack::stereo::testing
