// Library: folders read on demand, the embedded stdlib as a folder, package.order, within and
// file-name checks, user files with `within`, and the L-coded diagnostics for bad paths.
#include "lang/library/library.hpp"

#include "tests/unit/temp_dir.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace fs = std::filesystem;
using namespace lbrm;

namespace {

struct TempDir : lbrm::test::TempDir {
    TempDir() : lbrm::test::TempDir("lib_test") {}
};

struct Fixture {
    syntax::SourceManager sources;
    syntax::Diagnostics diags{sources};
    library::Library lib{sources, diags};

    std::string rendered() const {
        std::ostringstream out;
        diags.render(out);
        return out.str();
    }
    bool has_code(const std::string& code) const {
        for (const auto& d : diags.all())
            if (d.code == code) return true;
        return false;
    }
};

ast::ClassDefPtr member(library::Library& lib, const ast::ClassDefPtr& cls,
                        const std::string& name) {
    if (!cls) return nullptr;
    for (const auto& e : cls->elements)
        if (e && e->kind == ast::ElementKind::Class && e->class_def &&
            e->class_def->name.text == name)
            return e->class_def;
    return lib.folder_member(*cls, name);
}

}  // namespace

TEST_CASE("a folder package is read on demand, with nested files and package.order") {
    TempDir dir;
    dir.write("P/package.lbr", "within;\npackage P\n  model Inline end Inline;\nend P;\n");
    dir.write("P/package.order", "Z\nInline\nA\n");
    dir.write("P/A.lbr", "within P;\nmodel A Real x; equation x = 1; end A;\n");
    dir.write("P/Z.mo", "within P;\nmodel Z end Z;\n");
    dir.write("P/Sub/package.lbr", "within P;\npackage Sub end Sub;\n");
    dir.write("P/Sub/B.lbr", "within P.Sub;\nmodel B end B;\n");
    dir.write("P/notes.txt", "not a class");
    Fixture f;
    f.lib.add_directory(dir.path.string());
    ast::ClassDefPtr p = f.lib.top_level("P");
    REQUIRE(p);
    CHECK(f.lib.qualified_name(*p) == "P");
    CHECK(f.sources.size() == 2);  // only P/package.lbr has been read
    ast::ClassDefPtr a = f.lib.folder_member(*p, "A");
    REQUIRE(a);
    CHECK(f.lib.qualified_name(*a) == "P.A");
    CHECK(f.lib.folder_member(*p, "Z"));
    CHECK_FALSE(f.lib.folder_member(*p, "Inline"));  // written inside package.lbr
    CHECK_FALSE(f.lib.folder_member(*p, "notes"));
    ast::ClassDefPtr b = member(f.lib, member(f.lib, p, "Sub"), "B");
    REQUIRE(b);
    CHECK(f.lib.qualified_name(*b) == "P.Sub.B");
    ast::ClassDefPtr inl = member(f.lib, p, "Inline");
    REQUIRE(inl);
    CHECK(f.lib.qualified_name(*inl) == "P.Inline");
    // package.order first (without the inline class), then the rest alphabetically
    CHECK(f.lib.folder_member_names(*p) == std::vector<std::string>{"Z", "A", "Sub"});
    CHECK(f.lib.top_level_names() == std::vector<std::string>{"P"});
    CHECK_FALSE(f.lib.top_level("Missing"));
    CHECK_FALSE(f.lib.top_level("../P"));
    CHECK_FALSE(f.diags.has_errors());
}

TEST_CASE("the embedded stdlib behaves like a folder") {
    Fixture f;
    f.lib.add_embedded("stdlib/Lib/package.lbr", "package Lib end Lib;");
    f.lib.add_embedded("stdlib/Lib/M.lbr", "within Lib; model M end M;");
    f.lib.add_embedded("stdlib/Top.lbr", "model Top end Top;");
    ast::ClassDefPtr lib = f.lib.top_level("Lib");
    REQUIRE(lib);
    ast::ClassDefPtr m = f.lib.folder_member(*lib, "M");
    REQUIRE(m);
    CHECK(f.lib.qualified_name(*m) == "Lib.M");
    CHECK(f.sources.file(m->name.span.file).path() == "stdlib/Lib/M.lbr");
    CHECK(f.lib.top_level("Top"));
    CHECK(f.lib.top_level_names() == std::vector<std::string>{"Lib", "Top"});
    CHECK_FALSE(f.diags.has_errors());
}

TEST_CASE("an embedded file without a folder is a file of top-level classes") {
    Fixture f;
    f.lib.add_embedded("test.lbr", "model A end A; model B end B;");
    CHECK(f.lib.top_level("A"));
    CHECK(f.lib.top_level("B"));
    CHECK(f.lib.classes_of_file("test.lbr") == std::vector<std::string>{"A", "B"});
}

TEST_CASE("earlier folders win; a package folder given directly is used through its parent") {
    TempDir one, two;
    one.write("A.lbr", "model A Real first; end A;");
    two.write("A.lbr", "model A Real second; end A;");
    two.write("Q/package.lbr", "package Q end Q;");
    Fixture f;
    f.lib.add_directory(one.path.string());
    f.lib.add_directory((two.path / "Q").string());
    ast::ClassDefPtr a = f.lib.top_level("A");
    REQUIRE(a);
    REQUIRE(a->elements.size() == 1);
    CHECK(a->elements[0]->name.text == "first");
    CHECK(f.lib.top_level("Q"));
    CHECK_FALSE(f.diags.has_errors());
}

