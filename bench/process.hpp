// SPDX-License-Identifier: Apache-2.0
// Runs a program as a child process and measures it: wall time, CPU time, peak RSS.
#pragma once

#include <string>
#include <vector>

namespace bench {

struct Measurement {
    double wall = 0;        ///< seconds, fork to exit
    double cpu = 0;         ///< user + system seconds of the measured child
    long maxRssKiB = 0;     ///< ru_maxrss of the measured child (KiB on Linux)
    int exitCode = -1;      ///< exit status, or 128 + signal
    std::string out;        ///< standard output, when captured
    std::string err;        ///< standard error (always captured, for failure reports)
};

struct Command {
    std::vector<std::string> argv;
    std::string stdinFile;        ///< empty: /dev/null
    std::string pipeFromFile;     ///< non-empty: stdin is a pipe fed by `cat <file>`
    std::string stdoutFile;       ///< empty: /dev/null unless captureStdout
    bool captureStdout = false;
    std::string removeFirst;      ///< non-empty: deleted before each run (an output made afresh)
};

/// Runs `cmd` once. `tmpDir` holds the capture files. Never throws; a failure to start the
/// program shows as exitCode 127 with the reason in `err`.
Measurement runOnce(const Command& cmd, const std::string& tmpDir);

/// Runs `runs` times; returns the first run's output with the lowest wall and the lowest CPU
/// time seen and the highest peak RSS seen (memory is reported conservatively). Stops at,
/// and returns, a failed run.
Measurement runBest(const Command& cmd, const std::string& tmpDir, int runs);

}  // namespace bench
