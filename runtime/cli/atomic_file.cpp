#include "runtime/cli/atomic_file.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <unistd.h>

namespace lbrm::cli {

std::string write_file_atomically(const std::string& path,
                                  const std::function<void(std::ostream&)>& write) {
    std::string tmp = fmt::format("{}.tmp-{}", path, static_cast<long>(::getpid()));
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) return fmt::format("cannot write `{}`: {}", path, std::strerror(errno));
        write(out);
        out.flush();
        if (!out) {
            int err = errno;
            std::remove(tmp.c_str());
            return fmt::format("cannot write `{}`: {}", path, std::strerror(err));
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        int err = errno;
        std::remove(tmp.c_str());
        return fmt::format("cannot write `{}`: {}", path, std::strerror(err));
    }
    return "";
}

}  // namespace lbrm::cli
