// SPDX-License-Identifier: Apache-2.0
// One input read on its own thread into normalised events, handed over in chunks through
// a bounded queue, so that both inputs stream side by side in bounded memory.
#pragma once

#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "normal.hpp"

namespace rib::diff::detail {

class EventStream {
public:
    EventStream(Input& input, const Options& options);
    ~EventStream();   ///< stops the reader (what it still reads is dropped) and joins it
    EventStream(const EventStream&) = delete;
    EventStream& operator=(const EventStream&) = delete;

    /// The next event, or nullopt at the end of the input.
    std::optional<Event> next();
    /// The display name of a file of this input (names are recorded as inputs begin).
    std::string fileName(FileId file);
    bool failed() const { return m_failed; }

    // Called by the reader thread.
    void push(std::vector<Event>&& chunk);
    void recordName(FileId file, std::string name);

private:
    void run(Input& input, const Options& options);
    std::mutex m_mutex;
    std::condition_variable m_changed;
    std::deque<std::vector<Event>> m_chunks;
    std::map<FileId, std::string> m_names;
    bool m_done = false, m_stop = false, m_failed = false;
    std::vector<Event> m_current;
    std::size_t m_next = 0;
    std::thread m_thread;
};

}  // namespace rib::diff::detail
