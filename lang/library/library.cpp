// The class library (library.hpp): where each class's text lives, loaded on first use.
//
// Modelica 3.6 section 13.4 (mapping packages to a file system): a top-level class `X` is the
// file `X.mo` (here also `X.lbr`) or the folder `X/` holding `package.mo`; a folder package's
// members are further files and folders, ordered by `package.order`; a file stored in a folder
// holds exactly one class, named like the file, and its `within` clause names the enclosing
// package. Files named by the user hold any number of classes.
#include "lang/library/library.hpp"

#include "lang/library/folder_tree.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <unordered_map>

namespace lbrm::library {

namespace {

std::string join_names(const std::vector<ast::Name>& names) {
    std::string out;
    for (const ast::Name& n : names) {
        if (!out.empty()) out += '.';
        out += n.text;
    }
    return out;
}

std::string dotted(const std::string& parent, std::string_view name) {
    return parent.empty() ? std::string(name) : parent + "." + std::string(name);
}

// A name that can be a file or folder name of a class: no path separators, no `..`.
bool usable_as_file_name(std::string_view name) {
    if (name.empty() || name.front() == '.') return false;
    return name.find('/') == std::string_view::npos && name.find('\\') == std::string_view::npos &&
           name.find('\0') == std::string_view::npos;
}

bool is_class_file_name(const std::string& file, std::string& class_name) {
    for (const char* ext : {".lbr", ".mo"}) {
        std::string_view e(ext);
        if (file.size() > e.size() && file.compare(file.size() - e.size(), e.size(), e) == 0) {
            class_name = file.substr(0, file.size() - e.size());
            return class_name != "package";
        }
    }
    return false;
}

}  // namespace

// One class the library knows: its qualified name and, for a folder package, where its folder is.
struct ClassNode {
    std::string qualified;
    ast::ClassDefPtr def;
    int root = -1;       // FolderTree index of a folder package, else -1
    std::string folder;  // the package's folder inside that root
};

struct Library::Impl {
    syntax::SourceManager& sources;
    syntax::Diagnostics& diags;
    syntax::ParseLimits limits;

    std::vector<FolderTree> roots;            // in lookup order
    std::vector<std::string> root_only_name;  // "" or the one class a root may give
    std::vector<std::unique_ptr<ClassNode>> nodes;
    std::unordered_map<const ast::ClassDef*, ClassNode*> def_to_node;

    // classes of files named by the user (add_file, loose embedded files)
    std::map<std::string, ast::ClassDefPtr, std::less<>> user_top;
    std::map<std::string, ast::ClassDefPtr, std::less<>> user_within;  // qualified -> class
    std::map<std::string, std::vector<std::string>, std::less<>> file_to_classes;

    // lookups done so far, misses included (a null entry)
    std::map<std::string, ast::ClassDefPtr, std::less<>> top_cache;
    std::map<std::string, ast::ClassDefPtr, std::less<>> member_cache;  // qualified -> class

    Library* owner = nullptr;  // for lookups that go through the public interface

    Impl(syntax::SourceManager& s, syntax::Diagnostics& d, syntax::ParseLimits l)
        : sources(s), diags(d), limits(l) {}

    ast::ClassDefPtr owner_top_level(std::string_view name) { return owner->top_level(name); }
    ast::ClassDefPtr owner_folder_member(const ast::ClassDef& cls, std::string_view name) {
        return owner->folder_member(cls, name);
    }

