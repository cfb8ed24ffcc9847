#pragma once
// Renders a scene with `sig-scene render` once and keeps the folder for every later test (and
// every later ctest run) that asks for the same render. Header-only; a test using it links
// OpenSSL::Crypto (SHA-256) and Boost::boost (child_process.hpp).
//
//   using sigtrack::testing::SceneCache;
//   const auto r = SceneCache::from_env().render({scene_path, 7, {"--skip-video"}});
//   ... read r.dir / "audio.wav" (never write into r.dir: other tests share it)
//
// The key is the SHA-256 of what decides the output: the scene file's absolute path and bytes (a
// relative face or voice path resolves against the file's folder), the seed, the render options,
// the event-level defaults file (config/sim-events.yaml) and $SIG_DATA_DIR, and the sig-scene
// binary's identity (path, size and modification time: a rebuild is a new key). The face images and
// voices themselves are not hashed: they come from Debian packages and ../shared, which do not
// change under a build.
//
// Layout: <root>/<request hash>/<binary hash>/ holds a finished render (with a ".complete" marker
// describing it); <root>/<request hash>.lock serialises everyone who wants that request, so that
// concurrent `ctest -j` processes never render the same thing twice at once (flock; the kernel
// drops the lock when a process dies). A render is written into "<binary hash>.tmp-<pid>-<n>" and
// renamed into place only when sig-scene succeeded, so a half-written render is never seen; a stale
// .tmp left by a killed process is removed by the next one holding the lock, and so are renders
// made by older binaries of the same request (they can never be hit again).
//
// The cache root is $SIGTRACK_SCENE_CACHE, which sigtrack_add_test sets to
// <build>/scene-cache. Delete that folder to start afresh.

#include <fcntl.h>
#include <openssl/evp.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "child_process.hpp"

