// The REPL's session (repl_session.hpp) driven line by line: expressions, loading, listings and
// documentation, modifications, simulation against analytic solutions, results, completion, and
// that errors keep the session going.
#include "runtime/cli/repl/repl_session.hpp"

#include "tests/unit/temp_dir.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace fs = std::filesystem;
using namespace lbrm::cli;

namespace {

struct TempDir : lbrm::test::TempDir {
    TempDir() : lbrm::test::TempDir("repl_test") {}
};

/// A session with its output captured; `run` returns what one line printed.
struct Repl {
    std::ostringstream out, err;
    ReplSession session{ReplSettings{}, out, err};
    ReplSession::Outcome last = ReplSession::Outcome::Ok;

    std::string run(const std::string& line) {
        out.str("");
        err.str("");
        last = session.execute(line);
        return out.str();
    }
    bool ok() const { return last == ReplSession::Outcome::Ok; }
};

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

/// The number printed after `name = ` (print's format).
double printed_value(const std::string& text, const std::string& name) {
    std::size_t at = text.find(name);
    REQUIRE(at != std::string::npos);
    std::size_t eq = text.find('=', at);
    REQUIRE(eq != std::string::npos);
    return std::stod(text.substr(eq + 1));
}

const char* decay_model = R"lbr(model Decay "first-order decay, x = x0 exp(-t / T)"
  parameter Real T(unit = "s") = 0.5 "time constant";
  parameter Real x0 = 2 "initial value";
  parameter Integer n = 3;
  parameter Real v[n] = {1, 2, 3} * x0;
  Real x(start = x0, fixed = true) "the decaying value";
equation
  der(x) = -x / T;
  annotation(experiment(StopTime = 2));
end Decay;
)lbr";

}  // namespace

TEST_CASE("repl: expressions are evaluated without a model, with the stdlib in scope") {
    Repl r;
    CHECK(r.run("sin(0.3)*2") == "0.5910404133226791\n");
    CHECK(r.run("{1, 2} * 3") == "{3, 6}\n");
    CHECK(r.run("size(identity(4), 1)") == "4\n");
    // a stdlib function: the rotation matrix of 0.5 rad about z
    CHECK(r.run("Lbrm.Mechanics.Frames.axisRotation(3, 0.5)").starts_with(
              "{{0.8775825618903728, 0.479425538604203, 0.0}, {-0.479425538604203,"));
    CHECK(r.ok());
    CHECK(r.run("1 / 0").empty());
    CHECK(!r.ok());
    CHECK(contains(r.err.str(), "<input>:1:"));
    CHECK(contains(r.err.str(), "^"));
    r.run("1 +");  // a syntax error, then the session goes on
    CHECK(!r.ok());
    CHECK(r.run("2 + 2") == "4\n");
}

TEST_CASE("repl: load, list and document a model") {
    TempDir dir;
    std::string file = dir.write("decay.lbr", decay_model);
    Repl r;
    CHECK(contains(r.run("load " + file), "model Decay"));
    CHECK(r.session.current_model() == "Decay");
    CHECK(r.run("T * 2") == "1.0\n");
    CHECK(r.run("v") == "{2.0, 4.0, 6.0}\n");
    std::string params = r.run("parameters");
    CHECK(contains(params, "T "));
    CHECK(contains(params, "[s]"));
    CHECK(contains(params, "\"time constant\""));
    CHECK(contains(params, "v[3]"));
    std::string doc = r.run("?x");
    CHECK(contains(doc, "Real x(start = x0, fixed = true) \"the decaying value\""));
    CHECK(contains(doc, "start:       x0"));
    std::string inertia = r.run("?Lbrm.Rotational.Inertia");
    CHECK(contains(inertia, "model Lbrm.Rotational.Inertia"));
    CHECK(contains(inertia, "moment of inertia"));
    CHECK(contains(inertia, "connectors:"));
    std::string classes = r.run("classes Lbrm.Rotational");
    CHECK(contains(classes, "  model    Lbrm.Rotational.Inertia\n"));  // kinds aligned
    CHECK(contains(classes, "  package  Lbrm.Rotational.Interfaces\n"));
    CHECK(!contains(r.run("classes"), "__repl"));
    std::string conn = r.run("connectors Lbrm.Rotational.Inertia");
    CHECK(contains(conn, "flange_a"));
    CHECK(!contains(conn, " J "));
}

TEST_CASE("repl: set modifies the model as Modelica does, and bad modifications are refused") {
    TempDir dir;
    std::string file = dir.write("decay.lbr", decay_model);
    Repl r;
    r.run("load " + file);
    CHECK(r.run("set T = 0.25") == "T = 0.25\n");
    CHECK(r.run("T") == "0.25\n");
    CHECK(r.run("x0 = 4") == "x0 = 4.0\n");   // NAME = VALUE is `set`
    CHECK(r.run("v") == "{4.0, 8.0, 12.0}\n");  // bindings follow
    CHECK(r.run("set n = 2").empty());      // a structural change the binding of v cannot meet
    CHECK(!r.ok());
    CHECK(contains(r.err.str(), "the modification was not made"));
    CHECK(r.run("set Tx = 1").empty());
    CHECK(!r.ok());
    CHECK(contains(r.err.str(), "Tx"));
    CHECK(contains(r.run("settings"), "T = 0.25"));
    r.run("unset T");
    CHECK(r.ok());
    CHECK(r.run("T") == "0.5\n");
    r.run("unset nothing");
    CHECK(!r.ok());
    r.run("unset --all");
    CHECK(r.run("x0") == "2.0\n");
}

