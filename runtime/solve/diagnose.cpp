#include "runtime/solve/diagnose.hpp"

#include "lang/expr/evaluate.hpp"
#include "lang/symbolic/print.hpp"

#include <fmt/format.h>
#include <ida/ida.h>

#include <cmath>

namespace lbrm::solve {

const dae::ScalarEquation& init_equation(const dae::Dae& dae, std::int32_t id) {
    const auto n = static_cast<std::int32_t>(dae.equations.size());
    if (id < n) return dae.equations[static_cast<std::size_t>(id)];
    return dae.init.equations[static_cast<std::size_t>(id - n)];
}

std::string print_node(const dae::Dae& dae, dae::NodeId node) {
    symbolic::PrintNames names;
    names.symbol = [&](std::int32_t s) { return dae.system.symbols[static_cast<std::size_t>(s)].name; };
    names.function = [&](std::int32_t f) {
        return dae.system.model.functions[static_cast<std::size_t>(f)].name;
    };
    return symbolic::to_string(dae.system.dag, node, names);
}

std::int32_t row_equation(const dae::Dae& dae, std::int32_t row) {
    std::int32_t k = 0;
    for (const dae::Block& b : dae.blocks) {
        if (b.kind == dae::BlockKind::Residual) {
            for (std::int32_t eq : b.residual_equations)
                if (k++ == row) return eq;
        } else if (b.kind == dae::BlockKind::Linear) {
            // an ODE-form row y' - z of a linear loop: the loop's first residual equation
            const std::int32_t rows = dae::block_rows(dae, b);
            if (row < k + rows) return b.residual_equations.empty() ? -1 : b.residual_equations.front();
            k += rows;
        }
    }
    return -1;
}

namespace {

// Flat variables from the frame (through their symbols) or the folded parameter values.
class FrameContext : public expr::EvalContext {
public:
    explicit FrameContext(const LoadedModel& m) : m_(m) {}
    std::optional<expr::Value> variable(std::int32_t index, syntax::Span) override {
        const auto& sys = m_.dae.system;
        const auto& var = sys.model.variables[static_cast<std::size_t>(index)];
        std::int32_t s = static_cast<std::size_t>(index) < sys.symbol_of_variable.size()
                             ? sys.symbol_of_variable[static_cast<std::size_t>(index)]
                             : -1;
        if (s < 0) {
            for (const auto& p : sys.parameters)
                if (p.flat_variable == index) return p.value;
            for (const auto& a : m_.dae.aliases)  // an eliminated variable: through its alias
                if (a.symbol >= 0 && sys.symbols[static_cast<std::size_t>(a.symbol)].flat_variable == index)
                    return typed(var, a.representative < 0 ? a.value
                                                            : a.sign * m_.frame[static_cast<std::size_t>(a.representative)] + a.value);
            return std::nullopt;
        }
        for (const auto& a : m_.dae.aliases)
            if (a.symbol == s)
                return typed(var, a.representative < 0 ? a.value
                                                        : a.sign * m_.frame[static_cast<std::size_t>(a.representative)] + a.value);
        return typed(var, m_.frame[static_cast<std::size_t>(s)]);
    }
    const std::vector<flat::Function>& functions() const override { return m_.dae.system.model.functions; }
    const std::vector<flat::EnumType>& enums() const override { return m_.dae.system.model.enums; }
    std::optional<double> time() const override { return m_.frame[static_cast<std::size_t>(m_.layout.time)]; }

private:
    static expr::Value typed(const flat::Variable& var, double x) {
        switch (var.type) {
        case flat::ScalarType::Integer: return expr::Value::integer(std::llround(x));
        case flat::ScalarType::Boolean: return expr::Value::boolean(x != 0);
        case flat::ScalarType::Enumeration: return expr::Value::enumeration(var.enum_type, std::llround(x));
        default: return expr::Value::real(x);
        }
    }
    const LoadedModel& m_;
};

const char* ida_flag_words(int flag) {
    switch (flag) {
    case IDA_TOO_MUCH_WORK: return "the integrator took too many steps without reaching the next output";
    case IDA_TOO_MUCH_ACC: return "the integrator could not reach the accuracy asked for";
    case IDA_ERR_FAIL: return "the local error test failed repeatedly (the solution changes faster than the step size can follow, or is discontinuous)";
    case IDA_CONV_FAIL: return "the Newton iteration of the corrector did not converge (the Jacobian may be wrong or the DAE singular there)";
    case IDA_LINIT_FAIL: return "the linear solver could not be initialized";
    case IDA_LSETUP_FAIL: return "the linear solver setup failed (the Jacobian is singular or not finite)";
    case IDA_LSOLVE_FAIL: return "the linear solve failed";
    case IDA_RES_FAIL: return "the residual function failed unrecoverably";
    case IDA_REP_RES_ERR: return "the residual failed repeatedly (values not finite or out of their domain)";
    case IDA_CONSTR_FAIL: return "a constraint could not be satisfied";
    case IDA_FIRST_RES_FAIL: return "the residual failed at the first evaluation";
    case IDA_NO_RECOVERY: return "the residual or linear solver failed and the integrator could not recover";
    case IDA_BAD_EWT: return "an error weight became zero or negative (a component's absolute tolerance?)";
    case IDA_LINESEARCH_FAIL: return "the line search of the consistent initialization failed";
    case IDA_ILL_INPUT: return "the integrator was given an invalid input";
    default: return "the integrator failed";
    }
}

// The first symbol in block order that is not finite in the frame (-1: none).
std::int32_t first_non_finite(const LoadedModel& m) {
    auto bad = [&](std::int32_t s) { return !std::isfinite(m.frame[static_cast<std::size_t>(s)]); };
    for (std::int32_t s : m.model.y_symbols)
        if (bad(s)) return s;
    for (const dae::Block& b : m.dae.blocks) {
        for (std::int32_t s : b.tearing)
            if (bad(s)) return s;
        for (const dae::Assignment& a : b.inner)
            if (bad(a.symbol)) return a.symbol;
    }
    return -1;
}

}  // namespace

std::string evaluate_text(const LoadedModel& m, const flat::ExprPtr& e) {
    if (!e) return {};
    FrameContext ctx(m);
    std::optional<expr::Value> v = expr::try_evaluate(*e, ctx);
    if (!v) return {};
    if (v->type == flat::ScalarType::String && v->is_scalar()) return v->as_string();
    return expr::to_string(*v, &m.dae.system.model.enums);
}

int assertion_level(const LoadedModel& m, const flat::ExprPtr& level) {
    if (!level) return 1;
    FrameContext ctx(m);
    std::optional<expr::Value> v = expr::try_evaluate(*level, ctx);
    if (!v || !v->is_scalar() || v->type == flat::ScalarType::String || v->type == flat::ScalarType::Real) return 1;
    return v->as_integer() == 2 ? 2 : 1;
}

std::string report_singular_block(const LoadedModel& m, const std::vector<dae::Block>& blocks,
                                  std::int32_t block, double t, bool initial,
                                  syntax::Diagnostics& diags) {
    std::string msg = fmt::format("{}singular linear system at t = {}: block {} cannot be solved",
                                  initial ? "initialization: " : "", t, block + 1);
    syntax::Span span;
    if (block >= 0 && static_cast<std::size_t>(block) < blocks.size()) {
        const dae::Block& b = blocks[static_cast<std::size_t>(block)];
        std::string vars;
        for (std::int32_t s : b.tearing) vars += (vars.empty() ? "`" : ", `") + m.name(s) + "`";
        msg += " for " + vars;
        if (!b.residual_equations.empty()) span = init_equation(m.dae, b.residual_equations[0]).span;
        auto& d = diags.error("N004", span, msg);
        (void)d;
        for (std::size_t k = 0; k < b.residual_equations.size(); ++k)
            diags.note(init_equation(m.dae, b.residual_equations[k]).span,
                       "0 = " + print_node(m.dae, b.residuals[k]) + ", equation");
    } else {
        diags.error("N004", span, msg);
    }
    return msg;
}

std::string report_ida_failure(LoadedModel& m, IdaSession& ida, int flag, double t,
                               syntax::Diagnostics& diags) {
    const SolverHealth& h = ida.health;
    const dae::Dae& dae = m.dae;
    if (h.singular_block >= 0) return report_singular_block(m, dae.blocks, h.singular_block, h.time, false, diags);
    if (h.function_failed) {
        std::string msg = fmt::format("function call failed at t = {}: {}", h.time, h.function_message);
        diags.error("N009", syntax::Span{}, msg);
        return msg;
    }
    if (h.bad_row >= 0 && (flag == IDA_REP_RES_ERR || flag == IDA_CONV_FAIL || flag == IDA_ERR_FAIL ||
                           flag == IDA_FIRST_RES_FAIL || flag == IDA_RES_FAIL || flag == IDA_NO_RECOVERY)) {
        std::int32_t eq = row_equation(dae, h.bad_row);
        std::string msg = fmt::format("the residual is not finite (NaN or Inf) at t = {}", h.time);
        syntax::Span span;
        if (eq >= 0) {
            span = dae.equations[static_cast<std::size_t>(eq)].span;
            msg += ": 0 = " + print_node(dae, dae.equations[static_cast<std::size_t>(eq)].residual);
        }
        diags.error("N003", span, msg);
        std::int32_t s = first_non_finite(m);
        if (s >= 0)
            diags.note(dae.system.symbols[static_cast<std::size_t>(s)].span,
                       fmt::format("`{}` is the first variable that is not finite, declared", m.name(s)));
        diags.note(syntax::Span{}, std::string("the integrator gave up: ") + ida_flag_words(flag));
        return msg;
    }
    std::string msg = fmt::format("integration failed at t = {}: {}", t, ida_flag_words(flag));
    syntax::Span span;
    std::string blame;
    if (m.size() > 0) {  // the component with the largest weighted local error
        N_Vector ewt = N_VClone(ida.y_vector()), ele = N_VClone(ida.y_vector());
        if (IDAGetErrWeights(ida.mem(), ewt) == IDA_SUCCESS &&
            IDAGetEstLocalErrors(ida.mem(), ele) == IDA_SUCCESS) {
            const double* w = N_VGetArrayPointer(ewt);
            const double* e = N_VGetArrayPointer(ele);
            std::size_t worst = 0;
            double worst_value = -1;
            for (std::size_t i = 0; i < m.size(); ++i) {
                double v = std::abs(w[i] * e[i]);
                if (!std::isfinite(v)) v = HUGE_VAL;
                if (v > worst_value) worst_value = v, worst = i;
            }
            std::int32_t s = m.model.y_symbols[worst];
            span = dae.system.symbols[static_cast<std::size_t>(s)].span;
            blame = fmt::format("`{}` has the largest weighted local error ({:.3g})", m.name(s), worst_value);
        }
        N_VDestroy(ewt);
        N_VDestroy(ele);
    }
    diags.error("N002", span, msg);
    if (!blame.empty()) diags.note(syntax::Span{}, blame);
    if (!ida.ida_message().empty()) diags.note(syntax::Span{}, "IDA: " + ida.ida_message());
    return msg;
}

}  // namespace lbrm::solve
