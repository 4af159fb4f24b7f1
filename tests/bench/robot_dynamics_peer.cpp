// robot_dynamics_peer: the hand-coded dynamics of a chain file (robot_dynamics_peer.hpp), checked
// or timed.
//
//   robot_dynamics_peer --check CHAIN...    cross-checks on random states (fixed seed): ABA
//                                           undoes RNEA; with KDL (built with orocos_kdl) RNEA
//                                           equals ChainIdSolver_RNE and ABA ChainFdSolver_RNE;
//                                           each to |a - b| <= 1e-9 max(1, |b|); ends with
//                                           `N passed, N failed`, exit 1 on a failure
//   robot_dynamics_peer --time CHAIN [--calls N] [--repeats R]
//                                           ns per call of RNEA and ABA (and of KDL's two),
//                                           the best of R runs of N calls over 64 states
#include "robot_dynamics_peer.hpp"

#ifdef LBRM_HAVE_KDL
#include "kdl_chain.hpp"

#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/jntarray.hpp>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace {

using lbrm::peer::Model;

struct State {
    std::vector<double> q, qd, qdd;
};

std::vector<State> random_states(int dof, int count, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-1.5, 1.5), acc(-3.0, 3.0);
    std::vector<State> states(count);
    for (State& s : states)
        for (int j = 0; j < dof; ++j) {
            s.q.push_back(angle(rng));
            s.qd.push_back(rate(rng));
            s.qdd.push_back(acc(rng));
        }
    return states;
}

/// The worst of |a - b| / max(1, |b|).
double relative_error(const std::vector<double>& a, const std::vector<double>& b) {
    double worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        worst = std::max(worst, std::abs(a[i] - b[i]) / std::max(1.0, std::abs(b[i])));
    return worst;
}

#ifdef LBRM_HAVE_KDL
struct Kdl {
    explicit Kdl(const lbrm::robot::Chain& chain, const Model& model)
        : chain(lbrm::robot::kdl_chain(chain)),
          id(this->chain, KDL::Vector(model.gravity.x(), model.gravity.y(), model.gravity.z())),
          fd(this->chain, KDL::Vector(model.gravity.x(), model.gravity.y(), model.gravity.z())),
          q(model.dof()), qd(model.dof()), x(model.dof()), out(model.dof()),
          wrenches(this->chain.getNrOfSegments(), KDL::Wrench::Zero()) {}
    KDL::Chain chain;
    KDL::ChainIdSolver_RNE id;
    KDL::ChainFdSolver_RNE fd;
    KDL::JntArray q, qd, x, out;
    KDL::Wrenches wrenches;

    void load(const std::vector<double>& q_, const std::vector<double>& qd_,
              const std::vector<double>& x_) {
        for (std::size_t j = 0; j < q_.size(); ++j) {
            q(j) = q_[j];
            qd(j) = qd_[j];
            x(j) = x_[j];
        }
    }
    std::vector<double> result() const { return {out.data.data(), out.data.data() + out.rows()}; }
};
#endif

int check(const std::vector<std::string>& paths) {
    const double tol = 1e-9;
    int passed = 0, failed = 0;
    for (const std::string& path : paths) {
        const lbrm::robot::Chain chain = lbrm::robot::read_chain(path);
        const Model model = lbrm::peer::make_model(chain);
        lbrm::peer::Data data(model);
        const int n = model.dof();
        double worst_roundtrip = 0;
#ifdef LBRM_HAVE_KDL
        double worst_kdl_id = 0, worst_kdl_fd = 0;
        Kdl kdl(chain, model);
#endif
        for (const State& s : random_states(n, 20, 20260613)) {
            std::vector<double> tau(n), qdd(n);
            lbrm::peer::rnea(model, data, s.q.data(), s.qd.data(), s.qdd.data(), tau.data());
            lbrm::peer::aba(model, data, s.q.data(), s.qd.data(), tau.data(), qdd.data());
            std::vector<std::pair<const char*, double>> checks = {
                {"aba(rnea) = qdd", relative_error(qdd, s.qdd)}};
            worst_roundtrip = std::max(worst_roundtrip, checks.back().second);
#ifdef LBRM_HAVE_KDL
            kdl.load(s.q, s.qd, s.qdd);
            if (kdl.id.CartToJnt(kdl.q, kdl.qd, kdl.x, kdl.wrenches, kdl.out) < 0)
                throw std::runtime_error("KDL ChainIdSolver_RNE failed");
            checks.push_back({"rnea = KDL RNE", relative_error(tau, kdl.result())});
            worst_kdl_id = std::max(worst_kdl_id, checks.back().second);
            kdl.load(s.q, s.qd, tau);
            if (kdl.fd.CartToJnt(kdl.q, kdl.qd, kdl.x, kdl.wrenches, kdl.out) < 0)
                throw std::runtime_error("KDL ChainFdSolver_RNE failed");
            checks.push_back({"aba = KDL FD", relative_error(qdd, kdl.result())});
            worst_kdl_fd = std::max(worst_kdl_fd, checks.back().second);
#endif
            for (const auto& [what, err] : checks) {
                if (err <= tol) {
                    ++passed;
                } else {
                    ++failed;
                    std::printf("FAIL %s: %s: relative error %.3g\n", path.c_str(), what, err);
                }
            }
        }
        std::printf("%s: %d dof, worst relative error: aba(rnea) %.2g", chain.name.c_str(), n,
                    worst_roundtrip);
#ifdef LBRM_HAVE_KDL
        std::printf(", rnea vs KDL %.2g, aba vs KDL %.2g\n", worst_kdl_id, worst_kdl_fd);
#else
        std::printf(" (built without KDL: no cross-check with it)\n");
#endif
    }
    std::printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}

