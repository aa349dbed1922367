// Textured meshes from a pinhole camera with GL 3.3 core: one FBO with an R8 grey and an
// R32F depth attachment. Depth is written by the fragment shader as the interpolated camera
// z: z is affine on a triangle, so perspective-correct interpolation gives it exactly, with
// no depth-buffer linearization error. The z-buffer (visibility only) is 24-bit fixed point:
// with the usual [0, 1] depth mapping a 32-bit float buffer is no finer near 1 (far away),
// where the precision matters, and llvmpipe tests it faster (same pixels on the simulator's
// worlds; docs/BENCHMARKS.md, sim).
#include "render/mesh_renderer.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "render/gl_util.hpp"
#include "render/lens_remap.hpp"

namespace emvlio::render {

namespace {

const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec2 uv;
uniform mat4 clip_from_world;
uniform vec4 cam_z_row;  // row 2 of T_cam_world: camera z of a world point
out vec2 v_uv;
out float v_z;
void main() {
  gl_Position = clip_from_world * vec4(position, 1.0);
  v_uv = uv;
  v_z = dot(cam_z_row, vec4(position, 1.0));
})";

const char* kMeshFs = R"(#version 330 core
in vec2 v_uv;
in float v_z;
uniform sampler2D tex;
layout(location = 0) out float grey;
layout(location = 1) out float depth;
void main() {
  grey = texture(tex, v_uv).r;
  depth = v_z;
})";

// Grey only (render_grey): nothing is written to a second attachment.
const char* kMeshGreyFs = R"(#version 330 core
in vec2 v_uv;
uniform sampler2D tex;
layout(location = 0) out float grey;
void main() {
  grey = texture(tex, v_uv).r;
})";

constexpr int kMaxSide = 4096;

// OpenCV pixel convention -> clip space (w = camera z); see mesh_renderer.hpp.
Eigen::Matrix4d clip_from_camera(const PinholeCamera& c) {
  const double n = c.near_m, f = c.far_m, W = c.width, H = c.height;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * c.fx / W;
  P(0, 2) = 2.0 * (c.cx + 0.5) / W - 1.0;
  P(1, 1) = -2.0 * c.fy / H;
  P(1, 2) = 1.0 - 2.0 * (c.cy + 0.5) / H;
  P(2, 2) = (f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = 1.0;
  return P;
}

void check_camera(const PinholeCamera& c) {
  if (c.width < 1 || c.height < 1 || c.width > kMaxSide || c.height > kMaxSide)
    throw RenderError("camera: size " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                      " is outside [1, 4096]");
  if (!(c.fx > 0.0) || !(c.fy > 0.0) || !std::isfinite(c.cx) || !std::isfinite(c.cy))
    throw RenderError("camera: fx, fy must be > 0 and cx, cy finite");
  if (!(c.near_m > 0.0) || !(c.far_m > c.near_m))
    throw RenderError("camera: need 0 < near_m < far_m");
  if (c.lens && (c.lens->width != c.width || c.lens->height != c.height))
    throw RenderError("camera: lens table of " + std::to_string(c.lens->width) + "x" +
                      std::to_string(c.lens->height) + " for a " + std::to_string(c.width) + "x" +
                      std::to_string(c.height) + " image");
}

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei count = 0;
  int texture = 0;
};

}  // namespace

struct MeshRenderer::Impl {
  OffscreenContext& ctx;
  GLuint program = 0, grey_program = 0;
  std::vector<GLuint> textures;
  std::vector<GpuMesh> meshes;
  // fbo: grey + depth + z-buffer; grey_fbo: the same grey and z-buffer storage, no depth.
  GLuint fbo = 0, grey_fbo = 0, grey_rb = 0, depth_rb = 0, zbuffer_rb = 0;
  int fb_width = 0, fb_height = 0;
  std::vector<std::pair<PinholeCamera, LensRemap>> remaps;  // one per camera and lens seen
  std::vector<std::uint8_t> readback;  // render_grey's bottom-up scratch, reused

  Impl(OffscreenContext& c, const MeshWorld& world, const MeshRendererOptions& options);
  ~Impl();
  void upload_texture(const GreyTexture& t, std::size_t index, TextureFilter filter);
  void upload_mesh(const TexturedMesh& m, std::size_t index, std::size_t num_textures);
  void ensure_framebuffer(int w, int h);
  const LensRemap& remap_for(const PinholeCamera& cam);
  void draw(const PinholeCamera& cam, const Eigen::Isometry3d& T_world_cam, bool with_depth);
  CameraFrame render_pinhole(const PinholeCamera& cam, const Eigen::Isometry3d& T_world_cam);
  const std::uint8_t* render_grey_bottom_up(const PinholeCamera& cam,
                                            const Eigen::Isometry3d& T_world_cam);
};

