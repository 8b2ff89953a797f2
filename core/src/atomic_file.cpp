#include "marssim/core/atomic_file.hpp"

#include <fstream>
#include <system_error>

#include "marssim/core/error.hpp"

namespace marssim::core {

void WriteFileAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path partial = path.string() + ".partial";
  {
    std::ofstream out(partial, std::ios::binary);
    out << text;
    if (!out.flush()) throw InputError(partial.string() + ": cannot write");
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);  // atomic within one file system (POSIX rename)
  if (ec) throw InputError(path.string() + ": cannot replace (" + ec.message() + ")");
}

}  // namespace marssim::core
