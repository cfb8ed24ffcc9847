#include "sigtrack/sim/video.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>

namespace sigtrack::sim {

namespace fs = std::filesystem;

FaceImages FaceImages::load(const Scene& scene) {
  FaceImages faces;
  for (const Person& person : scene.people) {
    std::vector<cv::Mat> images;
    for (const fs::path& file : person.face_images) {
      cv::Mat image = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
      if (image.empty()) {
        throw std::runtime_error("face image of " + person.name +
                                 " does not load: " + file.string());
      }
      images.push_back(std::move(image));
    }
    faces.per_person.push_back(std::move(images));
  }
  return faces;
}

namespace {

// Texture: 1 texel = 1 cm on every surface, tiled.
constexpr int kTexSize = 512;  // 5.12 m before it repeats; small enough for the cache
constexpr int kTexMask = kTexSize - 1;
constexpr double kTexelsPerMetre = 100.0;
// A large positive offset so that truncation toward zero acts as floor for coordinates > −100 m.
constexpr double kTexOffset = 10240.0;
constexpr int kNoisePatterns = 4;
// Nothing is nearer than this to a camera (a person closer is not drawn).
constexpr double kNearClip_m = 0.3;

inline int texel(double metres) {
  return static_cast<int>((metres + kTexOffset) * kTexelsPerMetre);
}

using Palette = std::array<cv::Vec3b, 256>;

// A surface colour modulated by the texture value (128 = the colour itself).
Palette make_palette(cv::Vec3d bgr) {
  Palette p;
  for (int i = 0; i < 256; ++i) {
    const double k = 0.45 + 0.55 * i / 128.0;
    for (int c = 0; c < 3; ++c)
      p[static_cast<std::size_t>(i)][c] = cv::saturate_cast<uchar>(bgr[c] * k);
  }
  return p;
}

cv::Vec3d random_colour(cv::RNG& rng, double lo, double hi) {
  return {rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
}

// Band-limited noise with features from 1 to 16 texels, so block matching finds texture at any
// distance in the room; values centred on 128.
cv::Mat make_texture(cv::RNG& rng) {
  cv::Mat sum(kTexSize, kTexSize, CV_32F, cv::Scalar(0));
  const std::array<int, 4> scales{1, 3, 6, 16};
  const std::array<double, 4> weights{0.6, 0.8, 0.8, 0.6};
  for (std::size_t i = 0; i < scales.size(); ++i) {
    const int n = kTexSize / scales[i];
    cv::Mat small(n, n, CV_32F);
    rng.fill(small, cv::RNG::NORMAL, 0.0, 1.0);
    cv::Mat big;
    cv::resize(small, big, sum.size(), 0, 0, scales[i] == 1 ? cv::INTER_NEAREST : cv::INTER_CUBIC);
    sum += weights[i] * big;
  }
  cv::Mat tex;
  cv::Scalar mean, stddev;
  cv::meanStdDev(sum, mean, stddev);
  sum.convertTo(tex, CV_8U, 40.0 / stddev[0], 128.0 - 40.0 * mean[0] / stddev[0]);
  return tex;
}

struct Pose {
  double ox, oy, oz;  // optical centre in the room
  double c, s;        // cos, sin of the yaw
};

}  // namespace

struct VideoRenderer::Impl {
  Scene scene;
  FaceImages faces;
  VideoOptions options;
  geometry::PinholeCamera camera;
  double baseline_m;
  cv::Mat tex;
  std::array<Palette, 4> walls;
  Palette floor_palette, ceiling_palette;
  std::vector<Palette> occluders, shirts, hair, skin;
  std::vector<cv::Point> person_tex_offset;        // decorrelates the people's textures
  std::vector<std::pair<cv::Mat, cv::Mat>> noise;  // positive and negative parts
  // Background (room) image and depth per view, reused while the yaw stays the same.
  struct Cached {
    bool valid = false;
    double yaw_deg = 0.0;
    cv::Mat image, depth;
  };
  std::array<Cached, 3> cache;
  std::array<cv::Mat, 3> depth_work;  // per view, reused: fresh 1 MB buffers cost page faults

