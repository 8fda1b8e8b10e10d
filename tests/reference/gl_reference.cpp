#include "reference/gl_reference.hpp"

#include "glint/texture.hpp"

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/glu.h>
#include <GL/osmesa.h>

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <vector>

namespace glint::reference {

std::string to_string(GlPath path) {
  switch (path) {
    case GlPath::fixed_function:
      return "fixed-function";
    case GlPath::glsl_per_vertex:
      return "glsl-per-vertex";
    case GlPath::glsl_per_fragment:
      return "glsl-per-fragment";
    case GlPath::glsl_flat:
      return "glsl-flat";
  }
  return "?";
}

namespace {

// GL 2.0 entry points, fetched from OSMesa.
struct Gl20 {
  PFNGLCREATESHADERPROC CreateShader;
  PFNGLSHADERSOURCEPROC ShaderSource;
  PFNGLCOMPILESHADERPROC CompileShader;
  PFNGLGETSHADERIVPROC GetShaderiv;
  PFNGLGETSHADERINFOLOGPROC GetShaderInfoLog;
  PFNGLCREATEPROGRAMPROC CreateProgram;
  PFNGLATTACHSHADERPROC AttachShader;
  PFNGLLINKPROGRAMPROC LinkProgram;
  PFNGLGETPROGRAMIVPROC GetProgramiv;
  PFNGLGETPROGRAMINFOLOGPROC GetProgramInfoLog;
  PFNGLUSEPROGRAMPROC UseProgram;
  PFNGLGETUNIFORMLOCATIONPROC GetUniformLocation;
  PFNGLUNIFORM1IPROC Uniform1i;
  PFNGLUNIFORM1FPROC Uniform1f;
  PFNGLUNIFORM3FVPROC Uniform3fv;
  PFNGLUNIFORM4FVPROC Uniform4fv;
  PFNGLUNIFORM1FVPROC Uniform1fv;
  PFNGLGENBUFFERSPROC GenBuffers;
  PFNGLBINDBUFFERPROC BindBuffer;
  PFNGLBUFFERDATAPROC BufferData;
  PFNGLDELETEBUFFERSPROC DeleteBuffers;
  // Framebuffer objects (multisampling).
  PFNGLGENFRAMEBUFFERSPROC GenFramebuffers;
  PFNGLBINDFRAMEBUFFERPROC BindFramebuffer;
  PFNGLDELETEFRAMEBUFFERSPROC DeleteFramebuffers;
  PFNGLGENRENDERBUFFERSPROC GenRenderbuffers;
  PFNGLBINDRENDERBUFFERPROC BindRenderbuffer;
  PFNGLDELETERENDERBUFFERSPROC DeleteRenderbuffers;
  PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC RenderbufferStorageMultisample;
  PFNGLFRAMEBUFFERRENDERBUFFERPROC FramebufferRenderbuffer;
  PFNGLCHECKFRAMEBUFFERSTATUSPROC CheckFramebufferStatus;
  PFNGLBLITFRAMEBUFFERPROC BlitFramebuffer;
  PFNGLGENERATEMIPMAPPROC GenerateMipmap;

