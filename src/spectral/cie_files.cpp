// Reading colord-data's CIE tables, and the named spectra.
#include "spectral/cie_files.hpp"

#include "glint/error.hpp"

#include <fast_float/fast_float.h>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

namespace glint::spectral_io {
namespace {

constexpr std::string_view names_list[] = {
    "A",     "B",     "C",     "D50",   "D55",   "D65",   "D93",   "E",     "F1",    "F2",    "F3",    "F4",
    "F5",    "F6",    "F7",    "F8",    "F9",    "F10",   "F11",   "F12",   "TCS01", "TCS02", "TCS03", "TCS04",
    "TCS05", "TCS06", "TCS07", "TCS08", "TCS09", "TCS10", "TCS11", "TCS12", "TCS13", "TCS14", "TCS15"};

// Smits (1999), table 1: the seven basis spectra in ten equal bins over
// 380-720 nm, for BT.709 primaries with an equal-energy white.
constexpr float smits_table[7][10] = {
    {1.0000f, 1.0000f, 0.9999f, 0.9993f, 0.9992f, 0.9998f, 1.0000f, 1.0000f, 1.0000f, 1.0000f},  // white
    {0.9710f, 0.9426f, 1.0007f, 1.0007f, 1.0007f, 1.0007f, 0.1564f, 0.0000f, 0.0000f, 0.0000f},  // cyan
    {1.0000f, 1.0000f, 0.9685f, 0.2229f, 0.0000f, 0.0458f, 0.8369f, 1.0000f, 1.0000f, 0.9959f},  // magenta
    {0.0001f, 0.0000f, 0.1088f, 0.6651f, 1.0000f, 1.0000f, 0.9996f, 0.9586f, 0.9685f, 0.9840f},  // yellow
    {0.1012f, 0.0515f, 0.0000f, 0.0000f, 0.0000f, 0.0000f, 0.8325f, 1.0149f, 1.0149f, 1.0149f},  // red
    {0.0000f, 0.0000f, 0.0273f, 0.7937f, 1.0000f, 0.9418f, 0.1719f, 0.0000f, 0.0000f, 0.0025f},  // green
    {1.0000f, 1.0000f, 0.8916f, 0.3323f, 0.0000f, 0.0000f, 0.0003f, 0.0369f, 0.0483f, 0.0496f},  // blue
};
constexpr float basis_rgb[7][3] = {{1, 1, 1}, {0, 1, 1}, {1, 0, 1}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  if (!in || std::filesystem::is_directory(path, ec))
    throw InputError(path.string(),
                     "cannot open the CIE table (spectral color reads Debian's colord-data; "
                     "install it, or set GLINT_COLORD_DIR)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool parse_float(std::string_view token, float& out) {
  double v = 0;
  const auto [end, ec] = fast_float::from_chars(token.data(), token.data() + token.size(), v);
  if (ec != std::errc() || end != token.data() + token.size() || !std::isfinite(v) || std::fabs(v) > 3.0e38)
    return false;
  out = static_cast<float>(v);
  return true;
}

std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

const SpectralFile& file_in(const std::filesystem::path& dir, const std::string& relative);

}  // namespace

Spectrum SpectralFile::spectrum(std::size_t i) const {
  Spectrum s;
  const std::vector<float>& v = sets.at(i);
  const std::size_t n = v.size();
  for (std::size_t k = 0; k < n; ++k) {
    const float nm = n == 1 ? start_nm : start_nm + (end_nm - start_nm) * static_cast<float>(k) / float(n - 1);
    s.nm.push_back(nm), s.value.push_back(v[k]);
  }
  return s;
}

SpectralFile parse_spectral_file(const std::string& text, const std::string& file) {
  SpectralFile out;
  long bands = -1;
  bool have_start = false, have_end = false, in_data = false;
  int line_no = 0;
  std::size_t pos = 0;
  const auto fail = [&](const std::string& message) -> void { throw InputError(file, message, line_no, 0); };
  if (text.find('\0') != std::string::npos) {
    line_no = 1 + static_cast<int>(std::count(text.begin(), text.begin() + text.find('\0'), '\n'));
    fail("a NUL byte: not a CGATS text file");
  }
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++line_no;
    const auto t = tokens(line);
    if (t.empty()) continue;
    if (t[0] == "BEGIN_DATA") {
      if (in_data) fail("BEGIN_DATA inside a data block");
      if (!have_start || !have_end || bands < 1)
        fail("BEGIN_DATA before SPECTRAL_START_NM, SPECTRAL_END_NM and SPECTRAL_BANDS");
      in_data = true;
      continue;
    }
    if (t[0] == "END_DATA") {
      if (!in_data) fail("END_DATA outside a data block");
      in_data = false;
      continue;
    }
    if (in_data) {
      std::size_t first = 0;
      float v = 0;
      std::string name;
      if (!parse_float(t[0], v)) name = std::string(t[0]), first = 1;
      if (t.size() - first != static_cast<std::size_t>(bands))
        fail("expected " + std::to_string(bands) + " values (SPECTRAL_BANDS), found " +
             std::to_string(t.size() - first));
      std::vector<float> values;
      for (std::size_t k = first; k < t.size(); ++k) {
        if (!parse_float(t[k], v)) fail("'" + std::string(t[k]) + "' is not a number");
        values.push_back(v);
      }
      out.names.push_back(std::move(name));
      out.sets.push_back(std::move(values));
      if (out.sets.size() > 10000) fail("more than 10000 sets");
      continue;
    }
    const bool header = t[0] == "SPECTRAL_START_NM" || t[0] == "SPECTRAL_END_NM" || t[0] == "SPECTRAL_BANDS";
    if (header && !out.sets.empty()) fail(std::string(t[0]) + " after the data: every set has one grid");
    const auto number = [&](float& into) {
      if (t.size() < 2 || !parse_float(t[1], into)) fail(std::string(t[0]) + " needs a number");
    };
    if (t[0] == "SPECTRAL_START_NM") number(out.start_nm), have_start = true;
    if (t[0] == "SPECTRAL_END_NM") number(out.end_nm), have_end = true;
    if (t[0] == "SPECTRAL_BANDS") {
      float b = 0;
      number(b);
      if (!(b >= 1 && b <= 100000) || b != std::floor(b)) fail("SPECTRAL_BANDS must be an integer in [1, 100000]");
      bands = static_cast<long>(b);
    }
  }
  if (in_data) fail("a data block without END_DATA");
  if (out.sets.empty()) fail("no data (BEGIN_DATA ... END_DATA)");
  if (!(out.start_nm > 0.0f) || (bands > 1 && !(out.end_nm > out.start_nm)) || out.end_nm > 100000.0f)
    fail("SPECTRAL_START_NM and SPECTRAL_END_NM must be positive and increasing");
  return out;
}

std::filesystem::path colord_dir() {
  const char* dir = std::getenv("GLINT_COLORD_DIR");
  return dir && *dir ? std::filesystem::path(dir) : std::filesystem::path("/usr/share/colord");
}

namespace {

std::mutex cache_mutex;
std::map<std::string, std::unique_ptr<SpectralFile>> file_cache;
std::map<std::string, std::unique_ptr<Tables>> table_cache;

const SpectralFile& file_in(const std::filesystem::path& dir, const std::string& relative) {
  const std::filesystem::path path = dir / relative;
  const std::string key = path.string();
  {
    const std::lock_guard<std::mutex> lock(cache_mutex);
    if (const auto it = file_cache.find(key); it != file_cache.end()) return *it->second;
  }
  auto parsed = std::make_unique<SpectralFile>(parse_spectral_file(read_file(path), key));
  const std::lock_guard<std::mutex> lock(cache_mutex);
  auto& slot = file_cache[key];
  if (!slot) slot = std::move(parsed);
  return *slot;
}

// An illuminant file's first set, scaled to Y = 1 at the default sampling.
Spectrum illuminant(const std::filesystem::path& dir, const std::string& name, const Spectrum& x, const Spectrum& y,
                    const Spectrum& z) {
  const std::string relative = "illuminant/CIE-" + name + ".sp";
  Spectrum s = file_in(dir, relative).spectrum(0);
  const float luminance = integrate_xyz(x, y, z, s, nullptr, SpectralSampling{}).y;
  if (!(luminance > 0.0f)) throw InputError((dir / relative).string(), "the illuminant has Y = 0");
  for (float& v : s.value) v /= luminance;
  return s;
}

}  // namespace

const Tables& tables() {
  const std::filesystem::path dir = colord_dir();
  const std::string key = dir.string();
  {
    const std::lock_guard<std::mutex> lock(cache_mutex);
    if (const auto it = table_cache.find(key); it != table_cache.end()) return *it->second;
  }
  auto t = std::make_unique<Tables>();
  const std::string cmf_name = "cmf/CIE1931-2deg-XYZ.cmf";
  const SpectralFile& cmf = file_in(dir, cmf_name);
  if (cmf.sets.size() < 3) throw InputError((dir / cmf_name).string(), "expected the 3 functions x̄, ȳ, z̄");
  t->x = cmf.spectrum(0), t->y = cmf.spectrum(1), t->z = cmf.spectrum(2);
  t->d65 = illuminant(dir, "D65", t->x, t->y, t->z);

  // Smits' bins on the table's grid, each then adjusted by a combination of
  // x̄, ȳ, z̄ so that under D65 it gives its sRGB color exactly (the bins
  // were made for an equal-energy white; under D65 they are off by up to
  // 0.07). The adjusted spectra stay within [-0.05, 1.05].
  const SpectralSampling g;
  glm::mat3 m(0.0f);  // column k: linear sRGB of x̄/ȳ/z̄ as a reflectance under D65
  const Spectrum* cmfs[3] = {&t->x, &t->y, &t->z};
  for (int k = 0; k < 3; ++k) m[k] = linear_srgb_from_xyz(integrate_xyz(t->x, t->y, t->z, *cmfs[k], &t->d65, g));
  const glm::mat3 inverse = glm::inverse(m);
  for (int b = 0; b < 7; ++b) {
    Spectrum s;
    for (float nm = g.first; nm <= g.last + 1e-3f; nm += g.step) {
      const int bin = std::clamp(static_cast<int>(std::floor((nm - 380.0f) / 34.0f)), 0, 9);
      s.nm.push_back(nm), s.value.push_back(smits_table[b][bin]);
    }
    const Vec3 got = linear_srgb_from_xyz(integrate_xyz(t->x, t->y, t->z, s, &t->d65, g));
    const Vec3 c = inverse * (Vec3(basis_rgb[b][0], basis_rgb[b][1], basis_rgb[b][2]) - got);
    for (std::size_t i = 0; i < s.nm.size(); ++i)
      s.value[i] += c.x * t->x.at(s.nm[i]) + c.y * t->y.at(s.nm[i]) + c.z * t->z.at(s.nm[i]);
    t->basis[b] = std::move(s);
  }
  const std::lock_guard<std::mutex> lock(cache_mutex);
  auto& slot = table_cache[key];
  if (!slot) slot = std::move(t);
  return *slot;
}

}  // namespace glint::spectral_io

namespace glint {

std::span<const std::string_view> spectrum_names() noexcept { return spectral_io::names_list; }

Spectrum named_spectrum(std::string_view name) {
  using namespace spectral_io;
  if (std::find(std::begin(names_list), std::end(names_list), name) == std::end(names_list))
    throw InputError("", "no spectrum named '" + std::string(name) + "'");
  const std::filesystem::path dir = colord_dir();
  if (name.substr(0, 3) == "TCS") {
    const std::string relative = "ref/CIE-TCS.sp";
    const SpectralFile& f = file_in(dir, relative);
    for (std::size_t i = 0; i < f.names.size(); ++i)
      if (f.names[i] == name) return f.spectrum(i);
    throw InputError((dir / relative).string(), "has no sample " + std::string(name));
  }
  const Tables& t = tables();
  return illuminant(dir, std::string(name), t.x, t.y, t.z);
}

}  // namespace glint
