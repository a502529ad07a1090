// SPDX-License-Identifier: Apache-2.0
// Streaming parser: tokens -> raw values -> Calls bound to the request table's signatures.
//
// One request at a time: its tokens are collected as raw values (numbers into reused float
// and int arenas, strings as offsets into the window or the lexer's scratch), and when the
// next request name (or the end) arrives, the values are bound to the signature and the
// handler is called. Nothing is allocated per request once the arenas have grown.
#include "rib/parser.hpp"

#include <algorithm>
#include <cstring>
#include <memory>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "rib/declare.hpp"
#include "rib/lexer.hpp"
#include "rib/request.hpp"
#include "binder.hpp"

namespace rib {

// ---------------------------------------------------------------------------------------
// ArchiveSearch

void ArchiveSearch::setSearchPath(std::string_view value) {
    std::vector<std::string> next;
    std::size_t start = 0;
    while (start <= value.size()) {
        std::size_t colon = value.find(':', start);
        if (colon == std::string_view::npos) colon = value.size();
        std::string_view part = value.substr(start, colon - start);
        if (part == "&") {
            next.insert(next.end(), m_paths.begin(), m_paths.end());
        } else if (part == "@") {
            // The renderer's default archive path: none beyond the including file's directory.
        } else if (!part.empty()) {
            next.emplace_back(part);
        }
        start = colon + 1;
    }
    m_paths = std::move(next);
}

std::vector<std::filesystem::path> ArchiveSearch::candidates(std::string_view name,
                                                             const std::filesystem::path& includingFile) const {
    std::vector<std::filesystem::path> out;
    std::filesystem::path n{std::string(name)};
    if (n.is_absolute()) {
        out.push_back(n);
        return out;
    }
    out.push_back(includingFile.empty() ? n : includingFile.parent_path() / n);
    for (const std::string& p : m_paths) {
        std::filesystem::path dir{p};
        if (dir.is_relative() && !includingFile.empty()) dir = includingFile.parent_path() / dir;
        out.push_back(dir / n);
    }
    for (const auto& p : extraPaths) out.push_back(p / n);
    return out;
}

std::optional<std::filesystem::path> ArchiveSearch::resolve(std::string_view name,
                                                            const std::filesystem::path& includingFile) const {
    for (const auto& c : candidates(name, includingFile)) {
        std::error_code ec;
        if (std::filesystem::exists(c, ec) && !std::filesystem::is_directory(c, ec)) return c;
    }
    return std::nullopt;
}

// ---------------------------------------------------------------------------------------

namespace {

bool isNanOrInfWord(std::string_view s) {
    auto eq = [&](std::string_view w) {
        if (s.size() != w.size()) return false;
        for (std::size_t k = 0; k < s.size(); ++k)
            if ((s[k] | 0x20) != w[k]) return false;
        return true;
    };
    return eq("nan") || eq("inf") || eq("infinity");
}

class Parser {
public:
    Parser(SourceManager& sources, RequestHandler& handler, DiagnosticEngine& diags, const ParseOptions& options)
        : m_sources(sources), m_handler(handler), m_diags(diags), m_options(options), m_search(options.search),
          m_binder(m_decls, [this](DiagCode c, const SourceRange& r, std::string m) { report(c, r, std::move(m)); }) {
        m_errorBase = diags.errorCount();
        m_binder.keepSpellings(options.keepNumberSpellings);
    }

    void parseFile(FileId file, const SourceRange& includedFrom, bool top);

private:
    struct FileState {
        FileId file;
        Lexer* lexer;
        std::vector<Token> pendingComments;
    };

    void report(DiagCode code, const SourceRange& range, std::string message,
                std::vector<DiagnosticNote> notes = {});
    void flushComments(FileState& fs);
    void emitComment(FileState& fs, const Token& t);
    void finishRequest(FileState& fs);
    /// False when the ReadArchive cannot be followed statically and goes to the handler.
    bool followArchive(FileState& fs, const Call& call);
    void afterDispatch(const Call& call);