  Gl20() {
    auto get = [](const char* name) {
      auto p = OSMesaGetProcAddress(name);
      if (!p) throw std::runtime_error(std::string("OSMesa lacks ") + name);
      return p;
    };
#define GLINT_LOAD(name) name = reinterpret_cast<decltype(name)>(get("gl" #name))
    GLINT_LOAD(CreateShader);
    GLINT_LOAD(ShaderSource);
    GLINT_LOAD(CompileShader);
    GLINT_LOAD(GetShaderiv);
    GLINT_LOAD(GetShaderInfoLog);
    GLINT_LOAD(CreateProgram);
    GLINT_LOAD(AttachShader);
    GLINT_LOAD(LinkProgram);
    GLINT_LOAD(GetProgramiv);
    GLINT_LOAD(GetProgramInfoLog);
    GLINT_LOAD(UseProgram);
    GLINT_LOAD(GetUniformLocation);
    GLINT_LOAD(Uniform1i);
    GLINT_LOAD(Uniform1f);
    GLINT_LOAD(Uniform3fv);
    GLINT_LOAD(Uniform4fv);
    GLINT_LOAD(Uniform1fv);
    GLINT_LOAD(GenBuffers);
    GLINT_LOAD(BindBuffer);
    GLINT_LOAD(BufferData);
    GLINT_LOAD(DeleteBuffers);
    GLINT_LOAD(GenFramebuffers);
    GLINT_LOAD(BindFramebuffer);
    GLINT_LOAD(DeleteFramebuffers);
    GLINT_LOAD(GenRenderbuffers);
    GLINT_LOAD(BindRenderbuffer);
    GLINT_LOAD(DeleteRenderbuffers);
    GLINT_LOAD(RenderbufferStorageMultisample);
    GLINT_LOAD(FramebufferRenderbuffer);
    GLINT_LOAD(CheckFramebufferStatus);
    GLINT_LOAD(BlitFramebuffer);
    GLINT_LOAD(GenerateMipmap);
#undef GLINT_LOAD
  }
};

// The lighting equation in GLSL 1.20, written from the contract on its own.
const char* lighting_glsl = R"(
uniform vec4 light_position[NUM_LIGHTS];   // eye space
uniform vec3 light_ambient[NUM_LIGHTS];
uniform vec3 light_diffuse[NUM_LIGHTS];
uniform vec3 light_specular[NUM_LIGHTS];
uniform vec3 light_spot_direction[NUM_LIGHTS];
uniform float light_spot_cos_cutoff[NUM_LIGHTS];  // -2: no spotlight
uniform float light_spot_exponent[NUM_LIGHTS];
uniform vec3 light_attenuation[NUM_LIGHTS];
uniform vec3 global_ambient;
uniform int model;          // 0 emissive, 1 ambient, 2 lambert, 3 blinn-phong, 4 phong
uniform bool local_viewer;
uniform bool separate_specular;
uniform bool two_sided;
struct Surface { vec3 emission; vec3 ambient; vec3 diffuse; vec3 specular; float shininess; };
uniform Surface front_material;
uniform Surface back_material;
// GL_MODULATE: the primary color times the texel, the secondary added after.
uniform bool textured;
uniform sampler2D texture_map;
// Vertex colors standing for the ambient and diffuse colors (GL_COLOR_MATERIAL).
uniform bool front_colors;
uniform bool back_colors;
Surface tracked(Surface m, bool on, vec3 color) {
  if (on) { m.ambient = color; m.diffuse = color; }
  return m;
}

float power(float x, float y) {
  if (y == 0.0) return 1.0;
  return x <= 0.0 ? 0.0 : pow(x, y);
}

// Returns the unclamped primary color; `specular` gets the specular sum.
vec3 lighting(vec3 P, vec3 N, Surface m, out vec3 specular) {
  vec3 color = m.emission;
  specular = vec3(0.0);
  if (model == 0) return color;
  color += m.ambient * global_ambient;
  vec3 V = local_viewer ? normalize(-P) : vec3(0.0, 0.0, 1.0);
  for (int j = 0; j < NUM_LIGHTS; ++j) {
    vec3 L;
    float scale = 1.0;
    if (light_position[j].w == 0.0) {
      L = normalize(light_position[j].xyz);
    } else {
      vec3 VP = light_position[j].xyz / light_position[j].w - P;
      float d = length(VP);
      L = VP / d;
      scale = 1.0 / (light_attenuation[j].x + light_attenuation[j].y * d + light_attenuation[j].z * d * d);
      if (light_spot_cos_cutoff[j] > -1.5) {
        float c = dot(-L, normalize(light_spot_direction[j]));
        scale *= c >= light_spot_cos_cutoff[j] ? power(max(c, 0.0), light_spot_exponent[j]) : 0.0;
      }
    }
    color += scale * m.ambient * light_ambient[j];
    if (model == 1) continue;
    float NdotL = dot(N, L);
    if (NdotL > 0.0) {
      color += scale * NdotL * m.diffuse * light_diffuse[j];
      if (model == 2) continue;
      float f;
      if (model == 4) {
        vec3 R = 2.0 * NdotL * N - L;
        f = power(max(dot(R, V), 0.0), m.shininess);
      } else {
        vec3 H = normalize(L + V);
        f = power(max(dot(N, H), 0.0), m.shininess);
      }
      specular += scale * f * m.specular * light_specular[j];
    }
  }
  return color;
}

// The clamped colors GL carries: primary, secondary (separate specular).
void lit(vec3 P, vec3 N, Surface m, out vec3 primary, out vec3 secondary) {
  vec3 s;
  vec3 c = lighting(P, N, m, s);
  if (separate_specular) {
    primary = clamp(c, 0.0, 1.0);
    secondary = clamp(s, 0.0, 1.0);
  } else {
    primary = clamp(c + s, 0.0, 1.0);
    secondary = vec3(0.0);
  }
}
)";

// Per vertex: gouraud (and flat, whose three vertices carry the face normal and centroid).
const char* per_vertex_vs = R"(
attribute vec3 face_centroid;
uniform bool flat_faces;
varying vec3 front_primary; varying vec3 front_secondary;
varying vec3 back_primary; varying vec3 back_secondary;
varying vec2 texcoord;
void main() {
  texcoord = gl_MultiTexCoord0.xy;
  vec4 P = gl_ModelViewMatrix * (flat_faces ? vec4(face_centroid, 1.0) : gl_Vertex);
  vec3 N = normalize(gl_NormalMatrix * gl_Normal);
  lit(P.xyz, N, tracked(front_material, front_colors, gl_Color.rgb), front_primary, front_secondary);
  if (two_sided) lit(P.xyz, -N, tracked(back_material, back_colors, gl_Color.rgb), back_primary, back_secondary);
  else { back_primary = front_primary; back_secondary = front_secondary; }
  gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
}
)";
const char* per_vertex_fs = R"(
varying vec3 front_primary; varying vec3 front_secondary;
varying vec3 back_primary; varying vec3 back_secondary;
varying vec2 texcoord;
void main() {
  vec3 t = textured ? texture2D(texture_map, texcoord).rgb : vec3(1.0);
  vec3 c = gl_FrontFacing ? front_primary * t + front_secondary : back_primary * t + back_secondary;
  gl_FragColor = vec4(clamp(c, 0.0, 1.0), 1.0);
}
)";