MeshRenderer::Impl::Impl(OffscreenContext& c, const MeshWorld& world,
                         const MeshRendererOptions& options)
    : ctx(c) {
  ctx.make_current();
  program = gl::build_program(kMeshVs, kMeshFs, "mesh camera");
  grey_program = gl::build_program(kMeshVs, kMeshGreyFs, "mesh camera (grey)");
  for (std::size_t i = 0; i < world.textures.size(); ++i)
    upload_texture(world.textures[i], i, options.filter);
  for (std::size_t i = 0; i < world.meshes.size(); ++i)
    upload_mesh(world.meshes[i], i, world.textures.size());
  glBindVertexArray(0);
  gl::check_error("MeshRenderer upload");
}

MeshRenderer::Impl::~Impl() {
  if (!ctx.on_owner_thread()) return;  // GL objects die with the context
  ctx.make_current();
  for (auto& m : meshes) {
    glDeleteVertexArrays(1, &m.vao);
    glDeleteBuffers(1, &m.vbo);
    glDeleteBuffers(1, &m.ibo);
  }
  if (!textures.empty()) glDeleteTextures(static_cast<GLsizei>(textures.size()), textures.data());
  glDeleteFramebuffers(1, &fbo);
  glDeleteFramebuffers(1, &grey_fbo);
  glDeleteRenderbuffers(1, &grey_rb);
  glDeleteRenderbuffers(1, &depth_rb);
  glDeleteRenderbuffers(1, &zbuffer_rb);
  gl::delete_program(program);
  gl::delete_program(grey_program);
}

void MeshRenderer::Impl::upload_texture(const GreyTexture& t, std::size_t index,
                                        TextureFilter filter) {
  if (t.width < 1 || t.height < 1 || t.width > kMaxSide || t.height > kMaxSide ||
      t.pixels.size() != static_cast<std::size_t>(t.width) * t.height)
    throw RenderError("MeshWorld.textures[" + std::to_string(index) +
                      "]: size and pixel count disagree or exceed 4096");
  GLuint id = 0;
  glGenTextures(1, &id);
  textures.push_back(id);
  glBindTexture(GL_TEXTURE_2D, id);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, t.width, t.height, 0, GL_RED, GL_UNSIGNED_BYTE,
               t.pixels.data());
  glGenerateMipmap(GL_TEXTURE_2D);  // mipmaps: distant surfaces do not alias (KLT likes it)
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                  filter == TextureFilter::kTrilinear ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
}

void MeshRenderer::Impl::upload_mesh(const TexturedMesh& m, std::size_t index,
                                     std::size_t num_textures) {
  const std::string where = "MeshWorld.meshes[" + std::to_string(index) + "]: ";
  if (m.uvs.size() != m.vertices.size()) throw RenderError(where + "one uv per vertex needed");
  if (m.indices.size() % 3 != 0) throw RenderError(where + "indices are not triangles");
  for (std::uint32_t i : m.indices)
    if (i >= m.vertices.size()) throw RenderError(where + "index " + std::to_string(i) + " out of range");
  if (m.texture < 0 || static_cast<std::size_t>(m.texture) >= num_textures)
    throw RenderError(where + "texture " + std::to_string(m.texture) + " does not exist");
  std::vector<float> interleaved;
  interleaved.reserve(m.vertices.size() * 5);
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    interleaved.insert(interleaved.end(), {m.vertices[i].x(), m.vertices[i].y(), m.vertices[i].z(),
                                           m.uvs[i].x(), m.uvs[i].y()});
  }
  GpuMesh g;
  g.count = static_cast<GLsizei>(m.indices.size());
  g.texture = m.texture;
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(1, &g.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)),
               interleaved.data(), GL_STATIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 5 * sizeof(float), nullptr);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 5 * sizeof(float),
                        reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glGenBuffers(1, &g.ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(m.indices.size() * sizeof(std::uint32_t)),
               m.indices.data(), GL_STATIC_DRAW);
  meshes.push_back(g);
}

void MeshRenderer::Impl::ensure_framebuffer(int w, int h) {
  if (fbo != 0 && w == fb_width && h == fb_height) return;
  if (fbo == 0) {
    glGenFramebuffers(1, &fbo);
    glGenFramebuffers(1, &grey_fbo);
    glGenRenderbuffers(1, &grey_rb);
    glGenRenderbuffers(1, &depth_rb);
    glGenRenderbuffers(1, &zbuffer_rb);
  }
  glBindRenderbuffer(GL_RENDERBUFFER, grey_rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_R8, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_R32F, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, zbuffer_rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, grey_rb);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, depth_rb);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, zbuffer_rb);
  const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, buffers);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError("mesh framebuffer incomplete at " + std::to_string(w) + "x" +
                      std::to_string(h));
  glBindFramebuffer(GL_FRAMEBUFFER, grey_fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, grey_rb);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, zbuffer_rb);
  glDrawBuffers(1, buffers);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError("mesh grey framebuffer incomplete at " + std::to_string(w) + "x" +
                      std::to_string(h));
  fb_width = w;
  fb_height = h;
}