  Impl(const Scene& s, FaceImages f, VideoOptions o)
      : scene(s),
        faces(std::move(f)),
        options(o),
        camera(s.robot.camera.model()),
        baseline_m(s.robot.stereo_baseline_m) {
    if (faces.per_person.size() != scene.people.size()) {
      throw std::invalid_argument("VideoRenderer: face images for " +
                                  std::to_string(faces.per_person.size()) + " people, scene has " +
                                  std::to_string(scene.people.size()));
    }
    cv::RNG rng(scene.seed * 2654435761ULL + 0x5151);
    tex = make_texture(rng);
    for (auto& w : walls) w = make_palette(random_colour(rng, 150, 215));
    floor_palette = make_palette(random_colour(rng, 70, 120));
    ceiling_palette = make_palette(random_colour(rng, 200, 235));
    cv::RNG occluder_rng(scene.seed * 2654435761ULL + 0x0cc1);
    for (std::size_t i = 0; i < scene.occluders.size(); ++i) {
      occluders.push_back(make_palette(random_colour(occluder_rng, 40, 160)));
    }
    // Each person from their own generator, so adding or removing a person changes nothing else.
    for (std::size_t i = 0; i < scene.people.size(); ++i) {
      cv::RNG person_rng(scene.seed * 2654435761ULL + 0x7e57 + 977 * i);
      shirts.push_back(make_palette(random_colour(person_rng, 30, 220)));
      const double h = person_rng.uniform(20.0, 90.0);
      hair.push_back(make_palette({h * 0.6, h * 0.8, h}));
      skin.push_back(
          make_palette({person_rng.uniform(110.0, 150.0), person_rng.uniform(140.0, 175.0),
                        person_rng.uniform(180.0, 215.0)}));
      person_tex_offset.emplace_back(person_rng.uniform(0, kTexSize),
                                     person_rng.uniform(0, kTexSize));
    }
    const int w = camera.width_px();
    const int h = camera.height_px();
    if (options.sensor_noise_sigma > 0.0) {
      for (int k = 0; k < kNoisePatterns; ++k) {
        cv::Mat n(h, w, CV_16SC3);
        rng.fill(n, cv::RNG::NORMAL, 0.0, options.sensor_noise_sigma);
        cv::Mat pos = cv::max(n, 0.0);
        cv::Mat neg = cv::max(cv::Mat(-n), 0.0);
        pos.convertTo(pos, CV_8UC3);
        neg.convertTo(neg, CV_8UC3);
        noise.emplace_back(pos, neg);
      }
    }
  }

  Pose pose(double body_yaw_deg, double offset_y_m) const {
    const double yaw = geometry::deg_to_rad(body_yaw_deg);
    const double c = std::cos(yaw);
    const double s = std::sin(yaw);
    // The body's y axis in the room is (−sin, cos).
    return {scene.robot.x_m - s * offset_y_m, scene.robot.y_m + c * offset_y_m,
            scene.robot.head_height_m, c, s};
  }