// Per fragment: phong shading.
const char* per_fragment_vs = R"(
varying vec3 eye_position; varying vec3 eye_normal; varying vec3 vertex_color;
varying vec2 texcoord;
void main() {
  texcoord = gl_MultiTexCoord0.xy;
  vertex_color = gl_Color.rgb;
  eye_position = (gl_ModelViewMatrix * gl_Vertex).xyz;
  eye_normal = normalize(gl_NormalMatrix * gl_Normal);
  gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
}
)";
const char* per_fragment_fs = R"(
varying vec3 eye_position; varying vec3 eye_normal; varying vec3 vertex_color;
varying vec2 texcoord;
void main() {
  vec3 t = textured ? texture2D(texture_map, texcoord).rgb : vec3(1.0);
  vec3 N = normalize(eye_normal);
  vec3 p, s;
  if (two_sided && !gl_FrontFacing) lit(eye_position, -N, tracked(back_material, back_colors, vertex_color), p, s);
  else lit(eye_position, N, tracked(front_material, front_colors, vertex_color), p, s);
  gl_FragColor = vec4(clamp(p * t + s, 0.0, 1.0), 1.0);
}
)";

struct ContextDeleter {
  void operator()(osmesa_context* c) const noexcept { OSMesaDestroyContext(c); }
};

GLuint compile(const Gl20& gl, GLenum kind, const std::string& source) {
  const GLuint s = gl.CreateShader(kind);
  const char* text = source.c_str();
  gl.ShaderSource(s, 1, &text, nullptr);
  gl.CompileShader(s);
  GLint ok = 0;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("GLSL compile failed: ") + log);
  }
  return s;
}

void set_material_uniforms(const Gl20& gl, GLuint program, const char* name, const Material& m) {
  auto loc = [&](const char* field) {
    return gl.GetUniformLocation(program, (std::string(name) + "." + field).c_str());
  };
  gl.Uniform3fv(loc("emission"), 1, &m.emission[0]);
  gl.Uniform3fv(loc("ambient"), 1, &m.ambient[0]);
  gl.Uniform3fv(loc("diffuse"), 1, &m.diffuse[0]);
  gl.Uniform3fv(loc("specular"), 1, &m.specular[0]);
  gl.Uniform1f(loc("shininess"), m.shininess);
}

void gl_material(GLenum face, const Material& m) {
  glMaterialfv(face, GL_EMISSION, &m.emission[0]);
  glMaterialfv(face, GL_AMBIENT, &m.ambient[0]);
  glMaterialfv(face, GL_DIFFUSE, &m.diffuse[0]);
  glMaterialfv(face, GL_SPECULAR, &m.specular[0]);
  glMaterialf(face, GL_SHININESS, m.shininess);
}

void apply_transform(const std::vector<TransformStep>& steps) {
  for (const TransformStep& s : steps) {
    const auto& v = s.values;
    switch (s.kind) {
      case TransformStep::Kind::translate:
        glTranslatef(v[0], v[1], v[2]);
        break;
      case TransformStep::Kind::rotate:
        glRotatef(v[0], v[1], v[2], v[3]);
        break;
      case TransformStep::Kind::scale:
        glScalef(v[0], v[1], v[2]);
        break;
      case TransformStep::Kind::matrix:
        glMultTransposeMatrixf(v.data());
        break;  // row-major
    }
  }
}

