#include "patch_match.h"

#include <volchange/common/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace volchange::dense {
namespace {

// Per-pixel random numbers from a hash of (seed, pass, pixel): the same whatever thread takes the row.
struct PixelRandom {
  std::uint64_t state;
  PixelRandom(unsigned seed, int pass, int x, int y)
      : state((static_cast<std::uint64_t>(seed) << 40) ^ (static_cast<std::uint64_t>(pass) << 52) ^
              (static_cast<std::uint64_t>(y) << 20) ^ static_cast<std::uint64_t>(x)) {}
  std::uint64_t next() {  // splitmix64
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  float uniform() { return static_cast<float>(next() >> 40) * (1.0f / 16777216.0f); }  // [0, 1)
  float symmetric() { return 2.0f * uniform() - 1.0f; }                                 // [-1, 1)
};

using Vec3 = std::array<float, 3>;

inline float dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 normalized(const Vec3& a) {
  const float n = std::sqrt(dot(a, a));
  return {a[0] / n, a[1] / n, a[2] / n};
}

// A source view as the cost needs it: the motion from the reference camera to it and its pinhole.
struct Source {
  float R[9];
  float t[3];
  float f, cx, cy;
  const cv::Mat* grey;
  int width, height;
};

// The reference window of one pixel: sample offsets, bilateral weights and intensities, with the
// weighted mean and variance of the intensities.
struct Window {
  std::vector<float> w, r;
  float sum_w = 0, mean_r = 0, var_r = 0;
  int scale = 1;  ///< the offsets' multiplier at this pixel (textureScales)
};

// Views whose warped window leaves the image (or falls behind the camera) cost 1, an uncorrelated
// match: neither rewarded nor as bad as an anti-correlated one, so that a plane seen by fewer than k
// sources is not ruled out, and one that escapes every view is not preferred.
constexpr float kOutOfViewCost = 1.0f;
// Windows flatter than this (grey-level variance) carry no texture to match.
constexpr float kMinVariance = 0.25f;
// How far (pixels, odd) propagation looks for a neighbour's plane in each direction.
constexpr int kReach = 15;

class Matcher {
 public:
  Matcher(const DenseView& ref, const cv::Mat& grey, const std::vector<PatchMatchSource>& sources, double dmin,
          double dmax, const DensifyOptions& o)
      : ref_(ref), grey_(grey), dmin_(static_cast<float>(dmin)), dmax_(static_cast<float>(dmax)), o_(o) {
    for (const auto& s : sources) {
      const Eigen::Matrix3d R = s.view->R * ref.R.transpose();
      const Eigen::Vector3d t = s.view->t - R * ref.t;
      Source src{};
      for (int k = 0; k < 9; ++k) src.R[k] = static_cast<float>(R(k / 3, k % 3));
      for (int k = 0; k < 3; ++k) src.t[k] = static_cast<float>(t[k]);
      src.f = static_cast<float>(s.view->f);
      src.cx = static_cast<float>(s.view->cx);
      src.cy = static_cast<float>(s.view->cy);
      src.grey = s.grey;
      src.width = s.view->width;
      src.height = s.view->height;
      sources_.push_back(src);
    }
    for (int dy = -o.ncc_window_radius; dy <= o.ncc_window_radius; dy += o.ncc_window_step)
      for (int dx = -o.ncc_window_radius; dx <= o.ncc_window_radius; dx += o.ncc_window_step) {
        offsets_dx_.push_back(dx);
        offsets_dy_.push_back(dy);
        spatial_.push_back(static_cast<float>(std::exp(-(dx * dx + dy * dy) / (2.0 * o.ncc_sigma_spatial * o.ncc_sigma_spatial))));
      }
    for (int d = 0; d < 256; ++d) colour_lut_[d] = static_cast<float>(std::exp(-(d * d) / (2.0 * o.ncc_sigma_color * o.ncc_sigma_color)));
    f_ = static_cast<float>(ref.f);
    cx_ = static_cast<float>(ref.cx);
    cy_ = static_cast<float>(ref.cy);
    map_.resize(ref.width, ref.height);
    scale_ = textureScales();
  }