    SourceManager& m_sources;
    RequestHandler& m_handler;
    DiagnosticEngine& m_diags;
    const ParseOptions& m_options;
    ArchiveSearch m_search;
    DeclarationTable m_decls;
    detail::Binder m_binder;
    std::size_t m_errorBase = 0;
    bool m_stop = false;
    std::uint32_t m_depth = 0;
    std::vector<std::filesystem::path> m_stack;    // canonical paths of open inputs
    std::unordered_set<std::string> m_inlineArchives;
};

void Parser::report(DiagCode code, const SourceRange& range, std::string message,
                    std::vector<DiagnosticNote> notes) {
    if (m_stop) return;
    m_diags.report(code, range, std::move(message), std::move(notes));
    if (m_options.maxErrors && m_diags.errorCount() - m_errorBase >= m_options.maxErrors) {
        m_stop = true;
        m_diags.report(DiagCode::TooManyErrors, range,
                       "stopping after " + std::to_string(m_options.maxErrors) + " errors");
    }
}

void Parser::emitComment(FileState& fs, const Token& t) {
    Comment c;
    c.text = fs.lexer->text(t);
    c.structure = t.kind == TokenKind::StructureComment;
    c.range = t.range(fs.file);
    m_handler.comment(c);
}

void Parser::flushComments(FileState& fs) {
    for (const Token& t : fs.pendingComments) emitComment(fs, t);
    fs.pendingComments.clear();
}

void Parser::afterDispatch(const Call& call) {
    switch (call.id) {
        case RequestId::Option:
            if (call.args.size() == 1 && call.args[0].asString() == "searchpath") {
                for (const Param& p : call.params) {
                    if ((p.name == "archive" || p.name == "resource") && p.value.strings.size() == 1)
                        m_search.setSearchPath(p.value.strings[0]);
                }
            }
            break;
        case RequestId::ArchiveBegin:
            if (call.args.size() == 1) m_inlineArchives.emplace(call.args[0].asString());
            break;
        default: break;
    }
}

bool Parser::followArchive(FileState& fs, const Call& call) {
    const std::string name(call.args[0].asString());
    const SourceRange at = call.args[0].range;
    // As the checker (validator.cpp referenceAt): a name with `$` needs the renderer's
    // variables (`${MATDIR}/x.rib`), so it is passed on unfollowed, silently, unless a
    // resolveArchive callback knows it; prman's `a.zip!member.rib` names a zip member, so
    // only the zip file is looked up and the request is passed on (zips are never read).
    const bool variable = name.find('$') != std::string::npos;
    std::string lookup = name;
    const std::size_t bang = lookup.find(".zip!");
    if (bang != std::string::npos) lookup.resize(bang + 4);
    std::optional<std::filesystem::path> found;
    std::vector<DiagnosticNote> notes;
    if (m_options.resolveArchive) {
        found = m_options.resolveArchive(lookup, fs.file);
        if (!found && variable) return false;
    } else {
        if (variable) return false;
        found = m_search.resolve(lookup, m_sources.path(fs.file));
        if (!found) {
            for (const auto& c : m_search.candidates(lookup, m_sources.path(fs.file)))
                notes.push_back({SourceRange{}, "tried '" + c.string() + "'"});
        }
    }
    if (!found) {
        report(DiagCode::ArchiveNotFound, at,
               bang != std::string::npos ? "cannot find zip archive '" + lookup + "' (for '" + name + "')"
                                         : "cannot find archive '" + name + "'",
               std::move(notes));
        return true;
    }
    if (bang != std::string::npos) return false;
    if (m_depth + 1 > m_options.maxArchiveDepth) {
        report(DiagCode::ArchiveDepth, at,
               "ReadArchive nesting exceeds " + std::to_string(m_options.maxArchiveDepth) + " levels");
        return true;
    }
    std::error_code ec;
    std::filesystem::path canon = std::filesystem::weakly_canonical(*found, ec);
    if (ec) canon = *found;
    if (std::find(m_stack.begin(), m_stack.end(), canon) != m_stack.end()) {
        report(DiagCode::ArchiveCycle, at, "archive '" + name + "' (" + found->string() +
                                               ") is already being read: ReadArchive cycle");
        return true;
    }
    OpenError err;
    std::optional<FileId> id = m_sources.open(*found, &err);
    if (!id) {
        report(DiagCode::ArchiveReadError, at, err.message);
        return true;
    }
    (void)fs;
    m_stack.push_back(canon);
    ++m_depth;
    parseFile(*id, call.range, false);
    --m_depth;
    m_stack.pop_back();
    return true;
}

void Parser::finishRequest(FileState& fs) {
    detail::Binder& b = m_binder;
    if (!b.open()) return;
    if (b.errored() || m_stop) {
        b.reset();
        return;
    }
    const Call* call = b.bind(*fs.lexer, m_sources);
    if (call) {
        // Followed (or reported) ReadArchives are replaced; the rest go to the handler.
        const bool replaced = call->id == RequestId::ReadArchive && m_options.followArchives &&
                              call->args.size() == 1 &&
                              !m_inlineArchives.count(std::string(call->args[0].asString())) &&
                              followArchive(fs, *call);
        if (!replaced) {
            m_handler.request(*call);
            afterDispatch(*call);
        }
    }
    b.reset();
}

void Parser::parseFile(FileId file, const SourceRange& includedFrom, bool top) {
    std::unique_ptr<SourceStream> stream = m_sources.stream(file);
    // When the first window already holds the whole input (a memory or mapped input, or a
    // file smaller than one read), its size bounds how many numbers a request can have.
    const bool whole = !stream->fill(0);
    m_binder.reserveFor(whole ? std::optional<std::uint64_t>(stream->data().size()) : std::nullopt);
    LexOptions lo;
    lo.rawBackslashes = m_options.rawBackslashes;
    lo.maxTokenBytes = m_options.maxRequestBytes;
    lo.unsignedBinaryIntegers = m_options.unsignedBinaryIntegers;
    Lexer lexer(*stream, file, lo);
    FileState fs{file, &lexer, {}};
    if (top) {
        std::error_code ec;
        const auto& p = m_sources.path(file);
        if (!p.empty()) {
            auto canon = std::filesystem::weakly_canonical(p, ec);
            m_stack.push_back(ec ? p : canon);
        }
    }
    m_handler.beginInput(file, includedFrom);
    detail::Binder& b = m_binder;
    b.reset();
    bool strayReported = false;
    std::uint64_t requestStart = 0;
    while (!m_stop) {
        const Token& t = lexer.next();
        switch (t.kind) {
            case TokenKind::End:
                if (b.inArray() && !b.errored()) {
                    report(DiagCode::UnbalancedBracket, b.arrayRange(file), "array is not closed before the end of input");
                    b.setErrored();
                }
                finishRequest(fs);
                flushComments(fs);
                goto done;
            case TokenKind::Comment:
            case TokenKind::StructureComment:
                if (b.open() && !b.errored()) fs.pendingComments.push_back(t);
                else emitComment(fs, t);
                continue;
            case TokenKind::Name: {
                if (b.open() && !b.errored() && !t.binary && !t.knownRequest && isNanOrInfWord(lexer.text(t))) {
                    report(DiagCode::NotANumber, t.range(file),
                           "'" + std::string(lexer.text(t)) + "' is not a RIB number (RIB has no NaN or Inf literals); '" +
                               std::string(requestName(b.request())) + "' is skipped");
                    b.setErrored();
                    flushComments(fs);
                    continue;
                }
                if (b.inArray() && !b.errored()) {
                    report(DiagCode::UnbalancedBracket, b.arrayRange(file), "array is not closed before the next request");
                    b.setErrored();
                }
                finishRequest(fs);
                flushComments(fs);
                if (m_stop) goto done;
                lexer.clearScratch();
                lexer.setKeepFrom(t.begin);
                requestStart = t.begin;
                strayReported = false;
                if (!t.knownRequest) {
                    std::string name(lexer.nameText(t));
                    std::string msg = "unknown request '" + name + "'";
                    if (const RequestInfo* s = suggestRequest(name)) msg += "; did you mean '" + std::string(s->name) + "'?";
                    report(DiagCode::UnknownRequest, t.range(file), std::move(msg));
                    b.startUnknown();
                    continue;
                }
                b.start(t, file);
                continue;
            }
            case TokenKind::Invalid:
                if (t.error == DiagCode::BinaryUndefinedRequest) {
                    // An undefined request code stands where a request name would: the
                    // previous request is complete, the unknown one is skipped.
                    finishRequest(fs);
                    flushComments(fs);
                    lexer.clearScratch();
                    lexer.setKeepFrom(t.begin);
                    requestStart = t.begin;
                    report(t.error, t.range(file), lexer.errorMessage(t));
                    b.startUnknown();
                    continue;
                }
                if (b.errored()) {
                    // An unterminated string swallows the rest of the input: always say so.
                    if (t.error == DiagCode::UnterminatedString) report(t.error, t.range(file), lexer.errorMessage(t));
                    continue;
                }
                if (b.open()) {
                    report(t.error, t.range(file), lexer.errorMessage(t));
                    b.setErrored();
                    flushComments(fs);
                } else if (!strayReported) {
                    report(t.error, t.range(file), lexer.errorMessage(t));
                    strayReported = true;
                }
                continue;
            default:
                break;
        }
        if (!b.open()) {
            if (!strayReported) {
                report(DiagCode::UnexpectedToken, t.range(file),
                       "expected a request name, found " + std::string(toString(t.kind)));
                strayReported = true;
            }
            lexer.setKeepFrom(t.end);
            continue;
        }
        if (b.errored()) {
            lexer.setKeepFrom(t.end);
            continue;
        }
        if (t.end - requestStart > m_options.maxRequestBytes) {
            report(DiagCode::RequestTooLarge, b.nameRange(),
                   "request '" + std::string(requestName(b.request())) + "' is larger than " +
                       std::to_string(m_options.maxRequestBytes) + " bytes; skipped");
            b.setErrored();
            flushComments(fs);
            continue;
        }
        b.add(t, lexer, file);
        if (b.inArray()) {
            b.bulk(lexer);   // the rest of a numeric array without a token per number
            if (lexer.offset() - requestStart > m_options.maxRequestBytes) {
                report(DiagCode::RequestTooLarge, b.nameRange(),
                       "request '" + std::string(requestName(b.request())) + "' is larger than " +
                           std::to_string(m_options.maxRequestBytes) + " bytes; skipped");
                b.setErrored();
            }
        }
        if (b.errored()) flushComments(fs);
    }
done:
    if (!lexer.streamError().empty()) {
        SourceRange r{file, lexer.line(), 1, lexer.offset(), lexer.offset()};
        report(m_sources.compression(file) == Compression::Gzip ? DiagCode::GzipError : DiagCode::ReadError, r,
               lexer.streamError());
    }
    b.reset();
    m_handler.endInput(file);
    if (top && !m_stack.empty()) m_stack.pop_back();
}

}  // namespace

bool parse(SourceManager& sources, FileId file, RequestHandler& handler, DiagnosticEngine& diags,
           const ParseOptions& options) {
    const std::size_t before = diags.errorCount();
    Parser p(sources, handler, diags, options);
    p.parseFile(file, SourceRange{}, true);
    return diags.errorCount() == before;
}

}  // namespace rib
