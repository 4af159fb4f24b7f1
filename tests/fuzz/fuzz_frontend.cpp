// libFuzzer target for the whole front end: any bytes are parsed as a user file and its first
// class is flattened (lookup, modifiers, evaluation, connections, balance), with small limits.
// It must never crash, hang or overflow the stack; the diagnostics must render.
#include "lang/flatten/flatten.hpp"
#include "lang/library/library.hpp"

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace lbrm;
    syntax::ParseLimits limits;
    limits.max_source_bytes = 1u << 16;
    limits.max_nesting = 40;
    limits.max_expression_depth = 200;
    limits.max_literal_bytes = 4096;
    limits.max_identifier_bytes = 256;
    flatten::FlattenLimits flat_limits;
    flat_limits.max_scalars = 20'000;  // keeps one input's work small, so hangs stand out
    flat_limits.max_instance_depth = 20;

    syntax::SourceManager sources;
    syntax::Diagnostics diags(sources, 20);
    library::Library lib(sources, diags, limits);
    lib.add_embedded("fuzz.mo", std::string(reinterpret_cast<const char*>(data), size));
    std::ostringstream out;
    for (const std::string& name : lib.classes_of_file("fuzz.mo")) {
        if (auto model = flatten::flatten_class(lib, name, diags, flat_limits)) {
            flatten::print_flat(*model, out);
            flatten::count(*model);
        }
        break;  // the first class only: one flatten per input keeps executions fast
    }
    diags.render(out);
    return 0;
}
