// The platform layer in standard C++ alone: no memory advice, files read
// through std::FILE, temporary files named at random and opened exclusively.
#include "platform/platform.hpp"

#include "glint/error.hpp"

#include <random>
#include <system_error>

namespace glint::platform {

void advise_huge_pages(const void*, std::size_t) noexcept {}

bool releases_pages() noexcept { return false; }

void release_pages(const void*, std::size_t) noexcept {}

SequentialFile::SequentialFile(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    error_ = "cannot open file";
    return;
  }
  if (!std::filesystem::is_regular_file(status)) {
    error_ = "not a regular file";
    return;
  }
  std::FILE* f = std::fopen(path.string().c_str(), "rb");
  if (!f) {
    error_ = "cannot open file";
    return;
  }
  handle_ = reinterpret_cast<std::intptr_t>(f);
  const auto size = std::filesystem::file_size(path, ec);
  size_ = ec ? 0 : static_cast<std::uint64_t>(size);
}

SequentialFile::~SequentialFile() {
  if (handle_ != -1) std::fclose(reinterpret_cast<std::FILE*>(handle_));
}

std::ptrdiff_t SequentialFile::read(char* to, std::size_t n) noexcept {
  if (error_) return -1;
  auto* f = reinterpret_cast<std::FILE*>(handle_);
  const std::size_t got = std::fread(to, 1, n, f);
  if (got == 0 && std::ferror(f)) return -1;
  return static_cast<std::ptrdiff_t>(got);
}

std::FILE* create_temporary(const std::filesystem::path& path, std::string& name) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::random_device device;
  std::mt19937_64 random(device());
  for (int attempt = 0; attempt < 100; ++attempt) {
    char suffix[17];
    std::snprintf(suffix, sizeof suffix, "%016llx", static_cast<unsigned long long>(random()));
    name = (dir / ("." + path.filename().string() + "." + suffix)).string();
    // "x": fails where the file exists, so no other writer's file is taken.
    if (std::FILE* f = std::fopen(name.c_str(), "wbx")) return f;
    std::error_code ec;
    if (!std::filesystem::exists(name, ec)) return nullptr;  // not a name clash: the folder refuses
  }
  return nullptr;
}

bool writable_directory(const std::filesystem::path& dir) {
  // The one way standard C++ can tell: make a file there, then remove it.
  std::string name;
  std::FILE* f = create_temporary(dir / "probe", name);
  if (!f) return false;
  std::fclose(f);
  std::remove(name.c_str());
  return true;
}

bool is_terminal(std::FILE*) noexcept { return false; }

std::vector<std::string> glob(const std::string& pattern) {
  if (pattern.find_first_of("*?[") != std::string::npos)
    throw InputError(pattern, "file name patterns need the posix platform layer; name each file");
  std::error_code ec;
  if (!std::filesystem::exists(pattern, ec)) return {};
  return {pattern};
}

std::string run_isolated(const std::function<std::string()>& work, double, std::size_t, const std::string&) {
  return work();
}

bool isolates() noexcept { return false; }

}  // namespace glint::platform
