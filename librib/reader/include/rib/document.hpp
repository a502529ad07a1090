// SPDX-License-Identifier: Apache-2.0
// Lossless syntax document, for the formatter: every token, comment and line break of the
// input with its exact source text and range, grouped into requests.
//
// Entry points: DocumentReader (streaming: one request at a time, compact tokens, memory
// bounded by the largest request, as parse()) and parseDocument() (the whole input in memory,
// every token with its range; for tests and tools that want random access). Neither binds
// values nor follows archives; both group tokens and report syntax errors identically.
#pragma once

#include <cstdint>
#include <deque>
#include <iosfwd>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rib/diagnostics.hpp"
#include "rib/lexer.hpp"
#include "rib/request.hpp"
#include "rib/source.hpp"

namespace rib {

enum class SyntaxKind : std::uint8_t {
    RequestName,       ///< ASCII request name, or a binary request (0246)
    Integer,           ///< integer literal (or binary integer)
    Real,              ///< real literal (or binary float, double, fixed point)
    String,            ///< quoted string (or binary string / string reference)
    ArrayBegin,        ///< `[`
    ArrayEnd,          ///< `]`
    FloatArray,        ///< a binary float array (0310-0313): one token, several numbers
    Comment,           ///< `# ...` to end of line (text excludes the newline)
    StructureComment,  ///< `## ...`
    Invalid,           ///< bytes that could not be lexed (kept so nothing is lost)
};
std::string_view toString(SyntaxKind);

struct SyntaxToken {
    SyntaxKind kind;
    bool binary = false;          ///< came from binary encoding
    std::uint32_t newlinesBefore = 0;  ///< line breaks in the whitespace before this token
    SourceRange range;
    /// ASCII: the exact source bytes (quotes and escapes kept). Binary: an equivalent ASCII
    /// spelling owned by the Document (numbers written exactly, strings quoted and escaped,
    /// float arrays as `[a b c]`).
    std::string_view text;
};

struct SyntaxRequest {
    std::optional<RequestId> id;  ///< nullopt for an unknown request name
    std::uint32_t firstToken = 0; ///< index of the name token in Document::tokens
    std::uint32_t endToken = 0;   ///< one past the last token belonging to the request,
                                  ///< including comments inside it but not those after it
    /// Index of the first parameter-list token, or endToken if there is none. Positional
    /// arguments are [firstToken + 1, paramsBegin) minus comments.
    std::uint32_t paramsBegin = 0;
    SourceRange range;
};

struct Document {
    FileId file = kNoFile;
    std::vector<SyntaxToken> tokens;       ///< in source order, comments included
    std::vector<SyntaxRequest> requests;   ///< in source order
    std::uint32_t trailingNewlines = 0;    ///< line breaks after the last token
    bool hasErrors = false;                ///< a syntax error was reported
    std::deque<std::string> ownedText;     ///< storage for binary tokens' ASCII spellings
};

/// Builds the lossless document. Reports syntax errors (the same codes as parse()) and
/// sets hasErrors; never throws. Lifetime: token texts point into the SourceManager's
/// contents(file) or into Document::ownedText.
Document parseDocument(SourceManager& sources, FileId file, DiagnosticEngine& diags);

// ---------------------------------------------------------------------------------------
// Streaming

/// A token of a DocumentItem: 16 bytes, its text found by offset (see DocumentItem::text).
struct ItemToken {
    enum Flags : std::uint8_t {
        Binary = 1,   ///< came from binary encoding
        Owned = 2,    ///< text is in DocumentItem::spellings (a binary token's ASCII spelling)
    };
    std::uint64_t offset = 0;         ///< Owned: into spellings; else the absolute source offset
    std::uint32_t size = 0;           ///< text bytes
    SyntaxKind kind = SyntaxKind::Invalid;
    std::uint8_t flags = 0;
    std::uint16_t newlinesBefore = 0; ///< line breaks before the token (saturates at 65535)
    bool binary() const { return flags & Binary; }
};
static_assert(sizeof(ItemToken) == 16);

/// One request (name, arguments, parameters and the comments between them), or one token
/// outside any request (a comment between requests, a stray token of a file with errors).
/// A binary float array (0310) is given as `[`, one Real per element and `]`, each element
/// spelled as a real (`4.0`, `-0.0`), so formatters need no binary special case.
struct DocumentItem {
    std::optional<RequestId> id;        ///< request items: nullopt for an unknown name
    bool request = false;               ///< false: a single token outside requests
    std::span<const ItemToken> tokens;  ///< request items: the name first
    std::uint32_t paramsBegin = 0;      ///< index of the first parameter-list token in tokens
                                        ///< (tokens.size() if none)
    std::uint64_t begin = 0, end = 0;   ///< source bytes of the first and last token
    std::uint32_t firstLine = 0;        ///< line of the first token (0: binary)
    std::uint32_t lastLine = 0;         ///< line where the last token starts (0: binary)
    std::uint32_t newlinesBefore = 0;   ///< exact line breaks before the first token
    std::string_view window;            ///< resident source bytes, starting at windowBase
    std::uint64_t windowBase = 0;
    std::string_view spellings;         ///< storage of Owned token texts

    std::string_view text(const ItemToken& t) const {
        if (t.flags & ItemToken::Owned) return spellings.substr(static_cast<std::size_t>(t.offset), t.size);
        return window.substr(static_cast<std::size_t>(t.offset - windowBase), t.size);
    }
};

/// Reads a document item by item from a stream, holding only the current request's tokens
/// (plus the comments after it, until the next request shows whether they belong to it).
/// The lexer may release source bytes before the current item unless pin() keeps them.
class DocumentReader {
public:
    /// Streams `file` (SourceManager::stream: a mapping, or bounded buffers for gzip and
    /// pipes). A read or decompression error is reported at the end, as parse() does.
    /// A Begin request past `maxBlockDepth` open blocks reports nesting-too-deep and ends
    /// the items there (hasErrors() is then true), as parse() does with its budget.
    DocumentReader(SourceManager& sources, FileId file, DiagnosticEngine& diags, LexOptions options = {},
                   std::uint32_t maxBlockDepth = kDefaultMaxBlockDepth);
    ~DocumentReader();
    DocumentReader(const DocumentReader&) = delete;
    DocumentReader& operator=(const DocumentReader&) = delete;

    /// The next item, or null at the end of input. Valid until the next call. Reports syntax
    /// errors as it goes (the same codes and positions as parseDocument()).
    const DocumentItem* next();

    /// Keep source bytes from `offset` on resident (for copying gaps, comparing output);
    /// kNoPin releases the pin.
    static constexpr std::uint64_t kNoPin = ~std::uint64_t{0};
    void pin(std::uint64_t offset);
    /// Resident source bytes [begin, end), or empty if they are not (all) resident.
    std::string_view bytes(std::uint64_t begin, std::uint64_t end) const;
    /// One past the last resident source byte.
    std::uint64_t residentEnd() const;

    bool hasErrors() const;
    bool sawBinary() const;          ///< a binary token was read
    bool atEnd() const;              ///< next() returned null
    std::uint64_t endOffset() const; ///< size of the input (valid at the end)
    std::uint32_t trailingNewlines() const;   ///< line breaks after the last token (at the end)

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace rib
