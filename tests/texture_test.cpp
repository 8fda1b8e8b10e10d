// Textures: decoding (and refusing what is not an image), mipmaps, the level
// of detail and sampling against closed forms; OBJ texture coordinates and
// MTL map_Kd; GL_MODULATE in renders.
#include "glint/texture.hpp"
#include "glint/mesh.hpp"
#include "glint/render.hpp"
#include "glint/scene.hpp"

#include "scratch.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

namespace glint {
namespace {

const std::filesystem::path textures = std::filesystem::path(GLINT_SOURCE_DIR) / "tests/conformance/textures";

std::vector<std::uint8_t> bytes_of(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// An image of w x h with f(x, y) -> {r, g, b}, first row at the top.
template <class F>
Image image_of(int w, int h, F f) {
  Image image;
  image.width = w, image.height = h;
  image.rgb.resize(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::array<int, 3> c = f(x, y);
      for (int k = 0; k < 3; ++k) image.pixel(x, y)[k] = static_cast<std::uint8_t>(c[k]);
    }
  return image;
}

std::string error_of(const std::vector<std::uint8_t>& bytes, std::size_t max_pixels = SIZE_MAX) {
  try {
    (void)decode_image(bytes, "t.img", max_pixels);
  } catch (const InputError& e) {
    return e.describe();
  }
  return "";
}

TEST(Texture, DecodesPngAndJpegToTheSamePixelsAsTheirWriters) {
  const auto dir = testing::scratch_dir("glint-texture");
  const Image written = image_of(5, 3, [](int x, int y) { return std::array<int, 3>{x * 50, y * 100, 7}; });
  write_image(written, dir / "t.png");
  const Image read = read_image(dir / "t.png");
  EXPECT_EQ(read.width, 5);
  EXPECT_EQ(read.height, 3);
  EXPECT_EQ(read.rgb, written.rgb);
  // The JPEG fixture: smooth, so its decoded pixels lie near the picture it was made from.
  const Image jpeg = read_image(textures / "smooth.jpg");
  ASSERT_EQ(jpeg.width, 128);
  ASSERT_EQ(jpeg.height, 128);
  int worst = 0;
  for (int y = 0; y < 128; y += 7)
    for (int x = 0; x < 128; x += 5) {
      const int r = static_cast<int>(127 + 127 * std::sin(x / 9.0));
      worst = std::max(worst, std::abs(r - int(jpeg.pixel(x, y)[0])));
    }
  EXPECT_LE(worst, 12);
}

TEST(Texture, GrayPaletteSixteenBitAndAlphaPngsBecomeRgb) {
  const std::filesystem::path seeds = std::filesystem::path(GLINT_SOURCE_DIR) / "tests/fuzz/seeds/image";
  const Image gray = read_image(seeds / "gray-3x2.png");
  EXPECT_EQ(gray.rgb,
            (std::vector<std::uint8_t>{0, 0, 0, 128, 128, 128, 255, 255, 255, 30, 30, 30, 60, 60, 60, 90, 90, 90}));
  const Image palette = read_image(seeds / "palette-2x2.png");
  EXPECT_EQ(palette.rgb, (std::vector<std::uint8_t>{255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 0, 0}));
  const Image wide = read_image(seeds / "rgba16-2x1.png");  // high bytes, alpha dropped
  EXPECT_EQ(wide.rgb, (std::vector<std::uint8_t>{255, 0, 0, 0, 255, 0}));
  EXPECT_TRUE(wide.alpha.empty());
  EXPECT_EQ(read_image(seeds / "gray-alpha-1x1.png").rgb, (std::vector<std::uint8_t>{200, 200, 200}));
  const Image jpeg = read_image(seeds / "gray-8x6.jpg");
  EXPECT_EQ(jpeg.width, 8);
  EXPECT_EQ(jpeg.pixel(3, 2)[0], jpeg.pixel(3, 2)[2]);  // gray: r = g = b
  EXPECT_EQ(read_image(seeds / "progressive-8x6.jpg").height, 6);
}

TEST(Texture, RefusesWhatIsNoImageWithTheFileAndWhy) {
  EXPECT_EQ(error_of({}), "t.img: empty file, not an image");
  EXPECT_EQ(error_of({'G', 'I', 'F', '8', '9', 'a'}), "t.img: not a PNG or JPEG image");
  std::vector<std::uint8_t> png = bytes_of(textures / "checker.png");
  std::vector<std::uint8_t> truncated(png.begin(), png.begin() + static_cast<std::ptrdiff_t>(png.size() / 2));
  EXPECT_NE(error_of(truncated).find("t.img: damaged PNG"), std::string::npos) << error_of(truncated);
  std::vector<std::uint8_t> bad_crc = png;
  bad_crc[40] ^= 0x5A;  // inside IDAT
  EXPECT_NE(error_of(bad_crc).find("damaged PNG"), std::string::npos) << error_of(bad_crc);
  EXPECT_NE(error_of(png, 100).find("over the memory limit"), std::string::npos);
  std::vector<std::uint8_t> jpeg = bytes_of(textures / "smooth.jpg");
  std::vector<std::uint8_t> cut(jpeg.begin(), jpeg.begin() + static_cast<std::ptrdiff_t>(jpeg.size() / 2));
  EXPECT_NE(error_of(cut).find("t.img: damaged JPEG"), std::string::npos) << error_of(cut);
  EXPECT_NE(error_of(jpeg, 1000).find("over the memory limit"), std::string::npos);
  // A PNG header claiming more than a texture may hold.
  std::vector<std::uint8_t> huge = png;
  huge[16] = 0, huge[17] = 1, huge[18] = 0, huge[19] = 0;  // width 65536
  EXPECT_NE(error_of(huge).find("damaged PNG"), std::string::npos) << error_of(huge);
  try {
    (void)read_image("/nonexistent/t.png");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.describe(), "/nonexistent/t.png: cannot open image");
  }
}

TEST(Texture, MipmapsHalveDownToOneTexelAsRoundedMeans) {
  // 4 x 2: level 1 is 2 x 1, level 2 1 x 1; rows from t = 0, the image's bottom row.
  const Image image = image_of(4, 2, [](int x, int y) { return std::array<int, 3>{y == 1 ? 10 * x : 100, 0, 255}; });
  const Texture t = make_texture(image, "t");
  ASSERT_EQ(t.levels.size(), 3u);
  EXPECT_TRUE(valid_texture(t));
  EXPECT_EQ(t.levels[0].rgb[0], 0);     // t = 0: the bottom row, 10 x
  EXPECT_EQ(t.levels[0].rgb[12], 100);  // t = 1: the top row
  ASSERT_EQ(t.levels[1].width, 2);
  ASSERT_EQ(t.levels[1].height, 1);
  // (0, 10, 100, 100): lerp(5, 100) = 52.5 -> 53 (each step rounded); (20, 30, 100, 100) -> 63.
  EXPECT_EQ(t.levels[1].rgb[0], 53);
  EXPECT_EQ(t.levels[1].rgb[3], 63);
  EXPECT_EQ(t.levels[2].rgb[0], 58);
  EXPECT_EQ(t.levels[2].rgb[2], 255);
  Texture broken = t;
  broken.levels.pop_back();
  EXPECT_FALSE(valid_texture(broken));
}

TEST(Texture, LevelOfDetailIsLog2OfTheTexelsAPixelSpans) {
  Texture t;
  t.levels.push_back({64, 32, std::vector<std::uint8_t>(64 * 32 * 3)});
  const float d = 1.0f / 64.0f;
  EXPECT_EQ(texture_lod(t, d, 0, 0, 1.0f / 32.0f), 0.0f);  // a texel a pixel
  EXPECT_EQ(texture_lod(t, 2 * d, 0, 0, 0), 1.0f);
  EXPECT_EQ(texture_lod(t, 0, 0, 0, 4.0f / 32.0f), 2.0f);  // along y, in t
  EXPECT_EQ(texture_lod(t, 0.5f * d, 0, 0, 0), -1.0f);     // magnified
  // Between powers of two, the piecewise linear log2 of rho^2: 9 = 2^3 * 1.125 -> 2 + 1.125.
  EXPECT_FLOAT_EQ(texture_lod(t, 3 * d, 0, 0, 0), 0.5f * 3.125f);
  // The larger of the two directions, each the length of its (s, t) step.
  // (3, 4) texels along x, (1, 0) along y: rho^2 = 25 = 2^4 * 1.5625 -> 3 + 1.5625.
  EXPECT_FLOAT_EQ(texture_lod(t, 3 * d, 4.0f / 32.0f, d, 0), 0.5f * 4.5625f);
}

TEST(Texture, SamplesTexelsAtTheirCentersRepeatsAndInterpolates) {
  const Image image = image_of(4, 4, [](int x, int y) { return std::array<int, 3>{40 * x, 40 * (3 - y), 200}; });
  const Texture t = make_texture(image, "t");
  std::uint8_t c[3];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const float s = (float(i) + 0.5f) / 4, tt = (float(j) + 0.5f) / 4;
      sample_texture(t, s, tt, 0.0f, c);
      EXPECT_EQ(c[0], 40 * i);
      EXPECT_EQ(c[1], 40 * j);                           // t = 0 is the image's bottom row
      sample_texture(t, s + 3.0f, tt - 2.0f, -1.0f, c);  // GL_REPEAT
      EXPECT_EQ(c[0], 40 * i);
      EXPECT_EQ(c[1], 40 * j);
    }
  sample_texture(t, 0.25f, 0.125f, 0.0f, c);  // halfway between texels 0 and 1 in s: 20
  EXPECT_EQ(c[0], 20);
  sample_texture(t, 0.0f, 0.125f, 0.0f, c);  // the edge: halfway between texel 3 (wrapped) and texel 0
  EXPECT_EQ(c[0], 60);
  // Level 1 (2 x 2) and level 2 (1 x 1) and halfway between them.
  sample_texture(t, 0.5f, 0.5f, 2.0f, c);
  EXPECT_EQ(c[2], 200);
  std::uint8_t l1[3], l2[3];
  sample_texture(t, 0.25f, 0.25f, 1.0f, l1);
  sample_texture(t, 0.25f, 0.25f, 5.0f, l2);  // past the last level: the last level
  EXPECT_EQ(l1[0], t.levels[1].rgb[0]);
  EXPECT_EQ(l2[0], t.levels[2].rgb[0]);
  sample_texture(t, 0.25f, 0.25f, 1.5f, c);
  EXPECT_EQ(c[0], l1[0] + ((128 * (l2[0] - l1[0]) + 128) >> 8));
}

// A one-triangle mesh filling the view, with texture coordinates.
Scene textured_scene(Shading shading, std::shared_ptr<const Texture> texture, bool separate) {
  Scene s;
  s.width = s.height = 16;
  s.shading = shading;
  s.light_model.separate_specular = separate;
  SceneLight l;
  l.light.position = {0, 0, 1, 0};
  l.light.specular = {0.5f, 0.5f, 0.5f, 1};
  s.lights = {l};
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {{-4, -4, 0}, {4, -4, 0}, {0, 4, 0}};
  mesh->normals.assign(3, Vec3(0, 0, 1));
  mesh->texcoords = {{0.1f, 0.1f}, {0.9f, 0.1f}, {0.5f, 0.9f}};
  mesh->indices = {0, 1, 2};
  Object o;
  o.mesh = mesh;
  o.material.diffuse = {0.5f, 0.6f, 0.7f, 1};
  o.material.specular = {1, 1, 1, 1};
  o.material.shininess = 1;
  o.material.texture = std::move(texture);
  o.back_material = o.material;
  s.objects = {o};
  s.camera.eye = {0, 0, 5};
  return s;
}

TEST(Texture, ModulatesThePrimaryColorAndAddsTheSecondaryAfter) {
  const Image one_color = image_of(2, 2, [](int, int) { return std::array<int, 3>{255, 128, 0}; });
  const auto texture = std::make_shared<const Texture>(make_texture(one_color, "t"));
  for (const Shading shading : {Shading::flat, Shading::gouraud, Shading::phong})
    for (const bool separate : {false, true}) {
      const Scene plain = textured_scene(shading, nullptr, separate);
      const Scene textured = textured_scene(shading, texture, separate);
      // Lighting alone, each term: primary (emission, ambient, diffuse) and secondary (specular).
      Scene no_specular = plain;
      no_specular.objects[0].material.specular = no_specular.objects[0].back_material.specular = {0, 0, 0, 1};
      Scene only_specular = plain;
      for (Material* m : {&only_specular.objects[0].material, &only_specular.objects[0].back_material})
        m->diffuse = m->ambient = {0, 0, 0, 1};
      only_specular.light_model.ambient = {0, 0, 0, 1};
      const Image got = render(textured), p = render(no_specular), sp = render(only_specular), all = render(plain);
      const std::size_t at = (8 * 16 + 8) * 3;  // the middle pixel
      const float tex[3] = {1.0f, 128.0f / 255.0f, 0.0f};
      for (int c = 0; c < 3; ++c) {
        const float primary = float(p.rgb[at + c]) / 255, secondary = float(sp.rgb[at + c]) / 255;
        const float sum = float(all.rgb[at + c]) / 255;
        const float want = separate ? primary * tex[c] + secondary : sum * tex[c];
        EXPECT_NEAR(float(got.rgb[at + c]), std::round(std::min(want, 1.0f) * 255), 1.01f)
            << to_string(shading) << (separate ? " separate" : "") << " channel " << c;
      }
    }
}

TEST(Texture, WhiteTexturesChangeNothing) {
  const Image white = image_of(8, 8, [](int, int) { return std::array<int, 3>{255, 255, 255}; });
  const auto texture = std::make_shared<const Texture>(make_texture(white, "t"));
  for (const Shading shading : {Shading::flat, Shading::gouraud, Shading::phong})
    EXPECT_EQ(render(textured_scene(shading, texture, false)).rgb, render(textured_scene(shading, nullptr, false)).rgb)
        << to_string(shading);
}

TEST(Texture, RefusedInSpectralColorAndWhenMalformed) {
  const Image white = image_of(2, 2, [](int, int) { return std::array<int, 3>{255, 255, 255}; });
  Scene s = textured_scene(Shading::phong, std::make_shared<const Texture>(make_texture(white, "w.png")), false);
  s.color = ColorMode::spectral;
  EXPECT_THROW((void)render(s), InputError);
  s.color = ColorMode::rgb;
  Texture broken = make_texture(white, "w.png");
  broken.levels.resize(1);
  s.objects[0].material.texture = std::make_shared<const Texture>(broken);
  try {
    (void)render(s);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.describe(), "w.png: the texture's levels are not the mipmaps of an image at objects[0]");
  }
  s = textured_scene(Shading::phong, nullptr, false);
  auto mesh = std::make_shared<Mesh>(*s.objects[0].mesh);
  mesh->texcoords.pop_back();
  s.objects[0].mesh = mesh;
  EXPECT_THROW((void)render(s), InputError);
}

