// The platform layer on POSIX systems.
#include "platform/platform.hpp"

#include <fcntl.h>
#include <glob.h>
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cerrno>

#include "glint/error.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>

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

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool address_sanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool address_sanitizer = true;
#else
constexpr bool address_sanitizer = false;
#endif
#else
constexpr bool address_sanitizer = false;
#endif

// This process's address space in bytes (Linux's /proc; 0 where unknown).
std::size_t address_space() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0;
  statm >> pages;
  return pages * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}

bool write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w, n -= static_cast<std::size_t>(w);
  }
  return true;
}

}  // namespace

std::string run_isolated(const std::function<std::string()>& work, double seconds, std::size_t memory,
                         const std::string& name) {
  int fds[2];
  if (::pipe(fds) != 0) throw InputError(name, "cannot start the reader (no pipe)");
  const std::size_t limit = address_space() + memory;
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]), ::close(fds[1]);
    throw InputError(name, "cannot start the reader (fork failed)");
  }
  if (child == 0) {
    ::close(fds[0]);
    if (!address_sanitizer && limit > memory) {  // ASan's shadow memory needs room of its own
      const rlimit as{limit, limit};
      ::setrlimit(RLIMIT_AS, &as);
    }
    char status = 0;
    std::string out;
    try {
      out = work();
    } catch (const InputError& e) {
      status = 1, out = e.what();
    } catch (const std::bad_alloc&) {
      status = 1, out = "out of memory reading it (--max-memory)";
    } catch (const std::exception& e) {
      status = 1, out = e.what();
    } catch (...) {
      status = 1, out = "cannot read it";
    }
    const bool ok = write_all(fds[1], &status, 1) && write_all(fds[1], out.data(), out.size());
    ::_exit(ok ? 0 : 3);
  }
  ::close(fds[1]);
  std::string got;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  bool timed_out = false;
  char buffer[1 << 16];
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(child, SIGKILL);
  int wstatus = 0;
  while (::waitpid(child, &wstatus, 0) < 0 && errno == EINTR) {
  }
  if (timed_out)
    throw InputError(name, "not read in " + std::to_string(static_cast<int>(seconds)) +
                               " s: the reader was stopped (a damaged or hostile file)");
  if (WIFSIGNALED(wstatus))
    throw InputError(name, std::string("the reader crashed on this file (") + ::strsignal(WTERMSIG(wstatus)) +
                               "): a damaged or hostile file");
  if (!WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0 || got.empty())
    throw InputError(name, "the reader failed on this file (out of memory, or a damaged file)");
  if (got[0] == 1) throw InputError(name, got.substr(1));
  return got.substr(1);
}

bool isolates() noexcept { return true; }

}  // namespace glint::platform
