// SPDX-License-Identifier: Apache-2.0
// The archive options ribcheck, ribconv and ribrender share: --archive-root and the
// archive budgets (docs/archives.md). Header-only: only tools that use CLI11 include it.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "rib/archive.hpp"

namespace rib::tools {

struct ArchiveCliOptions {
    std::string root;
    ArchiveBudget budget;

    void add(CLI::App& app) {
        app.add_option("--archive-root", root,
                       "open no archive whose real path (after '..' and symbolic links) is outside DIR")
            ->type_name("DIR");
        app.add_option("--max-archive-depth", budget.maxDepth, "archives nested in one another (default 64)")
            ->type_name("N");
        app.add_option("--max-archive-reads", budget.maxReads, "archives read in one run (default 100000)")
            ->type_name("N");
        app.add_option("--max-archive-requests", budget.maxRequests,
                       "requests read from archives in one run (default 100000000)")
            ->type_name("N");
        app.add_option("--max-archive-bytes", budget.maxBytes, "bytes read from archives in one run (default 8 GiB)")
            ->type_name("N");
    }

    /// Applies --archive-root to `search`; false with `error` set if DIR is not a directory.
    bool apply(ArchiveSearch& search, std::string& error) const {
        return root.empty() || search.setRoot(root, &error);
    }
};

}  // namespace rib::tools