  // Room walls, floor and ceiling, ray-cast: one depth per column on the walls, one per row on
  // the floor and the ceiling.
  void render_room(const Pose& p, cv::Mat& image, cv::Mat& depth) const {
    const int w = camera.width_px();
    const int h = camera.height_px();
    const double fx = camera.fx_px(), fy = camera.fy_px(), cx = camera.cx_px(), cy = camera.cy_px();
    const double lx = scene.room.size_m[0], ly = scene.room.size_m[1], lz = scene.room.size_m[2];
    constexpr double kInf = std::numeric_limits<double>::infinity();
    std::vector<double> col_z(static_cast<std::size_t>(w)), col_s(col_z.size()),
        col_dx(col_z.size()), col_dy(col_z.size());
    std::vector<int> col_wall(col_z.size());
    for (int u = 0; u < w; ++u) {
      const double a = (u + 0.5 - cx) / fx;
      // Camera ray (1, −a, ·) turned into the room: its x component in the camera is 1, so the
      // ray parameter at a hit is the depth.
      const double dx = p.c + p.s * a;
      const double dy = p.s - p.c * a;
      const double tx = dx > 1e-12 ? (lx - p.ox) / dx : dx < -1e-12 ? -p.ox / dx : kInf;
      const double ty = dy > 1e-12 ? (ly - p.oy) / dy : dy < -1e-12 ? -p.oy / dy : kInf;
      const auto k = static_cast<std::size_t>(u);
      col_dx[k] = dx;
      col_dy[k] = dy;
      if (tx < ty) {
        col_z[k] = std::max(tx, kNearClip_m);
        col_s[k] = p.oy + col_z[k] * dy;
        col_wall[k] = dx > 0 ? 0 : 1;
      } else {
        col_z[k] = std::max(ty, kNearClip_m);
        col_s[k] = p.ox + col_z[k] * dx;
        col_wall[k] = dy > 0 ? 2 : 3;
      }
    }
    image.create(h, w, CV_8UC3);
    depth.create(h, w, CV_32F);
    // Locals, not members: stores through uchar pointers may alias anything, which would make the
    // compiler reload every member and vector pointer per pixel.
    const uchar* const td = tex.data;
    const std::size_t ts = tex.step[0];
    const double* const cz = col_z.data();
    const double* const cdx = col_dx.data();
    const double* const cdy = col_dy.data();
    const int* const cw = col_wall.data();
    const Palette* const wall_pal = walls.data();
    const Palette* const floor_pal = &floor_palette;
    const Palette* const ceiling_pal = &ceiling_palette;
    std::vector<std::size_t> col_su(col_z.size());
    std::vector<float> col_zf(col_z.size());
    std::vector<const Palette*> col_pal(col_z.size());
    for (std::size_t k = 0; k < col_z.size(); ++k) {
      col_su[k] = static_cast<std::size_t>(texel(col_s[k]) & kTexMask);
      col_zf[k] = static_cast<float>(col_z[k]);
      col_pal[k] = &wall_pal[cw[k]];
    }
    const std::size_t* const csu = col_su.data();
    const float* const czf = col_zf.data();
    const Palette* const* const cwp = col_pal.data();
    for (int v = 0; v < h; ++v) {
      const double b = (v + 0.5 - cy) / fy;  // the ray's z is −b per unit depth
      auto* out = image.ptr<cv::Vec3b>(v);
      auto* dep = depth.ptr<float>(v);
      const double floor_z = b > 1e-12 ? p.oz / b : kInf;
      const double ceiling_z = b < -1e-12 ? (lz - p.oz) / -b : kInf;
      const double oz = p.oz, ox = p.ox, oy = p.oy;
      // texel(zw) with zw = oz − b·z, folded into one multiply-add per pixel.
      const double row0 = (oz + kTexOffset) * kTexelsPerMetre;
      const double row_k = b * kTexelsPerMetre;
      for (int u = 0; u < w; ++u) {
        const double zw = oz - b * cz[u];
        if (zw >= 0.0 && zw <= lz) {
          const int tv = static_cast<int>(row0 - row_k * cz[u]) & kTexMask;
          const uchar t = td[ts * static_cast<std::size_t>(tv) + csu[u]];
          out[u] = (*cwp[u])[t];
          dep[u] = czf[u];
        } else {
          const double d = zw < 0.0 ? floor_z : ceiling_z;
          const double x = ox + d * cdx[u];
          const double y = oy + d * cdy[u];
          const uchar t = td[ts * static_cast<std::size_t>(texel(y) & kTexMask) +
                             static_cast<std::size_t>(texel(x) & kTexMask)];
          out[u] = (zw < 0.0 ? *floor_pal : *ceiling_pal)[t];
          dep[u] = static_cast<float>(d);
        }
      }
    }
  }