/// The best of `repeats` runs of `calls` calls of f, in ns per call.
double best_ns(int calls, int repeats, const std::function<void(int)>& f) {
    double best = 1e300;
    for (int r = 0; r < repeats; ++r) {
        const auto start = std::chrono::steady_clock::now();
        for (int k = 0; k < calls; ++k) f(k);
        const auto stop = std::chrono::steady_clock::now();
        best = std::min(best, std::chrono::duration<double, std::nano>(stop - start).count() / calls);
    }
    return best;
}

int time_chain(const std::string& path, int calls, int repeats) {
    const lbrm::robot::Chain chain = lbrm::robot::read_chain(path);
    const Model model = lbrm::peer::make_model(chain);
    lbrm::peer::Data data(model);
    const int n = model.dof();
    const std::vector<State> states = random_states(n, 64, 1);
    std::vector<double> out(n);
    double sink = 0;  // keeps the calls' results alive
    auto rnea = [&](int k) {
        const State& s = states[k & 63];
        lbrm::peer::rnea(model, data, s.q.data(), s.qd.data(), s.qdd.data(), out.data());
        sink += out[0];
    };
    auto aba = [&](int k) {
        const State& s = states[k & 63];
        lbrm::peer::aba(model, data, s.q.data(), s.qd.data(), s.qdd.data(), out.data());
        sink += out[0];
    };
    std::printf("%s: %d dof, best of %d runs of %d calls\n", chain.name.c_str(), n, repeats, calls);
    std::printf("rnea_ns %.1f\n", best_ns(calls, repeats, rnea));
    std::printf("aba_ns %.1f\n", best_ns(calls, repeats, aba));
#ifdef LBRM_HAVE_KDL
    Kdl kdl(chain, model);
    auto kdl_id = [&](int k) {
        const State& s = states[k & 63];
        kdl.load(s.q, s.qd, s.qdd);
        kdl.id.CartToJnt(kdl.q, kdl.qd, kdl.x, kdl.wrenches, kdl.out);
        sink += kdl.out(0);
    };
    auto kdl_fd = [&](int k) {
        const State& s = states[k & 63];
        kdl.load(s.q, s.qd, s.qdd);
        kdl.fd.CartToJnt(kdl.q, kdl.qd, kdl.x, kdl.wrenches, kdl.out);
        sink += kdl.out(0);
    };
    std::printf("kdl_rne_ns %.1f\n", best_ns(calls, repeats, kdl_id));
    std::printf("kdl_fd_ns %.1f\n", best_ns(calls, repeats, kdl_fd));
#endif
    std::fprintf(stderr, "(checksum %g)\n", sink);
    return 0;
}

int usage(const char* message) {
    std::fprintf(stderr,
                 "robot_dynamics_peer: error: %s\nusage: robot_dynamics_peer --check CHAIN...\n"
                 "       robot_dynamics_peer --time CHAIN [--calls N] [--repeats R]\n",
                 message);
    return 64;
}

}  // namespace

int main(int argc, char** argv) {
    std::string mode;
    std::vector<std::string> paths;
    int calls = 20000, repeats = 20;
    for (int i = 1; i < argc; ++i) {
        std::string arg = argv[i];
        if (arg == "--check" || arg == "--time") mode = arg;
        else if (arg == "--calls" || arg == "--repeats") {
            if (i + 1 >= argc) return usage((arg + " needs a number").c_str());
            char* end = nullptr;
            long value = std::strtol(argv[++i], &end, 10);
            if (*end != '\0' || value < 1) return usage((arg + " needs a positive number").c_str());
            (arg == "--calls" ? calls : repeats) = static_cast<int>(value);
        } else if (arg.size() > 1 && arg[0] == '-') return usage(("unknown option " + arg).c_str());
        else paths.push_back(arg);
    }
    if (mode.empty()) return usage("--check or --time needed");
    if (paths.empty()) return usage("missing CHAIN");
    if (mode == "--time" && paths.size() != 1) return usage("--time takes one CHAIN");
    try {
        return mode == "--check" ? check(paths) : time_chain(paths[0], calls, repeats);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "robot_dynamics_peer: error: %s\n", e.what());
        return 65;
    }
}
