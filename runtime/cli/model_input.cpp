#include "runtime/cli/model_input.hpp"

#include "runtime/cli/embedded_stdlib.hpp"
#include "runtime/cli/options.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <system_error>

namespace lbrm::cli {

namespace {

std::vector<std::string> split(const std::string& text, char sep) {
    std::vector<std::string> parts;
    std::size_t pos = 0;
    for (;;) {
        std::size_t next = text.find(sep, pos);
        parts.push_back(text.substr(pos, next == std::string::npos ? next : next - pos));
        if (next == std::string::npos) break;
        pos = next + 1;
    }
    return parts;
}

std::string last_part(const std::string& qualified) {
    auto dot = qualified.rfind('.');
    return dot == std::string::npos ? qualified : qualified.substr(dot + 1);
}

std::string join_list(const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names) {
        if (!out.empty()) out += ", ";
        out += "`" + n + "`";
    }
    return out;
}

bool is_simulatable(ast::Restriction r) {
    return r == ast::Restriction::Model || r == ast::Restriction::Block ||
           r == ast::Restriction::Class;
}

}  // namespace

ast::ClassDefPtr find_qualified(library::Library& lib, const std::string& qualified) {
    std::vector<std::string> parts = split(qualified, '.');
    ast::ClassDefPtr cls;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        if (parts[i].empty()) return nullptr;
        if (i == 0) {
            cls = lib.top_level(parts[0]);
        } else {
            ast::ClassDefPtr inner;
            for (const ast::ElementPtr& e : cls->elements)
                if (e && e->kind == ast::ElementKind::Class && e->class_def &&
                    e->class_def->name.text == parts[i])
                    inner = e->class_def;
            cls = inner ? inner : lib.folder_member(*cls, parts[i]);
        }
        if (!cls) return nullptr;
    }
    return cls;
}

void setup_library_path(library::Library& lib, syntax::Diagnostics& diags,
                        const ModelInput& input) {
    namespace fs = std::filesystem;
    if (input.embedded_stdlib)
        for (const EmbeddedFile& f : embedded_stdlib())
            lib.add_embedded("stdlib/" + std::string(f.path), std::string(f.text));
    if (input.lbrm_path) {
        for (const std::string& dir : split(*input.lbrm_path, ':')) {
            if (dir.empty()) continue;
            std::error_code ec;
            if (!fs::is_directory(dir, ec)) {
                diags.warning("L014", {},
                              fmt::format("folder `{}` of `LBRM_PATH` does not exist; skipped",
                                          dir));
                continue;
            }
            lib.add_directory(dir);
        }
    }
    for (const std::string& dir : input.lib_dirs) lib.add_directory(dir);
}

std::optional<std::string> choose_class(library::Library& lib, syntax::Diagnostics& diags,
                                        const std::string& file,
                                        const std::optional<std::string>& class_name) {
    std::vector<std::string> in_file = lib.classes_of_file(file);
    if (class_name) {
        for (const std::string& q : in_file)
            if (q == *class_name) return q;
        for (const std::string& q : in_file)
            if (last_part(q) == *class_name) return q;
        // a nested class of the file, or any library class, by qualified name
        if (find_qualified(lib, *class_name)) return *class_name;
        diags.error("L020", {}, fmt::format("class `{}` is not in `{}`", *class_name, file));
        std::vector<std::string> simple;
        for (const std::string& q : in_file) simple.push_back(last_part(q));
        if (auto near = closest_match(*class_name, simple))
            diags.note({}, fmt::format("did you mean `{}`?", *near));
        if (!in_file.empty())
            diags.note({}, fmt::format("the file defines {}", join_list(in_file)));
        return std::nullopt;
    }
    std::vector<std::string> non_package, simulatable;
    for (const std::string& q : in_file) {
        ast::ClassDefPtr cls = find_qualified(lib, q);
        if (!cls || cls->restriction == ast::Restriction::Package) continue;
        non_package.push_back(q);
        if (is_simulatable(cls->restriction)) simulatable.push_back(q);
    }
    if (non_package.size() == 1) return non_package[0];
    if (simulatable.size() == 1) return simulatable[0];
    std::string stem = std::filesystem::path(file).stem().string();
    for (const std::string& q : in_file)
        if (last_part(q) == stem) return q;
    if (in_file.empty()) {
        diags.error("L021", {}, fmt::format("`{}` defines no class to check", file));
        return std::nullopt;
    }
    diags.error("L021", {},
                fmt::format("cannot choose the class of `{}`: it defines {} classes and none is "
                            "named like the file",
                            file, in_file.size()));
    diags.note({}, fmt::format("choose one with `--class NAME`: {}", join_list(in_file)));
    return std::nullopt;
}

std::optional<std::string> load_model(library::Library& lib, syntax::Diagnostics& diags,
                                      const ModelInput& input) {
    setup_library_path(lib, diags, input);
    if (diags.has_errors()) return std::nullopt;
    if (!lib.add_file(input.file)) return std::nullopt;
    return choose_class(lib, diags, input.file, input.class_name);
}

}  // namespace lbrm::cli