  DepthMap run(const std::function<void(double)>& step) {
    const int passes = 1 + 2 * o_.patch_match_iterations;
    int pass = 0;
    sweep([&](int x, int y, Window& w) { initialise(x, y, w); }, -1);
    if (step) step(static_cast<double>(++pass) / passes);
    for (int it = 0; it < o_.patch_match_iterations; ++it)
      for (int colour = 0; colour < 2; ++colour) {
        sweep([&](int x, int y, Window& w) { update(x, y, it, colour, w); }, colour);
        if (step) step(static_cast<double>(++pass) / passes);
      }
    for (std::size_t i = 0; i < map_.depth.size(); ++i)
      if (map_.cost[i] > o_.max_photometric_cost) map_.depth[i] = 0.0f;
    return std::move(map_);
  }

 private:
  // Calls fn on every interior pixel of the colour (-1: all), rows in parallel.
  template <typename Fn>
  void sweep(const Fn& fn, int colour) {
    const int r = o_.ncc_window_radius;
    parallelFor(static_cast<std::size_t>(std::max(0, ref_.height - 2 * r)), 4, o_.threads,
                [&](std::size_t begin, std::size_t end) {
                  Window w;
                  for (std::size_t row = begin; row < end; ++row) {
                    const int y = static_cast<int>(row) + r;
                    int x0 = r;
                    if (colour >= 0 && ((x0 + y) & 1) != colour) ++x0;
                    for (int x = x0; x < ref_.width - r; x += colour >= 0 ? 2 : 1) fn(x, y, w);
                  }
                });
  }

  // The window's scale per pixel: the smallest power of two (up to ncc_max_window_scale) at which the
  // reference window, its offsets multiplied by it, no longer looks like itself shifted by one sample
  // step (the mean of its NCC with the window one step to the right and one step down is under
  // ncc_max_self_similarity). Where the texture is coarse against the pixel (a smooth wall at full
  // resolution, or any weakly textured surface) the plain window sees a ramp, whose NCC is the same at
  // every shift along it, and matches nothing reliably; the widened window keeps the same samples, so the
  // cost per pixel does not change. Where the texture is fine the base window stays and keeps edges sharp.
  std::vector<std::uint8_t> textureScales() const {
    std::vector<std::uint8_t> scales(static_cast<std::size_t>(ref_.width) * ref_.height, 1);
    if (o_.ncc_max_window_scale <= 1) return scales;
    const int r = o_.ncc_window_radius, step = o_.ncc_window_step;
    const std::size_t n = offsets_dx_.size();
    parallelFor(static_cast<std::size_t>(ref_.height), 8, o_.threads, [&](std::size_t begin, std::size_t end) {
      std::vector<float> a(n), b(n), c(n);
      for (std::size_t row = begin; row < end; ++row) {
        const int y = static_cast<int>(row);
        for (int x = 0; x < ref_.width; ++x) {
          int chosen = 1;
          for (int m = 1; m <= o_.ncc_max_window_scale; m *= 2) {
            // The window and its shifted copies must stay in the image.
            const int reach = m * (r + step);
            if (x - m * r < 0 || y - m * r < 0 || x + reach >= ref_.width || y + reach >= ref_.height) break;
            chosen = m;
            for (std::size_t k = 0; k < n; ++k) {
              const int px = x + m * offsets_dx_[k], py = y + m * offsets_dy_[k];
              a[k] = grey_.ptr<float>(py)[px];
              b[k] = grey_.ptr<float>(py)[px + m * step];
              c[k] = grey_.ptr<float>(py + m * step)[px];
            }
            if (0.5f * (plainNcc(a, b) + plainNcc(a, c)) < static_cast<float>(o_.ncc_max_self_similarity)) break;
          }
          scales[static_cast<std::size_t>(y) * ref_.width + x] = static_cast<std::uint8_t>(chosen);
        }
      }
    });
    return scales;
  }

