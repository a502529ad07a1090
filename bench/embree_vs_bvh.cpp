// SPDX-License-Identifier: Apache-2.0
// rib_bench_embree: ray-triangle throughput of the renderer's BVH against Embree 3 on the
// same rays of the same mesh, single-threaded, CPU time, with every hit cross-checked.
//
//   rib_bench_embree [--mesh sphere|soup] [--tris N] [--rays N] [--seed S] [--repeat R]
//                    [--no-packets]
//
// Exit status: 0 ok, 1 the two disagree on more than 0.1% of the rays of a set, 2 usage.
#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "bvh.hpp"
#include "math.hpp"
#include "scene_data.hpp"
#include "trace.hpp"

namespace {

using rib::render::detail::Hit;
using rib::render::detail::Mesh;
using rib::render::detail::Pcg32;
using rib::render::detail::PrimRef;
using rib::render::detail::SceneData;
using rib::Vec3;

// Thread CPU time: the machine is shared, so wall time measures the other jobs too, and
// Embree's TBB workers (idle while tracing) must not be charged to either side.
double threadCpu() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}
double processCpu() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

struct Options {
    std::string mesh = "sphere";
    std::uint64_t tris = 1000000;
    std::uint64_t rays = 1000000;   // per ray set
    std::uint64_t seed = 1;
    int repeat = 3;
    bool packets = true;
};

// The geometry in float, as Embree stores it; the renderer gets the same values widened
// to double, so both intersect exactly the same triangles.
struct FloatMesh {
    std::vector<float> P;             // xyz per vertex, plus one float of padding (Embree reads 16 bytes)
    std::vector<std::uint32_t> tri;   // 3 per triangle
    std::size_t vertexCount() const { return (P.size() - 1) / 3; }
};

// A bumpy sphere of radius about 1: rings of 2n vertices, two poles, 4 n (n - 1) triangles.
FloatMesh makeSphere(std::uint64_t wantTris) {
    const auto n = static_cast<std::uint32_t>(std::max(2.0, std::round(0.5 + 0.5 * std::sqrt(1.0 + static_cast<double>(wantTris)))));
    const std::uint32_t nu = 2 * n;
    FloatMesh m;
    auto vertex = [&](double theta, double phi) {
        const double r = 1 + 0.05 * std::sin(23 * theta) * std::cos(17 * phi);
        m.P.push_back(static_cast<float>(r * std::sin(theta) * std::cos(phi)));
        m.P.push_back(static_cast<float>(r * std::sin(theta) * std::sin(phi)));
        m.P.push_back(static_cast<float>(r * std::cos(theta)));
    };
    vertex(0, 0);   // north pole, vertex 0
    for (std::uint32_t j = 1; j < n; ++j)
        for (std::uint32_t i = 0; i < nu; ++i) vertex(std::numbers::pi * j / n, 2 * std::numbers::pi * i / nu);
    vertex(std::numbers::pi, 0);   // south pole
    const auto south = static_cast<std::uint32_t>(m.P.size() / 3 - 1);
    auto ring = [&](std::uint32_t j, std::uint32_t i) { return 1 + (j - 1) * nu + i % nu; };
    for (std::uint32_t i = 0; i < nu; ++i) m.tri.insert(m.tri.end(), {0u, ring(1, i), ring(1, i + 1)});
    for (std::uint32_t j = 1; j + 1 < n; ++j)
        for (std::uint32_t i = 0; i < nu; ++i) {
            m.tri.insert(m.tri.end(), {ring(j, i), ring(j + 1, i), ring(j + 1, i + 1)});
            m.tri.insert(m.tri.end(), {ring(j, i), ring(j + 1, i + 1), ring(j, i + 1)});
        }
    for (std::uint32_t i = 0; i < nu; ++i) m.tri.insert(m.tri.end(), {ring(n - 1, i), south, ring(n - 1, i + 1)});
    m.P.push_back(0);
    return m;
}

// Seeded random triangles in [-1, 1]^3, each a few times the mean spacing across, so they
// overlap and a ray crosses many boxes: the incoherent worst case.
FloatMesh makeSoup(std::uint64_t tris, std::uint64_t seed) {
    FloatMesh m;
    Pcg32 rng(seed, 7);
    const double size = 1.5 * std::cbrt(8.0 / static_cast<double>(tris));
    for (std::uint64_t t = 0; t < tris; ++t) {
        const double cx = 2 * rng.uniform() - 1, cy = 2 * rng.uniform() - 1, cz = 2 * rng.uniform() - 1;
        for (int k = 0; k < 3; ++k) {
            m.P.push_back(static_cast<float>(cx + size * (rng.uniform() - 0.5)));
            m.P.push_back(static_cast<float>(cy + size * (rng.uniform() - 0.5)));
            m.P.push_back(static_cast<float>(cz + size * (rng.uniform() - 0.5)));
            m.tri.push_back(static_cast<std::uint32_t>(3 * t + static_cast<std::uint64_t>(k)));
        }
    }
    m.P.push_back(0);
    return m;
}

