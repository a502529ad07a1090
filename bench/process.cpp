// SPDX-License-Identifier: Apache-2.0
// fork/exec/wait4 measurement of child processes.
#include "process.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace bench {
namespace {

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

int openOr(const std::string& path, int flags, const char* fallback) {
    return ::open(path.empty() ? fallback : path.c_str(), flags | O_CLOEXEC, 0666);
}

// In the child: wire fds 0/1/2 and exec; on failure write the reason to fd 2 and exit 127.
[[noreturn]] void execChild(const std::vector<std::string>& argv, int in, int out, int err) {
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    const std::string msg = "cannot run '" + argv[0] + "': " + std::strerror(errno) + "\n";
    [[maybe_unused]] ssize_t n = ::write(2, msg.data(), msg.size());
    ::_exit(127);
}

}  // namespace

Measurement runOnce(const Command& cmd, const std::string& tmpDir) {
    Measurement m;
    if (!cmd.removeFirst.empty()) ::unlink(cmd.removeFirst.c_str());
    const std::string outPath = tmpDir + "/.bench_stdout";
    const std::string errPath = tmpDir + "/.bench_stderr";
    const std::string& stdoutTarget = cmd.captureStdout ? outPath : cmd.stdoutFile;
    const int out = openOr(stdoutTarget, O_WRONLY | O_CREAT | O_TRUNC, "/dev/null");
    const int err = ::open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (out < 0 || err < 0) {
        m.exitCode = 127;
        m.err = "cannot create capture files in " + tmpDir + ": " + std::strerror(errno);
        if (out >= 0) ::close(out);
        if (err >= 0) ::close(err);
        return m;
    }

    int in = -1;
    pid_t feeder = -1;
    const auto start = std::chrono::steady_clock::now();
    if (!cmd.pipeFromFile.empty()) {
        int fds[2];
        if (::pipe2(fds, O_CLOEXEC) != 0) {
            m.exitCode = 127;
            m.err = std::string("pipe: ") + std::strerror(errno);
            ::close(out);
            ::close(err);
            return m;
        }
        const int src = ::open(cmd.pipeFromFile.c_str(), O_RDONLY | O_CLOEXEC);
        feeder = ::fork();
        if (feeder == 0) execChild({"cat"}, src < 0 ? 0 : src, fds[1], err);
        if (src >= 0) ::close(src);
        ::close(fds[1]);
        in = fds[0];
    } else {
        in = openOr(cmd.stdinFile, O_RDONLY, "/dev/null");
    }

    const pid_t pid = ::fork();
    if (pid == 0) execChild(cmd.argv, in, out, err);
    ::close(in);
    ::close(out);
    ::close(err);

    int status = 0;
    struct rusage ru {};
    while (::wait4(pid, &status, 0, &ru) < 0 && errno == EINTR) {
    }
    const auto stop = std::chrono::steady_clock::now();
    if (feeder > 0) {
        int fstatus = 0;
        while (::waitpid(feeder, &fstatus, 0) < 0 && errno == EINTR) {
        }
    }
    m.wall = std::chrono::duration<double>(stop - start).count();
    m.cpu = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
            static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
    m.maxRssKiB = ru.ru_maxrss;
    m.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (cmd.captureStdout) m.out = slurp(outPath);
    m.err = slurp(errPath);
    ::unlink(outPath.c_str());
    ::unlink(errPath.c_str());
    return m;
}

Measurement runBest(const Command& cmd, const std::string& tmpDir, int runs) {
    Measurement best;
    for (int i = 0; i < runs; ++i) {
        Measurement m = runOnce(cmd, tmpDir);
        if (i == 0 || m.exitCode != 0) {
            best = std::move(m);
            if (best.exitCode != 0) break;
            continue;
        }
        best.wall = std::min(best.wall, m.wall);
        best.cpu = std::min(best.cpu, m.cpu);
        best.maxRssKiB = std::max(best.maxRssKiB, m.maxRssKiB);
    }
    return best;
}

}  // namespace bench