  // Occluders: vertical prisms, ray-cast per column to their front face.
  void render_occluders(const Pose& p, cv::Mat& image, cv::Mat& depth) const {
    const int w = camera.width_px();
    const int h = camera.height_px();
    const double fx = camera.fx_px(), fy = camera.fy_px(), cx = camera.cx_px(), cy = camera.cy_px();
    for (std::size_t i = 0; i < scene.occluders.size(); ++i) {
      const Occluder& o = scene.occluders[i];
      for (int u = 0; u < w; ++u) {
        const double a = (u + 0.5 - cx) / fx;
        const double dx = p.c + p.s * a;
        const double dy = p.s - p.c * a;
        double t = 0.0;
        double s = 0.0;
        if (o.kind == OccluderKind::kBox) {
          const double x0 = o.x_m - o.size_x_m / 2, x1 = o.x_m + o.size_x_m / 2;
          const double y0 = o.y_m - o.size_y_m / 2, y1 = o.y_m + o.size_y_m / 2;
          double t0 = -std::numeric_limits<double>::infinity();
          double t1 = std::numeric_limits<double>::infinity();
          bool x_face = true;
          if (std::abs(dx) > 1e-12) {
            const double ta = (x0 - p.ox) / dx, tb = (x1 - p.ox) / dx;
            t0 = std::min(ta, tb);
            t1 = std::max(ta, tb);
          } else if (p.ox < x0 || p.ox > x1) {
            continue;
          }
          if (std::abs(dy) > 1e-12) {
            const double ta = (y0 - p.oy) / dy, tb = (y1 - p.oy) / dy;
            if (std::min(ta, tb) > t0) {
              t0 = std::min(ta, tb);
              x_face = false;
            }
            t1 = std::min(t1, std::max(ta, tb));
          } else if (p.oy < y0 || p.oy > y1) {
            continue;
          }
          if (!(t0 <= t1) || t0 < kNearClip_m) continue;
          t = t0;
          s = x_face ? p.oy + t * dy : p.ox + t * dx;
        } else {
          const double fxo = p.ox - o.x_m, fyo = p.oy - o.y_m;
          const double qa = dx * dx + dy * dy;
          const double qb = 2.0 * (fxo * dx + fyo * dy);
          const double qc = fxo * fxo + fyo * fyo - o.radius_m * o.radius_m;
          const double disc = qb * qb - 4.0 * qa * qc;
          if (disc < 0.0) continue;
          t = (-qb - std::sqrt(disc)) / (2.0 * qa);
          if (t < kNearClip_m) continue;
          s = o.radius_m * std::atan2(p.oy + t * dy - o.y_m, p.ox + t * dx - o.x_m);
        }
        // Rows where the hit lies between the floor and the top: z = oz − b·t ∈ [0, height].
        const int v0 = std::max(0, static_cast<int>(std::floor(cy + fy * (p.oz - o.height_m) / t)));
        const int v1 = std::min(h - 1, static_cast<int>(std::ceil(cy + fy * p.oz / t)));
        const int su = texel(s) & kTexMask;
        for (int v = v0; v <= v1; ++v) {
          const double zw = p.oz - (v + 0.5 - cy) / fy * t;
          if (zw < 0.0 || zw > o.height_m) continue;
          float& d = depth.at<float>(v, u);
          if (t >= d) continue;
          d = static_cast<float>(t);
          image.at<cv::Vec3b>(v, u) = occluders[i][tex.at<uchar>(texel(zw) & kTexMask, su)];
        }
      }
    }
  }

  // A fronto-parallel cut-out at depth `z`: every pixel whose ray meets the plane at camera
  // (y, room height zw) with y ∈ [y0, y1], zw ∈ [zw0, zw1] and shade(y, zw, pixel) true is
  // drawn; `shade` writes the colour. Later cut-outs at the same depth win (≤).
  template <typename Shade>
  void draw_cutout(const Pose& p, double z, double y0, double y1, double zw0, double zw1,
                   cv::Mat& image, cv::Mat& depth, Shade&& shade) const {
    const double fx = camera.fx_px(), fy = camera.fy_px(), cx = camera.cx_px(), cy = camera.cy_px();
    const int u0 = std::max(0, static_cast<int>(std::floor(cx - fx * y1 / z)));
    const int u1 = std::min(camera.width_px() - 1, static_cast<int>(std::ceil(cx - fx * y0 / z)));
    const int v0 = std::max(0, static_cast<int>(std::floor(cy - fy * (zw1 - p.oz) / z)));
    const int v1 =
        std::min(camera.height_px() - 1, static_cast<int>(std::ceil(cy - fy * (zw0 - p.oz) / z)));
    const auto zf = static_cast<float>(z);
    for (int v = v0; v <= v1; ++v) {
      const double zw = p.oz - (v + 0.5 - cy) / fy * z;
      if (zw < zw0 || zw > zw1) continue;
      auto* out = image.ptr<cv::Vec3b>(v);
      auto* dep = depth.ptr<float>(v);
      for (int u = u0; u <= u1; ++u) {
        const double y = -(u + 0.5 - cx) / fx * z;
        if (y < y0 || y > y1 || zf > dep[u]) continue;
        if (shade(y, zw, out[u])) dep[u] = zf;
      }
    }
  }