TEST_CASE("a library file named unlike its class is an error naming both") {
    TempDir dir;
    dir.write("Wrong.lbr", "model Right end Right;");
    Fixture f;
    f.lib.add_directory(dir.path.string());
    CHECK_FALSE(f.lib.top_level("Wrong"));
    CHECK(f.has_code("L007"));
    CHECK(f.rendered().find("class `Right` is in file") != std::string::npos);
}

TEST_CASE("a library file with two classes is an error") {
    TempDir dir;
    dir.write("Two.lbr", "model Two end Two;\nmodel Other end Other;\n");
    Fixture f;
    f.lib.add_directory(dir.path.string());
    CHECK(f.lib.top_level("Two"));
    CHECK(f.has_code("L006"));
}

TEST_CASE("a within clause that does not match the folder is an error") {
    TempDir dir;
    dir.write("P/package.lbr", "package P end P;");
    dir.write("P/A.lbr", "within Q;\nmodel A end A;");
    Fixture f;
    f.lib.add_directory(dir.path.string());
    ast::ClassDefPtr p = f.lib.top_level("P");
    REQUIRE(p);
    f.lib.folder_member(*p, "A");
    CHECK(f.has_code("L008"));
    CHECK(f.rendered().find("write `within P;`") != std::string::npos);
}

TEST_CASE("package.lbr must define a package named like the folder") {
    TempDir dir;
    dir.write("P/package.lbr", "model P end P;");
    dir.write("R/package.lbr", "package S end S;");
    Fixture f;
    f.lib.add_directory(dir.path.string());
    CHECK_FALSE(f.lib.top_level("P"));
    CHECK(f.has_code("L009"));
    CHECK_FALSE(f.lib.top_level("R"));
    CHECK(f.has_code("L007"));
}

TEST_CASE("a class stored twice in one folder is an error") {
    TempDir dir;
    dir.write("A.lbr", "model A end A;");
    dir.write("A.mo", "model A end A;");
    Fixture f;
    f.lib.add_directory(dir.path.string());
    CHECK(f.lib.top_level("A"));
    CHECK(f.has_code("L010"));
}

TEST_CASE("user files: several classes, within a library package, classes_of_file") {
    TempDir dir;
    dir.write("lib/P/package.lbr", "package P end P;");
    std::string file = dir.write("m.lbr", "within P;\nmodel M end M;\nmodel N end N;\n");
    std::string plain = dir.write("plain.lbr", "model X end X;\npackage Y end Y;\n");
    Fixture f;
    f.lib.add_directory((dir.path / "lib").string());
    CHECK(f.lib.add_file(file));
    CHECK(f.lib.add_file(plain));
    CHECK(f.lib.classes_of_file(file) == std::vector<std::string>{"P.M", "P.N"});
    CHECK(f.lib.classes_of_file(plain) == std::vector<std::string>{"X", "Y"});
    ast::ClassDefPtr p = f.lib.top_level("P");
    REQUIRE(p);
    ast::ClassDefPtr m = f.lib.folder_member(*p, "M");
    REQUIRE(m);
    CHECK(f.lib.qualified_name(*m) == "P.M");
    CHECK(f.lib.folder_member_names(*p) == std::vector<std::string>{"M", "N"});
    CHECK(f.lib.top_level("X"));
    CHECK_FALSE(f.diags.has_errors());
}

TEST_CASE("a user file within a missing package is an error") {
    TempDir dir;
    std::string file = dir.write("m.lbr", "within Nowhere.Sub;\nmodel M end M;\n");
    Fixture f;
    CHECK_FALSE(f.lib.add_file(file));
    CHECK(f.has_code("L012"));
    CHECK(f.rendered().find("package `Nowhere`") != std::string::npos);
}

TEST_CASE("bad paths give L-coded diagnostics with the path") {
    TempDir dir;
    Fixture f;
    std::string missing = (dir.path / "nope.lbr").string();
    CHECK_FALSE(f.lib.add_file(missing));
    CHECK(f.has_code("L001"));
    CHECK(f.rendered().find(missing) != std::string::npos);
    CHECK_FALSE(f.lib.add_file(dir.path.string()));
    CHECK(f.has_code("L002"));
    f.lib.add_directory((dir.path / "no_such_folder").string());
    CHECK(f.has_code("L013"));
    std::string file = dir.write("f.lbr", "model F end F;");
    f.lib.add_directory(file);
    CHECK(f.rendered().find("is not a folder") != std::string::npos);
}

TEST_CASE("a file past the source size limit is refused before it is read whole") {
    TempDir dir;
    std::string big = dir.write("big.lbr", "model Big\n" + std::string(2000, ' ') + "end Big;\n");
    syntax::SourceManager sources;
    syntax::Diagnostics diags(sources);
    syntax::ParseLimits limits;
    limits.max_source_bytes = 1000;
    library::Library lib(sources, diags, limits);
    CHECK_FALSE(lib.add_file(big));
    REQUIRE(diags.all().size() == 1);
    CHECK(diags.all()[0].code == "L003");
}

TEST_CASE("an empty file holds no class") {
    TempDir dir;
    std::string empty = dir.write("empty.lbr", "");
    Fixture f;
    CHECK_FALSE(f.lib.add_file(empty));
    CHECK(f.diags.has_errors());
}

TEST_CASE("a class defined twice in user files is an error") {
    TempDir dir;
    std::string one = dir.write("one.lbr", "model A end A;");
    std::string two = dir.write("two.lbr", "model A end A;");
    Fixture f;
    CHECK(f.lib.add_file(one));
    CHECK_FALSE(f.lib.add_file(two));
    CHECK(f.has_code("L011"));
}