  // The NCC of two sample vectors with spatial weights; 1 (alike) when either is flat.
  float plainNcc(const std::vector<float>& a, const std::vector<float>& b) const {
    float sw = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      const float w = spatial_[k];
      sw += w;
      sa += w * a[k];
      sb += w * b[k];
      saa += w * a[k] * a[k];
      sbb += w * b[k] * b[k];
      sab += w * a[k] * b[k];
    }
    const float ma = sa / sw, mb = sb / sw;
    const float va = saa / sw - ma * ma, vb = sbb / sw - mb * mb;
    if (va < kMinVariance || vb < kMinVariance) return 1.0f;
    return (sab / sw - ma * mb) / std::sqrt(va * vb);
  }

  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * ref_.width + x; }
  Vec3 ray(int x, int y) const { return {(x - cx_) / f_, (y - cy_) / f_, 1.0f}; }

  bool loadWindow(int x, int y, Window& w) const {
    const float centre = grey_.ptr<float>(y)[x];
    const std::size_t n = offsets_dx_.size();
    w.w.resize(n);
    w.r.resize(n);
    w.scale = scale_[index(x, y)];
    float sw = 0, swr = 0, swrr = 0;
    for (std::size_t s = 0; s < n; ++s) {
      const float v = grey_.ptr<float>(y + w.scale * offsets_dy_[s])[x + w.scale * offsets_dx_[s]];
      const int diff = std::min(255, static_cast<int>(std::abs(v - centre) + 0.5f));
      const float wt = spatial_[s] * colour_lut_[diff];
      w.w[s] = wt;
      w.r[s] = v;
      sw += wt;
      swr += wt * v;
      swrr += wt * v * v;
    }
    w.sum_w = sw;
    w.mean_r = swr / sw;
    w.var_r = swrr / sw - w.mean_r * w.mean_r;
    return w.var_r >= kMinVariance;
  }

