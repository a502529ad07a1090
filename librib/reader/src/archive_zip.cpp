// SPDX-License-Identifier: Apache-2.0
// Zip members for `ReadArchive "pkg.zip!member.rib"` (RIB archives baked into a zip), read
// with libzip. The only file that sees libzip.
#include <unistd.h>
#include <zip.h>

#include <memory>

#include "rib/archive.hpp"

namespace rib::detail {

std::optional<std::string> readZipMember(int fd, const std::string& zipName, const std::string& member,
                                         std::uint64_t maxBytes, std::string& error) {
    int code = 0;
    zip_t* raw = zip_fdopen(fd, 0, &code);
    if (!raw) {
        ::close(fd);   // zip_fdopen leaves the descriptor to the caller when it fails
        zip_error_t ze;
        zip_error_init_with_code(&ze, code);
        error = "cannot read zip archive '" + zipName + "': " + zip_error_strerror(&ze);
        zip_error_fini(&ze);
        return std::nullopt;
    }
    const std::unique_ptr<zip_t, decltype(&zip_discard)> archive(raw, &zip_discard);
    const zip_int64_t index = zip_name_locate(archive.get(), member.c_str(), 0);
    if (index < 0) {
        error = "zip archive '" + zipName + "' has no member '" + member + "'";
        return std::nullopt;
    }
    const std::unique_ptr<zip_file_t, decltype(&zip_fclose)> file(
        zip_fopen_index(archive.get(), static_cast<zip_uint64_t>(index), 0), &zip_fclose);
    if (!file) {
        error = "cannot read member '" + member + "' of zip archive '" + zipName + "': " +
                zip_strerror(archive.get());
        return std::nullopt;
    }
    // The sizes in the zip's directory are not trusted: reading stops one byte past the limit.
    std::string out;
    char buf[1 << 16];
    for (;;) {
        const zip_int64_t n = zip_fread(file.get(), buf, sizeof buf);
        if (n < 0) {
            error = "cannot read member '" + member + "' of zip archive '" + zipName + "': " +
                    zip_file_strerror(file.get());
            return std::nullopt;
        }
        if (n == 0) break;
        if (out.size() + static_cast<std::uint64_t>(n) > maxBytes) {
            error.clear();
            return std::nullopt;
        }
        out.append(buf, static_cast<std::size_t>(n));
    }
    return out;
}

}  // namespace rib::detail