  void render_people(const Pose& p, double t_s, cv::Mat& image, cv::Mat& depth) const {
    for (std::size_t i = 0; i < scene.people.size(); ++i) {
      const Person& person = scene.people[i];
      const geometry::Point3 head = person_position_at(person, t_s);
      const double rx = head.x_m - p.ox, ry = head.y_m - p.oy;
      const double z = p.c * rx + p.s * ry;    // depth along the optical axis
      const double yc = -p.s * rx + p.c * ry;  // camera y of the head point
      if (z < kNearClip_m) continue;
      const double fw = person.face_width_m;
      const double fh = fw * kFaceAspect;
      const double hz = head.z_m;
      const double shoulder = hz - 0.5 * fh - 0.06;
      const cv::Point off = person_tex_offset[i];
      const auto textured = [&](const Palette& pal) {
        return [&, pal_ptr = &pal](double y, double zw, cv::Vec3b& px) {
          const int tu = (texel(y - yc) + off.x) & kTexMask;
          const int tv = (texel(zw) + off.y) & kTexMask;
          px = (*pal_ptr)[tex.at<uchar>(tv, tu)];
          return true;
        };
      };
      // Body: floor to shoulders; neck; an arm held out to the image's right.
      draw_cutout(p, z, yc - kBodyWidth_m / 2, yc + kBodyWidth_m / 2, 0.0, shoulder, image, depth,
                  textured(shirts[i]));
      draw_cutout(p, z, yc - 0.05, yc + 0.05, shoulder - 0.02, hz, image, depth, textured(skin[i]));
      if (in_any(person.arm_out, t_s)) {
        draw_cutout(p, z, yc - kBodyWidth_m / 2 - kArmLength_m, yc - kBodyWidth_m / 2 + 0.02,
                    shoulder - 0.13, shoulder - 0.03, image, depth, textured(shirts[i]));
      }
      const auto& images = faces.per_person[i];
      const bool facing = !in_any(person.looking_away, t_s) && !images.empty();
      if (facing) {
        const auto n = static_cast<long>(images.size());
        const long k =
            static_cast<long>(std::floor(t_s / std::max(options.face_image_period_s, 1e-3)));
        const cv::Mat& face = images[static_cast<std::size_t>(((k % n) + n) % n)];
        const double sx = face.cols / fw;
        const double sy = face.rows / fh;
        // The image's columns run to −y (the image's right), its rows down: bilinear sampling at
        // the point's position in the face, so sub-pixel shifts (stereo) keep their detail.
        draw_cutout(
            p, z, yc - fw / 2, yc + fw / 2, hz - fh / 2, hz + fh / 2, image, depth,
            [&](double y, double zw, cv::Vec3b& px) {
              const double fu = std::clamp((yc + fw / 2 - y) * sx - 0.5, 0.0, face.cols - 1.0);
              const double fv = std::clamp((hz + fh / 2 - zw) * sy - 0.5, 0.0, face.rows - 1.0);
              const int iu = std::min(static_cast<int>(fu), face.cols - 2);
              const int iv = std::min(static_cast<int>(fv), face.rows - 2);
              const double au = fu - iu, av = fv - iv;
              const uchar* r0 = face.ptr<uchar>(iv) + iu;
              const uchar* r1 = face.ptr<uchar>(iv + 1) + iu;
              const double g =
                  (1 - av) * ((1 - au) * r0[0] + au * r0[1]) + av * ((1 - au) * r1[0] + au * r1[1]);
              const uchar gb = cv::saturate_cast<uchar>(g);
              px = cv::Vec3b(gb, gb, gb);
              return true;
            });
      } else {
        // The back of the head: a hair-coloured ellipse of the head's size.
        const auto hair_shade = textured(hair[i]);
        draw_cutout(p, z, yc - fw / 2, yc + fw / 2, hz - fh / 2, hz + fh / 2, image, depth,
                    [&](double y, double zw, cv::Vec3b& px) {
                      const double ey = (y - yc) / (fw / 2), ez = (zw - hz) / (fh / 2);
                      if (ey * ey + ez * ez > 1.0) return false;
                      return hair_shade(y, zw, px);
                    });
      }
    }
  }

