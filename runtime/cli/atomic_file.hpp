// Writing a result file atomically: the content goes to `<path>.tmp-<pid>` and is renamed over
// `path` only when complete, so a reader never sees a half-written file and a failed write leaves
// the previous file in place.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

namespace lbrm::cli {

/// Writes `path` through `write(stream)`; returns "" on success, else the reason (for an L001-style
/// error message: "cannot write `out.txt`: No space left on device").
std::string write_file_atomically(const std::string& path,
                                  const std::function<void(std::ostream&)>& write);

}  // namespace lbrm::cli