struct Rays {
    std::string name;
    std::vector<float> o, d;   // xyz each
    bool coherent = false;
    std::size_t size() const { return o.size() / 3; }
};

// Pinhole camera rays through the mesh's bound, jittered per pixel, in 8x8 tiles (8
// consecutive rays are one row of a tile), as a tile renderer shoots them.
Rays cameraRays(std::uint64_t count, std::uint64_t seed) {
    Rays r;
    r.name = "camera";
    r.coherent = true;
    auto side = static_cast<std::uint32_t>(std::max(8.0, std::floor(std::sqrt(static_cast<double>(count)) / 8) * 8));
    const Vec3 eye{0.7, 0.9, 3.4};
    const Vec3 fwd = rib::normalize(-eye);
    const Vec3 right = rib::normalize(rib::cross(fwd, Vec3{0, 1, 0}));
    const Vec3 up = rib::cross(right, fwd);
    const double tanHalf = std::tan(0.5 * 40 * std::numbers::pi / 180);
    Pcg32 rng(seed, 11);
    for (std::uint32_t ty = 0; ty < side; ty += 8)
        for (std::uint32_t tx = 0; tx < side; tx += 8)
            for (std::uint32_t y = ty; y < ty + 8; ++y)
                for (std::uint32_t x = tx; x < tx + 8; ++x) {
                    const double sx = (2 * (x + rng.uniform()) / side - 1) * tanHalf;
                    const double sy = (1 - 2 * (y + rng.uniform()) / side) * tanHalf;
                    const Vec3 d = rib::normalize(fwd + right * sx + up * sy);
                    r.o.insert(r.o.end(), {static_cast<float>(eye.x), static_cast<float>(eye.y), static_cast<float>(eye.z)});
                    r.d.insert(r.d.end(), {static_cast<float>(d.x), static_cast<float>(d.y), static_cast<float>(d.z)});
                }
    return r;
}

// Origins uniform in [-1.5, 1.5]^3 (inside and outside the mesh), directions uniform on
// the sphere: no two consecutive rays share anything.
Rays randomRays(std::uint64_t count, std::uint64_t seed) {
    Rays r;
    r.name = "random";
    Pcg32 rng(seed, 13);
    for (std::uint64_t i = 0; i < count; ++i) {
        const double ox = 3 * rng.uniform() - 1.5, oy = 3 * rng.uniform() - 1.5, oz = 3 * rng.uniform() - 1.5;
        const double z = 2 * rng.uniform() - 1, a = 2 * std::numbers::pi * rng.uniform();
        const double s = std::sqrt(std::max(0.0, 1 - z * z));
        r.o.insert(r.o.end(), {static_cast<float>(ox), static_cast<float>(oy), static_cast<float>(oz)});
        r.d.insert(r.d.end(), {static_cast<float>(s * std::cos(a)), static_cast<float>(s * std::sin(a)), static_cast<float>(z)});
    }
    return r;
}

struct Result {
    std::vector<float> t;              // +inf for a miss
    std::vector<std::uint32_t> prim;   // triangle index, or ~0u
    double cpu = 0;                    // best of the repeats, seconds
};

// The renderer's own traversal (trace.hpp, the function render.cpp calls per layer of a
// camera ray), on a scene that holds just this mesh.
void traceLibrib(const SceneData& scene, const Rays& rays, Result& res) {
    const std::size_t n = rays.size();
    const double inf = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 o{rays.o[3 * i], rays.o[3 * i + 1], rays.o[3 * i + 2]};
        const Vec3 d{rays.d[3 * i], rays.d[3 * i + 1], rays.d[3 * i + 2]};
        Hit h;
        const bool hit = rib::render::detail::closestHit(scene, o, d, 0, inf, h);
        res.t[i] = hit ? static_cast<float>(h.t) : std::numeric_limits<float>::infinity();
        res.prim[i] = hit ? h.ref.index : ~0u;
    }
}

