// The class library: every top-level class a model can name, and where its text lives.
//
// Sources, in lookup order: the stdlib embedded in the binary, then the folders of `LBRM_PATH`,
// then `--lib DIR` folders, and the files named on the command line. A folder holds top-level
// classes as `X.lbr` / `X.mo` files or as package folders `X/package.lbr` (or `package.mo`) whose
// members are further files and folders, ordered by `package.order`, as Modelica 13.4 describes.
// Files are parsed on first use only, so naming one class of a large library reads a few files.
#pragma once

#include "lang/syntax/ast.hpp"
#include "lang/syntax/diagnostics.hpp"
#include "lang/syntax/parser.hpp"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace lbrm::library {

class Library {
public:
    Library(syntax::SourceManager& sources, syntax::Diagnostics& diags,
            syntax::ParseLimits limits = {});
    ~Library();
    Library(const Library&) = delete;
    Library& operator=(const Library&) = delete;

    /// An in-memory file (the embedded stdlib); `virtual_path` is what diagnostics print. The
    /// part after its first `/` places it in an in-memory folder named by the part before
    /// (`stdlib/Lbrm/package.lbr` is `Lbrm/package.lbr` of folder `stdlib`), which behaves like
    /// a folder on disk; a path without `/` is a file of top-level classes, like add_file.
    void add_embedded(std::string virtual_path, std::string text);
    /// A folder of top-level classes and package folders, read on demand.
    void add_directory(const std::string& dir);
    /// A file named by the user: parsed now; its classes are top-level or, with `within P;`,
    /// members of package P. Returns false (with a diagnostic) if unreadable or not parsable.
    /// Its classes are found before the folders' classes of the same name (as a tool that loads
    /// a file replaces what it had loaded).
    bool add_file(const std::string& path);

    /// Top-level class `name`, loading it on first use; null if there is none.
    ast::ClassDefPtr top_level(std::string_view name);
    /// A member class of `package` that is stored as its own file or folder inside the package's
    /// folder (members written inside package.lbr are in the ClassDef itself); null if none.
    ast::ClassDefPtr folder_member(const ast::ClassDef& package, std::string_view name);
    /// All member names of a folder package, package.order first (for wildcard imports).
    std::vector<std::string> folder_member_names(const ast::ClassDef& package);
    std::vector<std::string> top_level_names();

    /// The fully qualified names of the classes of a file passed to add_file, in order.
    std::vector<std::string> classes_of_file(const std::string& path) const;
    /// The fully qualified name of a class known to the library (for messages and flat names).
    std::string qualified_name(const ast::ClassDef& cls) const;

    syntax::SourceManager& sources() { return sources_; }
    syntax::Diagnostics& diagnostics() { return diags_; }

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    syntax::SourceManager& sources_;
    syntax::Diagnostics& diags_;
};

}  // namespace lbrm::library
