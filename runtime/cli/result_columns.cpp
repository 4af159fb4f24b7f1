#include "runtime/cli/result_columns.hpp"

#include <cmath>
#include <unordered_map>

namespace lbrm::cli {

using results::ResultVariable;

NameFilter::NameFilter(const std::vector<std::string>& patterns) {
    for (const std::string& p : patterns) filters_.emplace_back(p, std::regex::ECMAScript);
}

bool NameFilter::operator()(const std::string& name) const {
    if (filters_.empty()) return true;
    for (const std::regex& r : filters_)
        if (std::regex_match(name, r)) return true;
    return false;
}

ResultColumns::ResultColumns(const dae::Dae& dae, const std::vector<std::string>& patterns) {
    const dae::EquationSystem& sys = dae.system;
    NameFilter wanted(patterns);
    std::unordered_map<std::int32_t, const dae::Alias*> alias_of;
    for (const dae::Alias& a : dae.aliases) alias_of.emplace(a.symbol, &a);
    std::unordered_map<std::int32_t, const expr::Value*> folded;
    for (const dae::ParameterValue& p : sys.parameters) folded.emplace(p.flat_variable, &p.value);

    std::unordered_map<std::int32_t, std::int32_t> column_of_symbol;  // -> index in variables_
    auto add = [&](const std::string& name, const std::string& description, bool constant,
                   Source source) {
        ResultVariable v;
        v.name = name;
        v.description = description;
        if (constant) {
            v.kind = ResultVariable::Kind::Parameter;
            v.source = static_cast<std::int32_t>(parameter_map_.size());
            parameter_map_.push_back(source);
        } else {
            v.kind = ResultVariable::Kind::Varying;
            v.source = static_cast<std::int32_t>(row_map_.size());
            row_map_.push_back(source);
        }
        variables_.push_back(std::move(v));
        return static_cast<std::int32_t>(variables_.size() - 1);
    };

    // First every variable that has a value of its own, then the aliases that refer to them.
    std::vector<std::int32_t> alias_variables;
    const std::vector<flat::Variable>& vars = sys.model.variables;
    for (std::size_t i = 0; i < vars.size(); ++i) {
        const flat::Variable& var = vars[i];
        if (var.is_protected || var.type == flat::ScalarType::String || !wanted(var.name)) continue;
        std::int32_t s = i < sys.symbol_of_variable.size() ? sys.symbol_of_variable[i] : -1;
        auto index = static_cast<std::int32_t>(i);
        if (s < 0 || dae.roles[static_cast<std::size_t>(s)] == dae::Role::Unused) {
            auto it = folded.find(index);
            double value = 0;
            if (it != folded.end() && it->second->is_scalar()) value = it->second->as_real();
            else if (s >= 0) value = sys.symbols[static_cast<std::size_t>(s)].start.value_or(0.0);
            else continue;
            add(var.name, var.description, true, Source{-1, 0, value});
            continue;
        }
        dae::Role role = dae.roles[static_cast<std::size_t>(s)];
        if (role == dae::Role::Alias) {
            alias_variables.push_back(index);
            continue;
        }
        bool constant = role == dae::Role::Parameter;
        column_of_symbol[s] = add(var.name, var.description, constant, Source{s, 1, 0});
    }
    for (std::int32_t i : alias_variables) {
        const flat::Variable& var = vars[static_cast<std::size_t>(i)];
        std::int32_t s = sys.symbol_of_variable[static_cast<std::size_t>(i)];
        auto it = alias_of.find(s);
        if (it == alias_of.end()) continue;
        const dae::Alias& a = *it->second;
        if (a.representative < 0) {
            add(var.name, var.description, true, Source{-1, 0, a.value});
            continue;
        }
        auto rep = column_of_symbol.find(a.representative);
        bool rep_constant = dae.roles[static_cast<std::size_t>(a.representative)] == dae::Role::Parameter;
        if (rep != column_of_symbol.end() && a.value == 0 && std::fabs(a.sign) == 1) {
            ResultVariable v;
            v.name = var.name;
            v.description = var.description;
            v.kind = ResultVariable::Kind::Alias;
            v.source = rep->second;
            v.negated = a.sign < 0;
            variables_.push_back(std::move(v));
            continue;
        }
        add(var.name, var.description, rep_constant, Source{a.representative, a.sign, a.value});
    }
    // der() of each state, as OpenModelica and Dymola write them
    for (std::size_t k = 0; k < dae.states.size(); ++k) {
        std::int32_t d = dae.derivatives[k];
        const std::string& name = sys.symbols[static_cast<std::size_t>(d)].name;
        std::int32_t flat_state = sys.symbols[static_cast<std::size_t>(dae.states[k])].flat_variable;
        if (flat_state >= 0 && vars[static_cast<std::size_t>(flat_state)].is_protected) continue;
        if (!wanted(name)) continue;
        add(name, "", false, Source{d, 1, 0});
    }
}

std::vector<double> ResultColumns::parameters(std::span<const double> frame) const {
    std::vector<double> values;
    values.reserve(parameter_map_.size());
    for (const Source& s : parameter_map_)
        values.push_back(s.slot < 0 ? s.offset
                                    : s.scale * frame[static_cast<std::size_t>(s.slot)] + s.offset);
    return values;
}

void ResultColumns::fill_row(std::span<const double> frame, std::vector<double>& row) const {
    row.resize(row_map_.size());
    for (std::size_t i = 0; i < row_map_.size(); ++i) {
        const Source& s = row_map_[i];
        row[i] = s.slot < 0 ? s.offset : s.scale * frame[static_cast<std::size_t>(s.slot)] + s.offset;
    }
}

}  // namespace lbrm::cli
