// The parser driver: input checks, the PEGTL control that builds the AST, the parser's own
// rules (whitespace, tokens, nesting guard, error recovery, class ends) and the entry points.
#include "lang/syntax/parser.hpp"

#include "lang/syntax/builders.hpp"
#include "lang/syntax/error_messages.hpp"
#include "lang/syntax/input_check.hpp"
#include "lang/syntax/lexer.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace lbrm::syntax {

namespace detail {

void ParseState::report(const SyntaxError &e) {
    // A second error at the position of the previous one is a consequence of it (e.g. a missing
    // `end` at the end of the file, then the `;` after it): one report is enough.
    if (reported_any && e.span.begin == last_error_at) return;
    if (e.code == "P013") nesting_exceeded = true;
    reported_any = true;
    last_error_at = e.span.begin;
    Diagnostic &d = diags.error(e.code, e.span, e.message);
    for (const DiagnosticNote &n : e.notes)
        d.notes.push_back(n);
}

void ParseState::truncate_slow(std::size_t mark) {
    values.erase(values.begin() + static_cast<std::ptrdiff_t>(mark), values.end());
}

[[noreturn]] void fail(std::string code, Span span, std::string message) {
    throw SyntaxError{std::move(code), span, std::move(message), {}};
}

namespace {

std::uint32_t token_length(const ParseState &st, std::uint32_t at) {
    const std::string &t = st.text;
    if (at >= t.size()) return 0;
    std::uint32_t i = at;
    auto word = [&](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' ||
               (c >= '0' && c <= '9');
    };
    if (word(t[i])) {
        while (i < t.size() && word(t[i]))
            ++i;
        return i - at;
    }
    return 1;
}

/// The error for a failed `must<Rule>` at `at`: the rule's message and what was found instead.
template <typename Rule> SyntaxError syntax_error(const ParseState &st, std::uint32_t at) {
    const std::string &t = st.text;
    Span span = st.span(at, at + std::max<std::uint32_t>(1, token_length(st, at)));
    if (at >= t.size()) span = st.span(at, at);
    std::string found = describe_token(st, at);
    if (at + 1 < t.size() && t[at] == '.' && t[at + 1] >= '0' && t[at + 1] <= '9')
        return {"P020",
                span,
                "a real literal needs a digit before the point: write `0.5`, not `.5`",
                {}};
    if (at < t.size()) {
        auto c = static_cast<unsigned char>(t[at]);
        bool known =
            c >= 0x20 && c < 0x7f &&
            std::string_view("$#@?`~!|&%\\").find(static_cast<char>(c)) == std::string_view::npos;
        if (!known && c != '\t' && c != '\n' && c != '\r')
            return {"P007", span, fmt::format("invalid character {} in the source", found), {}};
    }
    if constexpr (grammar::expects_name<Rule>) {
        if (std::uint32_t k = scan_keyword(t, at))
            return {"P006",
                    st.span(at, at + k),
                    fmt::format("`{}` is a reserved keyword and cannot be used as a name",
                                t.substr(at, k)),
                    {}};
    }
    if constexpr (std::is_same_v<Rule, grammar::assign_or_call>) {
        if (at < t.size() && t[at] == '=')
            return {"P021",
                    span,
                    "expected `:=` in an assignment, found `=` (`=` is for equations)",
                    {}};
    }
    if constexpr (std::is_same_v<Rule, grammar::equation_item> ||
                  std::is_same_v<Rule, grammar::statement_item> ||
                  std::is_same_v<Rule, grammar::composition_item>) {
        // a stray `end if` (or `else`) whose block was not opened
        for (std::string_view kw : {"if", "for", "when", "while"}) {
            if (std::uint32_t k = scan_keyword(t, at); k == 3 && t.compare(at, 3, "end") == 0) {
                std::uint32_t j = at + 3;
                while (j < t.size() && (t[j] == ' ' || t[j] == '\t'))
                    ++j;
                if (t.compare(j, kw.size(), kw) == 0)
                    return {"P001",
                            st.span(at, static_cast<std::uint32_t>(j + kw.size())),
                            fmt::format("`end {}` without an open `{}`", kw, kw),
                            {}};
            }
        }
        for (std::string_view kw : {"else", "elseif", "elsewhen"})
            if (scan_keyword(t, at) == kw.size() && t.compare(at, kw.size(), kw) == 0)
                return {"P001", span, fmt::format("`{}` without an open `if` or `when`", kw), {}};
    }
    const char *msg = grammar::error_message<Rule>;
    if (!msg) msg = "syntax error";
    return {"P001", span, fmt::format("{}, found {}", msg, found), {}};
}

} // namespace

} // namespace detail