void traceEmbree1(RTCScene scene, const Rays& rays, Result& res) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    const std::size_t n = rays.size();
    for (std::size_t i = 0; i < n; ++i) {
        RTCRayHit rh{};
        rh.ray.org_x = rays.o[3 * i], rh.ray.org_y = rays.o[3 * i + 1], rh.ray.org_z = rays.o[3 * i + 2];
        rh.ray.dir_x = rays.d[3 * i], rh.ray.dir_y = rays.d[3 * i + 1], rh.ray.dir_z = rays.d[3 * i + 2];
        rh.ray.tnear = 0;
        rh.ray.tfar = std::numeric_limits<float>::infinity();
        rh.ray.mask = ~0u;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &ctx, &rh);
        const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        res.t[i] = hit ? rh.ray.tfar : std::numeric_limits<float>::infinity();
        res.prim[i] = hit ? rh.hit.primID : ~0u;
    }
}

// Packets of W consecutive rays (a tile row for camera rays); the last one may be partial.
template <int W, typename Packet, typename Fn>
void traceEmbreeN(RTCScene scene, const Rays& rays, Result& res, Fn intersect) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = rays.coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    const std::size_t n = rays.size();
    alignas(64) int valid[W];
    alignas(64) Packet rh;
    for (std::size_t base = 0; base < n; base += W) {
        for (int k = 0; k < W; ++k) {
            const std::size_t i = base + static_cast<std::size_t>(k);
            const bool on = i < n;
            const std::size_t j = on ? i : base;
            valid[k] = on ? -1 : 0;
            rh.ray.org_x[k] = rays.o[3 * j], rh.ray.org_y[k] = rays.o[3 * j + 1], rh.ray.org_z[k] = rays.o[3 * j + 2];
            rh.ray.dir_x[k] = rays.d[3 * j], rh.ray.dir_y[k] = rays.d[3 * j + 1], rh.ray.dir_z[k] = rays.d[3 * j + 2];
            rh.ray.tnear[k] = 0;
            rh.ray.tfar[k] = std::numeric_limits<float>::infinity();
            rh.ray.mask[k] = ~0u;
            rh.ray.time[k] = 0;
            rh.ray.flags[k] = 0;
            rh.ray.id[k] = static_cast<unsigned>(k);
            rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
        }
        intersect(valid, scene, &ctx, &rh);
        for (int k = 0; k < W && base + static_cast<std::size_t>(k) < n; ++k) {
            const std::size_t i = base + static_cast<std::size_t>(k);
            const bool hit = rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
            res.t[i] = hit ? rh.ray.tfar[k] : std::numeric_limits<float>::infinity();
            res.prim[i] = hit ? rh.hit.primID[k] : ~0u;
        }
    }
}

struct Agreement {
    std::size_t rays = 0, agree = 0, hitMiss = 0, distance = 0, samePrim = 0, hits = 0;
    double fraction() const { return rays ? static_cast<double>(agree) / static_cast<double>(rays) : 1; }
};

// Hit/miss must match and hit distances agree within a relative 1e-4.
Agreement compare(const Result& a, const Result& b) {
    Agreement g;
    g.rays = a.t.size();
    for (std::size_t i = 0; i < g.rays; ++i) {
        const bool ha = std::isfinite(a.t[i]), hb = std::isfinite(b.t[i]);
        if (ha != hb) {
            ++g.hitMiss;
            continue;
        }
        if (ha) {
            ++g.hits;
            const double ta = a.t[i], tb = b.t[i];
            if (std::fabs(ta - tb) > 1e-4 * std::max(std::fabs(ta), std::fabs(tb))) {
                ++g.distance;
                continue;
            }
            if (a.prim[i] == b.prim[i]) ++g.samePrim;
        }
        ++g.agree;
    }
    return g;
}

[[noreturn]] void usage(const char* msg) {
    if (msg) std::fprintf(stderr, "rib_bench_embree: error: %s\n", msg);
    std::fprintf(stderr,
                 "usage: rib_bench_embree [--mesh sphere|soup] [--tris N] [--rays N] [--seed S] [--repeat R] [--no-packets]\n"
                 "  Traces the same seeded camera and random rays against the same mesh with librib's\n"
                 "  BVH and with Embree 3 (rtcIntersect1, rtcIntersect8, rtcIntersect16), single-threaded,\n"
                 "  and reports rays per CPU second and the ratio. librib's side is the renderer's own\n"
                 "  closestHit (librib/render/src/trace.hpp) on a scene holding just the mesh.\n"
                 "  --mesh     sphere (a bumpy sphere, default) or soup (random overlapping triangles)\n"
                 "  --tris     triangle count (default 1000000; the sphere rounds it)\n"
                 "  --rays     rays per set (default 1000000; camera rays round to a square of 8x8 tiles)\n"
                 "  --seed     seed of the soup and the rays (default 1)\n"
                 "  --repeat   runs of each trace; the lowest CPU time counts (default 3)\n"
                 "  --no-packets  only rtcIntersect1\n"
                 "exit status: 0 ok, 1 librib and Embree disagree on more than 0.1%% of a set's rays, 2 usage\n");
    std::exit(2);
}

