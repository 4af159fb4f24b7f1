// `lbrm run FILE`: translate (parse, flatten, reduce, compile), simulate with IDA, and stream the
// result file; print a summary. Exit codes: 0 finished (or terminate()), 64 bad options, 65 model
// error, 70 simulation failure, 74 result file not writable, 130 interrupted (Ctrl-C). A failed or
// interrupted run still completes the result file with every row computed.
#include "runtime/cli/commands.hpp"
#include "runtime/cli/exit_codes.hpp"
#include "runtime/cli/interrupt.hpp"
#include "runtime/cli/model_session.hpp"
#include "runtime/cli/progress_bar.hpp"
#include "runtime/cli/result_columns.hpp"
#include "runtime/cli/run_settings.hpp"
#include "runtime/cli/run_translation.hpp"
#include "runtime/cli/run_summary.hpp"
#include "runtime/eval/compiled_model.hpp"
#include "runtime/results/result_writer.hpp"
#include "runtime/solve/simulate.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <iostream>
#include <memory>
#include <ostream>

namespace lbrm::cli {

namespace {

constexpr int exit_interrupted = 130;  // 128 + SIGINT, as shells report it

/// Streams the simulation's rows into the result file (opened at the first row, when the
/// parameters computed at initialization are known) and drives the progress bar.
class ResultObserver : public solve::Observer {
public:
    ResultObserver(results::ResultWriter& writer, const ResultColumns& columns,
                   const solve::SimulationOptions& sim, ProgressBar& progress)
        : writer_(writer), columns_(columns), sim_(sim), progress_(progress) {}

    bool row(double t, std::span<const double> frame) override {
        if (!opened_) {
            opened_ = true;
            if (!writer_.begin(columns_.variables(), columns_.parameters(frame),
                               columns_.row_size(), sim_.start_time, sim_.stop_time)) {
                failed_ = true;
                return false;
            }
        }
        columns_.fill_row(frame, row_);
        if (!writer_.write_row(t, row_)) {
            failed_ = true;
            return false;
        }
        last_time_ = t;
        return true;
    }
    bool interrupted() override { return InterruptGuard::requested(); }
    void progress(double t) override { progress_.update(t); }

    bool opened() const { return opened_; }
    bool failed() const { return failed_; }
    double last_time() const { return last_time_; }

private:
    results::ResultWriter& writer_;
    const ResultColumns& columns_;
    const solve::SimulationOptions& sim_;
    ProgressBar& progress_;
    std::vector<double> row_;
    bool opened_ = false, failed_ = false;
    double last_time_ = 0;
};

int run_run(const ParsedOptions& options, CommandContext& ctx) {
    ModelSession session(options, ctx);
    syntax::Diagnostics& diags = session.diagnostics();
    int exit_code = exit_ok;
    std::optional<RunTranslation> translation = translate_for_run(session, options, exit_code);
    if (!translation) return exit_code;
    const RunSettings& settings = translation->settings;
    const dae::Dae& reduced = translation->dae;
    const eval::CompiledModel& compiled = translation->compiled;
    std::string problem;

    std::unique_ptr<results::ResultWriter> writer =
        results::make_writer(settings.output_file, problem);
    if (!writer) {
        diags.error("L040", {}, problem);
        return session.finish_with(exit_io);
    }
    ResultColumns columns(reduced, settings.output_patterns);
    double translation_seconds = session.elapsed();

    bool terminal = ctx.err.rdbuf() == std::cerr.rdbuf() && isatty(STDERR_FILENO);
    const solve::SimulationOptions& sim = settings.simulation;
    ProgressBar progress(ctx.err, terminal, sim.start_time, sim.stop_time);
    ResultObserver observer(*writer, columns, sim, progress);
    solve::SimulationResult result;
    {
        InterruptGuard guard;
        result = solve::simulate(reduced, compiled, sim, observer, diags);
    }
    progress.clear();
    session.mark("simulate");
    double simulation_seconds = session.elapsed() - translation_seconds;

    bool file_ok = !observer.failed() && (!observer.opened() || writer->finish());
    if (!file_ok) diags.error("L040", {}, writer->error());

    ctx.out << run_headline(session.class_name(), sim.start_time, result);
    if (observer.opened() && file_ok)
        ctx.out << fmt::format("  result file:          {} ({} rows of {} variables)\n",
                               settings.output_file, writer->rows(),
                               columns.variables().size() + 1);
    else if (!observer.opened())
        ctx.out << "  result file:          not written (no row was computed)\n";
    print_run_figures(ctx.out, result.stats, translation_seconds, simulation_seconds);

    switch (result.status) {
    case solve::SimulationStatus::Finished:
    case solve::SimulationStatus::Terminated:
        return session.finish_with(file_ok ? exit_ok : exit_io);
    case solve::SimulationStatus::Failed:
        if (observer.opened() && file_ok)
            ctx.err << fmt::format("note: the result file keeps the {} rows computed up to t = {}\n",
                                   writer->rows(), observer.last_time());
        return session.finish_with(file_ok ? exit_internal : exit_io);
    case solve::SimulationStatus::Interrupted:
        diags.warning("N012", {}, fmt::format("simulation interrupted at t = {}", result.end_time));
        if (observer.opened() && file_ok)
            ctx.err << fmt::format("note: the result file keeps the {} rows computed up to t = {}\n",
                                   writer->rows(), observer.last_time());
        session.finish_with(exit_ok);
        return exit_interrupted;
    }
    return session.finish_with(exit_internal);
}

}  // namespace

Command run_command() {
    Command c;
    c.name = "run";
    c.summary = "simulate a model and write its results (.mat or .csv)";
    c.usage = "lbrm run FILE [--class NAME] [--start-time T0] [--stop-time T1]\n"
              "       [--output-interval DT | --intervals N] [--tolerance TOL] [-o FILE.mat|FILE.csv]\n"
              "       [--output-variable REGEX]... [--start-value NAME=VALUE]... [-override=a=1,b=2]";
    c.description =
        "Translates the class (parse, flatten, symbolic reduction, compilation), initializes it\n"
        "consistently and integrates it with IDA (SUNDIALS), handling events as Modelica defines\n"
        "them. Results are streamed to FILE.mat (the Dymola/OpenModelica MATLAB v4 layout, read by\n"
        "OMPlot, DyMat or scipy) or FILE.csv; default `<Class>_res.mat`. The file is complete even\n"
        "when the run fails or is interrupted with Ctrl-C: it keeps every row computed.\n"
        "Defaults come from annotation(experiment(StartTime, StopTime, Interval, Tolerance)),\n"
        "else 0 .. 1 s, 500 intervals, tolerance 1e-6. `-override=a=1,stopTime=2` is accepted as\n"
        "OpenModelica takes it (startTime, stopTime, stepSize, numberOfIntervals, tolerance,\n"
        "variableFilter, or a variable's start value / a parameter's value).\n"
        "Exit code 0 when the run finished (or terminate() ended it), 64 bad options, 65 model\n"
        "error, 70 simulation failure, 74 result file not writable, 130 interrupted.";
    c.options = model_options();
    auto help_at = c.options.end() - 1;
    std::vector<OptionSpec> own = simulation_options();
    c.options.insert(help_at, own.begin(), own.end());
    c.min_positional = 1;
    c.max_positional = 1;
    c.run = run_run;
    return c;
}

}  // namespace lbrm::cli
