// SPDX-License-Identifier: Apache-2.0
// The benchmark scene (rib_benchgen, rib_bench_ri): a deterministic, production-like scene
// written through any implementation of the typed request functions.
//
// The scene is what DCC exporters write: a camera header, then many AttributeBegin blocks,
// each with an identifier, a ConcatTransform, a Color, a Surface with a few parameters and
// a PointsPolygons mesh carrying "P", "N" and "st". Most objects are small props; a few
// percent are big meshes (up to ~90k vertices, ~10 MB in one request), which is where the
// bytes are. Every value comes from a seeded splitmix64 and exactly rounded IEEE operations
// (+ - * / sqrt; no exp, log or trigonometry), so a seed gives the same bytes everywhere.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rib/api/values.hpp"

namespace bench {


// splitmix64: tiny, fast, and fully specified (std:: distributions are not).
class Rng {
public:
    explicit Rng(std::uint64_t seed) : m_state(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (m_state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    /// Uniform in [lo, hi), from 53 random bits.
    double uniform(double lo, double hi) {
        return lo + (hi - lo) * (static_cast<double>(next() >> 11) * 0x1.0p-53);
    }
    /// Uniform integer in [lo, hi].
    int between(int lo, int hi) {
        return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1));
    }
    bool chance(double p) { return uniform(0.0, 1.0) < p; }

private:
    std::uint64_t m_state;
};

struct Vec3 {
    double x, y, z;
};

Vec3 normalized(Vec3 v) {
    const double len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);  // sqrt is exact IEEE
    return {v.x / len, v.y / len, v.z / len};
}

// A rotation (from a random unit quaternion), a uniform scale and a translation, as the
// row-major RenderMan matrix (points are row vectors, translation in the last row).
std::vector<float> randomTransform(Rng& rng) {
    double q[4];
    double n2 = 0;
    do {
        n2 = 0;
        for (double& c : q) {
            c = rng.uniform(-1, 1);
            n2 += c * c;
        }
    } while (n2 < 1e-3 || n2 > 1);
    const double inv = 1 / std::sqrt(n2);
    const double w = q[0] * inv, x = q[1] * inv, y = q[2] * inv, z = q[3] * inv;
    const double s = rng.uniform(0.25, 4.0);
    const double r[3][3] = {
        {1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)},
        {2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)},
        {2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)},
    };
    std::vector<float> m(16, 0.0f);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m[static_cast<std::size_t>(i * 4 + j)] = static_cast<float>(r[i][j] * s);
    m[12] = static_cast<float>(rng.uniform(-500, 500));
    m[13] = static_cast<float>(rng.uniform(-50, 150));
    m[14] = static_cast<float>(rng.uniform(-500, 500));
    m[15] = 1.0f;
    return m;
}

const char* const kSurfaces[] = {"plastic", "matte", "metal", "shinymetal", "paintedplastic"};

/// The scene, written through `Out`: anything with the typed API's request functions
/// (rib::api::TypedRequests) and comment(text, structure). The caller decides how many
/// objects: header(), then object() while it wants more, then footer().
template <class Out>
class SceneGenerator {
public:
    SceneGenerator(std::uint64_t seed, Out& out) : m_rng(seed), m_out(out) {}

    std::uint64_t objects() const { return m_objects; }

    void header() {
        m_out.comment("RenderMan RIB", true);
        m_out.comment(" rib_benchgen: deterministic benchmark scene", false);
        m_out.version(3.04f);
        m_out.Display("bench.exr", "file", "rgba");
        m_out.Format(1920, 1080, 1);
        m_out.Projection("perspective", {{"fov", {40.0f}}});
        m_out.PixelSamples(4, 4);
        m_out.Clipping(0.1f, 10000);
        m_out.Translate(0, -50, 1500);
        m_out.WorldBegin();
        m_out.LightSource("distantlight", 1,
                          {{"intensity", {1.2f}}, {"from", {0.0f, 100.0f, -100.0f}}, {"to", {0.0f, 0.0f, 0.0f}}});
    }

    void footer() { m_out.WorldEnd(); }