TEST_CASE("repl: simulate keeps the results; print, values and save agree with exp(-t / T)") {
    TempDir dir;
    std::string file = dir.write("decay.lbr", decay_model);
    Repl r;
    r.run("load " + file);
    r.run("print x");
    CHECK(!r.ok());  // nothing simulated yet
    r.run("set T = 0.25");
    std::string sim = r.run("simulate --tolerance 1e-9");
    REQUIRE(r.ok());
    CHECK(contains(sim, "Decay: simulated 0 .. 2 s: finished"));  // the experiment's stop time
    CHECK(contains(sim, "results kept:         501 rows"));
    double x_end = printed_value(r.run("print x"), "x");
    CHECK(x_end == doctest::Approx(2 * std::exp(-2 / 0.25)).epsilon(1e-6));
    double x_half = printed_value(r.run("print x at 0.5"), "x");
    CHECK(x_half == doctest::Approx(2 * std::exp(-0.5 / 0.25)).epsilon(1e-6));
    r.run("print x at 3");
    CHECK(!r.ok());
    r.run("print y");
    CHECK(!r.ok());
    std::string table = r.run("values x --rows 3");
    CHECK(contains(table, "time"));
    CHECK(contains(table, "(3 of 501 rows"));
    std::string csv = (dir.path / "decay.csv").string();
    r.run("save " + csv + " x");
    REQUIRE(r.ok());
    std::ifstream in(csv);
    std::string header, first;
    std::getline(in, header);
    std::getline(in, first);
    CHECK(header == "\"time\",\"x\"");
    CHECK(first == "0,2");
    r.run("save " + (dir.path / "decay.txt").string());
    CHECK(!r.ok());  // neither .mat nor .csv
    std::string plot = r.run("plot x --ascii --height 6 --width 40");
    CHECK(contains(plot, "* x"));
    CHECK(contains(plot, "time [s]"));
}

TEST_CASE("repl: errors never end the session and name what was wrong") {
    Repl r;
    r.run("load /no/such/file.lbr");
    CHECK(!r.ok());
    CHECK(contains(r.err.str(), "/no/such/file.lbr"));
    r.run("check");
    CHECK(contains(r.err.str(), "no model is loaded"));
    r.run("simulate --stop-tim 1");
    CHECK(contains(r.err.str(), "did you mean `--stop-time`?"));
    r.run("lod x.lbr");
    CHECK(contains(r.err.str(), "did you mean the command `load`?"));
    r.run("help nothing");
    CHECK(!r.ok());
    CHECK(r.session.execute("quit") == ReplSession::Outcome::Quit);
    CHECK(r.run("1") == "1\n");  // quit is the caller's business: the session still works
}

TEST_CASE("repl: completion of commands, classes, components and result variables") {
    TempDir dir;
    std::string file = dir.write("decay.lbr", decay_model);
    Repl r;
    auto candidates = [&](const std::string& line) {
        return r.session.complete(line, line.size()).candidates;
    };
    auto has = [](const std::vector<std::string>& v, const std::string& s) {
        return std::find(v.begin(), v.end(), s) != v.end();
    };
    CHECK(candidates("sim") == std::vector<std::string>{"simulate"});
    CHECK(has(candidates("use Lbrm.Rot"), "Lbrm.Rotational."));
    CHECK(has(candidates("?Lbrm.Rotational.Iner"), "Lbrm.Rotational.Inertia"));
    r.run("load " + file);
    CHECK(has(candidates("set "), "T"));
    CHECK(has(candidates("set x"), "x0"));
    CHECK(has(candidates("simulate --stop"), "--stop-time"));
    CHECK(candidates("print x").empty());  // no results yet
    r.run("simulate");
    CHECK(has(candidates("print x"), "x"));
    CHECK(has(candidates("plot "), "time"));
    ReplSession::Completion c = r.session.complete("2 * si", 6);
    CHECK(c.word_start == 4);
    CHECK(has(c.candidates, "sin"));
}

TEST_CASE("repl: each REPL diagnostic code is reported where it should be") {
    TempDir dir;
    std::string file = dir.write("decay.lbr", decay_model);
    Repl r;
    auto code_of = [&](const std::string& line) {
        r.run(line);
        std::string err = r.err.str();
        std::size_t at = err.find("[L0");
        return at == std::string::npos ? std::string("none") : err.substr(at + 1, 4);
    };
    CHECK(code_of("check") == "L050");
    CHECK(code_of("use No.Such.Class") == "L051");
    CHECK(code_of("load \"unclosed") == "L052");
    CHECK(code_of("load") == "L053");
    CHECK(code_of("help nothing") == "L054");
    r.run("load " + file);
    CHECK(code_of("set") == "L055");
    CHECK(code_of("unset T") == "L056");
    CHECK(code_of("eval") == "L057");
    CHECK(code_of("print x") == "L060");
    r.run("simulate");
    CHECK(code_of("print y") == "L061");
    CHECK(code_of("variables [") == "L062");
    CHECK(code_of("print x at 5") == "L063");
    CHECK(code_of("values x --from 7") == "L063");
    CHECK(code_of("simulate --stop-tim 1") == "L031");
    CHECK(code_of("simulate --stop-time -1") == "L041");
    CHECK(code_of("save " + dir.file("out.txt")) == "L040");
    dir.write("decay.lbr", "model Other\nend Other;\n");
    CHECK(code_of("reload") == "L058");
    CHECK(r.session.current_model().empty());
}
