// SPDX-License-Identifier: Apache-2.0
// The reader thread of one input: parse() into a normalising handler, chunks to a queue.
#include "stream.hpp"

#include <exception>
#include <utility>

#include "rib/spelling.hpp"

namespace rib::diff::detail {

namespace {

// Chunks of this many events (or bytes of keys), at most kQueuedChunks queued: the reader
// runs ahead of the comparison by a bounded amount.
constexpr std::size_t kChunkEvents = 4096;
constexpr std::size_t kChunkBytes = std::size_t{1} << 20;
constexpr std::size_t kQueuedChunks = 4;

class Normaliser final : public RequestHandler {
public:
    Normaliser(EventStream& out, const Options& options, const SourceManager& sources)
        : m_out(out), m_options(options), m_sources(sources) {}

    void request(const Call& call) override {
        Event e;
        if (!encodeCall(call, m_options, e.key)) return;
        e.id = call.id;
        e.role = call.info().role;
        e.range = call.range;
        if (e.role == BlockRole::Begin) {
            e.label = blockLabel(call);
        } else if (auto name = identifierName(call)) {
            e.identifier = true;
            e.label = shortText(*name);
        }
        add(std::move(e));
    }
    void comment(const Comment& c) override {
        if (!c.structure || m_options.ignoreComments) return;
        Event e;
        e.comment = true;
        e.range = c.range;
        e.key.assign(c.text);
        add(std::move(e));
    }
    void beginInput(FileId file, const SourceRange&) override {
        m_out.recordName(file, displayText(m_sources.name(file)));
    }
    void flush() {
        if (!m_chunk.empty()) m_out.push(std::move(m_chunk));
        m_chunk.clear();
        m_bytes = 0;
    }

private:
    void add(Event&& e) {
        m_bytes += e.key.size();
        m_chunk.push_back(std::move(e));
        if (m_chunk.size() >= kChunkEvents || m_bytes >= kChunkBytes) flush();
    }
    EventStream& m_out;
    const Options& m_options;
    const SourceManager& m_sources;
    std::vector<Event> m_chunk;
    std::size_t m_bytes = 0;
};

}  // namespace

EventStream::EventStream(Input& input, const Options& options) {
    m_thread = std::thread([this, &input, &options] { run(input, options); });
}

EventStream::~EventStream() {
    {
        std::lock_guard lock(m_mutex);
        m_stop = true;
        m_chunks.clear();
    }
    m_changed.notify_all();
    if (m_thread.joinable()) m_thread.join();
}

void EventStream::run(Input& input, const Options& options) {
    try {
        recordName(input.file, displayText(input.sources->name(input.file)));
        Normaliser normaliser(*this, options, *input.sources);
        parse(*input.sources, input.file, normaliser, *input.diags, input.parse);
        normaliser.flush();
    } catch (const std::exception&) {
        // Out of memory on a huge request: the comparison says the input was not read.
        std::lock_guard lock(m_mutex);
        m_failed = true;
    }
    {
        std::lock_guard lock(m_mutex);
        m_done = true;
    }
    m_changed.notify_all();
}

void EventStream::push(std::vector<Event>&& chunk) {
    std::unique_lock lock(m_mutex);
    m_changed.wait(lock, [&] { return m_stop || m_chunks.size() < kQueuedChunks; });
    if (m_stop) return;
    m_chunks.push_back(std::move(chunk));
    lock.unlock();
    m_changed.notify_all();
}

void EventStream::recordName(FileId file, std::string name) {
    std::lock_guard lock(m_mutex);
    m_names.emplace(file, std::move(name));
}

std::string EventStream::fileName(FileId file) {
    std::lock_guard lock(m_mutex);
    auto it = m_names.find(file);
    return it != m_names.end() ? it->second : std::string("<input>");
}

std::optional<Event> EventStream::next() {
    while (m_next == m_current.size()) {
        std::unique_lock lock(m_mutex);
        m_changed.wait(lock, [&] { return m_done || !m_chunks.empty(); });
        if (m_chunks.empty()) return std::nullopt;
        m_current = std::move(m_chunks.front());
        m_chunks.pop_front();
        m_next = 0;
        lock.unlock();
        m_changed.notify_all();
    }
    return std::move(m_current[m_next++]);
}

}  // namespace rib::diff::detail
