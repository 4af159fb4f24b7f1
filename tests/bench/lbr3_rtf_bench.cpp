// The residual evaluation of the 7-DOF LBR 3 example against the hand-coded rigid-body dynamics
// of the same arm (lbr3_rtf.py runs this; tests/bench/README.md).
//
// Reduces and compiles MODEL (with the embedded stdlib), then times its residual F(t, y, y') per
// back end (vm, and jit when built in) over 64 points near the start point, and the peer's RNEA
// (robot_dynamics_peer.hpp) on CHAIN (the same arm's kinematics and masses, written by
// lbr3_rtf.py from the model's parameters) over 64 random states. With --gravity Q1..Qn it
// prints the peer's joint torques at rest at q = Q (tau = RNEA(q, 0, 0)), for the correctness
// check of lbr3_rtf.py.
//
// Usage: lbr3_rtf_bench MODEL.lbr CHAIN [--evals N] [--gravity Q1 .. Qn] (--gravity last)
// Output lines `key value`; exit 1 if the model does not compile.
#include "robot_dynamics_peer.hpp"

#include "lang/dae/reduce.hpp"
#include "lang/flatten/flatten.hpp"
#include "runtime/cli/model_input.hpp"
#include "runtime/eval/backend.hpp"
#include "runtime/eval/compiled_model.hpp"
#include "runtime/eval/function_calls.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <random>
#include <string>
#include <vector>

using namespace lbrm;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::cerr << "usage: lbr3_rtf_bench MODEL.lbr CHAIN [--evals N] [--gravity Q1 .. Qn]\n";
        return 2;
    }
    const std::string path = argv[1], chain_path = argv[2];
    long evals = 200'000;
    std::vector<double> gravity_q;
    for (int i = 3; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--evals") && i + 1 < argc) evals = std::atol(argv[++i]);
        else if (!std::strcmp(argv[i], "--gravity"))
            while (i + 1 < argc) gravity_q.push_back(std::atof(argv[++i]));  // the rest
    }

    // the peer
    const robot::Chain chain = robot::read_chain(chain_path);
    const peer::Model model = peer::make_model(chain);
    peer::Data data(model);
    const int dof = model.dof();
    if (!gravity_q.empty()) {
        if (static_cast<int>(gravity_q.size()) != dof) {
            std::cerr << "--gravity needs " << dof << " angles\n";
            return 2;
        }
        std::vector<double> zero(static_cast<std::size_t>(dof), 0.0), tau(zero);
        peer::rnea(model, data, gravity_q.data(), zero.data(), zero.data(), tau.data());
        for (int j = 0; j < dof; ++j) fmt::print("gravity_tau[{}] {:.17g}\n", j + 1, tau[static_cast<std::size_t>(j)]);
    }
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    std::vector<std::vector<double>> q(64), qd(64), qdd(64);
    for (int k = 0; k < 64; ++k)
        for (int j = 0; j < dof; ++j) {
            q[static_cast<std::size_t>(k)].push_back(3 * uni(rng));
            qd[static_cast<std::size_t>(k)].push_back(1.5 * uni(rng));
            qdd[static_cast<std::size_t>(k)].push_back(3 * uni(rng));
        }
    std::vector<double> tau(static_cast<std::size_t>(dof));
    double sink = 0, best = 1e300;
    for (int rep = 0; rep < 5; ++rep) {
        const auto s = Clock::now();
        for (long e = 0; e < evals; ++e) {
            const auto k = static_cast<std::size_t>(e % 64);
            peer::rnea(model, data, q[k].data(), qd[k].data(), qdd[k].data(), tau.data());
            sink += tau[0];
        }
        best = std::min(best, seconds_since(s) / static_cast<double>(evals));
    }
    fmt::print("rnea_ns {:.1f}\n", best * 1e9);

    // the model
    const auto t0 = Clock::now();
    syntax::SourceManager sources;
    syntax::Diagnostics diags(sources);
    library::Library lib(sources, diags);
    cli::ModelInput input;
    input.file = path;
    cli::setup_library_path(lib, diags, input);
    const std::optional<std::string> cls = cli::load_model(lib, diags, input);
    std::optional<flat::FlatModel> flat;
    if (cls) flat = flatten::flatten_class(lib, *cls, diags);
    std::optional<dae::Dae> dae;
    if (flat) dae = dae::reduce(std::move(*flat), diags);
    std::optional<eval::CompiledModel> cm;
    if (dae) cm = eval::compile(*dae, diags);
    const double translate_s = seconds_since(t0);
    if (!cm) {
        diags.render(std::cerr);
        return 1;
    }
    const eval::Program& residual = cm->residual;
    const std::size_t n = cm->y_symbols.size();
    fmt::print("instructions {}\nsolver_unknowns {}\ntranslate_seconds {:.6f}\n",
               residual.code.size(), n, translate_s);
    std::vector<std::vector<double>> y(64, std::vector<double>(n)), yp = y;
    for (std::size_t k = 0; k < 64; ++k)
        for (std::size_t j = 0; j < n; ++j) {
            y[k][j] = 0.5 * uni(rng);
            yp[k][j] = 0.5 * uni(rng);
        }
    eval::FunctionTable functions(dae->system.model);
    std::vector<double> f(n);
    for (const char* name : {"vm", "jit"}) {
        std::string error;
        std::unique_ptr<eval::Backend> backend = eval::make_backend(name, error);
        if (!backend) {
            fmt::print("{}_unavailable {}\n", name, error);
            continue;
        }
        std::unique_ptr<eval::Executable> exe = backend->load(residual, functions, cm->layout.error);
        if (!exe) {
            fmt::print("{}_unavailable load failed\n", name);
            continue;
        }
        std::vector<double> frame = cm->layout.initial_frame;
        double best_r = 1e300;
        const long r_evals = std::max(1L, evals / 4);
        for (int rep = 0; rep < 3; ++rep) {
            const auto s = Clock::now();
            for (long e = 0; e < r_evals; ++e) {
                const auto k = static_cast<std::size_t>(e % 64);
                frame[static_cast<std::size_t>(cm->layout.time)] = 0.5;
                exe->run(frame.data(), y[k].data(), yp[k].data(), f.data());
                sink += f[0];
            }
            best_r = std::min(best_r, seconds_since(s) / static_cast<double>(r_evals));
        }
        fmt::print("{}_residual_ns {:.1f}\n{}_ratio {:.2f}\n", name, best_r * 1e9, name,
                   best_r / best);
    }
    if (sink == 12345.678) std::puts("");
    return 0;
}