  // view 0: the camera; 1: left; 2: right.
  void render_view(int view, double t_s, double body_yaw_deg, cv::Mat& image, cv::Mat& depth) {
    const double offset = view == 0 ? 0.0 : (view == 1 ? 0.5 : -0.5) * baseline_m;
    const Pose p = pose(body_yaw_deg, offset);
    Cached& c = cache[static_cast<std::size_t>(view)];
    if (!c.valid || c.yaw_deg != body_yaw_deg) {
      render_room(p, c.image, c.depth);
      render_occluders(p, c.image, c.depth);
      c.valid = true;
      c.yaw_deg = body_yaw_deg;
    }
    c.image.copyTo(image);
    c.depth.copyTo(depth);
    // People after the occluders: the depth test puts an occluder in front where it is nearer.
    render_people(p, t_s, image, depth);
    if (options.lighting_changes) {
      const double gain = 1.0 + options.lighting_depth *
                                    std::sin(2.0 * geometry::kPi * t_s / options.lighting_period_s);
      image.convertTo(image, -1, gain, 0.0);
    }
    if (!noise.empty()) {
      const long frame = std::lround(t_s * scene.robot.camera.fps);
      const auto k = static_cast<std::size_t>(
          ((frame * 3 + view) % kNoisePatterns + kNoisePatterns) % kNoisePatterns);
      cv::add(image, noise[k].first, image);
      cv::subtract(image, noise[k].second, image);
    }
  }
};

VideoRenderer::VideoRenderer(const Scene& scene, FaceImages faces, VideoOptions options)
    : impl_(std::make_unique<Impl>(scene, std::move(faces), options)) {}

VideoRenderer::~VideoRenderer() = default;

cv::Mat VideoRenderer::camera_frame(double t_s, double body_yaw_deg) {
  cv::Mat image;
  camera_frame(t_s, body_yaw_deg, image);
  return image;
}

void VideoRenderer::camera_frame(double t_s, double body_yaw_deg, cv::Mat& out) {
  impl_->render_view(0, t_s, body_yaw_deg, out, impl_->depth_work[0]);
}

StereoFrame VideoRenderer::stereo_frame(double t_s, double body_yaw_deg) {
  StereoFrame out;
  stereo_frame(t_s, body_yaw_deg, out);
  return out;
}

void VideoRenderer::stereo_frame(double t_s, double body_yaw_deg, StereoFrame& out) {
  if (!(impl_->baseline_m > 0.0)) {
    throw std::runtime_error("stereo video: the scene's stereo baseline must be positive");
  }
  impl_->render_view(1, t_s, body_yaw_deg, out.left, impl_->depth_work[1]);
  impl_->render_view(2, t_s, body_yaw_deg, out.right, impl_->depth_work[2]);
  // disparity = f·B/Z for every pixel of the left image.
  cv::divide(impl_->camera.fx_px() * impl_->baseline_m, impl_->depth_work[1], out.disparity,
             CV_32F);
}

cv::Mat render_camera_frame(const Scene& scene, double t_s, double body_yaw_deg,
                            const FaceImages& faces, const VideoOptions& options) {
  return VideoRenderer(scene, faces, options).camera_frame(t_s, body_yaw_deg);
}

StereoFrame render_stereo_pair(const Scene& scene, double t_s, double body_yaw_deg,
                               const FaceImages& faces, const VideoOptions& options) {
  return VideoRenderer(scene, faces, options).stereo_frame(t_s, body_yaw_deg);
}

std::vector<double> frame_times_s(const Scene& scene) {
  const double fps = scene.robot.camera.fps;
  if (!(fps > 0.0)) throw std::invalid_argument("frame_times_s: the camera's fps must be positive");
  std::vector<double> times;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) / fps;
    if (t >= scene.duration_s - 1e-9) break;
    times.push_back(t);
  }
  return times;
}

