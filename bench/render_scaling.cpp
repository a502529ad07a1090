// SPDX-License-Identifier: Apache-2.0
// rib_bench_render: parallel efficiency of ribrender on 2 threads (issue 5's target),
// wall time of the real tool, 1 thread against 2, interleaved, in one run.
//
//   rib_bench_render [--runs N] [--scene FILE.rib] [--ribrender PATH] [--write-scene FILE.rib]
//
// Without --scene it writes its benchmark scene (a seeded bumpy-sphere mesh, a
// subdivision cube, quadrics and a ground plane under three standard lights) to a
// temporary directory. Both renders must give byte-identical images.
// Exit status: 0 ok, 1 a render failed or the images differ, 2 usage or I/O error.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "process.hpp"

namespace {

struct Options {
    int runs = 3;
    std::string scene;
#ifdef RIB_BENCH_RIBRENDER
    std::string ribrender = RIB_BENCH_RIBRENDER;
#else
    std::string ribrender;
#endif
};

// RtFloat is 32-bit: each number is written as the shortest text that reads back as the
// same float.
void num(std::string& out, double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, static_cast<float>(v));
    out.append(buf, r.ptr);
    out += ' ';
}

// A bumpy sphere of (2n)(n - 1) quads as PointsPolygons (about 4 n^2 triangles).
void bumpySphere(std::string& s, int n, double radius) {
    const int nu = 2 * n;
    s += "PointsPolygons [";
    for (int j = 0; j + 1 < n; ++j)
        for (int i = 0; i < nu; ++i) s += "4 ";
    s += "] [";
    auto id = [&](int j, int i) { return j * nu + (i % nu); };
    for (int j = 0; j + 1 < n; ++j)
        for (int i = 0; i < nu; ++i) {
            for (int v : {id(j, i), id(j + 1, i), id(j + 1, i + 1), id(j, i + 1)}) s += std::to_string(v) + ' ';
        }
    s += "] \"P\" [";
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < nu; ++i) {
            const double theta = std::numbers::pi * (j + 0.5) / n, phi = 2 * std::numbers::pi * i / nu;
            const double r = radius * (1 + 0.04 * std::sin(19 * theta) * std::cos(13 * phi));
            num(s, r * std::sin(theta) * std::cos(phi));
            num(s, r * std::cos(theta));
            num(s, r * std::sin(theta) * std::sin(phi));
        }
    s += "]\n";
}

std::string benchmarkScene() {
    std::string s =
        "# rib_bench_render: the parallel-efficiency benchmark scene\n"
        "Format 512 384 1\nPixelSamples 4 4\nPixelFilter \"gaussian\" 2 2\n"
        "Projection \"perspective\" \"fov\" [40]\nTranslate 0 -0.3 7\nRotate -15 1 0 0\n"
        "WorldBegin\n"
        "LightSource \"ambientlight\" 1 \"intensity\" [0.08]\n"
        "LightSource \"distantlight\" 2 \"from\" [1 3 -2] \"to\" [0 0 0] \"intensity\" [0.7]\n"
        "LightSource \"pointlight\" 3 \"from\" [-3 4 -3] \"intensity\" [14]\n"
        "AttributeBegin\nSurface \"matte\"\nColor [0.6 0.6 0.55]\n"
        "Polygon \"P\" [-6 -1 -6  6 -1 -6  6 -1 6  -6 -1 6]\nAttributeEnd\n"
        "AttributeBegin\nSurface \"plastic\" \"roughness\" [0.05]\nColor [0.8 0.3 0.2]\n";
    bumpySphere(s, 160, 1.0);
    s += "AttributeEnd\n";
    // A ring of quadrics around the mesh.
    const char* shapes[] = {"Sphere 0.45 -0.45 0.45 360", "Torus 0.35 0.12 0 360 360", "Cylinder 0.3 -0.4 0.4 300",
                            "Cone 0.8 0.35 360", "Paraboloid 0.4 0 0.7 360", "Hyperboloid 0.3 0 -0.4 0.1 0.3 0.4 360"};
    for (int k = 0; k < 12; ++k) {
        const double a = 2 * std::numbers::pi * k / 12;
        s += "AttributeBegin\nSurface \"" + std::string(k % 3 == 0 ? "metal" : "plastic") + "\"\nColor [";
        num(s, 0.3 + 0.05 * k);
        num(s, 0.9 - 0.05 * k);
        num(s, 0.5);
        s += "]\nTranslate ";
        num(s, 2.6 * std::cos(a));
        num(s, -0.5);
        num(s, 2.6 * std::sin(a));
        s += "\nRotate -90 1 0 0\n" + std::string(shapes[k % 6]) + "\nAttributeEnd\n";
    }
    s += "AttributeBegin\nSurface \"plastic\"\nColor [0.3 0.5 0.9]\nTranslate 0 1.6 0\nScale 0.5 0.5 0.5\n"
         "SubdivisionMesh \"catmull-clark\" [4 4 4 4 4 4] [0 1 3 2  2 3 5 4  4 5 7 6  6 7 1 0  1 7 5 3  6 0 2 4]\n"
         "  [\"interpolateboundary\"] [0 0] [] [] \"P\" [-1 -1 1  1 -1 1  -1 1 1  1 1 1  -1 1 -1  1 1 -1  -1 -1 -1  1 -1 -1]\n"
         "AttributeEnd\nWorldEnd\n";
    return s;
}

