// glint's one exception type: bad input, with the file and the place.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace glint {

// An input error: a scene file, a model file or an option that cannot be used.
// The library throws it and never prints; the CLI formats it as
// `FILE[:LINE:COL]: message [at PATH]`.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string message, int line = 0, int column = 0, std::string json_path = {})
      : std::runtime_error(message),
        file_(std::move(file)),
        line_(line),
        column_(column),
        json_path_(std::move(json_path)) {}

  const std::string& file() const noexcept { return file_; }            // file named by the error, may be empty
  int line() const noexcept { return line_; }                           // 1-based line, 0 when unknown
  int column() const noexcept { return column_; }                       // 1-based column, 0 when unknown
  const std::string& json_path() const noexcept { return json_path_; }  // `lights[1].spotCutoff`, may be empty

  // `FILE:LINE:COL: message at PATH`, the parts that are known.
  std::string describe() const {
    std::ostringstream out;
    out << file_;
    if (line_ > 0) out << ':' << line_ << ':' << (column_ > 0 ? column_ : 1);
    if (!file_.empty() || line_ > 0) out << ": ";
    out << what();
    if (!json_path_.empty()) out << " at " << json_path_;
    return out.str();
  }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string json_path_;
};

// A render or load stopped because its caller asked it to (RenderOptions::cancel).
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

// Non-fatal notes collected during loading or rendering (the library never prints them).
using Warnings = std::vector<std::string>;

}  // namespace glint
