// SPDX-License-Identifier: Apache-2.0
// The ray caster: camera rays, BVH traversal, standard shaders and lights, pixel filter.
//
// Only primary rays exist: RISpec's standard lights cast no shadows and the standard
// surfaces trace nothing (shinymetal's environment term needs a map), so a sample is the
// front-to-back composite of the surfaces along one camera ray.
#include "rib/render/render.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <thread>

#include "deadline.hpp"
#include "rib/spelling.hpp"
#include "scene_data.hpp"
#include "trace.hpp"

namespace rib::render {

using namespace detail;

double filterWeight(const FilterSpec& f, double x, double y) {
    const double hx = f.xwidth * 0.5, hy = f.ywidth * 0.5;
    // Half-open support [-w/2, w/2): a sample on a shared pixel boundary counts once.
    if (!(x >= -hx && x < hx && y >= -hy && y < hy)) return 0;
    const std::string& n = f.name;
    if (n == "box") return 1;
    if (n == "triangle") return ((hx - std::fabs(x)) / hx) * ((hy - std::fabs(y)) / hy);
    if (n == "catmull-rom") {
        const double r = std::hypot(x, y);
        if (r < 1) return 3 * r * r * r - 5 * r * r + 2;
        if (r < 2) return -r * r * r + 5 * r * r - 8 * r + 4;
        return 0;
    }
    if (n == "sinc") {
        auto s = [](double t) {
            if (t == 0) return 1.0;
            const double a = std::numbers::pi * t;
            return std::sin(a) / a;
        };
        return s(x) * s(y);
    }
    // gaussian (the default and the fallback for unknown names, warned by the builder).
    return std::exp(-8.0 * (x * x / (f.xwidth * f.xwidth) + y * y / (f.ywidth * f.ywidth)));
}

namespace {

// 32x32: a filter margin of one pixel re-traces 13% of a tile's samples (27% at 16x16), and a
// 512x384 image still has 192 tiles to balance over the threads.
constexpr int kTile = 32;
constexpr int kMaxLayers = 64;

struct RayCamera {
    bool perspective = false;
    double tanHalf = 1;
    double l = -1, r = 1, b = -1, t = 1;
    double xres = 1, yres = 1;
    double nearClip = 0, farClip = 1e38;

