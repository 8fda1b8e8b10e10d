// The shading explorer's JavaScript API (embind): glint::web::Session as the
// class Explorer, for the page's worker and the Node tests.
#include "session.hpp"

#include <emscripten/bind.h>
#include <emscripten/val.h>

namespace {

using glint::web::Session;

// Images as typed views into the module's memory, valid until the next call.
emscripten::val bytes(const std::vector<std::uint8_t>& v) {
  return emscripten::val(emscripten::typed_memory_view(v.size(), v.data()));
}

}  // namespace

EMSCRIPTEN_BINDINGS(glint) {
  emscripten::function("version", &glint::web::version);
  emscripten::function("presets", &glint::web::presets);
  emscripten::class_<Session>("Explorer")
      .constructor<>()
      .function("load", &Session::load)
      .function("loadModel", &Session::load_model)
      .function("set", &Session::set)
      .function("scene", &Session::scene)
      .function("file", &Session::file)
      .function("render", &Session::render)
      .function("difference", &Session::difference)
      .function("pixels", emscripten::optional_override([](Session& s, int slot) { return bytes(s.rgba(slot)); }))
      .function("rgb", emscripten::optional_override([](Session& s, int slot) { return bytes(s.rgb(slot)); }))
      .function("width", &Session::width)
      .function("height", &Session::height)
      .function("ms", &Session::ms)
      .function("timings", &Session::timings)
      .function("probe", &Session::probe)
      .function("values", &Session::values)
      .function("lobe", &Session::lobe);
}