// Sets glLight i from a scene light under the current modelview, with the
// terms the model leaves out set to zero.
void gl_light(GLenum id, const Light& l, IlluminationModel model) {
  const Color black{0.0f, 0.0f, 0.0f, 1.0f};
  glEnable(id);
  glLightfv(id, GL_POSITION, &l.position[0]);
  glLightfv(id, GL_AMBIENT, &l.ambient[0]);
  glLightfv(id, GL_DIFFUSE, model >= IlluminationModel::lambert ? &l.diffuse[0] : &black[0]);
  glLightfv(id, GL_SPECULAR, model >= IlluminationModel::blinn_phong ? &l.specular[0] : &black[0]);
  glLightfv(id, GL_SPOT_DIRECTION, &l.spot_direction[0]);
  glLightf(id, GL_SPOT_CUTOFF, l.spot_cutoff);
  glLightf(id, GL_SPOT_EXPONENT, l.spot_exponent);
  glLightf(id, GL_CONSTANT_ATTENUATION, l.constant_attenuation);
  glLightf(id, GL_LINEAR_ATTENUATION, l.linear_attenuation);
  glLightf(id, GL_QUADRATIC_ATTENUATION, l.quadratic_attenuation);
}

}  // namespace

Image render_gl(const Scene& scene, const RenderOptions& options, GlPath* path_out) {
  return render_gl_timed(scene, options, 0, nullptr, path_out);
}