TEST(ObjTextures, VertexPerPositionAndTexcoordWithNormalsMadeFirst) {
  const auto dir = testing::scratch_dir("glint-obj-vt");
  std::ofstream(dir / "m.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                  "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5 0\n"
                                  "f 1/1 2/2 3/3\nf 1/5 3/3 4/4\n";
  const Mesh m = load_obj(dir / "m.obj");
  // Position 1 has two texture coordinates: two vertices, with one normal.
  ASSERT_EQ(m.positions.size(), 5u);
  ASSERT_EQ(m.texcoords.size(), 5u);
  ASSERT_EQ(m.normals.size(), 5u);
  EXPECT_EQ(m.texcoords[m.indices[0]], Vec2(0, 0));
  EXPECT_EQ(m.texcoords[m.indices[3]], Vec2(0.5f, 0.5f));
  EXPECT_EQ(m.positions[m.indices[0]], m.positions[m.indices[3]]);
  EXPECT_EQ(m.normals[m.indices[0]], m.normals[m.indices[3]]);
  EXPECT_EQ(m.texcoords[m.indices[5]], Vec2(0, 1));
  // Corners without vt next to ones with: (0, 0), as GL's current coordinate.
  std::ofstream(dir / "n.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0.25 0.75\nf 1 2 3/1\n";
  const Mesh n = load_obj(dir / "n.obj");
  EXPECT_EQ(n.texcoords[n.indices[0]], Vec2(0, 0));
  EXPECT_EQ(n.texcoords[n.indices[2]], Vec2(0.25f, 0.75f));
  std::ofstream(dir / "bad.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nf 1/1 2/2 3/1\n";
  try {
    (void)load_obj(dir / "bad.obj");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.describe(),
              (dir / "bad.obj").string() + ":5:7: texture coordinate index 2 is out of range (1 defined so far)");
  }
}

TEST(ObjTextures, MapKdLoadsItsTextureAndAMissingOneIsAWarning) {
  const auto dir = testing::scratch_dir("glint-obj-map");
  std::filesystem::copy_file(textures / "checker.png", dir / "c.png");
  std::ofstream(dir / "m.mtl") << "newmtl a\nKd 1 1 1\nmap_Kd c.png\nnewmtl b\nKd 1 0 0\nmap_Kd -s 2 2 1 gone.png\n";
  std::ofstream(dir / "m.obj") << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\n"
                                  "usemtl a\nf 1/1 2/1 3/1\nusemtl b\nf 1/1 3/1 2/1\n";
  Warnings warnings;
  const Mesh m = load_obj(dir / "m.obj", &warnings);
  ASSERT_EQ(m.runs.size(), 2u);
  ASSERT_TRUE(m.runs[0].material && m.runs[0].material->texture);
  EXPECT_EQ(m.runs[0].material->texture->levels.front().width, 64);
  ASSERT_TRUE(m.runs[1].material);
  EXPECT_FALSE(m.runs[1].material->texture);
  bool warned = false;
  for (const std::string& w : warnings) warned = warned || w.find("texture 'gone.png' not found") != std::string::npos;
  EXPECT_TRUE(warned) << ::testing::PrintToString(warnings);
  // Present but no image: an error naming the texture.
  std::ofstream(dir / "c.png", std::ios::trunc) << "not a picture";
  try {
    (void)load_obj(dir / "m.obj");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.describe(), (dir / "c.png").string() + ": not a PNG or JPEG image");
  }
}

TEST(SceneTextures, TheMaterialKeyNamesAnImageRelativeToTheScene) {
  const auto dir = testing::scratch_dir("glint-scene-texture");
  std::filesystem::copy_file(textures / "checker.png", dir / "c.png");
  const std::string head = R"({"objects": [{"plane": {}, "material": {"texture": )";
  const Scene s = parse_scene(head + R"("c.png"}}]})", dir / "s.json");
  ASSERT_TRUE(s.objects[0].material.texture);
  EXPECT_EQ(s.objects[0].material.texture->levels.size(), 7u);
  EXPECT_EQ(s.objects[0].back_material.texture, s.objects[0].material.texture);
  ASSERT_EQ(s.objects[0].mesh->texcoords.size(), s.objects[0].mesh->positions.size());
  const auto error = [&](const std::string& value) {
    try {
      (void)parse_scene(head + value + "}}]}", dir / "s.json");
    } catch (const InputError& e) {
      return e.describe();
    }
    return std::string();
  };
  const std::string file = (dir / "s.json").string();
  EXPECT_EQ(error("3"), file + ": expected a string, found a number at objects[0].material.texture");
  EXPECT_EQ(error(R"("")"), file + ": must name an image file (PNG or JPEG) at objects[0].material.texture");
  EXPECT_EQ(error(R"("no.png")"),
            file + ": cannot open texture file '" + (dir / "no.png").string() + "' at objects[0].material.texture");
  std::ofstream(dir / "bad.png") << "\x89PNG\r\n\x1a\n garbage";
  EXPECT_NE(error(R"("bad.png")").find(": texture " + (dir / "bad.png").string() + ": damaged PNG"), std::string::npos)
      << error(R"("bad.png")");
}

}  // namespace
}  // namespace glint