  // 1 - NCC of the window of (x, y) warped by the plane (depth d at the pixel, normal n) into source s.
  float viewCost(const Source& s, int x, int y, float d, const Vec3& n, const Window& w) const {
    const Vec3 rp = ray(x, y);
    const float dp = d * dot(n, rp);  // n . X_p
    // M = R + t n^T / dp maps reference camera coordinates of the plane's points to the source's.
    float M[9];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) M[3 * i + j] = s.R[3 * i + j] + s.t[i] * n[j] / dp;
    // H = K_s M K_ref^-1, applied to (x + dx, y + dy, 1) as base + dx * c0 + dy * c1.
    float c0[3], c1[3], base[3];
    for (int i = 0; i < 3; ++i) {
      c0[i] = M[3 * i] / f_;
      c1[i] = M[3 * i + 1] / f_;
      base[i] = M[3 * i] * rp[0] + M[3 * i + 1] * rp[1] + M[3 * i + 2];
    }
    auto toPixel = [&](float* v) {
      const float X = v[0], Y = v[1], Z = v[2];
      v[0] = s.f * X + s.cx * Z;
      v[1] = s.f * Y + s.cy * Z;
      v[2] = Z;
    };
    toPixel(c0);
    toPixel(c1);
    toPixel(base);
    // The window's corners: when all four are in front of the source and inside it, so is every sample
    // (with a positive depth over the window, the homography keeps the window's image convex).
    const float max_x = static_cast<float>(s.width - 1), max_y = static_cast<float>(s.height - 1);
    const float r = static_cast<float>(w.scale * o_.ncc_window_radius);
    for (const float cxs : {-r, r})
      for (const float cys : {-r, r}) {
        const float hz = base[2] + cxs * c0[2] + cys * c1[2];
        if (hz <= 1e-6f) return kOutOfViewCost;
        const float u = (base[0] + cxs * c0[0] + cys * c1[0]) / hz;
        const float v = (base[1] + cxs * c0[1] + cys * c1[1]) / hz;
        if (!(u >= 0.0f && v >= 0.0f && u < max_x && v < max_y)) return kOutOfViewCost;
      }
    const std::size_t n_samples = offsets_dx_.size();
    const std::size_t stride = s.grey->step1();
    const float* img = s.grey->ptr<float>(0);
    float sws = 0, swss = 0, swrs = 0;
    for (std::size_t k = 0; k < n_samples; ++k) {
      const float fx = static_cast<float>(w.scale * offsets_dx_[k]), fy = static_cast<float>(w.scale * offsets_dy_[k]);
      const float inv_z = 1.0f / (base[2] + fx * c0[2] + fy * c1[2]);
      const float u = (base[0] + fx * c0[0] + fy * c1[0]) * inv_z;
      const float v = (base[1] + fx * c0[1] + fy * c1[1]) * inv_z;
      const int iu = static_cast<int>(u), iv = static_cast<int>(v);
      const float au = u - iu, av = v - iv;
      const float* p = img + static_cast<std::size_t>(iv) * stride + iu;
      const float top = p[0] + au * (p[1] - p[0]);
      const float bottom = p[stride] + au * (p[stride + 1] - p[stride]);
      const float val = top + av * (bottom - top);
      const float wt = w.w[k];
      sws += wt * val;
      swss += wt * val * val;
      swrs += wt * w.r[k] * val;
    }
    const float ms = sws / w.sum_w;
    const float var_s = swss / w.sum_w - ms * ms;
    if (var_s < kMinVariance) return kOutOfViewCost;
    const float cov = swrs / w.sum_w - w.mean_r * ms;
    const float ncc = cov / std::sqrt(w.var_r * var_s);
    return 1.0f - std::clamp(ncc, -1.0f, 1.0f);
  }

  float cost(int x, int y, float d, const Vec3& n, const Window& w) const {
    if (!(d >= dmin_ && d <= dmax_)) return 2.0f;
    if (dot(n, ray(x, y)) >= -1e-3f) return 2.0f;  // a plane seen edge-on or from behind
    std::array<float, 64> costs;
    const std::size_t k_all = sources_.size();
    for (std::size_t s = 0; s < k_all; ++s) costs[s] = viewCost(sources_[s], x, y, d, n, w);
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(o_.best_k_views), k_all);
    std::partial_sort(costs.begin(), costs.begin() + static_cast<std::ptrdiff_t>(k), costs.begin() + static_cast<std::ptrdiff_t>(k_all));
    float sum = 0;
    for (std::size_t i = 0; i < k; ++i) sum += costs[i];
    return sum / static_cast<float>(k);
  }

  Vec3 randomNormal(int x, int y, PixelRandom& rnd) const {
    const Vec3 r = normalized(ray(x, y));
    for (;;) {
      const Vec3 v{rnd.symmetric(), rnd.symmetric(), rnd.symmetric()};
      const float len2 = dot(v, v);
      if (len2 > 1.0f || len2 < 1e-4f) continue;
      // Uniform directions about the viewing ray, restricted to planes facing the camera.
      Vec3 n = normalized(v);
      if (dot(n, r) > 0.0f) n = {-n[0], -n[1], -n[2]};
      if (dot(n, r) < -0.1f) return n;
    }
  }

  Vec3 perturbNormal(const Vec3& n, float sigma, int x, int y, PixelRandom& rnd) const {
    const Vec3 p = normalized({n[0] + sigma * rnd.symmetric(), n[1] + sigma * rnd.symmetric(), n[2] + sigma * rnd.symmetric()});
    return dot(p, ray(x, y)) < -1e-3f ? p : n;
  }

  void store(std::size_t i, float d, const Vec3& n, float c) {
    map_.depth[i] = d;
    map_.normal[3 * i] = n[0];
    map_.normal[3 * i + 1] = n[1];
    map_.normal[3 * i + 2] = n[2];
    map_.cost[i] = c;
  }
  Vec3 normalAt(std::size_t i) const { return {map_.normal[3 * i], map_.normal[3 * i + 1], map_.normal[3 * i + 2]}; }

  void initialise(int x, int y, Window& w) {
    const std::size_t i = index(x, y);
    if (!loadWindow(x, y, w)) {
      store(i, 0.0f, {0, 0, -1}, 2.0f);
      return;
    }
    PixelRandom rnd(o_.seed, 0, x, y);
    // Uniform in inverse depth: as many samples per pixel of disparity near as far.
    const float d = 1.0f / (1.0f / dmax_ + rnd.uniform() * (1.0f / dmin_ - 1.0f / dmax_));
    const Vec3 n = randomNormal(x, y, rnd);
    store(i, d, n, cost(x, y, d, n, w));
  }

  void update(int x, int y, int it, int colour, Window& w) {
    const std::size_t i = index(x, y);
    if (map_.depth[i] <= 0.0f) return;  // untextured: left out from the start
    loadWindow(x, y, w);
    float best_d = map_.depth[i], best_c = map_.cost[i];
    Vec3 best_n = normalAt(i);
    const Vec3 rp = ray(x, y);
    auto tryPlane = [&](float d, const Vec3& n) {
      const float c = cost(x, y, d, n, w);
      if (c < best_c) {
        best_c = c;
        best_d = d;
        best_n = n;
      }
    };
    // Propagation (the adaptive checkerboard of ACMH): in each of the four directions, of the pixels of
    // the other colour on the line up to kReach away (fixed during this half-sweep), the plane with the
    // lowest cost, intersected with this pixel's ray. One evaluation per direction reaches as far as 15
    // pixels.
    static constexpr int kDirections[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
    for (const auto& dir : kDirections) {
      std::size_t pick = 0;
      float pick_cost = 3.0f;
      int pick_x = 0, pick_y = 0;
      for (int dist = 1; dist <= kReach; dist += 2) {
        const int nx = x + dir[0] * dist, ny = y + dir[1] * dist;
        if (nx < 0 || ny < 0 || nx >= ref_.width || ny >= ref_.height) break;
        const std::size_t j = index(nx, ny);
        if (map_.depth[j] > 0.0f && map_.cost[j] < pick_cost) {
          pick = j;
          pick_cost = map_.cost[j];
          pick_x = nx;
          pick_y = ny;
        }
      }
      if (pick_cost > 2.0f) continue;
      const Vec3 nj = normalAt(pick);
      const float denom = dot(nj, rp);
      if (denom >= -1e-6f) continue;
      tryPlane(map_.depth[pick] * dot(nj, ray(pick_x, pick_y)) / denom, nj);
    }
    // Refinement: a coarse and a fine random step about the best plane, shrinking every iteration.
    PixelRandom rnd(o_.seed, 1 + 2 * it + colour, x, y);
    const float scale = std::ldexp(1.0f, -it);
    const Vec3 n0 = best_n;
    const float d0 = best_d;
    tryPlane(d0 + 0.25f * scale * (dmax_ - dmin_) * rnd.symmetric(), perturbNormal(n0, 0.5f * scale, x, y, rnd));
    tryPlane(d0 * (1.0f + 0.02f * scale * rnd.symmetric()), perturbNormal(n0, 0.1f * scale, x, y, rnd));
    store(i, best_d, best_n, best_c);
  }

  const DenseView& ref_;
  const cv::Mat& grey_;
  float dmin_, dmax_;
  DensifyOptions o_;
  std::vector<Source> sources_;
  std::vector<int> offsets_dx_, offsets_dy_;
  std::vector<float> spatial_;
  std::array<float, 256> colour_lut_{};
  float f_ = 1, cx_ = 0, cy_ = 0;
  DepthMap map_;
  std::vector<std::uint8_t> scale_;  ///< textureScales
};

}  // namespace

DepthMap patchMatch(const DenseView& ref, const cv::Mat& ref_grey, const std::vector<PatchMatchSource>& sources,
                    double depth_min, double depth_max, const DensifyOptions& options,
                    const std::function<void(double)>& step) {
  Matcher matcher(ref, ref_grey, sources, depth_min, depth_max, options);
  return matcher.run(step);
}

}  // namespace volchange::dense
