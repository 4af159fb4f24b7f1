#include "runtime/cli/repl/result_table.hpp"

#include "runtime/cli/interrupt.hpp"
#include "runtime/cli/progress_bar.hpp"

#include <algorithm>
#include <optional>
#include <regex>

namespace lbrm::cli {

using results::ResultVariable;

ResultTable::ResultTable(const dae::Dae& dae) : columns_(dae, {}) {}

void ResultTable::add_row(double t, std::span<const double> frame) {
    if (times_.empty()) parameters_ = columns_.parameters(frame);
    columns_.fill_row(frame, scratch_);
    times_.push_back(t);
    rows_.push_back(scratch_);
}

std::vector<std::string> ResultTable::names() const {
    std::vector<std::string> out;
    out.reserve(columns_.variables().size());
    for (const ResultVariable& v : columns_.variables()) out.push_back(v.name);
    return out;
}

std::optional<std::size_t> ResultTable::column_of(const std::string& name) const {
    const std::vector<ResultVariable>& vars = columns_.variables();
    for (std::size_t i = 0; i < vars.size(); ++i)
        if (vars[i].name == name) return i;
    return std::nullopt;
}

const std::string& ResultTable::description(const std::string& name) const {
    static const std::string none;
    std::optional<std::size_t> c = column_of(name);
    return c ? columns_.variables()[*c].description : none;
}

double ResultTable::value(std::size_t column, std::size_t row) const {
    const ResultVariable& v = columns_.variables()[column];
    auto source = static_cast<std::size_t>(v.source);
    switch (v.kind) {
    case ResultVariable::Kind::Varying: return rows_[row][source];
    case ResultVariable::Kind::Parameter: return parameters_[source];
    case ResultVariable::Kind::Alias: {
        double x = value(source, row);
        return v.negated ? -x : x;
    }
    }
    return 0;
}

std::optional<std::vector<double>> ResultTable::series(const std::string& name) const {
    if (name == "time") return times_;
    std::optional<std::size_t> c = column_of(name);
    if (!c) return std::nullopt;
    std::vector<double> out(times_.size());
    for (std::size_t r = 0; r < times_.size(); ++r) out[r] = value(*c, r);
    return out;
}

std::optional<double> ResultTable::value_at(const std::string& name, double t) const {
    std::optional<std::size_t> c;
    if (name != "time" && !(c = column_of(name))) return std::nullopt;
    if (times_.empty() || t < times_.front() || t > times_.back()) return std::nullopt;
    // the last row with time <= t: after an event's two rows, the value after it
    auto after = std::upper_bound(times_.begin(), times_.end(), t);
    std::size_t hi = static_cast<std::size_t>(after - times_.begin());
    std::size_t lo = hi - 1;
    auto at = [&](std::size_t r) { return c ? value(*c, r) : times_[r]; };
    if (times_[lo] == t || hi == times_.size()) return at(lo);
    double w = (t - times_[lo]) / (times_[hi] - times_[lo]);
    return (1 - w) * at(lo) + w * at(hi);
}

std::string ResultTable::save(const std::string& path,
                              const std::vector<std::string>& patterns) const {
    std::optional<NameFilter> filter;
    try {
        filter.emplace(patterns);
    } catch (const std::regex_error& e) {
        return "invalid regular expression: " + std::string(e.what());
    }
    const NameFilter& wanted = *filter;
    // The file's columns: every chosen column with its own values (aliases written out, so a
    // subset never refers to a column it left out).
    std::vector<ResultVariable> out_vars;
    std::vector<std::size_t> varying, constant;  // table columns of the file's sources
    const std::vector<ResultVariable>& vars = columns_.variables();
    for (std::size_t i = 0; i < vars.size(); ++i) {
        if (!wanted(vars[i].name)) continue;
        ResultVariable v;
        v.name = vars[i].name;
        v.description = vars[i].description;
        const ResultVariable* root = &vars[i];
        while (root->kind == ResultVariable::Kind::Alias)
            root = &vars[static_cast<std::size_t>(root->source)];
        if (root->kind == ResultVariable::Kind::Parameter) {
            v.kind = ResultVariable::Kind::Parameter;
            v.source = static_cast<std::int32_t>(constant.size());
            constant.push_back(i);
        } else {
            v.kind = ResultVariable::Kind::Varying;
            v.source = static_cast<std::int32_t>(varying.size());
            varying.push_back(i);
        }
        out_vars.push_back(std::move(v));
    }
    if (out_vars.empty()) return "no variable matches";
    std::string problem;
    std::unique_ptr<results::ResultWriter> writer = results::make_writer(path, problem);
    if (!writer) return problem;
    std::vector<double> params;
    for (std::size_t c : constant) params.push_back(rows_.empty() ? 0.0 : value(c, 0));
    double start = times_.empty() ? 0.0 : times_.front();
    double stop = times_.empty() ? 0.0 : times_.back();
    if (!writer->begin(out_vars, params, static_cast<std::int32_t>(varying.size()), start, stop))
        return writer->error();
    std::vector<double> row(varying.size());
    for (std::size_t r = 0; r < times_.size(); ++r) {
        for (std::size_t k = 0; k < varying.size(); ++k) row[k] = value(varying[k], r);
        if (!writer->write_row(times_[r], row)) break;
    }
    if (!writer->finish()) return writer->error();
    return "";
}

bool TableObserver::interrupted() { return InterruptGuard::requested(); }

void TableObserver::progress(double t) { progress_.update(t); }

}  // namespace lbrm::cli
