// The model a command works on: the library path, the file, and the class chosen from it.
//
// Library path (lookup order): the stdlib embedded in the binary, the folders of `LBRM_PATH`
// (separated by `:`), then each `--lib DIR`. The class: `--class NAME` (a class of the file, by
// simple or qualified name, or any library class by qualified name), else the only non-package
// class of the file (if several, the only model/block/class among them), else the class named
// like the file (`arm.lbr` -> `arm`); otherwise an error listing the candidates.
#pragma once

#include "lang/library/library.hpp"
#include "lang/syntax/diagnostics.hpp"

#include <optional>
#include <string>
#include <vector>

namespace lbrm::cli {

struct ModelInput {
    std::string file;
    std::optional<std::string> class_name;
    std::vector<std::string> lib_dirs;
    std::optional<std::string> lbrm_path;
    bool embedded_stdlib = true;
};

/// Adds the embedded stdlib, `LBRM_PATH` and the `--lib` folders to `lib` (missing `LBRM_PATH`
/// folders are warnings, missing `--lib` folders errors).
void setup_library_path(library::Library& lib, syntax::Diagnostics& diags,
                        const ModelInput& input);

/// Reads the file and chooses the class; the qualified class name, or nullopt after an error.
std::optional<std::string> load_model(library::Library& lib, syntax::Diagnostics& diags,
                                      const ModelInput& input);

/// The class choice alone (the file already added to `lib`).
std::optional<std::string> choose_class(library::Library& lib, syntax::Diagnostics& diags,
                                        const std::string& file,
                                        const std::optional<std::string>& class_name);

/// A class by qualified name through the library (top level, then members); null if none.
ast::ClassDefPtr find_qualified(library::Library& lib, const std::string& qualified);

}  // namespace lbrm::cli