namespace grammar {

using detail::ParseState;
using detail::SyntaxError;

/// Builds the AST as rules succeed and cuts the value stack back as rules fail (see
/// parse_state.hpp); raises SyntaxError with the rule's message.
template <typename Rule> struct control : pg::normal<Rule> {
    template <pg::apply_mode A, pg::rewind_mode M, template <typename...> class Action,
              template <typename...> class Control, typename ParseInput>
    [[nodiscard]] static bool match(ParseInput &in, ParseState &st) {
        const std::size_t mark = st.values.size();
        if constexpr (detail::builder<Rule>::node) {
            const std::uint32_t begin = offset_of(in.current(), st);
            if (!pg::normal<Rule>::template match<A, M, Action, Control>(in, st)) {
                st.truncate(mark);
                return false;
            }
            const std::uint32_t end = std::max(begin, st.token_end(offset_of(in.current(), st)));
            detail::builder<Rule>::build(st, mark, st.span(begin, end));
            return true;
        } else {
            if (pg::normal<Rule>::template match<A, M, Action, Control>(in, st)) return true;
            st.truncate(mark);
            return false;
        }
    }

    template <typename ParseInput>
    [[noreturn]] static void raise(const ParseInput &in, ParseState &st) {
        throw detail::syntax_error<Rule>(st, offset_of(in.current(), st));
    }
};

template <pg::apply_mode, pg::rewind_mode, template <typename...> class,
          template <typename...> class, typename ParseInput>
bool ws::match(ParseInput &in, ParseState &st) {
    const std::uint32_t at = offset_of(in.current(), st);
    const std::uint32_t to = detail::skip_whitespace(st, at);
    st.ws_begin = at;
    st.ws_end = to;
    in.bump(to - at);
    return true;
}

template <pg::apply_mode, pg::rewind_mode, template <typename...> class,
          template <typename...> class, typename ParseInput>
bool IDENT::match(ParseInput &in, ParseState &st) {
    const std::uint32_t at = offset_of(in.current(), st);
    const std::uint32_t n = detail::scan_ident(st, at);
    if (n == 0) return false;
    st.push(ast::Name{st.text.substr(at, n), st.span(at, at + n)});
    in.bump(n);
    return ws::match<pg::apply_mode::action, pg::rewind_mode::dontcare, pg::nothing, control>(in,
                                                                                              st);
}

template <pg::apply_mode, pg::rewind_mode, template <typename...> class,
          template <typename...> class, typename ParseInput>
bool STRING::match(ParseInput &in, ParseState &st) {
    const std::uint32_t at = offset_of(in.current(), st);
    detail::StrTok tok;
    const std::uint32_t n = detail::scan_string(st, at, tok.text);
    if (n == 0) return false;
    tok.span = st.span(at, at + n);
    st.push(std::move(tok));
    in.bump(n);
    return ws::match<pg::apply_mode::action, pg::rewind_mode::dontcare, pg::nothing, control>(in,
                                                                                              st);
}

template <pg::apply_mode, pg::rewind_mode, template <typename...> class,
          template <typename...> class, typename ParseInput>
bool UNSIGNED_NUMBER::match(ParseInput &in, ParseState &st) {
    const std::uint32_t at = offset_of(in.current(), st);
    ast::Expr e;
    const std::uint32_t n = detail::scan_number(st, at, e);
    if (n == 0) return false;
    e.span = st.span(at, at + n);
    st.push(detail::make_expr(std::move(e)));
    in.bump(n);
    return ws::match<pg::apply_mode::action, pg::rewind_mode::dontcare, pg::nothing, control>(in,
                                                                                              st);
}

template <typename ParseInput>
[[noreturn]] void expression_too_deep(ParseInput &in, ParseState &st) {
    const std::uint32_t end = st.token_end(offset_of(in.current(), st));
    detail::fail("P013", st.span(end > 0 ? end - 1 : 0, end),
                 fmt::format("expression deeper than the limit of {} levels "
                             "(max_expression_depth; a chain `a + b + ...` counts one level per "
                             "operator)",
                             st.limits.max_expression_depth));
}

template <typename... R>
template <pg::apply_mode A, pg::rewind_mode M, template <typename...> class Action,
          template <typename...> class Control, typename ParseInput>
bool nest<R...>::match(ParseInput &in, ParseState &st) {
    if (st.depth >= st.limits.max_nesting) {
        // point at the opening token just read: `(`, `[`, `{`, `if`, `for`, a class name...
        const std::uint32_t end = st.token_end(offset_of(in.current(), st));
        std::uint32_t begin = end > 0 ? end - 1 : 0;
        auto word = [&](char c) {
            return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' ||
                   (c >= '0' && c <= '9');
        };
        while (begin > 0 && word(st.text[begin]) && word(st.text[begin - 1]))
            --begin;
        detail::fail("P013", st.span(begin, end),
                     fmt::format("nesting deeper than the limit of {} levels (max_nesting)",
                                 st.limits.max_nesting));
    }
    if (st.expr_depth >= st.limits.max_expression_depth) expression_too_deep(in, st);
    struct Guard {
        ParseState &st;
        ~Guard() {
            --st.depth;
            --st.expr_depth;
        }
    } guard{st};
    ++st.depth;
    ++st.expr_depth;
    return Control<seq<R...>>::template match<A, M, Action, Control>(in, st);
}

template <typename Operand, typename Op, typename Next>
template <pg::apply_mode A, pg::rewind_mode M, template <typename...> class Action,
          template <typename...> class Control, typename ParseInput>
bool chain<Operand, Op, Next>::match(ParseInput &in, ParseState &st) {
    if (!Control<Operand>::template match<A, M, Action, Control>(in, st)) return false;
    struct Guard {
        ParseState &st;
        std::size_t added = 0;
        ~Guard() { st.expr_depth -= added; }
    } guard{st};
    while (Control<Op>::template match<A, pg::rewind_mode::required, Action, Control>(in, st)) {
        if (st.expr_depth >= st.limits.max_expression_depth) expression_too_deep(in, st);
        ++st.expr_depth;
        ++guard.added;
        if (!Control<Next>::template match<A, M, Action, Control>(in, st)) return false;
    }
    return true;
}

namespace {

bool is_word(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || (c >= '0' && c <= '9');
}

bool word_at(const std::string &t, std::uint32_t at, std::string_view w) {
    return t.compare(at, w.size(), w) == 0 &&
           (at + w.size() >= t.size() || !is_word(t[at + w.size()]));
}

std::uint32_t skip_ws_quietly(ParseState &st, std::uint32_t at) {
    try {
        return detail::skip_whitespace(st, at);
    } catch (const SyntaxError &) {
        return static_cast<std::uint32_t>(st.text.size()); // unterminated comment: rest is gone
    }
}

/// Skips tokens from `at` to the synchronization point of `sync` (see recover<>): past the next
/// `;` outside brackets and nested blocks, or before a keyword that ends the enclosing list.
/// Always moves past at least one token.
std::uint32_t skip_to_sync(ParseState &st, std::uint32_t at, Sync sync) {
    const std::string &t = st.text;
    const auto n = static_cast<std::uint32_t>(t.size());
    std::uint32_t i = skip_ws_quietly(st, at);
    const std::uint32_t start = i;
    int brackets = 0;           // ( and { (a `;` inside them is an error: it ends the item anyway)
    int squares = 0;            // [ (a `;` inside is a matrix row separator)
    std::uint32_t fallback = n; // the first `;` outside ( and {, if the [ never close
    int blocks = 0;             // if/for/when/while blocks opened inside the skipped text
    bool item_start = true;     // at the start of an equation or statement
    while (i < n) {
        const char c = t[i];
        const bool first = i == start;
        bool next_item_start = false;
        if (brackets == 0 && squares == 0 && blocks == 0 && !first) {
            auto stop_word = [&](std::string_view w) { return word_at(t, i, w); };
            bool stop = stop_word("equation") || stop_word("algorithm") || stop_word("public") ||
                        stop_word("protected") || stop_word("external");
            if (stop_word("initial")) {
                std::uint32_t j = skip_ws_quietly(st, i + 7);
                stop = word_at(t, j, "equation") || word_at(t, j, "algorithm");
            }
            if (sync != Sync::TopLevel && stop_word("end")) stop = true;
            if (sync == Sync::Equation &&
                (stop_word("else") || stop_word("elseif") || stop_word("elsewhen")))
                stop = true;
            if (sync == Sync::TopLevel) stop = false;
            if (stop) return i;
        }
        if (c == ';') {
            ++i;
            if (squares == 0 && blocks == 0) return i;
            if (fallback == n) fallback = i;
            next_item_start = true;
        } else if (c == '(' || c == '{') {
            ++brackets;
            ++i;
        } else if (c == ')' || c == '}') {
            brackets = std::max(0, brackets - 1);
            ++i;
        } else if (c == '[') {
            ++squares;
            ++i;
        } else if (c == ']') {
            squares = std::max(0, squares - 1);
            ++i;
        } else if (c == '"') {
            std::uint32_t j = i + 1;
            while (j < n && t[j] != '"')
                j += (t[j] == '\\') ? 2 : 1;
            i = std::min(n, j + 1);
        } else if (c == '\'') {
            std::uint32_t j = i + 1;
            while (j < n && t[j] != '\'' && t[j] != '\n')
                j += (t[j] == '\\') ? 2 : 1;
            i = std::min(n, j + 1);
        } else if (is_word(c)) {
            std::uint32_t j = i;
            while (j < n && is_word(t[j]))
                ++j;
            std::string_view w(t.data() + i, j - i);
            if (sync == Sync::Equation && brackets == 0) {
                if (item_start && (w == "if" || w == "for" || w == "when" || w == "while")) {
                    ++blocks;
                } else if (w == "end" && blocks > 0) {
                    std::uint32_t k = skip_ws_quietly(st, j);
                    if (word_at(t, k, "if") || word_at(t, k, "for") || word_at(t, k, "when") ||
                        word_at(t, k, "while")) {
                        --blocks;
                        j = k;
                        while (j < n && is_word(t[j]))
                            ++j;
                    }
                }
                next_item_start = w == "then" || w == "else" || w == "loop";
            }
            i = j;
        } else {
            ++i;
        }
        item_start = next_item_start;
        i = skip_ws_quietly(st, i);
    }
    return fallback;
}

/// The end of the word or quoted identifier at `at` (`at` itself when there is none).
std::uint32_t name_end(const std::string &t, std::uint32_t at) {
    const auto n = static_cast<std::uint32_t>(t.size());
    if (at < n && t[at] == '\'') {
        std::uint32_t j = at + 1;
        while (j < n && t[j] != '\'' && t[j] != '\n')
            j += (t[j] == '\\') ? 2 : 1;
        return std::min(n, j + 1);
    }
    std::uint32_t j = at;
    while (j < n && is_word(t[j]))
        ++j;
    return j;
}

bool is_restriction(std::string_view w) {
    return w == "class" || w == "model" || w == "record" || w == "block" || w == "connector" ||
           w == "type" || w == "package" || w == "function" || w == "operator";
}

/// Whether the item at `at` is a class definition: element prefixes, then a restriction.
bool starts_class_definition(ParseState &st, std::uint32_t at) {
    const std::string &t = st.text;
    std::uint32_t i = skip_ws_quietly(st, at);
    for (;;) {
        const std::uint32_t j = name_end(t, i);
        if (j == i || t[i] == '\'') return false;
        std::string_view w(t.data() + i, j - i);
        if (is_restriction(w)) return true;
        if (w != "redeclare" && w != "final" && w != "inner" && w != "outer" &&
            w != "replaceable" && w != "encapsulated" && w != "partial" && w != "expandable" &&
            w != "pure" && w != "impure")
            return false;
        i = skip_ws_quietly(st, j);
    }
}

/// Skips a class definition that failed on the nesting limit, together with all the classes
/// nested in it: counts the long class definitions opened (a restriction keyword and a name not
/// followed by `=`) against the `end Name` that close them, and stops after the `;` of the
/// closing that balances the first opening, or before an `end` of an enclosing class. Without
/// this, the `end`s of the over-deep classes would be matched against the enclosing classes
/// one by one, each a false "does not match" error.
std::uint32_t skip_over_deep_class(ParseState &st, std::uint32_t at) {
    const std::string &t = st.text;
    const auto n = static_cast<std::uint32_t>(t.size());
    std::uint32_t i = skip_ws_quietly(st, at);
    std::size_t open = 0;
    int brackets = 0; // a `function` inside brackets is a partial application, not a class
    while (i < n) {
        const char c = t[i];
        std::uint32_t next = i + 1;
        if (c == '(' || c == '{' || c == '[') {
            ++brackets;
        } else if (c == ')' || c == '}' || c == ']') {
            brackets = std::max(0, brackets - 1);
        } else if (c == '"') {
            std::uint32_t j = i + 1;
            while (j < n && t[j] != '"')
                j += (t[j] == '\\') ? 2 : 1;
            next = std::min(n, j + 1);
        } else if (c == '\'' || is_word(c)) {
            next = name_end(t, i);
            std::string_view w(t.data() + i, next - i);
            if (c != '\'' && brackets == 0 && is_restriction(w)) {
                std::uint32_t k = skip_ws_quietly(st, next);
                const std::uint32_t k_end = name_end(t, k);
                std::string_view after(t.data() + k, k_end - k);
                // `operator record`, `operator function`: the second keyword counts
                const bool prefix = w == "operator" && (after == "record" || after == "function");
                if (!prefix && k_end > k) {
                    const std::uint32_t eq = skip_ws_quietly(st, k_end);
                    // a short class definition (`type T = Real;`) has no `end`
                    if (after == "extends" || eq >= n || t[eq] != '=') ++open;
                    next = k_end;
                }
            } else if (c != '\'' && w == "end") {
                const std::uint32_t k = skip_ws_quietly(st, next);
                const std::uint32_t k_end = name_end(t, k);
                std::string_view after(t.data() + k, k_end - k);
                const bool block = after == "if" || after == "for" || after == "when" ||
                                   after == "while";
                if (k_end > k && !(k < n && t[k] >= '0' && t[k] <= '9')) {
                    if (!block) {
                        if (open == 0) return i; // the `end` of an enclosing class
                        --open;
                        if (open == 0) {
                            const std::uint32_t semi = skip_ws_quietly(st, k_end);
                            return semi < n && t[semi] == ';' ? semi + 1 : k_end;
                        }
                    }
                    next = k_end;
                }
            }
        }
        i = skip_ws_quietly(st, next);
    }
    return n;
}

} // namespace

template <Sync S, typename R>
template <pg::apply_mode A, pg::rewind_mode M, template <typename...> class Action,
          template <typename...> class Control, typename ParseInput>
bool recover<S, R>::match(ParseInput &in, ParseState &st) {
    const std::size_t values = st.values.size();
    const std::size_t open = st.open_classes.size();
    const std::size_t depth = st.depth;
    const std::size_t expr_depth = st.expr_depth;
    const char *start = in.current();
    try {
        return Control<R>::template match<A, M, Action, Control>(in, st);
    } catch (const SyntaxError &e) {
        st.report(e);
        st.truncate(values);
        st.open_classes.resize(open);
        st.depth = depth;
        st.expr_depth = expr_depth;
        std::uint32_t to = 0;
        if (e.code == "P004" || e.code == "P005" || e.code == "P019") {
            to = static_cast<std::uint32_t>(st.text.size()); // the rest is inside the token
        } else if (e.code == "P013" && S != Sync::Equation &&
                   starts_class_definition(st, offset_of(start, st))) {
            to = skip_over_deep_class(st, offset_of(start, st));
        } else {
            to = skip_to_sync(st, offset_of(start, st), S);
        }
        const std::uint32_t next = skip_ws_quietly(st, to);
        in.iterator() = st.text.data() + next;
        st.ws_begin = to;
        st.ws_end = next;
        return true;
    }
}

template <typename Semi>
template <pg::apply_mode, pg::rewind_mode, template <typename...> class,
          template <typename...> class, typename ParseInput>
bool missing_semi<Semi>::match(ParseInput& in, ParseState& st) {
    const std::uint32_t at = offset_of(in.current(), st);
    const std::uint32_t prev = st.token_end(at);
    if (at >= st.text.size() || st.text.find('\n', prev) >= at) return false;  // same line
    // the error is where the `;` was found missing (the message names that token); the note
    // shows where it belongs
    SyntaxError e = detail::syntax_error<Semi>(st, at);
    e.notes.push_back(
        DiagnosticNote{st.span(prev, prev + 1), "the previous line ends without `;`"});
    st.report(e);
    return true;
}

template <pg::apply_mode, pg::rewind_mode, template <typename...> class,
          template <typename...> class, typename ParseInput>
bool open_class::match(ParseInput &, ParseState &st) {
    for (auto it = st.values.rbegin(); it != st.values.rend(); ++it) {
        if (const ast::Name *n = std::get_if<ast::Name>(&*it)) {
            st.open_classes.push_back(detail::OpenClass{n->text, n->span});
            return true;
        }
    }
    st.open_classes.push_back(detail::OpenClass{"?", {}});
    return true;
}

template <pg::apply_mode, pg::rewind_mode, template <typename...> class,
          template <typename...> class, typename ParseInput>
bool class_end::match(ParseInput &in, ParseState &st) {
    if (st.open_classes.empty()) return true;
    const detail::OpenClass open = st.open_classes.back();
    st.open_classes.pop_back();
    const std::string &t = st.text;
    const std::uint32_t at = offset_of(in.current(), st);
    auto missing = [&] {
        // after a nesting error the rest of the file was skipped: the missing ends are its echo
        if (st.nesting_exceeded && at >= t.size()) return;
        SyntaxError e{"P002",
                      st.span(at, at + (at < t.size() ? 1 : 0)),
                      fmt::format("missing `end {};` for class `{}`, found {}", open.name,
                                  open.name, detail::describe_token(st, at)),
                      {DiagnosticNote{open.span, fmt::format("class `{}` opened", open.name)}}};
        st.report(e);
    };
    if (!word_at(t, at, "end")) {
        missing();
        st.implicit_end_at = at;
        return true;
    }
    const std::uint32_t name_at = skip_ws_quietly(st, at + 3);
    std::uint32_t len = 0;
    try {
        len = detail::scan_ident(st, name_at);
    } catch (const SyntaxError &) {
        len = 0;
    }
    if (len == 0) {
        st.report(SyntaxError{"P001",
                              st.span(at, at + 3),
                              fmt::format("expected `end {};`, found `end` followed by {}",
                                          open.name, detail::describe_token(st, name_at)),
                              {}});
        in.bump(name_at - at);
        return ws::match<pg::apply_mode::action, pg::rewind_mode::dontcare, pg::nothing, control>(
            in, st);
    }
    const std::string end_name = t.substr(name_at, len);
    if (end_name != open.name) {
        // `end P;` where P is an enclosing class: this class lacks its end; leave `end P;` to P
        for (const detail::OpenClass &outer : st.open_classes) {
            if (outer.name == end_name) {
                missing();
                st.implicit_end_at = at;
                return true;
            }
        }
        st.report(SyntaxError{
            "P003",
            st.span(name_at, name_at + len),
            fmt::format("`end {}` does not match the name of class `{}`", end_name, open.name),
            {DiagnosticNote{open.span, fmt::format("class `{}` opened", open.name)}}});
    }
    st.push(ast::Name{end_name, st.span(name_at, name_at + len)});
    in.bump(name_at + len - at);
    return ws::match<pg::apply_mode::action, pg::rewind_mode::dontcare, pg::nothing, control>(in,
                                                                                              st);
}

} // namespace grammar

