// SPDX-License-Identifier: Apache-2.0
// The RIB lexer: one scanner for ASCII, binary and mixed streams, zero-copy.
//
// Entry point: Lexer::next(). Tokens carry absolute byte offsets, never pointers, because the
// stream window may move when more bytes are read (SourceStream::fill). Views of a token's
// bytes (text(), stringValue()) are valid until the next call to next() that reads more
// input, i.e. while the token's bytes are at or after keepFrom().
//
// The lexer reports nothing itself: malformed input yields an Invalid token carrying the
// diagnostic code, and the caller (parser or document builder) decides whether to report it.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <utility>
#include <string>
#include <string_view>
#include <vector>

#include "rib/buffer_memory.hpp"
#include "rib/diagnostics.hpp"
#include "rib/request.hpp"
#include "rib/source.hpp"
#include "rib/value.hpp"

namespace rib {

enum class TokenKind : std::uint8_t {
    End,               ///< end of input
    Name,              ///< ASCII request name, or binary request use (0246)
    Integer,           ///< ASCII integer, binary integer (0200-0203)
    Real,              ///< ASCII real, binary fixed point (0204-0217), float (0244), double (0245)
    String,            ///< ASCII quoted string, binary string (0220-0243), string reference (0317-0320)
    ArrayBegin,        ///< `[`
    ArrayEnd,          ///< `]`
    FloatArray,        ///< binary float array (0310-0313)
    Comment,           ///< `#...` (text excludes the `#` and the line break)
    StructureComment,  ///< `##...` (text excludes the `##`)
    Invalid,           ///< malformed bytes; `error` says why
};
std::string_view toString(TokenKind);

/// Where a token's string value lives.
enum class StringStore : std::uint8_t {
    Window,    ///< bytes [valueBegin, valueBegin + valueSize) of the input (zero-copy)
    Scratch,   ///< Lexer::scratch() [valueBegin, valueBegin + valueSize): decoded escapes,
               ///< or a copy of a binary string definition
};

struct Token {
    TokenKind kind = TokenKind::End;
    bool binary = false;         ///< came from binary encoding
    bool overflow = false;       ///< Integer: the literal does not fit in 32 bits (i wraps, f is exact)
    bool fixedPoint = false;     ///< Real from binary fixed point/float/double (not an integer even if integral)
    bool knownRequest = false;   ///< Name: `request` is valid
    StringStore store = StringStore::Window;
    std::uint8_t binaryCode = 0; ///< first byte of a binary token (0200-0377); the 0246 code for Names
    DiagCode error{};            ///< Invalid: what went wrong
    std::uint32_t newlinesBefore = 0;
    std::uint32_t line = 0;      ///< 1-based; 0 for binary tokens
    std::uint32_t column = 0;    ///< 1-based; 0 for binary tokens
    std::uint64_t begin = 0;     ///< absolute byte offset of the first byte
    std::uint64_t end = 0;       ///< one past the last byte
    RequestId request{};         ///< Name with knownRequest
    std::int32_t i = 0;          ///< Integer value
    float f = 0;                 ///< Integer or Real value (integers converted exactly)
    std::uint64_t valueBegin = 0;   ///< String value; FloatArray: offset of the first float
    std::uint32_t valueSize = 0;    ///< String byte count; FloatArray element count
    std::uint32_t errorDetail = 0;  ///< Invalid: the offending byte / code / token number

    SourceRange range(FileId file) const { return {file, line, column, begin, end}; }
};

/// std::allocator, except that resize() leaves new elements of trivial types
/// uninitialised (the number buffers grow in chunks that are written at once, so
/// zero-filling them first was wasted work: a few percent of a parse), and that big
/// buffers are buffer memory (huge pages where available, see buffer_memory.hpp).
template <class T>
struct UninitialisedAllocator : std::allocator<T> {
    static_assert(alignof(T) <= __STDCPP_DEFAULT_NEW_ALIGNMENT__);
    template <class U>
    struct rebind {
        using other = UninitialisedAllocator<U>;
    };
    UninitialisedAllocator() = default;
    template <class U>
    UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}
    T* allocate(std::size_t n) { return static_cast<T*>(allocateBufferMemory(n * sizeof(T))); }
    void deallocate(T* p, std::size_t n) noexcept { releaseBufferMemory(p, n * sizeof(T)); }
    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};
/// The buffers number runs append to.
using FloatBuffer = std::vector<float, UninitialisedAllocator<float>>;
using IntBuffer = std::vector<std::int32_t, UninitialisedAllocator<std::int32_t>>;
using SpellingBuffer = std::vector<NumberSpelling, UninitialisedAllocator<NumberSpelling>>;

struct LexOptions {
    /// Keep backslashes in ASCII strings verbatim (no escape processing; `"` always ends a
    /// string), for Windows paths, as Aqsis (2014+) and Pixie do.
    bool rawBackslashes = false;
    /// Binary length fields above this are rejected instead of waiting for that many bytes.
    std::uint64_t maxTokenBytes = std::uint64_t{1} << 31;
    /// Decode binary integers and fixed-point numbers as unsigned (Aqsis 1.8 behaviour)
    /// instead of signed two's complement (RISpec, Affine, prman). See docs/reader.md.
    bool unsignedBinaryIntegers = false;
};

class Lexer {
public:
    Lexer(SourceStream& stream, FileId file, LexOptions options = {});

    /// The next token (End at end of input, repeatedly). Binary definitions (0314, 0315,
    /// 0316) are consumed silently; a malformed one yields an Invalid token.
    const Token& next();

