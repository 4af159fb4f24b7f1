#include "runtime/cli/run_translation.hpp"

#include "runtime/cli/exit_codes.hpp"

namespace lbrm::cli {

std::optional<RunTranslation> translate_for_run(ModelSession& session, const ParsedOptions& options,
                                                int& exit_code) {
    syntax::Diagnostics& diags = session.diagnostics();
    std::optional<flat::FlatModel> model = session.flatten();
    if (!model) {
        exit_code = session.finish(false);
        return std::nullopt;
    }
    std::string problem;
    std::optional<RunSettings> settings =
        read_run_settings(options, model->experiment, session.class_name(), problem);
    if (!settings) {
        diags.error("L041", {}, problem);
        exit_code = session.finish_with(exit_usage);
        return std::nullopt;
    }
    if (problem = apply_value_overrides(*model, settings->values); !problem.empty()) {
        diags.error("L042", {}, problem);
        exit_code = session.finish_with(exit_usage);
        return std::nullopt;
    }
    std::optional<dae::Dae> reduced = session.reduce(std::move(*model));
    if (!reduced) {
        exit_code = session.finish(false);
        return std::nullopt;
    }
    std::optional<eval::CompiledModel> compiled = eval::compile(*reduced, diags);
    session.mark("compile");
    if (!compiled || diags.has_errors()) {
        exit_code = session.finish(false);
        return std::nullopt;
    }
    return RunTranslation{std::move(*settings), std::move(*reduced), std::move(*compiled)};
}

}  // namespace lbrm::cli