// Draws every mesh into fbo (with_depth) or grey_fbo; leaves that framebuffer bound.
void MeshRenderer::Impl::draw(const PinholeCamera& cam, const Eigen::Isometry3d& T_world_cam,
                              bool with_depth) {
  ensure_framebuffer(cam.width, cam.height);
  const Eigen::Matrix4d T_cam_world = T_world_cam.inverse().matrix();
  const Eigen::Matrix4f clip = (clip_from_camera(cam) * T_cam_world).cast<float>();
  const Eigen::Vector4f z_row = T_cam_world.row(2).transpose().cast<float>();
  const GLuint prog = with_depth ? program : grey_program;
  glBindFramebuffer(GL_FRAMEBUFFER, with_depth ? fbo : grey_fbo);
  glViewport(0, 0, cam.width, cam.height);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  const GLfloat zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  glClearBufferfv(GL_COLOR, 0, zero);
  if (with_depth) glClearBufferfv(GL_COLOR, 1, zero);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  glUseProgram(prog);
  glUniformMatrix4fv(glGetUniformLocation(prog, "clip_from_world"), 1, GL_FALSE, clip.data());
  if (with_depth) glUniform4fv(glGetUniformLocation(prog, "cam_z_row"), 1, z_row.data());
  glUniform1i(glGetUniformLocation(prog, "tex"), 0);
  glActiveTexture(GL_TEXTURE0);
  for (const auto& m : meshes) {
    glBindTexture(GL_TEXTURE_2D, textures[static_cast<std::size_t>(m.texture)]);
    glBindVertexArray(m.vao);
    glDrawElements(GL_TRIANGLES, m.count, GL_UNSIGNED_INT, nullptr);
  }
  glBindVertexArray(0);
}

CameraFrame MeshRenderer::Impl::render_pinhole(const PinholeCamera& cam,
                                               const Eigen::Isometry3d& T_world_cam) {
  draw(cam, T_world_cam, true);
  CameraFrame frame;
  frame.grey = Image(cam.width, cam.height, 1);
  frame.depth.width = cam.width;
  frame.depth.height = cam.height;
  frame.depth.depth_m.assign(static_cast<std::size_t>(cam.width) * cam.height, 0.0f);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, cam.width, cam.height, GL_RED, GL_UNSIGNED_BYTE, frame.grey.pixels.data());
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, 0, cam.width, cam.height, GL_RED, GL_FLOAT, frame.depth.depth_m.data());
  gl::check_error("mesh camera render");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::flip_rows(frame.grey.pixels.data(), static_cast<std::size_t>(cam.width), cam.height);
  gl::flip_rows(reinterpret_cast<std::uint8_t*>(frame.depth.depth_m.data()),
            static_cast<std::size_t>(cam.width) * sizeof(float), cam.height);
  return frame;
}

// The grey image of cam, bottom row first, in the reused scratch buffer.
const std::uint8_t* MeshRenderer::Impl::render_grey_bottom_up(
    const PinholeCamera& cam, const Eigen::Isometry3d& T_world_cam) {
  draw(cam, T_world_cam, false);
  readback.resize(static_cast<std::size_t>(cam.width) * cam.height);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, cam.width, cam.height, GL_RED, GL_UNSIGNED_BYTE, readback.data());
  gl::check_error("mesh camera render (grey)");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return readback.data();
}

const LensRemap& MeshRenderer::Impl::remap_for(const PinholeCamera& camera) {
  for (const auto& [cam, r] : remaps)
    if (same_camera(cam, camera)) return r;
  // Once per camera and lens (a table of taps for every output pixel).
  remaps.emplace_back(camera, make_lens_remap(camera, kMaxSide));
  return remaps.back().second;
}

MeshRenderer::MeshRenderer(OffscreenContext& ctx, const MeshWorld& world,
                           MeshRendererOptions options)
    : impl_(std::make_unique<Impl>(ctx, world, options)) {}
MeshRenderer::~MeshRenderer() = default;

CameraFrame MeshRenderer::render(const PinholeCamera& camera, const Eigen::Isometry3d& T_world_cam) {
  check_camera(camera);
  impl_->ctx.make_current();
  if (!camera.lens) return impl_->render_pinhole(camera, T_world_cam);
  const LensRemap& remap = impl_->remap_for(camera);
  const CameraFrame wide = impl_->render_pinhole(remap.source, T_world_cam);
  return apply_lens_remap(remap, camera, wide);
}

void MeshRenderer::render_grey(const PinholeCamera& camera, const Eigen::Isometry3d& T_world_cam,
                               Image& grey) {
  check_camera(camera);
  impl_->ctx.make_current();
  if (camera.lens) {
    const LensRemap& remap = impl_->remap_for(camera);
    apply_lens_remap_grey_bottom_up(remap, camera, impl_->render_grey_bottom_up(remap.source, T_world_cam), grey);
    return;
  }
  const std::uint8_t* src = impl_->render_grey_bottom_up(camera, T_world_cam);
  const auto w = static_cast<std::size_t>(camera.width);
  grey.width = camera.width;
  grey.height = camera.height;
  grey.channels = 1;
  grey.pixels.resize(w * static_cast<std::size_t>(camera.height));
  for (int r = 0; r < camera.height; ++r)  // GL's bottom row is the image's last
    std::copy_n(src + static_cast<std::size_t>(camera.height - 1 - r) * w, w, grey.pixels.data() + r * w);
}

}  // namespace emvlio::render
