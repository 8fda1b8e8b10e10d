// The platform layer on POSIX systems.
#include "platform/platform.hpp"

#include <fcntl.h>
#include <glob.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>

#include "glint/error.hpp"

#include <algorithm>

namespace glint::platform {
namespace {

constexpr std::uintptr_t huge_page = std::uintptr_t{2} << 20;
constexpr std::uintptr_t page = 4096;

}  // namespace

void advise_huge_pages([[maybe_unused]] const void* p, [[maybe_unused]] std::size_t bytes) noexcept {
#ifdef MADV_HUGEPAGE
  const auto first = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t begin = (first + huge_page - 1) & ~(huge_page - 1), end = (first + bytes) & ~(huge_page - 1);
  if (begin < end) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

bool releases_pages() noexcept { return true; }

void release_pages(const void* p, std::size_t bytes) noexcept {
  const auto first = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t begin = (first + page - 1) & ~(page - 1), end = (first + bytes) & ~(page - 1);
  if (begin < end) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_DONTNEED);
}

SequentialFile::SequentialFile(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    error_ = "cannot open file";
    return;
  }
  handle_ = fd;
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    error_ = "not a regular file";
    return;
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
#ifdef POSIX_FADV_SEQUENTIAL
  ::posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL);
#endif
}

SequentialFile::~SequentialFile() {
  if (handle_ >= 0) ::close(static_cast<int>(handle_));
}

std::ptrdiff_t SequentialFile::read(char* to, std::size_t n) noexcept {
  if (error_) return -1;
  for (;;) {
    const ssize_t got = ::read(static_cast<int>(handle_), to, n);
    if (got >= 0 || errno != EINTR) return got;
  }
}

std::FILE* create_temporary(const std::filesystem::path& path, std::string& name) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  name = (dir / ("." + path.filename().string() + ".XXXXXX")).string();
  const int fd = ::mkstemp(name.data());
  if (fd < 0) return nullptr;
  std::FILE* f = ::fdopen(fd, "wb");
  if (!f) {
    ::close(fd);
    std::remove(name.c_str());
  }
  return f;
}

bool writable_directory(const std::filesystem::path& dir) { return ::access(dir.c_str(), W_OK | X_OK) == 0; }

bool is_terminal(std::FILE* f) noexcept { return ::isatty(::fileno(f)) == 1; }

std::vector<std::string> glob(const std::string& pattern) {
  glob_t found{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &found);
  std::vector<std::string> out;
  if (rc == 0)
    for (std::size_t i = 0; i < found.gl_pathc; ++i) out.emplace_back(found.gl_pathv[i]);
  ::globfree(&found);
  if (rc != 0 && rc != GLOB_NOMATCH) throw InputError(pattern, "cannot expand the pattern (a folder cannot be read)");
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace glint::platform
