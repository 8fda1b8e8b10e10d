// The scene reader's helpers: did-you-mean suggestions, type names, and the
// JSON parser with line:col errors.
#include "scene/scene_io.hpp"

#include <cctype>

namespace glint::scene_io {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same =
          std::tolower(static_cast<unsigned char>(a[i - 1])) == std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string suggestion(std::string_view word, std::initializer_list<std::string_view> choices) {
  return suggestion<std::initializer_list<std::string_view>>(word, choices);
}

const char* type_name(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return "a boolean";
    case Json::value_t::string:
      return "a string";
    case Json::value_t::array:
      return "an array";
    case Json::value_t::object:
      return "an object";
    case Json::value_t::discarded:
      return "nothing";
    default:
      return "a number";
  }
}

Json parse_json(const std::string& text, const std::string& name) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::parse_error& e) {
    // e.byte is the 1-based offset of the character where parsing stopped.
    const std::size_t end = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    int line = 1, col = 1;
    for (std::size_t i = 0; i < end; ++i) {
      if (text[i] == '\n')
        ++line, col = 1;
      else
        ++col;
    }
    std::string what = e.what();
    // "[json.exception.parse_error.101] parse error at line 1, column 2: syntax error while parsing value - ..."
    if (const auto colon = what.find(": "); colon != std::string::npos) what = what.substr(colon + 2);
    if (what.rfind("syntax error ", 0) == 0) what = what.substr(13);
    throw InputError(name, "invalid JSON: " + what, line, col);
  } catch (const Json::exception& e) {
    // Not a syntax error but a value JSON cannot hold, such as a number too
    // large for a double: "number overflow parsing '1e999'". Find it in the text.
    std::string what = e.what();
    if (const auto space = what.find("] "); space != std::string::npos) what = what.substr(space + 2);
    int line = 0, col = 0;
    const auto q0 = what.find('\''), q1 = what.rfind('\'');
    if (q0 != std::string::npos && q1 > q0) {
      const std::size_t at = text.find(what.substr(q0 + 1, q1 - q0 - 1));
      if (at != std::string::npos) {
        line = 1, col = 1;
        for (std::size_t i = 0; i < at; ++i) text[i] == '\n' ? (++line, col = 1) : ++col;
      }
    }
    throw InputError(name, "invalid JSON: " + what, line, col);
  }
  return root;
}

}  // namespace glint::scene_io
