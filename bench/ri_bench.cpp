// SPDX-License-Identifier: Apache-2.0
// rib_bench_ri: the benchmark scene (scene_generator.hpp) written through the RenderMan C
// binding, timed against ribconv writing the same calls, in one run.
//
//   rib_bench_ri --objects N --ribconv PATH [--dir DIR]
//
// Three timings, best of --repeat runs each: the generator alone (a backend that does
// nothing), the generator through the binding into DIR/ri.rib (RiBegin ... RiEnd, the
// exporter's path), and ribconv converting DIR/ri.rib to DIR/ribconv.rib (the writer fed by
// the reader). Option "rib" "asciistyle" "indented" makes the binding indent as ribconv
// does, so the two files must be byte-identical: the floats went through the binding
// bit-exactly. Prints the throughputs and the ratio binding / ribconv (bytes per second of
// each), with and without the generator's own time.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <filesystem>
#include <string>
#include <vector>

#include <ri.h>

#include "scene_generator.hpp"

namespace {

/// The generator's calls as a C exporter makes them: Ri*V with token and value arrays.
class RiBackend {
public:
    void comment(std::string_view text, bool structure) {
        const std::string t(text);
        RiArchiveRecord(structure ? RI_STRUCTURE : RI_COMMENT, "%s", t.c_str());
    }
    void version(float) { RiArchiveRecord(RI_VERBATIM, "version 3.04\n"); }
    void Display(const char* name, const char* type, const char* mode) { RiDisplay(name, type, mode, RI_NULL); }
    void Format(int x, int y, float a) { RiFormat(x, y, a); }
    void Projection(const char* name, rib::api::Params ps) {
        list(ps);
        RiProjectionV(name, n(), m_tokens.data(), m_values.data());
    }
    void PixelSamples(float x, float y) { RiPixelSamples(x, y); }
    void Clipping(float a, float b) { RiClipping(a, b); }
    void Translate(float x, float y, float z) { RiTranslate(x, y, z); }
    void WorldBegin() { RiWorldBegin(); }
    void WorldEnd() { RiWorldEnd(); }
    void AttributeBegin() { RiAttributeBegin(); }
    void AttributeEnd() { RiAttributeEnd(); }
    void LightSource(const char* name, int, rib::api::Params ps) {
        list(ps);
        RiLightSourceV(name, n(), m_tokens.data(), m_values.data());
    }
    void Attribute(const char* name, rib::api::Params ps) {
        list(ps);
        RiAttributeV(name, n(), m_tokens.data(), m_values.data());
    }
    void ConcatTransform(std::span<const float, 16> m) {
        RtMatrix t;
        std::memcpy(t, m.data(), sizeof t);
        RiConcatTransform(t);
    }
    void Color(std::span<const float> c) {
        RtColor rgb = {c[0], c[1], c[2]};
        RiColor(rgb);
    }
    void Surface(const char* name, rib::api::Params ps) {
        list(ps);
        RiSurfaceV(name, n(), m_tokens.data(), m_values.data());
    }
    void PointsPolygons(const std::vector<std::int32_t>& nverts, const std::vector<std::int32_t>& verts,
                        rib::api::Params ps) {
        list(ps);
        RiPointsPolygonsV(static_cast<RtInt>(nverts.size()), const_cast<RtInt*>(nverts.data()),
                          const_cast<RtInt*>(verts.data()), n(), m_tokens.data(), m_values.data());
    }

private:
    RtInt n() const { return static_cast<RtInt>(m_tokens.size()); }
    // Tokens and string values need NUL-terminated copies; numbers are passed in place.
    void list(rib::api::Params ps) {
        m_tokens.clear();
        m_values.clear();
        m_text.clear();
        m_text.reserve(ps.size() * 2);
        m_stringPtrs.resize(ps.size());
        std::size_t i = 0;
        for (const rib::api::Parameter& p : ps) {
            m_tokens.push_back(m_text.emplace_back(p.token()).c_str());
            if (p.elementType() == rib::ValueType::StringArray) {
                m_stringPtrs[i] = m_text.emplace_back(p.strings()[0]).c_str();
                m_values.push_back(&m_stringPtrs[i]);
            } else if (p.elementType() == rib::ValueType::IntArray) {
                m_values.push_back(const_cast<std::int32_t*>(p.ints().data()));
            } else {
                m_values.push_back(const_cast<float*>(p.floats().data()));
            }
            ++i;
        }
    }
    std::vector<RtToken> m_tokens;
    std::vector<RtPointer> m_values;
    std::vector<std::string> m_text;
    std::vector<const char*> m_stringPtrs;
};

/// Does nothing: what the generator costs by itself.
struct NullBackend {
    template <class... A>
    void operator()(A&&...) {}
    void comment(std::string_view, bool) {}
    void version(float) {}
    void Display(const char*, const char*, const char*) {}
    void Format(int, int, float) {}
    void Projection(const char*, rib::api::Params) {}
    void PixelSamples(float, float) {}
    void Clipping(float, float) {}
    void Translate(float, float, float) {}
    void WorldBegin() {}
    void WorldEnd() {}
    void AttributeBegin() {}
    void AttributeEnd() {}
    void LightSource(const char*, int, rib::api::Params) {}
    void Attribute(const char*, rib::api::Params ps) { sink += ps.size(); }
    void ConcatTransform(std::span<const float, 16> m) { sink += m[0] != 0; }
    void Color(std::span<const float> c) { sink += c[0] != 0; }
    void Surface(const char*, rib::api::Params ps) { sink += ps.size(); }
    void PointsPolygons(const std::vector<std::int32_t>& nv, const std::vector<std::int32_t>&, rib::api::Params) {
        sink += nv.size();
    }
    std::size_t sink = 0;
};

template <class Out>
double timed(Out& out, std::uint64_t objects, const std::function<void()>& before = {},
             const std::function<void()>& after = {}) {
    const auto t0 = std::chrono::steady_clock::now();
    if (before) before();
    bench::SceneGenerator<Out> gen(1, out);
    gen.header();
    for (std::uint64_t i = 0; i < objects; ++i) gen.object();
    gen.footer();
    if (after) after();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string contents(const std::filesystem::path& p) {
    std::string out;
    if (FILE* f = std::fopen(p.c_str(), "rb")) {
        char buf[1 << 16];
        std::size_t n;
        while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
        std::fclose(f);
    }
    return out;
}

int errors = 0;
RtVoid countErrors(RtInt, RtInt, RtString message) {
    ++errors;
    std::fprintf(stderr, "rib_bench_ri: %s\n", message);
}

}  // namespace

int main(int argc, char** argv) {
    std::uint64_t objects = 20000;
    int repeat = 3;
    std::string ribconv;
    std::filesystem::path dir = std::filesystem::temp_directory_path();
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        if (a == "--objects") objects = std::strtoull(argv[i + 1], nullptr, 10);
        else if (a == "--repeat") repeat = std::atoi(argv[i + 1]);
        else if (a == "--ribconv") ribconv = argv[i + 1];
        else if (a == "--dir") dir = argv[i + 1];
        else {
            std::fprintf(stderr, "usage: rib_bench_ri --objects N --ribconv PATH [--dir DIR] [--repeat N]\n");
            return 2;
        }
    }
    if (ribconv.empty() || repeat < 1) {
        std::fprintf(stderr, "usage: rib_bench_ri --objects N --ribconv PATH [--dir DIR] [--repeat N]\n");
        return 2;
    }
    RiErrorHandler(countErrors);
    const std::filesystem::path riFile = dir / "ri.rib", convFile = dir / "ribconv.rib";
    double tNull = 1e300, tRi = 1e300, tConv = 1e300;
    for (int r = 0; r < repeat; ++r) {
        NullBackend null;
        tNull = std::min(tNull, timed(null, objects));
        RiBackend ri;
        tRi = std::min(tRi, timed(
                                ri, objects,
                                [&] {
                                    RiBegin(riFile.c_str());
                                    RtString indented = "indented";
                                    RiOption("rib", "string asciistyle", &indented, RI_NULL);
                                },
                                [] { RiEnd(); }));
        const std::string cmd = "'" + ribconv + "' '" + riFile.string() + "' -o '" + convFile.string() + "'";
        const auto t0 = std::chrono::steady_clock::now();
        if (std::system(cmd.c_str()) != 0) {
            std::fprintf(stderr, "rib_bench_ri: ribconv failed\n");
            return 1;
        }
        tConv = std::min(tConv, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    const auto bytes = std::filesystem::file_size(riFile);
    const bool identical = contents(riFile) == contents(convFile);
    const double mb = static_cast<double>(bytes) / 1e6;
    std::printf("objects %llu, %.1f MB of ASCII RIB, best of %d\n", static_cast<unsigned long long>(objects), mb, repeat);
    std::printf("generator alone        %.3f s\n", tNull);
    std::printf("C binding (RiBegin..)  %.3f s  %.1f MB/s\n", tRi, mb / tRi);
    std::printf("ribconv same calls     %.3f s  %.1f MB/s\n", tConv, mb / tConv);
    std::printf("ratio binding/ribconv  %.2fx (generator's own time excluded: %.2fx)\n", tConv / tRi,
                tConv / std::max(1e-9, tRi - tNull));
    std::printf("outputs byte-identical %s; binding errors %d\n", identical ? "yes" : "NO", errors);
    return identical && errors == 0 ? 0 : 1;
}