struct Run {
    double wall = std::numeric_limits<double>::infinity();
    double cpu = std::numeric_limits<double>::infinity();
    double render = std::numeric_limits<double>::infinity();   // from ribrender's timing line
    double building = std::numeric_limits<double>::infinity();
    std::string timing;
};

// "... %.3f s total (%.3f s rendering, %.3f s reading and building)"
bool parseTiming(const std::string& err, double& render, double& building, std::string& line) {
    const auto p = err.rfind("ribrender: ");
    if (p == std::string::npos) return false;
    line = err.substr(p, err.find('\n', p) - p);
    const auto q = line.find(" s total (");
    if (q == std::string::npos) return false;
    return std::sscanf(line.c_str() + q, " s total (%lf s rendering, %lf s reading and building)", &render, &building) == 2;
}

std::string loadAverage() {
    std::string load;
    std::getline(std::ifstream("/proc/loadavg"), load);
    std::istringstream in(load);
    std::string a, b, c;
    in >> a >> b >> c;
    return a + " " + b + " " + c;
}

std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

[[noreturn]] void usage(const char* msg) {
    if (msg) std::fprintf(stderr, "rib_bench_render: error: %s\n", msg);
    std::fprintf(stderr,
                 "usage: rib_bench_render [--runs N] [--scene FILE.rib] [--ribrender PATH] [--write-scene FILE.rib]\n"
                 "  Renders the benchmark scene (or FILE.rib) with ribrender --threads 1 and --threads 2,\n"
                 "  interleaved, best wall time of N runs each (default 3), and reports the parallel\n"
                 "  efficiency T1 / (2 T2) of the whole run and of the rendering phase (ribrender's timing\n"
                 "  line). The two images must be byte-identical. --write-scene writes the benchmark scene\n"
                 "  and exits.\n"
                 "exit status: 0 ok, 1 a render failed or the images differ, 2 usage or I/O error\n");
    std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
    Options opt;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) usage("missing value");
            return argv[++i];
        };
        if (a == "--runs") {
            const std::string v = value();
            char* end = nullptr;
            const long n = std::strtol(v.c_str(), &end, 10);
            if (end == v.c_str() || *end != '\0' || n < 1 || n > 100) usage("--runs takes 1 to 100");
            opt.runs = static_cast<int>(n);
        } else if (a == "--scene") {
            opt.scene = value();
        } else if (a == "--ribrender") {
            opt.ribrender = value();
        } else if (a == "--write-scene") {
            const std::string path = value();
            std::ofstream out(path, std::ios::binary);
            out << benchmarkScene();
            out.close();
            if (!out) {
                std::fprintf(stderr, "rib_bench_render: error: cannot write %s\n", path.c_str());
                return 2;
            }
            return 0;
        } else if (a == "-h" || a == "--help") {
            usage(nullptr);
        } else {
            usage(("unknown argument '" + a + "'").c_str());
        }
    }
    if (opt.ribrender.empty()) usage("this build has no ribrender; pass --ribrender PATH");

    std::error_code ec;
    char tmpl[] = "/tmp/rib-bench-render.XXXXXX";
    if (!mkdtemp(tmpl)) {
        std::fprintf(stderr, "rib_bench_render: error: cannot create a temporary directory\n");
        return 2;
    }
    const std::filesystem::path tmp = tmpl;
    std::string scenePath = opt.scene;
    if (scenePath.empty()) {
        scenePath = (tmp / "scene.rib").string();
        std::ofstream out(scenePath, std::ios::binary);
        out << benchmarkScene();
        if (!out) {
            std::fprintf(stderr, "rib_bench_render: error: cannot write %s\n", scenePath.c_str());
            return 2;
        }
    }

    std::time_t now = std::time(nullptr);
    char date[64];
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    std::printf("rib_bench_render  %s  %u CPUs, best of %d runs each, interleaved, wall time\n", date,
                std::thread::hardware_concurrency(), opt.runs);
    std::printf("  scene %s%s\n", opt.scene.empty() ? "(generated) " : "", scenePath.c_str());
    std::printf("  load average before: %s\n", loadAverage().c_str());

    Run runs[2];
    const int threads[2] = {1, 2};
    std::string image[2];
    for (int rep = 0; rep < opt.runs; ++rep)
        for (int k = 0; k < 2; ++k) {
            const std::filesystem::path out = tmp / ("out" + std::to_string(threads[k]) + ".exr");
            bench::Command cmd;
            cmd.argv = {opt.ribrender, "--threads", std::to_string(threads[k]), "-o", out.string(), scenePath};
            const bench::Measurement m = bench::runOnce(cmd, tmp.string());
            double render = 0, building = 0;
            std::string line;
            if ((m.exitCode != 0 && m.exitCode != 1) || !parseTiming(m.err, render, building, line)) {
                std::fprintf(stderr, "rib_bench_render: error: ribrender --threads %d failed (exit %d):\n%s\n", threads[k],
                             m.exitCode, m.err.c_str());
                std::filesystem::remove_all(tmp, ec);
                return 1;
            }
            Run& r = runs[k];
            if (m.wall < r.wall) r.wall = m.wall, r.timing = line;
            r.cpu = std::min(r.cpu, m.cpu);
            r.render = std::min(r.render, render);
            r.building = std::min(r.building, building);
            if (rep == 0) image[k] = slurp(out);
        }
    const std::string loadAfter = loadAverage();
    std::filesystem::remove_all(tmp, ec);

    for (int k = 0; k < 2; ++k)
        std::printf("  --threads %d: wall %.3f s, CPU %.3f s; rendering %.3f s, reading and building %.3f s\n    %s\n",
                    threads[k], runs[k].wall, runs[k].cpu, runs[k].render, runs[k].building, runs[k].timing.c_str());
    const bool same = !image[0].empty() && image[0] == image[1];
    std::printf("  images of 1 and 2 threads: %s\n", same ? "byte-identical" : "DIFFER");
    const double whole = runs[0].wall / (2 * runs[1].wall);
    const double phase = runs[0].render / (2 * runs[1].render);
    std::printf("parallel efficiency T1 / (2 T2): whole run %.3f, rendering phase %.3f\n", whole, phase);
    // Near 1 when threading adds no work; wall-time efficiency is only meaningful when the
    // second core was free (see the load averages).
    std::printf("  CPU time, 2 threads / 1 thread: %.3f\n", runs[1].cpu / runs[0].cpu);
    std::printf("target (issue 5): parallel efficiency >= 0.9 on 2 cores (whole run): %s\n", whole >= 0.9 ? "met" : "NOT met");
    std::printf("  load average after: %s\n", loadAfter.c_str());
    return same ? 0 : 1;
}