namespace {

using Input = tao::pegtl::memory_input<tao::pegtl::tracking_mode::lazy, tao::pegtl::eol::lf_crlf>;

template <typename Grammar> bool run(detail::ParseState &st, std::uint32_t start) {
    const std::string &text = st.text;
    Input in(text.data() + start, text.data() + text.size(), "");
    try {
        return tao::pegtl::parse<Grammar, tao::pegtl::nothing, grammar::control>(in, st);
    } catch (const detail::SyntaxError &e) {
        st.report(e);
        return false;
    }
}

} // namespace

ast::StoredDefinition parse_file(const SourceManager &sources, std::uint32_t file,
                                 Diagnostics &diags, const ParseLimits &limits) {
    ast::StoredDefinition out;
    out.file = file;
    const SourceFile &src = sources.file(file);
    std::uint32_t start = 0;
    if (!check_input(src.text(), file, diags, limits, start)) return out;
    detail::ParseState st(sources, file, diags, limits);
    run<grammar::stored_definition>(st, start);
    for (detail::Value &v : st.values) {
        if (auto *w = std::get_if<detail::Within>(&v)) {
            out.has_within = true;
            out.within = std::move(w->names);
        } else if (auto *f = std::get_if<detail::Flag>(&v); f && f->kw == detail::Kw::Final) {
            out.class_final.push_back(true); // the class follows
        } else if (auto *c = std::get_if<detail::ClassDefV>(&v)) {
            if (out.class_final.size() < out.classes.size() + 1) out.class_final.push_back(false);
            out.classes.push_back(std::move(c->def));
        }
    }
    out.class_final.resize(out.classes.size());
    return out;
}

ast::ExprPtr parse_expression(const SourceManager &sources, std::uint32_t file, Diagnostics &diags,
                              const ParseLimits &limits) {
    const SourceFile &src = sources.file(file);
    std::uint32_t start = 0;
    if (!check_input(src.text(), file, diags, limits, start)) return nullptr;
    detail::ParseState st(sources, file, diags, limits);
    const std::size_t errors = diags.error_count();
    if (!run<grammar::expression_input>(st, start) || diags.error_count() != errors) return nullptr;
    for (detail::Value &v : st.values)
        if (auto *e = std::get_if<ast::ExprPtr>(&v)) return std::move(*e);
    return nullptr;
}

} // namespace lbrm::syntax
