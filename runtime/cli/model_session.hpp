// One run of a model command: the sources, diagnostics and library it owns, the phase timings,
// and the steps every model command starts with (read and parse the file, choose the class,
// flatten, reduce). check_command.cpp and flatten_command.cpp differ only in what they print.
#pragma once

#include "lang/dae/reduce.hpp"
#include "lang/flatten/flatten.hpp"
#include "lang/library/library.hpp"
#include "lang/syntax/diagnostics.hpp"
#include "runtime/cli/commands.hpp"
#include "runtime/cli/model_input.hpp"

#include <chrono>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lbrm::cli {

/// Symbolic reduction of a flat model meant for simulation: a component model (whose
/// overdetermined connectors reach no root) is an error F025. nullopt after an error.
std::optional<dae::Dae> reduce_model(flat::FlatModel model, syntax::Diagnostics& diags);

class ModelSession {
public:
    ModelSession(const ParsedOptions& options, CommandContext& ctx);

    /// Reads the file and chooses the class (its qualified name); nullopt after an error.
    std::optional<std::string> load();
    /// Reads the file and flattens the chosen class; nullopt after an error (already rendered
    /// by finish()).
    std::optional<flat::FlatModel> flatten();
    /// Symbolic reduction of a flattened model; each pass's time goes into the timings as
    /// `reduce.<pass>`. nullopt after an error.
    std::optional<dae::Dae> reduce(flat::FlatModel model);
    /// Prints the diagnostics and (with --timings) the phase times; returns the exit code for
    /// `ok` (65 if any error was reported).
    int finish(bool ok);
    /// Prints the diagnostics and timings like finish(), and returns `exit_code` as it is (for
    /// commands whose run-time failures have exit codes of their own).
    int finish_with(int exit_code);

    syntax::Diagnostics& diagnostics() { return diags_; }
    library::Library& library() { return lib_; }
    /// Seconds since the session started.
    double elapsed() const;

    /// Records the time since the previous mark as phase `name`.
    void mark(std::string name);

    const std::string& class_name() const { return class_name_; }

private:
    using Clock = std::chrono::steady_clock;
    CommandContext& ctx_;
    ModelInput input_;
    bool timings_ = false;
    syntax::SourceManager sources_;
    syntax::Diagnostics diags_;
    library::Library lib_;
    std::string class_name_;
    Clock::time_point start_, last_;
    std::vector<std::pair<std::string, double>> phase_seconds_;
};

}  // namespace lbrm::cli
