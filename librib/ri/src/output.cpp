// SPDX-License-Identifier: Apache-2.0
// RibOutput: sinks, encoder and the validator filter behind the typed API.
#include "rib/ri/output.hpp"

#include <unistd.h>

namespace rib::ri {

/// Between the validator and the writer: holds back a request the validator has just
/// reported an error for, unless it opens or closes a block.
class RibOutput::Gate final : public Filter {
public:
    Gate(RequestHandler& next, RibOutput& owner) : Filter(next), m_owner(owner) {}
    void request(const Call& c) override {
        if (m_owner.m_engine.errorCount() > m_owner.m_errorsBefore && c.info().role == BlockRole::None) {
            ++m_owner.m_dropped;
            return;
        }
        next().request(c);
    }

private:
    RibOutput& m_owner;
};

namespace {
std::unique_ptr<Encoder> makeEncoder(ByteSink& sink, const OutputOptions& o) {
    if (o.encoding == Encoding::Binary) return std::make_unique<BinaryEncoder>(sink, o.binary);
    return std::make_unique<AsciiEncoder>(sink, o.ascii);
}
ByteSink& outer(std::unique_ptr<ByteSink>& gzip, ByteSink& inner, const OutputOptions& o) {
    if (!o.gzip) return inner;
    gzip = std::make_unique<GzipSink>(inner, o.gzipLevel);
    return *gzip;
}
}  // namespace

RibOutput::RibOutput(ByteSink& sink, OutputOptions options, DiagnosticSink* findings)
    : RibOutput(nullptr, sink, std::move(options), findings) {}

RibOutput::RibOutput(std::unique_ptr<ByteSink> owned, ByteSink& sink, OutputOptions options,
                     DiagnosticSink* findings)
    : m_ownedSink(std::move(owned)),
      m_sink(&outer(m_gzip, sink, options)),
      m_encoder(makeEncoder(*m_sink, options)),
      m_writer(*m_encoder),
      m_engine(findings ? *findings : m_nullSink, m_sources),
      m_gate(options.validate ? std::make_unique<Gate>(m_writer, *this) : nullptr),
      m_validator(options.validate ? std::make_unique<Validator>(*m_gate, m_engine, options.validator) : nullptr),
      m_emitter(m_validator ? static_cast<RequestHandler&>(*m_validator) : m_writer) {
    m_encoder->setDiagnostics(&m_engine);
}

std::unique_ptr<RibOutput> RibOutput::open(const std::filesystem::path& path, OutputOptions options,
                                           DiagnosticSink* findings, std::string* error) {
    if (path.empty() || path == "-") {
        auto out = std::make_unique<FdSink>(STDOUT_FILENO, "<stdout>");
        ByteSink& sink = *out;
        return std::unique_ptr<RibOutput>(new RibOutput(std::move(out), sink, std::move(options), findings));
    }
    auto file = std::make_unique<AtomicFileSink>(path);
    if (!file->ok()) {
        if (error) *error = file->error();
        return nullptr;
    }
    if (path.extension() == ".gz") options.gzip = true;
    AtomicFileSink* raw = file.get();
    auto out = std::unique_ptr<RibOutput>(new RibOutput(std::move(file), *raw, std::move(options), findings));
    out->m_file = raw;
    return out;
}

RibOutput::~RibOutput() {
    if (!m_closed) abandon();
}

void RibOutput::emitRequest(RequestId id, std::span<const Value> args, api::Params params) {
    m_errorsBefore = m_engine.errorCount();
    ++m_requests;
    m_emitter.emitRequest(id, args, params);
}

bool RibOutput::close(std::string* error) {
    if (!m_closed) {
        m_closed = true;
        if (m_validator) m_validator->finish();
        // Closes the outer sink; gzip closes the one under it (the file: renamed into place).
        m_result = m_encoder->finish();
        if (!m_result) {
            m_error = m_sink->ok() ? std::string("cannot write the output") : m_sink->error();
            if (m_file) m_file->abandon();
        }
    }
    if (!m_result && error) *error = m_error;
    return m_result;
}

void RibOutput::abandon() {
    m_closed = true;
    m_result = false;
    m_error = "abandoned";
    if (m_file) m_file->abandon();
}

}  // namespace rib::ri
