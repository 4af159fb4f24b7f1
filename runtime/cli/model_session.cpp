#include "runtime/cli/model_session.hpp"

#include "runtime/cli/exit_codes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <ostream>

namespace lbrm::cli {

ModelSession::ModelSession(const ParsedOptions& options, CommandContext& ctx)
    : ctx_(ctx), diags_(sources_), lib_(sources_, diags_) {
    input_.file = options.positional.at(0);
    input_.class_name = options.value("class");
    input_.lib_dirs = options.values("lib");
    input_.lbrm_path = ctx.lbrm_path;
    timings_ = options.has("timings");
    start_ = last_ = Clock::now();
}

void ModelSession::mark(std::string name) {
    Clock::time_point now = Clock::now();
    phase_seconds_.emplace_back(std::move(name),
                                std::chrono::duration<double>(now - last_).count());
    last_ = now;
}

std::optional<std::string> ModelSession::load() {
    std::optional<std::string> cls = load_model(lib_, diags_, input_);
    mark("read+parse");
    if (!cls || diags_.has_errors()) return std::nullopt;
    class_name_ = *cls;
    return cls;
}

std::optional<flat::FlatModel> ModelSession::flatten() {
    if (!load()) return std::nullopt;
    std::optional<flat::FlatModel> model = flatten::flatten_class(lib_, class_name_, diags_);
    mark("flatten");
    if (diags_.has_errors()) return std::nullopt;
    return model;
}

std::optional<dae::Dae> reduce_model(flat::FlatModel model, syntax::Diagnostics& diags) {
    if (!model.unrooted.empty()) {  // balanced as a component (4.7), not a simulation model
        diags.error("F025", syntax::Span{},
                    fmt::format("`{}` is a component model: the overdetermined connector `{}` "
                                "reaches no Connections.root (its root is outside the class); "
                                "connect it to a World or a fixed frame to reduce or simulate it",
                                model.name, model.unrooted.front()));
        return std::nullopt;
    }
    return dae::reduce(std::move(model), diags);
}

std::optional<dae::Dae> ModelSession::reduce(flat::FlatModel model) {
    std::optional<dae::Dae> result = reduce_model(std::move(model), diags_);
    Clock::time_point now = Clock::now();
    if (result) {  // the passes' own times, then the rest (printing excluded) as "reduce"
        double passes = 0;
        for (const dae::PassReport& p : result->passes) {
            std::string name = "reduce." + p.name;  // one word, so scripts can split the line
            std::replace(name.begin(), name.end(), ' ', '_');
            phase_seconds_.emplace_back(std::move(name), p.seconds);
            passes += p.seconds;
        }
        double all = std::chrono::duration<double>(now - last_).count();
        phase_seconds_.emplace_back("reduce.other", std::max(0.0, all - passes));
    } else {
        phase_seconds_.emplace_back("reduce", std::chrono::duration<double>(now - last_).count());
    }
    last_ = now;
    if (diags_.has_errors()) return std::nullopt;
    return result;
}

int ModelSession::finish(bool ok) {
    finish_with(exit_ok);
    return ok && !diags_.has_errors() ? exit_ok : exit_model;
}

double ModelSession::elapsed() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
}

int ModelSession::finish_with(int exit_code) {
    diags_.render(ctx_.err);
    if (timings_) {
        double total = std::chrono::duration<double>(Clock::now() - start_).count();
        for (const auto& [name, seconds] : phase_seconds_)
            ctx_.err << fmt::format("time {:<24} {:10.6f} s\n", name, seconds);
        ctx_.err << fmt::format("time {:<24} {:10.6f} s\n", "total", total);
    }
    return exit_code;
}

}  // namespace lbrm::cli
