// What the REPL's command files share: the workspace (sources, diagnostics, library), the last
// run, and word splitting.
#pragma once

#include "lang/library/library.hpp"
#include "lang/syntax/diagnostics.hpp"
#include "runtime/cli/repl/repl_session.hpp"
#include "runtime/cli/repl/result_table.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lbrm::cli {

/// Rebuilt by `reload`, so files edited since are read again.
struct ReplSession::Workspace {
    syntax::SourceManager sources;
    syntax::Diagnostics diags{sources};
    library::Library lib{sources, diags};
};

struct ReplSession::LastRun {
    std::string model;  ///< the class simulated
    ResultTable table;
};

/// Classes the REPL makes for its scope start so; `classes` and completion hide them.
inline constexpr std::string_view scope_prefix = "__repl_scope_";

std::string trim(std::string_view text);
/// Words separated by blanks; "double quotes" group (for paths with spaces). nullopt if a quote
/// is not closed.
std::optional<std::vector<std::string>> split_words(std::string_view text);

}  // namespace lbrm::cli
