// What `lbrm run` and `lbrm linearize` start with: the session's class flattened, the run
// settings read (L041), --start-value / -override applied (L042), reduced and compiled.
#pragma once

#include "lang/dae/dae.hpp"
#include "runtime/cli/model_session.hpp"
#include "runtime/cli/run_settings.hpp"
#include "runtime/eval/compiled_model.hpp"

#include <optional>

namespace lbrm::cli {

struct RunTranslation {
    RunSettings settings;
    dae::Dae dae;
    eval::CompiledModel compiled;
};

/// nullopt after an error, with `exit_code` set to what the command returns (the session's
/// diagnostics already printed).
std::optional<RunTranslation> translate_for_run(ModelSession& session, const ParsedOptions& options,
                                                int& exit_code);

}  // namespace lbrm::cli