Image render_gl_timed(const Scene& scene, const RenderOptions& options, int frames, double* ms_per_frame,
                      GlPath* path_out, MeshStorage storage) {
  const bool vbo = storage == MeshStorage::buffer_objects;
  const int width = options.width.value_or(scene.width);
  const int height = options.height.value_or(scene.height);
  const IlluminationModel model = options.model.value_or(scene.model);
  const Shading shading = options.shading.value_or(scene.shading);

  std::vector<const SceneLight*> lights;
  for (const SceneLight& l : scene.lights)
    if (l.light.enabled) lights.push_back(&l);
  bool fixed_ok = shading == Shading::gouraud && model != IlluminationModel::phong && lights.size() <= 8;
  for (const SceneLight* l : lights) fixed_ok = fixed_ok && l->light.spot_exponent <= 128.0f;
  for (const Object& o : scene.objects) {
    fixed_ok = fixed_ok && o.material.shininess <= 128.0f && o.back_material.shininess <= 128.0f;
    for (std::size_t r = 0; r < o.run_materials.size(); ++r)
      fixed_ok = fixed_ok && o.material_of(r, false).shininess <= 128.0f && o.material_of(r, true).shininess <= 128.0f;
  }
  const GlPath path = fixed_ok                    ? GlPath::fixed_function
                      : shading == Shading::phong ? GlPath::glsl_per_fragment
                      : shading == Shading::flat  ? GlPath::glsl_flat
                                                  : GlPath::glsl_per_vertex;
  if (path_out) *path_out = path;

  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_PROFILE,
                         OSMESA_COMPAT_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         2,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         1,
                         0};
  std::unique_ptr<osmesa_context, ContextDeleter> context(OSMesaCreateContextAttribs(attribs, nullptr));
  if (!context) throw std::runtime_error("OSMesaCreateContextAttribs failed");
  std::vector<std::uint8_t> buffer(static_cast<std::size_t>(width) * height * 4);
  if (!OSMesaMakeCurrent(context.get(), buffer.data(), GL_UNSIGNED_BYTE, width, height))
    throw std::runtime_error("OSMesaMakeCurrent failed");
  const Gl20 gl;

  // Multisampling: draw into a framebuffer object of `samples` color and
  // depth samples a pixel, then resolve it with glBlitFramebuffer, as an
  // application does: into OSMesa's buffer, or (sRGB) into a one-sample sRGB
  // framebuffer object the pixels are read from. sRGB: the color buffers are
  // GL_SRGB8_ALPHA8 and GL_FRAMEBUFFER_SRGB is enabled, so GL encodes each
  // color (the clear color too) as it is written, and resolves in linear.
  const int samples = options.samples.value_or(scene.samples);
  const bool srgb = options.srgb;
  GLuint fbo = 0, resolved = 0, renderbuffers[3] = {0, 0, 0};
  const auto framebuffer = [&](GLuint& name, int n, GLuint color, GLuint depth) {
    gl.GenFramebuffers(1, &name);
    gl.BindFramebuffer(GL_FRAMEBUFFER, name);
    gl.BindRenderbuffer(GL_RENDERBUFFER, color);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, n, srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, width, height);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    if (depth) {
      gl.BindRenderbuffer(GL_RENDERBUFFER, depth);
      gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, n, GL_DEPTH_COMPONENT24, width, height);
      gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    }
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("a framebuffer object is incomplete");
  };
  if (samples > 1 || srgb) {
    gl.GenRenderbuffers(3, renderbuffers);
    if (srgb && samples > 1) framebuffer(resolved, 0, renderbuffers[2], 0);
    framebuffer(fbo, samples > 1 ? samples : 0, renderbuffers[0], renderbuffers[1]);
    GLint got = 0;
    glGetIntegerv(GL_SAMPLES, &got);
    if (samples > 1 && got != samples) throw std::runtime_error("Mesa gave " + std::to_string(got) + " samples");
    if (samples > 1) glEnable(GL_MULTISAMPLE);
    if (srgb) glEnable(GL_FRAMEBUFFER_SRGB);
  }
  // Where the pixels are read from.
  const GLuint read_from = !srgb ? 0 : resolved ? resolved : fbo;

  glViewport(0, 0, width, height);
  glClearColor(scene.background.r, scene.background.g, scene.background.b, scene.background.a);
  glClearDepth(1.0);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glFrontFace(GL_CCW);
  glEnable(GL_NORMALIZE);

  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  const double aspect = double(width) / double(height);
  const Camera& cam = scene.camera;
  if (cam.orthographic_height) {
    const double h = *cam.orthographic_height / 2.0;
    glOrtho(-h * aspect, h * aspect, -h, h, cam.near_plane, cam.far_plane);
  } else {
    gluPerspective(cam.fovy, aspect, cam.near_plane, cam.far_plane);
  }
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();

  // Lights in eye space: the fixed-function path sets them with glLight; the
  // GLSL path reads back the modelview GL built and transforms them alike.
  GLuint program = 0;
  std::vector<Light> eye_lights;
  GLfloat view[16];
  auto set_lights = [&](LightSpace space, const GLfloat* m) {
    for (std::size_t i = 0; i < lights.size(); ++i) {
      if (lights[i]->space != space) continue;
      if (path == GlPath::fixed_function) {
        gl_light(GL_LIGHT0 + static_cast<GLenum>(i), lights[i]->light, model);
        continue;
      }
      Light l = lights[i]->light;
      const Vec4 p = l.position;
      const Vec3 s = l.spot_direction;
      for (int r = 0; r < 4; ++r) l.position[r] = m[r] * p.x + m[4 + r] * p.y + m[8 + r] * p.z + m[12 + r] * p.w;
      for (int r = 0; r < 3; ++r) l.spot_direction[r] = m[r] * s.x + m[4 + r] * s.y + m[8 + r] * s.z;
      eye_lights[i] = l;
    }
  };
  eye_lights.resize(lights.size());
  const GLfloat identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  set_lights(LightSpace::eye, identity);
  gluLookAt(cam.eye.x, cam.eye.y, cam.eye.z, cam.target.x, cam.target.y, cam.target.z, cam.up.x, cam.up.y, cam.up.z);
  glGetFloatv(GL_MODELVIEW_MATRIX, view);
  set_lights(LightSpace::world, view);

  const Color zero{0.0f, 0.0f, 0.0f, 1.0f};
  if (path == GlPath::fixed_function) {
    glEnable(GL_LIGHTING);
    glShadeModel(GL_SMOOTH);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT,
                   model == IlluminationModel::emissive ? &zero[0] : &scene.light_model.ambient[0]);
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, scene.light_model.local_viewer);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, scene.light_model.two_sided);
    glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL,
                  scene.light_model.separate_specular ? GL_SEPARATE_SPECULAR_COLOR : GL_SINGLE_COLOR);
    if (model == IlluminationModel::emissive)
      for (std::size_t i = 0; i < lights.size(); ++i) glDisable(GL_LIGHT0 + static_cast<GLenum>(i));
  } else {
    const std::string header = "#version 120\n#define NUM_LIGHTS " +
                               std::to_string(std::max<std::size_t>(lights.size(), 1)) + "\n" + lighting_glsl;
    const bool per_fragment = path == GlPath::glsl_per_fragment;
    program = gl.CreateProgram();
    gl.AttachShader(program, compile(gl, GL_VERTEX_SHADER, header + (per_fragment ? per_fragment_vs : per_vertex_vs)));
    gl.AttachShader(program,
                    compile(gl, GL_FRAGMENT_SHADER, header + (per_fragment ? per_fragment_fs : per_vertex_fs)));
    gl.LinkProgram(program);
    GLint ok = 0;
    gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[4096];
      gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
      throw std::runtime_error(std::string("GLSL link failed: ") + log);
    }
    gl.UseProgram(program);
    auto u = [&](const char* name) { return gl.GetUniformLocation(program, name); };
    const int n = static_cast<int>(lights.size());
    if (n == 0) {  // one black light keeps the arrays non-empty
      Light dark;
      dark.diffuse = dark.specular = zero;
      eye_lights.push_back(dark);
    }
    std::vector<float> pos, amb, dif, spe, dir, cosc, expo, att;
    for (const Light& l : eye_lights) {
      pos.insert(pos.end(), {l.position.x, l.position.y, l.position.z, l.position.w});
      amb.insert(amb.end(), {l.ambient.r, l.ambient.g, l.ambient.b});
      dif.insert(dif.end(), {l.diffuse.r, l.diffuse.g, l.diffuse.b});
      spe.insert(spe.end(), {l.specular.r, l.specular.g, l.specular.b});
      dir.insert(dir.end(), {l.spot_direction.x, l.spot_direction.y, l.spot_direction.z});
      cosc.push_back(l.spot_cutoff == 180.0f ? -2.0f : std::cos(l.spot_cutoff * float(M_PI) / 180.0f));
      expo.push_back(l.spot_exponent);
      att.insert(att.end(), {l.constant_attenuation, l.linear_attenuation, l.quadratic_attenuation});
    }
    const int count = static_cast<int>(eye_lights.size());
    gl.Uniform4fv(u("light_position"), count, pos.data());
    gl.Uniform3fv(u("light_ambient"), count, amb.data());
    gl.Uniform3fv(u("light_diffuse"), count, dif.data());
    gl.Uniform3fv(u("light_specular"), count, spe.data());
    gl.Uniform3fv(u("light_spot_direction"), count, dir.data());
    gl.Uniform1fv(u("light_spot_cos_cutoff"), count, cosc.data());
    gl.Uniform1fv(u("light_spot_exponent"), count, expo.data());
    gl.Uniform3fv(u("light_attenuation"), count, att.data());
    gl.Uniform3fv(u("global_ambient"), 1, &scene.light_model.ambient[0]);
    gl.Uniform1i(u("model"), static_cast<int>(model));
    gl.Uniform1i(u("local_viewer"), scene.light_model.local_viewer);
    gl.Uniform1i(u("separate_specular"), scene.light_model.separate_specular);
    gl.Uniform1i(u("two_sided"), scene.light_model.two_sided);
    gl.Uniform1i(u("flat_faces"), path == GlPath::glsl_flat);
  }

  PFNGLVERTEXATTRIBPOINTERPROC VertexAttribPointer =
      reinterpret_cast<PFNGLVERTEXATTRIBPOINTERPROC>(OSMesaGetProcAddress("glVertexAttribPointer"));
  PFNGLENABLEVERTEXATTRIBARRAYPROC EnableVertexAttribArray =
      reinterpret_cast<PFNGLENABLEVERTEXATTRIBARRAYPROC>(OSMesaGetProcAddress("glEnableVertexAttribArray"));
  PFNGLGETATTRIBLOCATIONPROC GetAttribLocation =
      reinterpret_cast<PFNGLGETATTRIBLOCATIONPROC>(OSMesaGetProcAddress("glGetAttribLocation"));

  // Flat shading draws unshared corners, each with its face's normal and centroid.
  struct FlatArrays {
    std::vector<Vec3> p, n, c, color;  // color: the mean of the face's vertex colors
    std::vector<Vec2> t;
  };
  std::vector<FlatArrays> flat(scene.objects.size());
  if (path == GlPath::glsl_flat)
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
      const Mesh& mesh = *scene.objects[o].mesh;
      for (std::size_t f = 0; f < mesh.triangle_count(); ++f) {
        const Vec3 a = mesh.positions[mesh.indices[3 * f]], b = mesh.positions[mesh.indices[3 * f + 1]],
                   d = mesh.positions[mesh.indices[3 * f + 2]];
        const Vec3 normal = glm::cross(b - a, d - a);
        const Vec3 centroid = (a + b + d) / 3.0f;
        flat[o].p.insert(flat[o].p.end(), {a, b, d});
        flat[o].n.insert(flat[o].n.end(), {normal, normal, normal});
        flat[o].c.insert(flat[o].c.end(), {centroid, centroid, centroid});
        if (!mesh.texcoords.empty())
          for (int k = 0; k < 3; ++k) flat[o].t.push_back(mesh.texcoords[mesh.indices[3 * f + k]]);
        if (!mesh.colors.empty()) {
          const Vec3 mean = (mesh.colors[mesh.indices[3 * f]] + mesh.colors[mesh.indices[3 * f + 1]] +
                             mesh.colors[mesh.indices[3 * f + 2]]) /
                            3.0f;
          flat[o].color.insert(flat[o].color.end(), {mean, mean, mean});
        }
      }
    }
  const GLint centroid_location = path == GlPath::glsl_flat ? GetAttribLocation(program, "face_centroid") : -1;

  // Each mesh is uploaded once into buffer objects, as an OpenGL application
  // keeps its meshes, and drawn from them every frame: positions, normals
  // (and flat shading's centroids) in array buffers, indices in an element
  // array buffer.
  struct Buffers {
    GLuint positions = 0, normals = 0, centroids = 0, indices = 0, colors = 0, texcoords = 0;
  };
  std::vector<Buffers> buffers(scene.objects.size());
  const auto upload = [&](GLenum target, GLuint& name, const void* data, std::size_t bytes) {
    gl.GenBuffers(1, &name);
    gl.BindBuffer(target, name);
    gl.BufferData(target, static_cast<GLsizeiptr>(bytes), data, GL_STATIC_DRAW);
  };
  for (std::size_t o = 0; vbo && o < scene.objects.size(); ++o) {
    const Mesh& mesh = *scene.objects[o].mesh;
    Buffers& b = buffers[o];
    if (path == GlPath::glsl_flat) {
      upload(GL_ARRAY_BUFFER, b.positions, flat[o].p.data(), flat[o].p.size() * sizeof(Vec3));
      upload(GL_ARRAY_BUFFER, b.normals, flat[o].n.data(), flat[o].n.size() * sizeof(Vec3));
      upload(GL_ARRAY_BUFFER, b.centroids, flat[o].c.data(), flat[o].c.size() * sizeof(Vec3));
      if (!flat[o].color.empty())
        upload(GL_ARRAY_BUFFER, b.colors, flat[o].color.data(), flat[o].color.size() * sizeof(Vec3));
      if (!flat[o].t.empty()) upload(GL_ARRAY_BUFFER, b.texcoords, flat[o].t.data(), flat[o].t.size() * sizeof(Vec2));
    } else {
      upload(GL_ARRAY_BUFFER, b.positions, mesh.positions.data(), mesh.positions.size() * sizeof(Vec3));
      upload(GL_ARRAY_BUFFER, b.normals, mesh.normals.data(), mesh.normals.size() * sizeof(Vec3));
      if (!mesh.colors.empty())
        upload(GL_ARRAY_BUFFER, b.colors, mesh.colors.data(), mesh.colors.size() * sizeof(Vec3));
      if (!mesh.texcoords.empty())
        upload(GL_ARRAY_BUFFER, b.texcoords, mesh.texcoords.data(), mesh.texcoords.size() * sizeof(Vec2));
      upload(GL_ELEMENT_ARRAY_BUFFER, b.indices, mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t));
    }
  }

  // Each texture once: level 0 as glTexImage2D takes it (GL_RGB8), the
  // mipmaps by glGenerateMipmap, GL_LINEAR_MIPMAP_LINEAR, GL_REPEAT.
  std::map<const Texture*, GLuint> textures;
  for (const Object& o : scene.objects)
    for (std::size_t r = 0; r < std::max<std::size_t>(1, o.run_materials.size()); ++r) {
      const Texture* t = o.material_of(r, false).texture.get();
      if (!t || textures.count(t)) continue;
      GLuint name = 0;
      glGenTextures(1, &name);
      glBindTexture(GL_TEXTURE_2D, name);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      const Texture::Level& base = t->levels.front();
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, base.width, base.height, 0, GL_RGB, GL_UNSIGNED_BYTE, base.rgb.data());
      gl.GenerateMipmap(GL_TEXTURE_2D);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
      textures[t] = name;
    }
  if (path == GlPath::fixed_function) glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
  if (program) gl.Uniform1i(gl.GetUniformLocation(program, "texture_map"), 0);

  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  auto draw_frame = [&] {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
      const Object& object = scene.objects[o];
      glPushMatrix();
      apply_transform(object.transform);
      const Mesh& mesh = *object.mesh;
      const Buffers& b = buffers[o];
      // Buffer objects: offsets into them; client arrays: the data itself.
      const auto at = [&](GLuint name, GLenum target, const void* data) -> const void* {
        if (!vbo) return data;
        gl.BindBuffer(target, name);
        return nullptr;
      };
      const bool faces = path == GlPath::glsl_flat;
      glVertexPointer(3, GL_FLOAT, 0,
                      at(b.positions, GL_ARRAY_BUFFER, faces ? flat[o].p.data() : mesh.positions.data()));
      glNormalPointer(GL_FLOAT, 0, at(b.normals, GL_ARRAY_BUFFER, faces ? flat[o].n.data() : mesh.normals.data()));
      // Vertex colors: the color array, tracked by the material (GL_COLOR_MATERIAL).
      const bool colored = !mesh.colors.empty() && (object.color_material.any() || object.back_color_material.any());
      if (colored) {
        glEnableClientState(GL_COLOR_ARRAY);
        glColorPointer(3, GL_FLOAT, 0,
                       at(b.colors, GL_ARRAY_BUFFER, faces ? flat[o].color.data() : mesh.colors.data()));
      } else {
        glDisableClientState(GL_COLOR_ARRAY);
      }
      if (path != GlPath::fixed_function) {
        gl.Uniform1i(gl.GetUniformLocation(program, "front_colors"), colored && object.color_material.any());
        gl.Uniform1i(gl.GetUniformLocation(program, "back_colors"), colored && object.back_color_material.any());
      }
      // Texture coordinates: the array, or none (GL's current (0, 0)).
      const bool has_texcoords = !mesh.texcoords.empty();
      if (has_texcoords) {
        glEnableClientState(GL_TEXTURE_COORD_ARRAY);
        glTexCoordPointer(2, GL_FLOAT, 0,
                          at(b.texcoords, GL_ARRAY_BUFFER, faces ? flat[o].t.data() : mesh.texcoords.data()));
      } else {
        glDisableClientState(GL_TEXTURE_COORD_ARRAY);
        glTexCoord2f(0.0f, 0.0f);
      }
      if (faces && centroid_location >= 0) {
        const void* centroids = at(b.centroids, GL_ARRAY_BUFFER, flat[o].c.data());
        EnableVertexAttribArray(static_cast<GLuint>(centroid_location));
        VertexAttribPointer(static_cast<GLuint>(centroid_location), 3, GL_FLOAT, GL_FALSE, 0, centroids);
      }
      const void* indices = faces ? nullptr : at(b.indices, GL_ELEMENT_ARRAY_BUFFER, mesh.indices.data());
      // One draw call per usemtl run, in file order, each with its material
      // (one for a mesh without runs).
      const std::size_t runs = std::max<std::size_t>(1, object.run_materials.size());
      for (std::size_t r = 0; r < runs; ++r) {
        const std::size_t first = object.run_materials.empty() ? 0 : mesh.runs[r].first_triangle;
        const std::size_t last =
            r + 1 < runs && !object.run_materials.empty() ? mesh.runs[r + 1].first_triangle : mesh.triangle_count();
        // The front material's texture, for both sides (GL binds one a draw call).
        const Texture* texture = object.material_of(r, false).texture.get();
        if (texture) glBindTexture(GL_TEXTURE_2D, textures.at(texture));
        if (path == GlPath::fixed_function) {
          if (texture)
            glEnable(GL_TEXTURE_2D);
          else
            glDisable(GL_TEXTURE_2D);
        } else {
          gl.Uniform1i(gl.GetUniformLocation(program, "textured"), texture != nullptr);
        }
        if (path == GlPath::fixed_function) {
          glDisable(GL_COLOR_MATERIAL);
          gl_material(GL_FRONT, object.material_of(r, false));
          gl_material(GL_BACK, object.material_of(r, true));
          if (colored) {
            const bool front = object.color_material.any(), back = object.back_color_material.any();
            glColorMaterial(front && back ? GL_FRONT_AND_BACK : front ? GL_FRONT : GL_BACK, GL_AMBIENT_AND_DIFFUSE);
            glEnable(GL_COLOR_MATERIAL);
          }
        } else {
          set_material_uniforms(gl, program, "front_material", object.material_of(r, false));
          set_material_uniforms(gl, program, "back_material", object.material_of(r, true));
        }
        const auto count = static_cast<GLsizei>(3 * (last - first));
        if (faces) {
          glDrawArrays(GL_TRIANGLES, static_cast<GLint>(3 * first), count);
        } else {
          // An offset into the bound buffer, or into the client array (no arithmetic on a null pointer).
          const auto base = reinterpret_cast<const void*>(reinterpret_cast<std::uintptr_t>(indices) +
                                                          3 * first * sizeof(std::uint32_t));
          glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, base);
        }
      }
      glPopMatrix();
    }
    if (samples > 1) {
      gl.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
      gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, srgb ? resolved : 0);
      gl.BlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
    }
    glFinish();
  };
  draw_frame();
  if (frames > 0) {
    const auto start = std::chrono::steady_clock::now();
    for (int f = 0; f < frames; ++f) draw_frame();
    const auto elapsed = std::chrono::steady_clock::now() - start;
    if (ms_per_frame) *ms_per_frame = std::chrono::duration<double, std::milli>(elapsed).count() / frames;
  }

  for (const Buffers& b : buffers) {
    const GLuint names[] = {b.positions, b.normals, b.centroids, b.indices, b.colors, b.texcoords};
    gl.DeleteBuffers(6, names);  // names of 0 (none made) are ignored
  }
  for (const auto& [texture, name] : textures) glDeleteTextures(1, &name);

  Image image;
  image.width = width;
  image.height = height;
  image.rgb.resize(static_cast<std::size_t>(width) * height * 3);
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.BindFramebuffer(GL_FRAMEBUFFER, read_from);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  const GLuint framebuffers[2] = {fbo, resolved};
  gl.DeleteFramebuffers(2, framebuffers);  // names of 0 are ignored
  gl.DeleteRenderbuffers(3, renderbuffers);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* src = &rgba[(static_cast<std::size_t>(height - 1 - y) * width + x) * 4];
      std::uint8_t* dst = image.pixel(x, y);
      dst[0] = src[0], dst[1] = src[1], dst[2] = src[2];
    }
  return image;
}

}  // namespace glint::reference
