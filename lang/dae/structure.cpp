// Structural singularity: is there a matching of every equation to a distinct unknown, with a
// derivative counted as its variable (x and der(x) are one column)? Pantelides (1988) shows that
// index reduction terminates exactly when this matching is perfect, so this test comes first, and
// when it fails the Dulmage-Mendelsohn decomposition (Dulmage and Mendelsohn 1958; Pothen and Fan
// 1990) says where: the over-determined part (equations reaching fewer variables than their
// number) and the under-determined part (variables reaching fewer equations). Each connected piece
// of a part is one diagnostic (G001, G002) naming its equations (with spans and instance paths) and variables,
// so a user sees which component wrote the extra equation, not only a count.
#include "lang/dae/reduce_internal.hpp"
#include "lang/graph/dulmage_mendelsohn.hpp"
#include "lang/graph/matching.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

namespace lbrm::dae::detail {

namespace {

constexpr std::size_t kMaxNotes = 20;

// Union-find over rows and columns of one part, to split it into its connected pieces.
struct Pieces {
    std::vector<std::int32_t> parent;
    explicit Pieces(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    std::int32_t find(std::int32_t a) {
        while (parent[static_cast<std::size_t>(a)] != a) {
            auto& p = parent[static_cast<std::size_t>(a)];
            p = parent[static_cast<std::size_t>(p)];
            a = p;
        }
        return a;
    }
    void join(std::int32_t a, std::int32_t b) {
        a = find(a);
        b = find(b);
        if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
};

struct Piece {
    std::vector<std::int32_t> rows, columns;
};

// Splits the part (rows x columns of g) into connected pieces, in order of their first row.
std::vector<Piece> split(const graph::Bipartite& g, const std::vector<std::int32_t>& rows,
                         const std::vector<std::int32_t>& columns) {
    const auto nr = static_cast<std::int32_t>(g.rows);
    std::vector<char> in_part(static_cast<std::size_t>(g.columns), 0);
    for (std::int32_t c : columns) in_part[static_cast<std::size_t>(c)] = 1;
    // Node ids: rows 0..nr-1, columns nr..nr+nc-1.
    Pieces uf(static_cast<std::size_t>(g.rows) + static_cast<std::size_t>(g.columns));
    for (std::int32_t r : rows)
        for (std::int32_t c : g.row(r))
            if (in_part[static_cast<std::size_t>(c)]) uf.join(r, nr + c);
    std::vector<Piece> pieces;
    std::vector<std::int32_t> piece_of(uf.parent.size(), -1);
    auto piece = [&](std::int32_t node) -> Piece& {
        auto& p = piece_of[static_cast<std::size_t>(uf.find(node))];
        if (p < 0) {
            p = static_cast<std::int32_t>(pieces.size());
            pieces.emplace_back();
        }
        return pieces[static_cast<std::size_t>(p)];
    };
    for (std::int32_t r : rows) piece(r).rows.push_back(r);
    for (std::int32_t c : columns) piece(nr + c).columns.push_back(c);
    return pieces;
}

void equation_notes(syntax::Diagnostics& diags, const EquationSystem& sys,
                    const std::vector<ScalarEquation>& equations,
                    const std::vector<std::int32_t>& rows, const char* what) {
    for (std::size_t i = 0; i < rows.size() && i < kMaxNotes; ++i) {
        const ScalarEquation& eq = equations[static_cast<std::size_t>(rows[i])];
        diags.note(eq.span, fmt::format("{} {}", what, describe_equation(sys, eq)));
    }
    if (rows.size() > kMaxNotes)
        diags.note({}, fmt::format("and {} more equations", rows.size() - kMaxNotes));
}

}  // namespace

bool check_structure(const EquationSystem& sys, const std::vector<ScalarEquation>& equations,
                     const Classified& cls, syntax::Diagnostics& diags, PassReport& report,
                     std::vector<std::int32_t>& matched) {
    // Columns: every unknown that is not a derivative (its derivatives share its column).
    std::vector<std::int32_t> column_of(sys.symbols.size(), -1);
    std::vector<std::int32_t> column_symbol;
    for (std::size_t s = 0; s < sys.symbols.size(); ++s) {
        if (!cls.unknown(static_cast<std::int32_t>(s))) continue;
        if (sys.symbols[s].kind == SymbolKind::Derivative) continue;
        column_of[s] = static_cast<std::int32_t>(column_symbol.size());
        column_symbol.push_back(static_cast<std::int32_t>(s));
    }
    graph::Bipartite g;
    g.columns = static_cast<std::int32_t>(column_symbol.size());
    g.rows = static_cast<std::int32_t>(equations.size());
    g.start.reserve(equations.size() + 1);
    std::vector<std::int32_t> seen(column_symbol.size(), -1);
    for (std::size_t r = 0; r < equations.size(); ++r) {
        for (std::int32_t s : cls.incidence[r]) {
            std::int32_t c = column_of[static_cast<std::size_t>(base_symbol(sys, s))];
            if (c < 0 || seen[static_cast<std::size_t>(c)] == static_cast<std::int32_t>(r))
                continue;
            seen[static_cast<std::size_t>(c)] = static_cast<std::int32_t>(r);
            g.cols.push_back(c);
        }
        g.start.push_back(static_cast<std::int32_t>(g.cols.size()));
    }
    graph::Matching m = graph::maximum_matching(g);
    report.name = "matching";
    report.unknowns = g.columns;
    report.equations = g.rows;
    if (m.perfect()) {
        report.detail = "structurally regular";
        matched.resize(equations.size());
        for (std::size_t r = 0; r < equations.size(); ++r)
            matched[r] = column_symbol[static_cast<std::size_t>(m.var_of[r])];
        return true;
    }
    graph::DulmageMendelsohn dm = graph::dulmage_mendelsohn(g, m);
    report.detail = fmt::format("structurally singular: {} equations over-determined, {} "
                                "variables under-determined",
                                dm.free_rows.size(), dm.free_columns.size());

    // Equations left without unknowns (after folding parameters and eliminating aliases) are
    // over-determined on their own: name each one.
    std::vector<std::int32_t> over_rows;
    for (std::int32_t r : dm.over_rows) {
        if (g.row(r).empty()) {
            // Named as written; what folding and alias elimination left of it is a note (the
            // residual alone, `0 = 0`, would not tell the user which equation it was).
            const ScalarEquation& eq = equations[static_cast<std::size_t>(r)];
            const std::string written = source_text(sys, eq);
            const std::string where = eq.origin.empty() ? "" : fmt::format(" in `{}`", eq.origin);
            diags.error("G001", eq.span,
                        fmt::format("structurally singular (over-determined): equation {} has "
                                    "no unknowns left",
                                    written.empty() ? describe_equation(sys, eq)
                                                    : fmt::format("`{}`{}", written, where)));
            diags.note({}, fmt::format("after folding parameters and eliminating aliases it "
                                            "is `{}`",
                                            residual_text(sys, eq.residual)));
            continue;
        }
        over_rows.push_back(r);
    }
    std::vector<char> free_row(equations.size(), 0), free_column(column_symbol.size(), 0);
    for (std::int32_t r : dm.free_rows) free_row[static_cast<std::size_t>(r)] = 1;
    for (std::int32_t c : dm.free_columns) free_column[static_cast<std::size_t>(c)] = 1;
    auto symbols_of = [&](const std::vector<std::int32_t>& columns) {
        std::vector<std::int32_t> out;
        for (std::int32_t c : columns) out.push_back(column_symbol[static_cast<std::size_t>(c)]);
        return out;
    };

    for (const Piece& p : split(g, over_rows, dm.over_columns)) {
        // The primary span is an equation the matching could not place: one of the surplus.
        std::int32_t first = p.rows.front();
        for (std::int32_t r : p.rows)
            if (free_row[static_cast<std::size_t>(r)]) {
                first = r;
                break;
            }
        const std::size_t excess = p.rows.size() - p.columns.size();
        diags.error("G001", equations[static_cast<std::size_t>(first)].span,
                    fmt::format("structurally singular (over-determined): {} equations for "
                                "the {} variable{} {} ({} equation{} too many)",
                                p.rows.size(), p.columns.size(), p.columns.size() == 1 ? "" : "s",
                                name_list(sys, symbols_of(p.columns)), excess,
                                excess == 1 ? "" : "s"));
        equation_notes(diags, sys, equations, p.rows, "over-determined equation");
    }
    std::vector<char> occurs(column_symbol.size(), 0);
    for (std::int32_t c : g.cols) occurs[static_cast<std::size_t>(c)] = 1;
    for (const Piece& p : split(g, dm.under_rows, dm.under_columns)) {
        std::vector<std::int32_t> missing, unused;
        for (std::int32_t c : p.columns) {
            if (free_column[static_cast<std::size_t>(c)])
                missing.push_back(column_symbol[static_cast<std::size_t>(c)]);
        }
        for (std::int32_t c : p.columns)
            if (!occurs[static_cast<std::size_t>(c)])
                unused.push_back(column_symbol[static_cast<std::size_t>(c)]);
        const std::size_t deficit = p.columns.size() - p.rows.size();
        const Symbol& lead = sys.symbols[static_cast<std::size_t>(
            missing.empty() ? column_symbol[static_cast<std::size_t>(p.columns.front())]
                            : missing.front())];
        diags.error("G002", lead.span,
                    fmt::format("structurally singular (under-determined): {} variable{} {} "
                                "{} only {} equation{} ({} missing)",
                                p.columns.size(), p.columns.size() == 1 ? "" : "s",
                                name_list(sys, symbols_of(p.columns)),
                                p.columns.size() == 1 ? "has" : "have",
                                p.rows.size(), p.rows.size() == 1 ? "" : "s", deficit));
        for (std::size_t i = 0; i < unused.size() && i < kMaxNotes; ++i) {
            const Symbol& s = sys.symbols[static_cast<std::size_t>(unused[i])];
            diags.note(s.span, fmt::format("`{}` occurs in no equation; declared", s.name));
        }
        equation_notes(diags, sys, equations, p.rows, "equation");
        if (deficit > 0 && !missing.empty())
            diags.note({}, fmt::format("one more equation is needed for each of {} (or for "
                                       "variables they can be exchanged with)",
                                       name_list(sys, missing)));
    }
    return false;
}

}  // namespace lbrm::dae::detail