namespace sigtrack::testing {

struct SceneRenderRequest {
  std::filesystem::path scene;        // the scene file
  std::optional<std::uint64_t> seed;  // `--seed`; empty: the scene's own
  std::vector<std::string> options;   // more `sig-scene render` flags, e.g. {"--skip-video"}
};

struct SceneRender {
  std::filesystem::path dir;  // the finished render (read only: shared with other tests)
  bool rendered = false;      // this call ran sig-scene (false: it was in the cache)
};

namespace scene_cache_detail {

inline std::string hex(const unsigned char* bytes, unsigned n) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  for (unsigned i = 0; i < n; ++i) {
    out += kDigits[bytes[i] >> 4];
    out += kDigits[bytes[i] & 0xf];
  }
  return out;
}

inline std::string sha256_hex(std::string_view data) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned n = 0;
  if (EVP_Digest(data.data(), data.size(), digest, &n, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("scene cache: SHA-256 failed");
  return hex(digest, n);
}

inline std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("scene cache: cannot read " + p.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A field of the key material: length-prefixed, so that no two requests concatenate alike.
inline void add(std::string& material, std::string_view name, std::string_view value) {
  material.append(name).append("=").append(std::to_string(value.size())).append(":");
  material.append(value).append("\n");
}

inline std::string env_or_empty(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr ? v : "";
}

// The event-level defaults sig-scene reads (sim::default_event_noise_file()'s rule).
inline std::filesystem::path event_defaults_file() {
  if (const auto dir = env_or_empty("SIGTRACK_CONFIG_DIR"); !dir.empty())
    return std::filesystem::path(dir) / "sim-events.yaml";
  if (const auto src = env_or_empty("SIGTRACK_SOURCE_DIR"); !src.empty())
    return std::filesystem::path(src) / "config/sim-events.yaml";
  return {};
}

// Holds an exclusive flock on a file for its lifetime.
class FileLock {
 public:
  explicit FileLock(const std::filesystem::path& path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw std::system_error(errno, std::generic_category(), "scene cache: open " + path.string());
    while (::flock(fd_, LOCK_EX) != 0) {
      if (errno != EINTR) {
        const int e = errno;
        ::close(fd_);
        throw std::system_error(e, std::generic_category(), "scene cache: flock " + path.string());
      }
    }
  }
  ~FileLock() {
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
  }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace scene_cache_detail

class SceneCache {
 public:
  explicit SceneCache(std::filesystem::path root) : root_(std::move(root)) {}

  // The cache at $SIGTRACK_SCENE_CACHE (set by sigtrack_add_test).
  static SceneCache from_env() {
    const auto root = scene_cache_detail::env_or_empty("SIGTRACK_SCENE_CACHE");
    if (root.empty())
      throw std::runtime_error("SIGTRACK_SCENE_CACHE is not set (run the tests through ctest)");
    return SceneCache(root);
  }

  const std::filesystem::path& root() const { return root_; }

  // Where the render of `request` is (or will be) kept.
  std::filesystem::path entry_dir(const SceneRenderRequest& request) const {
    return root_ / request_hash(request) / binary_hash();
  }

  // The render of `request`, made now if no finished one is in the cache.
  SceneRender render(const SceneRenderRequest& request,
                     std::chrono::milliseconds timeout = std::chrono::minutes(5)) const {
    namespace fs = std::filesystem;
    const std::string req = request_hash(request);
    const std::string bin = binary_hash();
    fs::create_directories(root_ / req);
    const scene_cache_detail::FileLock lock(root_ / (req + ".lock"));
    const fs::path final_dir = root_ / req / bin;
    if (fs::exists(final_dir / kMarker)) return {final_dir, false};

    // Holding the lock: anything else under this request is stale (a killed render's .tmp, a
    // render by an older binary, a folder without its marker).
    // (error_code: an orphaned sig-scene of a killed test may still be writing into its .tmp.)
    for (const auto& e : fs::directory_iterator(root_ / req)) {
      std::error_code ec;
      fs::remove_all(e.path(), ec);
    }
    // A name of its own, so that such an orphan never writes into this render.
    static std::atomic<unsigned> counter{0};
    const fs::path tmp =
        root_ / req /
        (bin + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(++counter));
    std::vector<std::string> args{"render", fs::absolute(request.scene).string(), "--out",
                                  tmp.string()};
    if (request.seed) args.insert(args.end(), {"--seed", std::to_string(*request.seed)});
    args.insert(args.end(), request.options.begin(), request.options.end());
    ChildProcess p("sig-scene", args, root_ / req, "render");
    const auto status = p.wait(timeout);
    if (status != 0) {
      std::error_code ec;
      fs::remove_all(tmp, ec);
      const std::string why = status ? "exit status " + std::to_string(*status) : "timed out";
      throw std::runtime_error("scene cache: sig-scene render " + request.scene.string() + " " +
                               why + ":\n" + p.err());
    }
    std::ofstream marker(tmp / kMarker);
    marker << describe(request);
    marker.close();
    if (!marker) throw std::runtime_error("scene cache: cannot write " + (tmp / kMarker).string());
    fs::rename(tmp, final_dir);  // atomic: the folder appears whole
    return {final_dir, true};
  }

  // A scene given as text, stored once as <root>/scenes/<SHA-256 of the text>.yaml and rendered
  // from there: its face and voice paths must be absolute or $SIG_DATA_DIR/... .
  SceneRender render_text(std::string_view yaml, std::optional<std::uint64_t> seed = {},
                          std::vector<std::string> options = {}) const {
    return render({scene_text_file(yaml), seed, std::move(options)});
  }

  std::filesystem::path scene_text_file(std::string_view yaml) const {
    namespace fs = std::filesystem;
    fs::create_directories(root_ / "scenes");
    const fs::path path = root_ / "scenes" / (scene_cache_detail::sha256_hex(yaml) + ".yaml");
    const scene_cache_detail::FileLock lock(root_ / "scenes.lock");
    if (!fs::exists(path)) {
      const fs::path tmp = path.string() + ".tmp";
      std::ofstream(tmp, std::ios::binary) << yaml;
      fs::rename(tmp, path);
    }
    return path;
  }

  static constexpr const char* kMarker = ".complete";

 private:
  std::string describe(const SceneRenderRequest& request) const {
    namespace fs = std::filesystem;
    std::string m;
    scene_cache_detail::add(m, "scene", fs::weakly_canonical(request.scene).string());
    scene_cache_detail::add(m, "seed", request.seed ? std::to_string(*request.seed) : "scene's");
    for (const auto& o : request.options) scene_cache_detail::add(m, "option", o);
    const auto defaults = scene_cache_detail::event_defaults_file();
    scene_cache_detail::add(m, "event_defaults", defaults.string());
    scene_cache_detail::add(m, "SIG_DATA_DIR", scene_cache_detail::env_or_empty("SIG_DATA_DIR"));
    return m;
  }

  std::string request_hash(const SceneRenderRequest& request) const {
    std::string m = "sigtrack scene cache v1\n" + describe(request);
    scene_cache_detail::add(m, "scene_bytes", scene_cache_detail::file_bytes(request.scene));
    const auto defaults = scene_cache_detail::event_defaults_file();
    std::error_code ec;
    if (!defaults.empty() && std::filesystem::is_regular_file(defaults, ec))
      scene_cache_detail::add(m, "event_defaults_bytes", scene_cache_detail::file_bytes(defaults));
    return scene_cache_detail::sha256_hex(m);
  }

  // sig-scene's path, size and modification time.
  static std::string binary_hash() {
    namespace fs = std::filesystem;
    const fs::path exe = fs::weakly_canonical(bin_dir() / "sig-scene");
    std::error_code ec;
    const auto size = fs::file_size(exe, ec);
    if (ec) throw std::runtime_error("scene cache: no sig-scene at " + exe.string());
    const auto mtime = fs::last_write_time(exe).time_since_epoch().count();
    std::string m;
    scene_cache_detail::add(m, "path", exe.string());
    scene_cache_detail::add(m, "size", std::to_string(size));
    scene_cache_detail::add(m, "mtime", std::to_string(mtime));
    return scene_cache_detail::sha256_hex(m).substr(0, 16);
  }

  std::filesystem::path root_;
};

}  // namespace sigtrack::testing
