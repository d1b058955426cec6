// Files the CLI writes (files.hpp).
#include "files.hpp"

#include <fstream>
#include <stdexcept>

namespace rovis::cli {

void write_atomically(const std::filesystem::path& path, const std::string& content) {
  std::string name = path.filename().string();
  name.insert(0, 1, '.');
  name.append(".partial");
  const std::filesystem::path partial = path.parent_path() / name;
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out << content;
    if (!out.flush()) {
      out.close();
      std::error_code ignored;
      std::filesystem::remove(partial, ignored);
      throw std::runtime_error("cannot write " + path.string());
    }
  }
  std::filesystem::rename(partial, path);
}

}  // namespace rovis::cli