    void register_tree(const ast::ClassDefPtr& def, const std::string& qualified, int root,
                       const std::string& folder);
    void report_read_error(const std::string& path, ReadError error);
    ast::ClassDefPtr probe(int root, const std::string& dir, std::string_view name,
                           const std::string& parent);
    ast::ClassDefPtr load_library_file(int root, const std::string& rel, std::string_view name,
                                       const std::string& parent, bool package_file,
                                       const std::string& folder);
    bool add_user_text(const std::string& path, std::string text);
    ast::ClassDefPtr find_member(const ast::ClassDefPtr& cls, std::string_view name);
    std::vector<std::string> member_names_of_folder(int root, const std::string& folder);
    int embedded_root(const std::string& prefix);
};

void Library::Impl::register_tree(const ast::ClassDefPtr& def, const std::string& qualified,
                                  int root, const std::string& folder) {
    if (!def) return;
    auto node = std::make_unique<ClassNode>();
    node->qualified = qualified;
    node->def = def;
    node->root = root;
    node->folder = folder;
    def_to_node[def.get()] = node.get();
    nodes.push_back(std::move(node));
    // Nested classes get their qualified names too; the parser bounds the nesting depth.
    for (const ast::ElementPtr& e : def->elements)
        if (e && e->kind == ast::ElementKind::Class && e->class_def)
            register_tree(e->class_def, dotted(qualified, e->class_def->name.text), -1, "");
}

void Library::Impl::report_read_error(const std::string& path, ReadError error) {
    switch (error) {
    case ReadError::None: break;
    case ReadError::NotFound:
        diags.error("L001", {}, fmt::format("cannot read `{}`: no such file", path));
        break;
    case ReadError::IsFolder:
        diags.error("L002", {}, fmt::format("cannot read `{}`: it is a folder, not a file", path));
        diags.note({}, "a folder of classes is given with `--lib DIR` or in `LBRM_PATH`");
        break;
    case ReadError::TooLarge:
        diags.error("L003", {},
                    fmt::format("cannot read `{}`: larger than the source size limit of {} bytes",
                                path, limits.max_source_bytes));
        break;
    case ReadError::Unreadable:
        diags.error("L001", {}, fmt::format("cannot read `{}`: permission denied or I/O error",
                                            path));
        break;
    }
}

ast::ClassDefPtr Library::Impl::probe(int root, const std::string& dir, std::string_view name,
                                      const std::string& parent) {
    if (!usable_as_file_name(name)) return nullptr;
    const FolderTree& tree = roots[static_cast<std::size_t>(root)];
    std::string n(name);
    std::vector<std::string> found;  // relative paths of the candidate files
    std::string folder = join_rel(dir, n);
    for (const char* ext : {".lbr", ".mo"}) {
        std::string rel = folder + ext;
        if (tree.kind(rel) == EntryKind::File) found.push_back(rel);
    }
    std::size_t plain_files = found.size();
    if (tree.kind(folder) == EntryKind::Folder) {
        for (const char* pkg : {"package.lbr", "package.mo"}) {
            std::string rel = join_rel(folder, pkg);
            if (tree.kind(rel) == EntryKind::File) found.push_back(rel);
        }
    }
    if (found.empty()) return nullptr;
    if (found.size() > 1) {
        diags.error("L010", {},
                    fmt::format("class `{}` is stored twice: `{}` and `{}`", dotted(parent, name),
                                tree.display_path(found[0]), tree.display_path(found[1])));
        diags.note({}, "keep one of them; the first is used");
    }
    bool package_file = plain_files == 0;
    return load_library_file(root, found[0], name, parent, package_file,
                             package_file ? folder : std::string());
}

ast::ClassDefPtr Library::Impl::load_library_file(int root, const std::string& rel,
                                                  std::string_view name,
                                                  const std::string& parent, bool package_file,
                                                  const std::string& folder) {
    const FolderTree& tree = roots[static_cast<std::size_t>(root)];
    std::string path = tree.display_path(rel);
    ReadError error = ReadError::None;
    std::optional<std::string> text = tree.read(rel, limits.max_source_bytes, error);
    if (!text) {
        report_read_error(path, error);
        return nullptr;
    }
    std::uint32_t id = sources.add(path, std::move(*text));
    ast::StoredDefinition sd = syntax::parse_file(sources, id, diags, limits);

    std::string within = join_names(sd.within);
    if (sd.has_within && within != parent) {
        syntax::Span span{id, 0, 0};
        if (!sd.within.empty())
            span = syntax::Span::cover(sd.within.front().span, sd.within.back().span);
        else if (auto pos = sources.file(id).text().find("within"); pos != std::string::npos)
            span = syntax::Span{id, static_cast<std::uint32_t>(pos),
                                static_cast<std::uint32_t>(pos + 6)};
        std::string place = parent.empty() ? std::string("the top level of its library folder")
                                           : fmt::format("package `{}`", parent);
        diags.error("L008", span,
                    fmt::format("`within {};` does not match the file's place in the library, "
                                "which is {}",
                                within, place));
        diags.note({}, parent.empty() ? std::string("write `within;` or no within clause")
                                      : fmt::format("write `within {};`", parent));
    }
    if (sd.classes.empty()) {
        diags.error("L006", syntax::Span{id, 0, 0},
                    fmt::format("library file `{}` holds no class; it must define `{}`", path,
                                name));
        return nullptr;
    }
    if (sd.classes.size() > 1) {
        const ast::ClassDefPtr& second = sd.classes[1];
        diags.error("L006", second ? second->name.span : syntax::Span{id, 0, 0},
                    fmt::format("library file `{}` holds {} classes; a file in a library folder "
                                "holds exactly one",
                                path, sd.classes.size()));
        diags.note({}, "move each further class into its own file beside it");
    }
    ast::ClassDefPtr cls = sd.classes.front();
    if (!cls) return nullptr;
    if (cls->name.text != name) {
        if (package_file)
            diags.error("L007", cls->name.span,
                        fmt::format("`{}` defines class `{}`, but its folder is named `{}`", path,
                                    cls->name.text, name));
        else
            diags.error("L007", cls->name.span,
                        fmt::format("class `{}` is in file `{}`; a library file is named after "
                                    "its class",
                                    cls->name.text, path));
        diags.note({}, fmt::format("rename the class to `{}` or the {} to `{}`", name,
                                   package_file ? "folder" : "file", cls->name.text));
        return nullptr;
    }
    if (package_file && cls->restriction != ast::Restriction::Package) {
        diags.error("L009", cls->name.span,
                    fmt::format("`{}` defines a {}; the package file of a folder defines a "
                                "package",
                                path, ast::restriction_keyword(cls->restriction)));
        return nullptr;
    }
    register_tree(cls, dotted(parent, name), package_file ? root : -1, folder);
    return cls;
}

bool Library::Impl::add_user_text(const std::string& path, std::string text) {
    std::size_t errors_before = diags.error_count();
    std::uint32_t id = sources.add(path, std::move(text));
    ast::StoredDefinition sd = syntax::parse_file(sources, id, diags, limits);
    bool ok = diags.error_count() == errors_before;
    if (ok && sd.classes.empty()) {
        diags.error("L005", syntax::Span{id, 0, 0}, fmt::format("`{}` holds no class", path));
        diags.note({}, "a model file holds at least one class, e.g. `model M ... end M;`");
        ok = false;
    }
    std::string within = join_names(sd.within);
    std::vector<std::string>& names = file_to_classes[path];
    for (const ast::ClassDefPtr& cls : sd.classes) {
        if (!cls) continue;
        std::string q = dotted(within, cls->name.text);
        auto& table = within.empty() ? user_top : user_within;
        const std::string& key = within.empty() ? cls->name.text : q;
        if (auto it = table.find(key); it != table.end() && it->second) {
            diags.error("L011", cls->name.span, fmt::format("class `{}` is defined twice", q));
            diags.note(it->second->name.span, "previous definition");
            ok = false;
            continue;
        }
        table[key] = cls;
        register_tree(cls, q, -1, "");
        names.push_back(q);
    }
    if (!within.empty()) {
        // The package named by `within` must exist, or every class of the file is unreachable.
        ast::ClassDefPtr pkg;
        for (std::size_t i = 0; i < sd.within.size(); ++i) {
            pkg = i == 0 ? owner_top_level(sd.within[0].text) : find_member(pkg, sd.within[i].text);
            if (!pkg) {
                std::string missing;
                for (std::size_t k = 0; k <= i; ++k) missing = dotted(missing, sd.within[k].text);
                diags.error("L012", sd.within[i].span,
                            fmt::format("package `{}` of the within clause is not in the library",
                                        missing));
                diags.note({}, "the library is the embedded stdlib, the folders of `LBRM_PATH` "
                               "and the `--lib` folders");
                ok = false;
                break;
            }
        }
    }
    return ok;
}

ast::ClassDefPtr Library::Impl::find_member(const ast::ClassDefPtr& cls, std::string_view name) {
    if (!cls) return nullptr;
    for (const ast::ElementPtr& e : cls->elements)
        if (e && e->kind == ast::ElementKind::Class && e->class_def &&
            e->class_def->name.text == name)
            return e->class_def;
    return owner_folder_member(*cls, name);
}

std::vector<std::string> Library::Impl::member_names_of_folder(int root,
                                                               const std::string& folder) {
    const FolderTree& tree = roots[static_cast<std::size_t>(root)];
    std::vector<std::string> stored;  // every member stored as a file or folder
    for (const std::string& entry : tree.list(folder)) {
        std::string cls;
        std::string rel = join_rel(folder, entry);
        if (is_class_file_name(entry, cls)) {
            if (tree.kind(rel) == EntryKind::File) stored.push_back(cls);
        } else if (tree.kind(rel) == EntryKind::Folder &&
                   (tree.kind(join_rel(rel, "package.lbr")) == EntryKind::File ||
                    tree.kind(join_rel(rel, "package.mo")) == EntryKind::File)) {
            stored.push_back(entry);
        }
    }
    std::set<std::string> stored_set(stored.begin(), stored.end());
    std::vector<std::string> names;
    std::set<std::string> seen;
    // package.order first (names it lists that are not stored are classes of package.lbr)
    std::string order_rel = join_rel(folder, "package.order");
    if (tree.kind(order_rel) == EntryKind::File) {
        ReadError error = ReadError::None;
        if (auto text = tree.read(order_rel, limits.max_source_bytes, error)) {
            std::size_t pos = 0;
            while (pos <= text->size()) {
                std::size_t end = text->find('\n', pos);
                if (end == std::string::npos) end = text->size();
                std::string line = text->substr(pos, end - pos);
                while (!line.empty() && (line.back() == '\r' || line.back() == ' ' ||
                                         line.back() == '\t'))
                    line.pop_back();
                std::size_t first = line.find_first_not_of(" \t");
                if (first != std::string::npos) line = line.substr(first);
                else line.clear();
                if (!line.empty() && stored_set.count(line) && seen.insert(line).second)
                    names.push_back(line);
                pos = end + 1;
            }
        } else {
            report_read_error(tree.display_path(order_rel), error);
        }
    }
    for (const std::string& n : stored)
        if (seen.insert(n).second) names.push_back(n);
    return names;
}

int Library::Impl::embedded_root(const std::string& prefix) {
    for (std::size_t i = 0; i < roots.size(); ++i)
        if (roots[i].is_embedded() && roots[i].location() == prefix) return static_cast<int>(i);
    roots.push_back(FolderTree::embedded(prefix));
    root_only_name.emplace_back();
    return static_cast<int>(roots.size() - 1);
}

// ---------------------------------------------------------------------------------------------

Library::Library(syntax::SourceManager& sources, syntax::Diagnostics& diags,
                 syntax::ParseLimits limits)
    : impl_(std::make_unique<Impl>(sources, diags, limits)), sources_(sources), diags_(diags) {
    impl_->owner = this;
}

Library::~Library() = default;

void Library::add_embedded(std::string virtual_path, std::string text) {
    std::size_t slash = virtual_path.find('/');
    if (slash == std::string::npos || slash == 0) {
        impl_->add_user_text(virtual_path, std::move(text));
        return;
    }
    int root = impl_->embedded_root(virtual_path.substr(0, slash));
    impl_->roots[static_cast<std::size_t>(root)].add_file(virtual_path.substr(slash + 1),
                                                          std::move(text));
    impl_->top_cache.clear();  // a new file may define a class looked up (and missed) before
    impl_->member_cache.clear();
}

void Library::add_directory(const std::string& dir) {
    namespace fs = std::filesystem;
    FolderTree tree = FolderTree::disk(dir);
    EntryKind kind = tree.kind("");
    if (kind == EntryKind::None) {
        diags_.error("L013", {}, fmt::format("library folder `{}` does not exist", dir));
        return;
    }
    if (kind != EntryKind::Folder) {
        diags_.error("L013", {}, fmt::format("library folder `{}` is not a folder", dir));
        diags_.note({}, "a model file is named without `--lib`: `lbrm check FILE`");
        return;
    }
    std::string only;
    // A package folder given directly (`--lib .../Lbrm`): use its parent, for that class only.
    if (tree.kind("package.lbr") == EntryKind::File || tree.kind("package.mo") == EntryKind::File) {
        std::error_code ec;
        fs::path p = fs::weakly_canonical(fs::path(dir), ec);
        if (ec) p = fs::path(dir);
        if (p.filename().empty()) p = p.parent_path();
        only = p.filename().string();
        tree = FolderTree::disk(p.parent_path().string());
    }
    impl_->roots.push_back(std::move(tree));
    impl_->root_only_name.push_back(only);
    impl_->top_cache.clear();
    impl_->member_cache.clear();
}

bool Library::add_file(const std::string& path) {
    ReadError error = ReadError::None;
    std::optional<std::string> text =
        read_disk_file(path, impl_->limits.max_source_bytes, error);
    if (!text) {
        impl_->report_read_error(path, error);
        return false;
    }
    return impl_->add_user_text(path, std::move(*text));
}

ast::ClassDefPtr Library::top_level(std::string_view name) {
    if (auto it = impl_->user_top.find(name); it != impl_->user_top.end()) return it->second;
    if (auto it = impl_->top_cache.find(name); it != impl_->top_cache.end()) return it->second;
    ast::ClassDefPtr found;
    for (std::size_t r = 0; r < impl_->roots.size() && !found; ++r) {
        const std::string& only = impl_->root_only_name[r];
        if (!only.empty() && only != name) continue;
        found = impl_->probe(static_cast<int>(r), "", name, "");
    }
    impl_->top_cache.emplace(std::string(name), found);
    return found;
}

ast::ClassDefPtr Library::folder_member(const ast::ClassDef& package, std::string_view name) {
    auto node_it = impl_->def_to_node.find(&package);
    if (node_it == impl_->def_to_node.end()) return nullptr;
    const ClassNode& node = *node_it->second;
    std::string q = dotted(node.qualified, name);
    if (auto it = impl_->user_within.find(q); it != impl_->user_within.end()) return it->second;
    if (node.root < 0) return nullptr;
    if (auto it = impl_->member_cache.find(q); it != impl_->member_cache.end()) return it->second;
    ast::ClassDefPtr found = impl_->probe(node.root, node.folder, name, node.qualified);
    impl_->member_cache.emplace(q, found);
    return found;
}

std::vector<std::string> Library::folder_member_names(const ast::ClassDef& package) {
    auto node_it = impl_->def_to_node.find(&package);
    if (node_it == impl_->def_to_node.end()) return {};
    const ClassNode& node = *node_it->second;
    std::vector<std::string> names;
    if (node.root >= 0) names = impl_->member_names_of_folder(node.root, node.folder);
    std::string prefix = node.qualified + ".";
    for (auto it = impl_->user_within.lower_bound(prefix); it != impl_->user_within.end(); ++it) {
        if (it->first.compare(0, prefix.size(), prefix) != 0) break;
        std::string rest = it->first.substr(prefix.size());
        if (rest.find('.') == std::string::npos &&
            std::find(names.begin(), names.end(), rest) == names.end())
            names.push_back(rest);
    }
    return names;
}

std::vector<std::string> Library::top_level_names() {
    std::vector<std::string> names;
    std::set<std::string> seen;
    for (const auto& [name, cls] : impl_->user_top)
        if (seen.insert(name).second) names.push_back(name);
    for (std::size_t r = 0; r < impl_->roots.size(); ++r) {
        const std::string& only = impl_->root_only_name[r];
        for (const std::string& n : impl_->member_names_of_folder(static_cast<int>(r), ""))
            if ((only.empty() || only == n) && seen.insert(n).second) names.push_back(n);
    }
    return names;
}

std::vector<std::string> Library::classes_of_file(const std::string& path) const {
    auto it = impl_->file_to_classes.find(path);
    if (it == impl_->file_to_classes.end()) return {};
    return it->second;
}

std::string Library::qualified_name(const ast::ClassDef& cls) const {
    auto it = impl_->def_to_node.find(&cls);
    if (it == impl_->def_to_node.end()) return cls.name.text;
    return it->second->qualified;
}

}  // namespace lbrm::library