std::uint64_t number(int& i, int argc, char** argv) {
    if (i + 1 >= argc) usage("missing value");
    char* end = nullptr;
    const char* s = argv[++i];
    const unsigned long long v = std::strtoull(s, &end, 10);
    if (end == s || *end != '\0' || v == 0) usage("expected a positive integer");
    return v;
}

}  // namespace

int main(int argc, char** argv) {
    Options opt;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--mesh") {
            if (i + 1 >= argc) usage("missing value");
            opt.mesh = argv[++i];
        }
        else if (a == "--tris") opt.tris = number(i, argc, argv);
        else if (a == "--rays") opt.rays = number(i, argc, argv);
        else if (a == "--seed") opt.seed = number(i, argc, argv);
        else if (a == "--repeat") opt.repeat = static_cast<int>(std::min<std::uint64_t>(100, number(i, argc, argv)));
        else if (a == "--no-packets") opt.packets = false;
        else if (a == "-h" || a == "--help") usage(nullptr);
        else usage(("unknown argument '" + a + "'").c_str());
    }
    if (opt.mesh != "sphere" && opt.mesh != "soup") usage("--mesh must be sphere or soup");
    if (opt.tris > 50000000 || opt.rays > 50000000) usage("--tris and --rays are limited to 50000000");

    const FloatMesh fm = opt.mesh == "sphere" ? makeSphere(opt.tris) : makeSoup(opt.tris, opt.seed);
    const std::size_t triCount = fm.tri.size() / 3;

    // librib: the mesh in double, primitive bounds as the scene builder computes them, in
    // a render scene of its own.
    SceneData sd;
    sd.meshes.emplace_back();
    Mesh& mesh = sd.meshes.back();
    mesh.P.resize(fm.vertexCount());
    for (std::size_t v = 0; v < mesh.P.size(); ++v) mesh.P[v] = {fm.P[3 * v], fm.P[3 * v + 1], fm.P[3 * v + 2]};
    mesh.tri = fm.tri;
    double libribBuild = 0;
    {
        std::vector<PrimRef> refs(triCount);
        std::vector<Vec3> lo(triCount), hi(triCount);
        for (std::size_t t = 0; t < triCount; ++t) {
            const Vec3& a = mesh.P[mesh.tri[3 * t]];
            const Vec3& b = mesh.P[mesh.tri[3 * t + 1]];
            const Vec3& c = mesh.P[mesh.tri[3 * t + 2]];
            refs[t] = {0, static_cast<std::uint32_t>(t)};
            lo[t] = rib::render::detail::vmin(a, rib::render::detail::vmin(b, c));
            hi[t] = rib::render::detail::vmax(a, rib::render::detail::vmax(b, c));
        }
        const double c0 = processCpu();
        sd.bvh.build(std::move(refs), std::move(lo), std::move(hi), sd.meshes);
        libribBuild = processCpu() - c0;
    }

    // Embree: one thread, so its build is comparable too; high-quality SAH build.
    RTCDevice device = rtcNewDevice("threads=1,set_affinity=0");
    if (!device) {
        std::fprintf(stderr, "rib_bench_embree: error: rtcNewDevice failed (%d)\n", static_cast<int>(rtcGetDeviceError(nullptr)));
        return 2;
    }
    RTCScene scene = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, fm.P.data(), 0, 3 * sizeof(float), fm.vertexCount());
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, fm.tri.data(), 0, 3 * sizeof(std::uint32_t), triCount);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    const double e0 = processCpu();
    rtcCommitScene(scene);
    const double embreeBuild = processCpu() - e0;
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE) {
        std::fprintf(stderr, "rib_bench_embree: error: Embree scene build failed\n");
        return 2;
    }
    const bool native8 = rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED) != 0;
    const bool native16 = rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) != 0;

    std::printf("rib_bench_embree: Embree %d.%d.%d, mesh %s, %zu triangles, %zu vertices, seed %llu, best of %d runs\n",
                RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH, opt.mesh.c_str(), triCount, fm.vertexCount(),
                static_cast<unsigned long long>(opt.seed), opt.repeat);
    std::printf("build (CPU s, 1 thread): librib binned SAH %.3f (%zu 4-wide nodes, %zu leaf blocks), Embree HIGH %.3f\n",
                libribBuild, sd.bvh.nodes.size(), sd.bvh.blocks.size(), embreeBuild);
    std::printf("native packets: ray8 %s, ray16 %s\n", native8 ? "yes" : "no", native16 ? "yes" : "no");

    const std::vector<Rays> sets = {cameraRays(opt.rays, opt.seed), randomRays(opt.rays, opt.seed)};
    enum { kLibrib, kE1, kE8, kE16, kTracers };
    const char* tracerName[kTracers] = {"librib closestHit (renderer's)", "Embree rtcIntersect1", "Embree rtcIntersect8",
                                         "Embree rtcIntersect16"};
    const int tracers = opt.packets ? kTracers : kE8;
    double totalCpu[kTracers] = {};
    std::size_t totalRays = 0;
    bool ok = true;
    for (const Rays& rays : sets) {
        const std::size_t n = rays.size();
        totalRays += n;
        std::vector<Result> res(kTracers);
        for (auto& r : res) {
            r.t.assign(n, 0);
            r.prim.assign(n, 0);
            r.cpu = std::numeric_limits<double>::infinity();
        }
        // Interleaved repeats: each tracer sees the same machine load on average.
        for (int rep = 0; rep < opt.repeat; ++rep) {
            for (int k = 0; k < tracers; ++k) {
                const double c0 = threadCpu();
                switch (k) {
                case kLibrib: traceLibrib(sd, rays, res[kLibrib]); break;
                case kE1: traceEmbree1(scene, rays, res[kE1]); break;
                case kE8: traceEmbreeN<8, RTCRayHit8>(scene, rays, res[kE8], rtcIntersect8); break;
                default: traceEmbreeN<16, RTCRayHit16>(scene, rays, res[kE16], rtcIntersect16); break;
                }
                res[static_cast<std::size_t>(k)].cpu = std::min(res[static_cast<std::size_t>(k)].cpu, threadCpu() - c0);
            }
        }
        std::size_t hits = 0;
        for (float t : res[kLibrib].t) hits += std::isfinite(t) ? 1 : 0;
        std::printf("\n%s rays: %zu (%zu hit the mesh in librib)\n", rays.name.c_str(), n, hits);
        std::printf("  %-34s %10s %12s %10s   %s\n", "tracer", "CPU s", "Mrays/s", "x librib", "agreement with librib");
        const double libribRate = static_cast<double>(n) / res[kLibrib].cpu;
        for (int k = 0; k < tracers; ++k) {
            const Result& r = res[static_cast<std::size_t>(k)];
            totalCpu[k] += r.cpu;
            const double rate = static_cast<double>(n) / r.cpu;
            std::printf("  %-34s %10.3f %12.3f %10.2fx", tracerName[k], r.cpu, rate * 1e-6, rate / libribRate);
            if (k == kLibrib) {
                std::printf("   -\n");
                continue;
            }
            const Agreement g = compare(res[kLibrib], r);
            std::printf("   %.5f%% (hit/miss differ %zu, distance differs %zu; same triangle on %.4f%% of hits)\n",
                        100 * g.fraction(), g.hitMiss, g.distance,
                        g.hits ? 100.0 * static_cast<double>(g.samePrim) / static_cast<double>(g.hits) : 100.0);
            if (g.fraction() < 0.999) {
                std::printf("  FAIL: %s agrees with librib on fewer than 99.9%% of the %s rays\n", tracerName[k], rays.name.c_str());
                ok = false;
            }
        }
    }
    std::printf("\nall %zu rays:\n", totalRays);
    const double libribRate = static_cast<double>(totalRays) / totalCpu[kLibrib];
    for (int k = 0; k < tracers; ++k) {
        const double rate = static_cast<double>(totalRays) / totalCpu[k];
        std::printf("  %-34s %12.3f Mrays/s %10.2fx\n", tracerName[k], rate * 1e-6, rate / libribRate);
    }
    const double ratio1 = (static_cast<double>(totalRays) / totalCpu[kE1]) / libribRate;
    std::printf("target (issue 5): Embree rtcIntersect1 / librib <= 3: %.2fx, %s\n", ratio1, ratio1 <= 3 ? "met" : "NOT met");

    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
    return ok ? 0 : 1;
}
