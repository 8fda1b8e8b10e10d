// Everything glint asks of the operating system beyond standard C++, in one
// place: memory advice for large buffers, sequential file reads, temporary
// files for atomic writes, file name patterns and terminal detection. (The teaching pictures'
// font is a build setting, GLINT_DEFAULT_FONT, and GLINT_FONT at run time.) Two
// implementations: posix.cpp (Linux, macOS, the BSDs) and portable.cpp (plain
// C++ for anything else, WebAssembly included); CMake's GLINT_PLATFORM picks
// one, and the test suite runs on both.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace glint::platform {

// Asks for [p, p + bytes) to be backed by huge pages where the system offers
// them (a hint: it spares a large buffer's first writes their page faults).
void advise_huge_pages(const void* p, std::size_t bytes) noexcept;

// Whether release_pages gives memory back (pages then read as zeros).
bool releases_pages() noexcept;
// Tells the system the whole pages inside [p, p + bytes) are no longer needed:
// they stop counting as memory in use and read as zeros if touched again, or,
// where the system cannot do that, keep their contents.
void release_pages(const void* p, std::size_t bytes) noexcept;

// A file read from start to end in large blocks.
class SequentialFile {
 public:
  // Opens path; error() says why that failed.
  explicit SequentialFile(const std::filesystem::path& path);
  ~SequentialFile();
  SequentialFile(const SequentialFile&) = delete;
  SequentialFile& operator=(const SequentialFile&) = delete;

  // Why the file cannot be read ("cannot open file", "not a regular file"),
  // or nullptr when it is open.
  const char* error() const noexcept { return error_; }
  // Its size in bytes when it was opened.
  std::uint64_t size() const noexcept { return size_; }
  // Reads up to n bytes into `to`: the count read, 0 at the end, -1 on an error.
  std::ptrdiff_t read(char* to, std::size_t n) noexcept;

 private:
  const char* error_ = nullptr;
  std::uint64_t size_ = 0;
  std::intptr_t handle_ = -1;  // a file descriptor, or a std::FILE*
};

// A new, empty file beside `path` (in its folder, named after it), opened for
// binary writing; its name in `name`. nullptr where none can be made.
std::FILE* create_temporary(const std::filesystem::path& path, std::string& name);

// Whether files can be created in the folder `dir`.
bool writable_directory(const std::filesystem::path& dir);

// The paths matching a shell pattern (`*`, `?`, `[...]`), sorted; empty
// where none does. Throws InputError where the platform cannot expand
// patterns (the portable layer takes a path without wildcards only).
std::vector<std::string> glob(const std::string& pattern);

// Runs `work` apart from this process where the platform can (posix: a
// forked child, with at most `memory` bytes more address space, killed after
// `seconds`), for code that hostile input may crash or hang (a library of
// someone else's). Returns what work returned; throws InputError naming
// `name` when work threw one (its message), crashed, ran out of memory or
// out of time. The portable layer runs work here, unguarded.
std::string run_isolated(const std::function<std::string()>& work, double seconds, std::size_t memory,
                         const std::string& name);
// Whether run_isolated guards its work (false: it runs it here).
bool isolates() noexcept;

// Whether f writes to a terminal.
bool is_terminal(std::FILE* f) noexcept;

}  // namespace glint::platform