    void ray(double xr, double yr, Vec3& o, Vec3& d) const {
        const double xs = l + (xr / xres) * (r - l);
        const double ys = t - (yr / yres) * (t - b);
        if (perspective) {
            o = {0, 0, 0};
            d = {xs * tanHalf, ys * tanHalf, 1};
        } else {
            o = {xs, ys, 0};
            d = {0, 0, 1};
        }
    }
};

double smoothstep(double a, double b, double x) {
    if (a == b) return x < a ? 0 : 1;
    const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
    return t * t * (3 - 2 * t);
}

struct Surface {
    Vec3 P, N, Ng, Cs, Os;
    double s = 0, t = 0;
    const Material* material = nullptr;
    bool twoSided = true;
};

void surfaceAt(const SceneData& s, const Hit& h, const Vec3& o, const Vec3& d, Surface& out) {
    out.P = o + d * h.t;
    if (h.ref.geom == PrimRef::kQuadricGeom) {
        const Quadric& q = s.quadrics[h.ref.index];
        const Vec3 g = quadricGradient(q, h.po) * q.normalSign;
        out.Ng = normalize(xformNormal(g, q.toObject));
        out.N = out.Ng;
        out.Cs = q.Cs.at(h.u, h.v);
        out.Os = q.Os.at(h.u, h.v);
        const auto& st = q.st;
        const double u = h.u, v = h.v;
        out.s = (st[0] * (1 - u) + st[2] * u) * (1 - v) + (st[4] * (1 - u) + st[6] * u) * v;
        out.t = (st[1] * (1 - u) + st[3] * u) * (1 - v) + (st[5] * (1 - u) + st[7] * u) * v;
        out.material = &s.materials[q.material];
        out.twoSided = q.twoSided;
        return;
    }
    const Mesh& m = s.meshes[h.ref.geom];
    const std::uint32_t* tri = &m.tri[std::size_t{h.ref.index} * 3];
    const double b1 = h.u, b2 = h.v, b0 = 1 - b1 - b2;
    const Vec3 ng = cross(m.P[tri[1]] - m.P[tri[0]], m.P[tri[2]] - m.P[tri[0]]);
    out.Ng = normalize(m.flip ? -ng : ng);
    out.N = m.N.empty() ? out.Ng : normalize(m.N[tri[0]] * b0 + m.N[tri[1]] * b1 + m.N[tri[2]] * b2);
    if (!finite(out.N) || length(out.N) == 0) out.N = out.Ng;
    auto interp = [&](const std::vector<Vec3>& a, const std::vector<Vec3>& face, const Vec3& c) {
        if (!a.empty()) return a[tri[0]] * b0 + a[tri[1]] * b1 + a[tri[2]] * b2;
        if (!face.empty()) return face[m.face[h.ref.index]];
        return c;
    };
    out.Cs = interp(m.Cs, m.faceCs, m.constCs);
    out.Os = interp(m.Os, m.faceOs, m.constOs);
    if (!m.st.empty()) {
        out.s = m.st[tri[0]][0] * b0 + m.st[tri[1]][0] * b1 + m.st[tri[2]][0] * b2;
        out.t = m.st[tri[0]][1] * b0 + m.st[tri[1]][1] * b1 + m.st[tri[2]][1] * b2;
    }
    out.material = &s.materials[m.material];
    out.twoSided = m.twoSided;
}

Vec3 shade(const SceneData& s, const Surface& sf, const Vec3& I, Vec3& Oi) {
    const Material& mat = *sf.material;
    Oi = sf.Os;
    Vec3 Cs = mat.tint ? *mat.tint : sf.Cs;
    if (mat.kind == SurfaceKind::Constant) return sf.Os * Cs;
    // faceforward(normalize(N), I) with Ng as the reference (RSL).
    const Vec3 Nf = dot(I, sf.Ng) > 0 ? -sf.N : sf.N;
    const Vec3 V = -normalize(I);
    if (mat.kind == SurfaceKind::Default) return sf.Os * Cs * std::fabs(dot(Nf, V));
    Vec3 amb{}, diff{}, spec{};
    const bool wantSpec = mat.kind != SurfaceKind::Matte;
    const double invRough = mat.roughness > 0 ? 1.0 / mat.roughness : 1e6;
    for (std::uint32_t li : mat.lights) {
        const Light& l = s.lights[li];
        Vec3 Cl = l.color, L;
        switch (l.kind) {
        case LightKind::Ambient: amb += Cl; continue;
        case LightKind::Distant: L = -l.axis; break;
        case LightKind::Point: {
            const Vec3 Lv = l.from - sf.P;
            const double d2 = dot(Lv, Lv);
            Cl = Cl / d2;
            L = normalize(Lv);
            break;
        }
        case LightKind::Spot: {
            const Vec3 Lv = l.from - sf.P;
            const double d2 = dot(Lv, Lv);
            L = normalize(Lv);
            const double cosangle = dot(-L, l.axis);
            if (cosangle < l.cosOuter) continue;
            Cl = Cl * (std::pow(cosangle, l.beam) / d2 * smoothstep(l.cosOuter, l.cosInner, cosangle));
            break;
        }
        }
        const double nl = dot(Nf, L);
        if (nl > 0) diff += Cl * nl;
        if (wantSpec) {
            const Vec3 H = normalize(L + V);
            const double nh = dot(Nf, H);
            if (nh > 0) spec += Cl * std::pow(nh, invRough);
        }
    }
    switch (mat.kind) {
    case SurfaceKind::Matte: return sf.Os * Cs * (amb * mat.Ka + diff * mat.Kd);
    case SurfaceKind::Metal:
    case SurfaceKind::ShinyMetal: return sf.Os * Cs * (amb * mat.Ka + spec * mat.Ks);
    case SurfaceKind::PaintedPlastic:
        if (mat.texture >= 0) Cs = Cs * s.textures[static_cast<std::size_t>(mat.texture)].lookup(sf.s, sf.t);
        [[fallthrough]];
    case SurfaceKind::Plastic:
        return sf.Os * (Cs * (amb * mat.Ka + diff * mat.Kd) + mat.specularColor * spec * mat.Ks);
    case SurfaceKind::Constant:
    case SurfaceKind::Default: break;
    }
    return sf.Os * Cs;
}

Vec3 sanitize(const Vec3& v) {
    return {std::isfinite(v.x) ? v.x : 0, std::isfinite(v.y) ? v.y : 0, std::isfinite(v.z) ? v.z : 0};
}

struct Sample {
    float dx, dy;     // offset inside the pixel, [0, 1)
    float r, g, b, a;
    float z;
};

// Front-to-back compositing of every surface along the ray.
void traceSample(const SceneData& s, const RayCamera& cam, double xr, double yr, Sample& out) {
    Vec3 o, d;
    cam.ray(xr, yr, o, d);
    Vec3 C{}, A{};
    double firstZ = cam.farClip;
    double tmin = cam.nearClip;
    // Primitives are closed in their own (tmin, tmax) test; start just inside the near plane.
    double lo = std::nextafter(tmin, -1.0);
    bool any = false;
    for (int layer = 0; layer < kMaxLayers; ++layer) {
        Hit h;
        if (!closestHit(s, o, d, lo, cam.farClip, h)) break;
        lo = h.t;
        Surface sf;
        surfaceAt(s, h, o, d, sf);
        if (!sf.twoSided && dot(sf.Ng, d) > 0) continue;   // Sides 1: back faces are invisible
        if (!any) firstZ = h.t * d.z;
        any = true;
        if (sf.material->matte) {
            // Holdout: hides what is behind, adds neither colour nor alpha.
            break;
        }
        Vec3 Oi;
        Vec3 Ci = sanitize(shade(s, sf, d, Oi));
        Oi = sanitize(Oi);
        const Vec3 T = Vec3{1, 1, 1} - A;
        C += T * Ci;
        A += T * Oi;
        if (A.x >= 0.9999 && A.y >= 0.9999 && A.z >= 0.9999) break;
    }
    out.r = static_cast<float>(C.x);
    out.g = static_cast<float>(C.y);
    out.b = static_cast<float>(C.z);
    out.a = static_cast<float>(std::clamp((A.x + A.y + A.z) / 3.0, 0.0, 1.0));
    out.z = static_cast<float>(std::min(firstZ, 3.0e38));
}

std::uint64_t pixelSeed(std::uint64_t seed, int x, int y) {
    const auto ux = static_cast<std::uint64_t>(static_cast<std::uint32_t>(x));
    const auto uy = static_cast<std::uint64_t>(static_cast<std::uint32_t>(y));
    return splitmix64(splitmix64(seed) ^ (ux << 32 | uy));
}

}  // namespace

FrameCost frameCost(const Scene& scene, const RenderOptions& options) {
    const Camera& cam = scene.camera;
    const auto px = cam.cropPixels(options.crop ? *options.crop : cam.crop);
    FrameCost cost;
    cost.width = static_cast<std::uint64_t>(std::max(0, px[1] - px[0]));
    cost.height = static_cast<std::uint64_t>(std::max(0, px[3] - px[2]));
    cost.xsamples = options.samples > 0 ? std::min(options.samples, 64)
                                        : std::clamp(static_cast<int>(std::ceil(cam.xsamples)), 1, 64);
    cost.ysamples = options.samples > 0 ? std::min(options.samples, 64)
                                        : std::clamp(static_cast<int>(std::ceil(cam.ysamples)), 1, 64);
    return cost;
}

bool checkFrameBudgets(const Scene& scene, const RenderOptions& options, DiagnosticEngine& diags) {
    const FrameCost cost = frameCost(scene, options);
    bool ok = true;
    if (cost.pixels() > options.maxPixels) {
        diags.report(DiagCode::RenderPixelBudget, scene.camera.formatRange,
                     "the image is " + std::to_string(cost.width) + " x " + std::to_string(cost.height) + " = " +
                         std::to_string(cost.pixels()) + " pixels, over the pixel budget of " +
                         std::to_string(options.maxPixels) + " (raise it with ribrender --max-pixels); frame " +
                         std::to_string(scene.index) + " is not rendered");
        ok = false;
    }
    if (cost.samples() > options.maxSamples) {
        const bool fromOption = options.samples > 0;
        diags.report(DiagCode::RenderSampleBudget, fromOption ? SourceRange{} : scene.camera.pixelSamplesRange,
                     std::to_string(cost.xsamples) + " x " + std::to_string(cost.ysamples) + " = " +
                         std::to_string(cost.samples()) + " samples per pixel" +
                         (fromOption ? " (--samples)" : "") + ", over the sample budget of " +
                         std::to_string(options.maxSamples) + " (raise it with ribrender --max-samples); frame " +
                         std::to_string(scene.index) + " is not rendered");
        ok = false;
    }
    return ok;
}

namespace {

// The renderer proper; false (and an empty image) when the time budget ran out first.
bool renderWithin(const Scene& scene, const RenderOptions& options, Image& img) {
    const Deadline deadline(options.maxSeconds);
    const Camera& cam = scene.camera;
    const FrameCost cost = frameCost(scene, options);
    if (cost.pixels() > options.maxPixels || cost.samples() > options.maxSamples) return true;   // over a budget
    img.xres = std::max(1, cam.xres);
    img.yres = std::max(1, cam.yres);
    const auto px = cam.cropPixels(options.crop ? *options.crop : cam.crop);
    img.x0 = px[0];
    img.y0 = px[2];
    img.width = static_cast<int>(cost.width);
    img.height = static_cast<int>(cost.height);
    const std::size_t npix = static_cast<std::size_t>(cost.pixels());
    img.rgba.assign(npix * 4, 0.0f);
    img.depth.assign(npix, static_cast<float>(std::min(cam.farClip, 3.0e38)));
    if (npix == 0) return true;

    RayCamera rc;
    rc.perspective = cam.projection == ProjectionKind::Perspective;
    rc.tanHalf = std::tan(std::clamp(cam.fov, 1e-9, 180.0) * std::numbers::pi / 360.0);
    const auto sw = cam.effectiveScreenWindow();
    rc.l = sw[0], rc.r = sw[1], rc.b = sw[2], rc.t = sw[3];
    rc.xres = img.xres, rc.yres = img.yres;
    rc.nearClip = cam.nearClip;
    rc.farClip = cam.farClip;

    const int nx = cost.xsamples, ny = cost.ysamples, spp = cost.samples();
    FilterSpec filter = cam.filter;
    filter.xwidth = std::clamp(filter.xwidth, 1e-3f, 16.0f);
    filter.ywidth = std::clamp(filter.ywidth, 1e-3f, 16.0f);
    const int mx = static_cast<int>(std::floor(filter.xwidth * 0.5 + 0.5));
    const int my = static_cast<int>(std::floor(filter.ywidth * 0.5 + 0.5));
    const SceneData empty{};
    const SceneData& sd = scene.data ? *scene.data : empty;

    // In 64 bits: a width near 2^31 (a raised budget) must not wrap the tile count.
    const std::int64_t tilesX64 = (std::int64_t{img.width} + kTile - 1) / kTile;
    const std::int64_t tilesY64 = (std::int64_t{img.height} + kTile - 1) / kTile;
    if (tilesX64 * tilesY64 > std::numeric_limits<int>::max()) {
        img = Image{};
        return true;
    }
    const int tilesX = static_cast<int>(tilesX64), ntiles = static_cast<int>(tilesX64 * tilesY64);
    // Tiles are handed out dynamically; the two counters sit on separate cache lines.
    alignas(64) std::atomic<int> nextTile{0};
    alignas(64) std::atomic<int> doneTiles{0};
    std::mutex progressMutex;
    // Set by the first worker to see the deadline pass; every worker stops at its next pixel.
    std::atomic<bool> outOfTime{false};
    const double invGamma = cam.gamma > 0 ? 1.0 / cam.gamma : 1.0;

    auto worker = [&] {
        const int bw = kTile + 2 * mx, bh = kTile + 2 * my;
        std::vector<Sample> buf(static_cast<std::size_t>(bw) * static_cast<std::size_t>(bh) * static_cast<std::size_t>(spp));
        for (;;) {
            const int tile = nextTile.fetch_add(1);
            if (tile >= ntiles || outOfTime.load(std::memory_order_relaxed)) break;
            const int tx0 = img.x0 + (tile % tilesX) * kTile, ty0 = img.y0 + (tile / tilesX) * kTile;
            const int tx1 = std::min(tx0 + kTile, img.x0 + img.width), ty1 = std::min(ty0 + kTile, img.y0 + img.height);
            // Samples of the tile plus the filter margin; every pixel's samples depend only on
            // its raster position, so tiles overlap without changing any value.
            const int sx0 = tx0 - mx, sy0 = ty0 - my, sx1 = tx1 + mx, sy1 = ty1 + my;
            for (int y = sy0; y < sy1; ++y)
                for (int x = sx0; x < sx1; ++x) {
                    // A pixel costs at least its samples' rays, far more than reading the clock.
                    if (outOfTime.load(std::memory_order_relaxed)) return;
                    if (deadline.passed()) {
                        outOfTime.store(true, std::memory_order_relaxed);
                        return;
                    }
                    Pcg32 rng(pixelSeed(options.seed, x, y));
                    Sample* ps = &buf[(static_cast<std::size_t>(y - sy0) * static_cast<std::size_t>(bw) + static_cast<std::size_t>(x - sx0)) * static_cast<std::size_t>(spp)];
                    for (int j = 0; j < ny; ++j)
                        for (int i = 0; i < nx; ++i) {
                            const double dx = (i + rng.uniform()) / nx, dy = (j + rng.uniform()) / ny;
                            Sample& smp = ps[j * nx + i];
                            smp.dx = static_cast<float>(dx);
                            smp.dy = static_cast<float>(dy);
                            traceSample(sd, rc, x + dx, y + dy, smp);
                        }
                }
            for (int y = ty0; y < ty1; ++y)
                for (int x = tx0; x < tx1; ++x) {
                    double acc[4] = {0, 0, 0, 0}, wsum = 0;
                    for (int qy = y - my; qy <= y + my; ++qy)
                        for (int qx = x - mx; qx <= x + mx; ++qx) {
                            const Sample* ps = &buf[(static_cast<std::size_t>(qy - sy0) * static_cast<std::size_t>(bw) + static_cast<std::size_t>(qx - sx0)) * static_cast<std::size_t>(spp)];
                            for (int k = 0; k < spp; ++k) {
                                const Sample& smp = ps[k];
                                const double w = filterWeight(filter, qx + static_cast<double>(smp.dx) - (x + 0.5),
                                                              qy + static_cast<double>(smp.dy) - (y + 0.5));
                                if (w == 0) continue;
                                acc[0] += w * smp.r, acc[1] += w * smp.g, acc[2] += w * smp.b, acc[3] += w * smp.a;
                                wsum += w;
                            }
                        }
                    const std::size_t o = static_cast<std::size_t>(y - img.y0) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x - img.x0);
                    for (int c = 0; c < 4; ++c) {
                        double v = wsum != 0 ? acc[c] / wsum : 0;
                        if (c < 3) {
                            v *= cam.gain;
                            if (invGamma != 1 && v > 0) v = std::pow(v, invGamma);
                        }
                        if (!std::isfinite(v)) v = 0;
                        img.rgba[o * 4 + static_cast<std::size_t>(c)] = static_cast<float>(v);
                    }
                    // Depth: nearest hit among the pixel's own samples.
                    const Sample* own = &buf[(static_cast<std::size_t>(y - sy0) * static_cast<std::size_t>(bw) + static_cast<std::size_t>(x - sx0)) * static_cast<std::size_t>(spp)];
                    float z = img.depth[o];
                    for (int k = 0; k < spp; ++k) z = std::min(z, own[k].z);
                    img.depth[o] = z;
                }
            const int done = doneTiles.fetch_add(1) + 1;
            if (options.progress) {
                std::lock_guard<std::mutex> lock(progressMutex);
                options.progress(done, ntiles);
            }
        }
    };
    int threads = options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
    threads = std::clamp(threads, 1, std::max(1, ntiles));
    if (threads == 1) {
        worker();
    } else {
        std::vector<std::thread> pool;
        pool.reserve(static_cast<std::size_t>(threads));
        for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
        for (auto& t : pool) t.join();
    }
    if (outOfTime.load()) {
        img = Image{};
        return false;
    }
    return true;
}

}  // namespace

Image render(const Scene& scene, const RenderOptions& options) {
    Image img;
    renderWithin(scene, options, img);
    return img;
}

std::optional<Image> render(const Scene& scene, const RenderOptions& options, DiagnosticEngine& diags) {
    if (!checkFrameBudgets(scene, options, diags)) return std::nullopt;
    Image img;
    if (!renderWithin(scene, options, img)) {
        diags.report(DiagCode::RenderTimeBudget, SourceRange{},
                     "frame " + std::to_string(scene.index) + " ran past the time budget of " +
                         doubleText(options.maxSeconds) +
                         " s (raise it with ribrender --max-seconds, RenderOptions::maxSeconds); it is not rendered, "
                         "no image is written");
        return std::nullopt;
    }
    return img;
}

}  // namespace rib::render