void write_frame_times_sidecar(const fs::path& recording, const std::vector<double>& times_s) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "start_time_ns" << YAML::Value << 0;
  out << YAML::Key << "frame_times_ns" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double t : times_s) out << static_cast<long long>(std::llround(t * 1e9));
  out << YAML::EndSeq << YAML::EndMap;
  // Beside the folder for an image folder ("frames/" → "frames.time.yaml").
  fs::path base = recording;
  if (!base.has_filename()) base = base.parent_path();
  const fs::path path = base.string() + ".time.yaml";
  std::ofstream file(path);
  file << out.c_str() << '\n';
  if (!file) throw std::runtime_error("cannot write " + path.string());
}

namespace {

cv::VideoWriter open_writer(const fs::path& path, const Scene& scene) {
  const CameraSpec& cam = scene.robot.camera;
  cv::VideoWriter writer(path.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                         cam.fps, cv::Size(cam.width_px, cam.height_px), true);
  if (!writer.isOpened())
    throw std::runtime_error("cannot open video for writing: " + path.string());
  // MJPG at high quality: block matching on the decoded pair needs the texture to survive.
  writer.set(cv::VIDEOWRITER_PROP_QUALITY, 95);
  return writer;
}

}  // namespace

std::size_t write_camera_video(const Scene& scene, const FaceImages& faces, const fs::path& path,
                               const VideoOptions& options) {
  VideoRenderer renderer(scene, faces, options);
  cv::VideoWriter writer = open_writer(path, scene);
  const auto times = frame_times_s(scene);
  cv::Mat frame;
  for (double t : times) {
    renderer.camera_frame(t, body_yaw_at(scene, t), frame);
    writer.write(frame);
  }
  writer.release();
  write_frame_times_sidecar(path, times);
  return times.size();
}

std::size_t write_stereo_videos(const Scene& scene, const FaceImages& faces,
                                const fs::path& left_path, const fs::path& right_path,
                                const fs::path& disparity_dir, const VideoOptions& options) {
  VideoRenderer renderer(scene, faces, options);
  cv::VideoWriter left = open_writer(left_path, scene);
  cv::VideoWriter right = open_writer(right_path, scene);
  if (!disparity_dir.empty()) fs::create_directories(disparity_dir);
  const auto times = frame_times_s(scene);
  cv::Mat fixed;
  StereoFrame f;
  for (std::size_t k = 0; k < times.size(); ++k) {
    renderer.stereo_frame(times[k], body_yaw_at(scene, times[k]), f);
    left.write(f.left);
    right.write(f.right);
    if (!disparity_dir.empty()) {
      f.disparity.convertTo(fixed, CV_16U, 16.0);
      char name[32];
      std::snprintf(name, sizeof name, "%06zu.png", k);
      const fs::path file = disparity_dir / name;
      // Fast compression: the files are for tests and tools, and zlib dominates otherwise.
      if (!cv::imwrite(file.string(), fixed, {cv::IMWRITE_PNG_COMPRESSION, 1}))
        throw std::runtime_error("cannot write " + file.string());
    }
  }
  left.release();
  right.release();
  write_frame_times_sidecar(left_path, times);
  write_frame_times_sidecar(right_path, times);
  if (!disparity_dir.empty()) write_frame_times_sidecar(disparity_dir / "", times);
  return times.size();
}

}  // namespace sigtrack::sim