    /// Fast path for the inside of `[` ... `]`: scans the plain ASCII numbers that follow,
    /// separated by whitespace, and binary integers, fixed-point numbers and floats, appending each value to `floats` and, while `intsActive` and
    /// no real was seen, to `ints`. Stops before anything else (`]`, a string, a comment, a
    /// binary byte, a malformed or out-of-range number, the end of the window), which the
    /// next call to next() then returns. Cheaper than one next() per number.
    struct NumberRun {
        std::uint32_t count = 0;   ///< numbers appended
        bool real = false;         ///< one of them was real (ints stopped there)
        bool binaryReal = false;   ///< one of them was a binary fixed-point or float token
    };
    NumberRun numberRun(FloatBuffer& floats, IntBuffer& ints, bool intsActive);

    /// Where a number taken by numberRun is, for the lossless document (which keeps
    /// spellings, not values).
    /// (Trivial, so that numberRun grows its output without constructing elements.)
    struct NumberSpan {
        std::uint64_t begin;            ///< absolute offset of the first byte
        std::uint32_t size;             ///< bytes of its spelling
        std::uint32_t line;             ///< 1-based line
        std::uint32_t newlinesBefore;   ///< line breaks since the previous token
        bool real;                      ///< a real (else an integer)
    };
    /// numberRun that also writes the span of each number it takes to spans[0, count): the
    /// vector is only ever grown (so a reused one costs no construction), its size is not the
    /// count. It takes only ASCII numbers (a binary number has no spelling in the text;
    /// next() returns it), and about 4096 at most per call.
    NumberRun numberRun(FloatBuffer& floats, IntBuffer& ints, bool intsActive,
                        std::vector<NumberSpan>& spans);

    /// numberRun that also appends to `spellings` how each number was written (in step with
    /// `floats`, which must be the same size on entry): ParseOptions::keepNumberSpellings.
    NumberRun numberRun(FloatBuffer& floats, IntBuffer& ints, bool intsActive,
                        SpellingBuffer& spellings);

    /// One past the last resident byte of the window (absolute offset).
    std::uint64_t windowEnd() const { return m_base + m_size; }

    /// Bytes before `offset` may be released (and the window may move) on later reads.
    void setKeepFrom(std::uint64_t offset);
    std::uint64_t keepFrom() const { return m_keepFrom; }

    /// Source bytes of [begin, end) (must be resident).
    std::string_view bytes(std::uint64_t begin, std::uint64_t end) const;
    /// The token's exact source bytes (ASCII: quotes and escapes kept; comments without '#').
    std::string_view text(const Token& t) const;
    /// A String token's decoded value.
    std::string_view stringValue(const Token& t) const;
    /// Copies a FloatArray token's elements (big-endian in the input) to `out`.
    void floatArray(const Token& t, float* out) const;
    /// Appends a FloatArray token's elements to `out` (no zero-filling of the new elements).
    void appendFloatArray(const Token& t, FloatBuffer& out) const;
    /// A Name token's spelling (for binary requests, the name given by 0314).
    std::string_view nameText(const Token& t) const;
    /// Human-readable message for an Invalid token.
    std::string errorMessage(const Token& t) const;

    /// Decoded string storage, reset by the caller at request boundaries.
    const std::string& scratch() const { return m_scratch; }
    void clearScratch() { m_scratch.clear(); }

    /// Read or decompression error of the stream, if any (after End).
    const std::string& streamError() const { return m_stream.error(); }
    FileId file() const { return m_file; }
    /// Current line (1-based), for positions at end of input.
    std::uint32_t line() const { return m_line; }
    std::uint64_t offset() const { return m_pos; }

private:
    enum class Scan : std::uint8_t { Done, NeedMore, Skip };
    template <bool kSpans, bool kSpellings>
    NumberRun runNumbers(FloatBuffer& floats, IntBuffer& ints, bool intsActive,
                         std::vector<NumberSpan>* spans, SpellingBuffer* spellings);
    bool refill();
    void syncWindow();
    Scan scanNumber(const char* p, const char* end, Token& t);
    Scan scanString(const char* p, const char* end, Token& t);
    Scan scanComment(const char* p, const char* end, Token& t);
    Scan scanName(const char* p, const char* end, Token& t);
    Scan scanBinary(const char* p, const char* end, Token& t);
    Scan scanBinaryStringOperand(const char*& p, const char* end, std::string& out, Token& t);
    std::uint32_t decodeEscapes(const char* b, const char* e);

    SourceStream& m_stream;
    FileId m_file;
    LexOptions m_options;
    const char* m_data = nullptr;
    std::uint64_t m_base = 0;
    std::size_t m_size = 0;
    std::uint64_t m_pos = 0;
    std::uint64_t m_keepFrom = 0;
    std::uint64_t m_lastRelease = 0;
    bool m_eof = false;
    std::uint32_t m_line = 1;
    std::uint64_t m_lineStart = 0;
    // Pending line state for the token being scanned (committed when it completes).
    std::uint32_t m_tokLines = 0;
    std::uint64_t m_tokLineStart = 0;
    std::string m_scratch;
    Token m_tok;
    // Binary stream state: 0314 request codes and 0315/0316 string tokens.
    struct RequestCode {
        bool defined = false;
        bool known = false;
        RequestId id{};
        std::string name;
    };
    std::vector<RequestCode> m_requests;     // 256 from the first 0314 on (none for ASCII input)
    // 0315/0316 strings by token number (at most 65535), in pages of 256 made as they are
    // used: one high number used to make 65536 strings (2 MiB) for a few-byte input.
    struct StringPage {
        std::array<std::string, 256> text;
        std::array<bool, 256> defined{};
    };
    std::vector<std::unique_ptr<StringPage>> m_stringPages;
    const std::string* definedString(unsigned slot) const;
};

}  // namespace rib