    void object() {
        ++m_objects;
        m_out.AttributeBegin();
        {
            const std::string name = "obj_" + std::to_string(m_objects);
            m_out.Attribute("identifier", {{"string name", std::string_view(name)}});
        }
        {
            const auto m = randomTransform(m_rng);
            m_out.ConcatTransform(std::span<const float, 16>(m.data(), 16));
        }
        {
            const float c[3] = {f(m_rng.uniform(0, 1)), f(m_rng.uniform(0, 1)), f(m_rng.uniform(0, 1))};
            m_out.Color(c);
        }
        surface();
        // Big meshes are rare but carry most of the bytes, as in production scenes.
        const bool big = m_rng.chance(0.03);
        const int nu = big ? logUniform(24, 300) : m_rng.between(1, 12);
        const int nv = big ? logUniform(24, 300) : m_rng.between(1, 12);
        mesh(nu, nv, m_rng.chance(0.3));
        m_out.AttributeEnd();
    }

private:
    void surface() {
        const char* shader = kSurfaces[m_rng.between(0, 4)];
        // The draws happen in the order the parameters are written.
        const float ka = f(m_rng.uniform(0, 1));
        const float kd = f(m_rng.uniform(0, 1));
        const float ks = f(m_rng.uniform(0, 1));
        const float rough = f(m_rng.uniform(0.01, 0.5));
        float spec[3];
        const bool withSpecular = m_rng.chance(0.5);
        if (withSpecular)
            for (float& c : spec) c = f(m_rng.uniform(0, 1));
        const rib::api::Parameter ps[] = {{"Ka", ka}, {"Kd", kd}, {"Ks", ks}, {"roughness", rough},
                                          {"specularcolor", std::span<const float>(spec)}};
        m_out.Surface(shader, std::span<const rib::api::Parameter>(ps, withSpecular ? 5 : 4));
    }

    // A bumpy height-field patch of nu x nv quads (or twice as many triangles), with its
    // analytic normals and st; values are computed in double and rounded to float.
    void mesh(int nu, int nv, bool triangles) {
        const double sx = m_rng.uniform(1, 40), sy = m_rng.uniform(1, 40);
        const double a = m_rng.uniform(-0.05, 0.05), b = m_rng.uniform(-0.05, 0.05);
        const double c = m_rng.uniform(-0.05, 0.05);
        const std::size_t nverts = static_cast<std::size_t>(nu + 1) * static_cast<std::size_t>(nv + 1);
        m_p.clear();
        m_n.clear();
        m_st.clear();
        m_p.reserve(nverts * 3);
        m_n.reserve(nverts * 3);
        m_st.reserve(nverts * 2);
        for (int j = 0; j <= nv; ++j) {
            for (int i = 0; i <= nu; ++i) {
                const double s = static_cast<double>(i) / nu, t = static_cast<double>(j) / nv;
                const double x = (s - 0.5) * sx, y = (t - 0.5) * sy;
                const double bump = m_rng.uniform(-0.01, 0.01);
                m_p.push_back(f(x));
                m_p.push_back(f(y));
                m_p.push_back(f(a * x * x + b * y * y + c * x * y + bump));
                const Vec3 n = normalized({-(2 * a * x + c * y), -(2 * b * y + c * x), 1});
                m_n.push_back(f(n.x));
                m_n.push_back(f(n.y));
                m_n.push_back(f(n.z));
                m_st.push_back(f(s));
                m_st.push_back(f(t));
            }
        }
        m_counts.clear();
        m_indices.clear();
        const int row = nu + 1;
        for (int j = 0; j < nv; ++j) {
            for (int i = 0; i < nu; ++i) {
                const int v00 = j * row + i, v10 = v00 + 1, v01 = v00 + row, v11 = v01 + 1;
                if (triangles) {
                    m_counts.insert(m_counts.end(), {3, 3});
                    m_indices.insert(m_indices.end(), {v00, v10, v11, v00, v11, v01});
                } else {
                    m_counts.push_back(4);
                    m_indices.insert(m_indices.end(), {v00, v10, v11, v01});
                }
            }
        }
        m_out.PointsPolygons(m_counts, m_indices,
                             {{"P", std::span<const float>(m_p)}, {"N", std::span<const float>(m_n)},
                              {"st", std::span<const float>(m_st)}});
    }

    int logUniform(int lo, int hi) {
        // lo * (hi/lo)^u for a uniform u, i.e. log-uniform, without exp/log (not exactly
        // rounded, so not reproducible across libms): u's binary digits select repeated square
        // roots of the ratio.
        double v = lo;
        double r = static_cast<double>(hi) / lo;
        double frac = m_rng.uniform(0, 1);
        for (int k = 0; k < 24; ++k) {
            r = std::sqrt(r);
            frac *= 2;
            if (frac >= 1) {
                v *= r;
                frac -= 1;
            }
        }
        return std::clamp(static_cast<int>(v), lo, hi);
    }

    // `+ 0.0f` turns -0 into +0: ASCII "-0" is an integer literal and would read back as +0,
    // so a -0 would make the ASCII and binary twins differ for a reason of no interest here.
    static float f(double v) { return static_cast<float>(v) + 0.0f; }

    Rng m_rng;
    Out& m_out;
    std::uint64_t m_objects = 0;
    std::vector<float> m_p, m_n, m_st;
    std::vector<std::int32_t> m_counts, m_indices;
};

}  // namespace bench
