// Snapshot drawing with GL 3.3 core: one FBO (RGBA8, no depth: layers are drawn in order); the grid, then the map points
// (splatted on the CPU, see point_splat.hpp, composited as a texture), then trajectories,
// frusta and the pose marker as clip-space triangles from snapshot_geometry.
// Determinism: no MSAA, no blending, a fixed draw order, llvmpipe pinned by the context.
#include "render/snapshot_renderer.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <chrono>

#include "render/gl_util.hpp"
#include "render/overlay.hpp"
#include "render/point_splat.hpp"
#include "render/snapshot_geometry.hpp"
#include "render/view_camera.hpp"

namespace emvlio::render {

namespace {

// The CPU-splatted points (point_splat.hpp) as one full-screen triangle; empty texels
// (alpha 0) let the grid show through.
const char* kCompositeVs = R"(#version 330 core
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
})";

const char* kCompositeFs = R"(#version 330 core
uniform sampler2D points;
out vec4 frag;
void main() {
  vec4 c = texelFetch(points, ivec2(gl_FragCoord.xy), 0);
  if (c.a == 0.0) discard;
  frag = c;
})";

const char* kLineVs = R"(#version 330 core
layout(location = 0) in vec4 clip;
layout(location = 1) in vec4 color;
out vec4 v_color;
void main() { gl_Position = clip; v_color = color; })";

const char* kLineFs = R"(#version 330 core
in vec4 v_color;
out vec4 frag;
void main() { frag = v_color; })";

constexpr Rgba kScaleBarColor{235, 235, 235, 255};

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

Eigen::Isometry3d follow_pose(const Scene& scene) {
  if (scene.current_pose) return *scene.current_pose;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const auto& path = scene.trajectory.points;
  if (path.empty()) return pose;
  pose.translation() = path.back();
  if (path.size() >= 2) {
    const Eigen::Vector3d d = path.back() - path[path.size() - 2];
    pose.linear() = Eigen::AngleAxisd(std::atan2(d.y(), d.x()), Eigen::Vector3d::UnitZ())
                        .toRotationMatrix();
  }
  return pose;
}

// Position (float x components) + RGBA8 colour, interleaved in one buffer.
void make_vertex_array(GLuint& vao, GLuint& vbo, GLint components, std::size_t stride,
                       std::size_t color_offset) {
  glGenVertexArrays(1, &vao);
  glGenBuffers(1, &vbo);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  const auto s = static_cast<GLsizei>(stride);
  glVertexAttribPointer(0, components, GL_FLOAT, GL_FALSE, s, nullptr);
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, s, reinterpret_cast<void*>(color_offset));
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
}

}  // namespace

struct SnapshotRenderer::Impl {
  OffscreenContext& ctx;
  RenderParams params;
  GLuint composite_program = 0, line_program = 0;
  GLuint line_vao = 0, line_vbo = 0;
  GLuint fbo = 0, color_rb = 0, points_tex = 0;
  SplatBuffer splat;
  int fb_width = 0, fb_height = 0;

  Impl(OffscreenContext& c, RenderParams p) : ctx(c), params(p) {
    ctx.make_current();
    composite_program = gl::build_program(kCompositeVs, kCompositeFs, "snapshot points");
    line_program = gl::build_program(kLineVs, kLineFs, "snapshot lines");
    make_vertex_array(line_vao, line_vbo, 4, sizeof(LineVertex), offsetof(LineVertex, color));
    glBindVertexArray(0);
    gl::check_error("SnapshotRenderer setup");
  }

  ~Impl() {
    if (!ctx.on_owner_thread()) return;  // GL objects die with the context
    ctx.make_current();
    glDeleteBuffers(1, &line_vbo);
    glDeleteVertexArrays(1, &line_vao);
    glDeleteTextures(1, &points_tex);
    glDeleteFramebuffers(1, &fbo);
    glDeleteRenderbuffers(1, &color_rb);
    gl::delete_program(composite_program);
    gl::delete_program(line_program);
  }

  void ensure_framebuffer(int w, int h) {
    if (fbo != 0 && w == fb_width && h == fb_height) return;
    if (fbo == 0) {
      glGenFramebuffers(1, &fbo);
      glGenRenderbuffers(1, &color_rb);
      glGenTextures(1, &points_tex);
    }
    glBindTexture(GL_TEXTURE_2D, points_tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindRenderbuffer(GL_RENDERBUFFER, color_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw RenderError("snapshot framebuffer incomplete at " + std::to_string(w) + "x" +
                        std::to_string(h));
    fb_width = w;
    fb_height = h;
  }

  std::vector<LineVertex> overlay_geometry(const Scene& scene, const View& view,
                                           const ViewCamera& cam, const Bounds& bounds,
                                           double grid_z, LineBuilder& under) const;

  SnapshotResult render(const Scene& scene, const View& view);
};

std::vector<LineVertex> SnapshotRenderer::Impl::overlay_geometry(
    const Scene& scene, const View& view, const ViewCamera& cam, const Bounds& bounds,
    double grid_z, LineBuilder& under) const {
  if (view.show_grid) add_grid(under, bounds, grid_z, params.grid_target_cells);
  LineBuilder over(cam.clip_from_world(), view.width, view.height);
  const double extent = bounds.valid ? std::max(1.0, 2.0 * bounds.radius()) : 10.0;
  if (view.show_frusta) {
    const double size = params.frustum_size_m > 0.0 ? params.frustum_size_m : 0.015 * extent;
    for (const auto& kf : scene.keyframes) add_frustum(over, kf, size);
  }
  if (view.show_trajectory) {
    over.polyline(scene.ground_truth.points, params.trajectory_width_px, kGroundTruthColor);
    over.polyline(scene.trajectory.points, params.trajectory_width_px, kTrajectoryColor);
    for (const auto& [from, to] : scene.loop_edges)
      over.polyline({from, to}, std::max(1.0, 0.5 * params.trajectory_width_px), kLoopEdgeColor);
  }
  if (scene.current_pose) {
    const double len = params.marker_size_m > 0.0 ? params.marker_size_m : 0.03 * extent;
    add_pose_marker(over, *scene.current_pose, len);
  }
  return std::move(over.vertices());
}

SnapshotResult SnapshotRenderer::Impl::render(const Scene& scene, const View& view) {
  validate(view);
  ctx.make_current();
  SnapshotResult result;
  auto t0 = Clock::now();
  const Bounds bounds = fit_bounds(scene, view.fit_fraction, view.fit_margin);  // frames the view and the grid
  const ViewCamera cam = make_view_camera(bounds, view, follow_pose(scene));
  const Eigen::Vector3d origin = bounds.valid ? bounds.center() : Eigen::Vector3d::Zero();
  HeightRange range;
  const std::vector<PointVertex> points = build_point_vertices(scene, params, origin, range);
  const double grid_z = scene.points.empty() ? bounds.min.z() : range.low;
  LineBuilder under(cam.clip_from_world(), view.width, view.height);
  const std::vector<LineVertex> over = overlay_geometry(scene, view, cam, bounds, grid_z, under);
  Eigen::Affine3d local = Eigen::Affine3d::Identity();
  local.translation() = origin;
  const Eigen::Matrix4f clip_from_local = (cam.clip_from_world() * local.matrix()).cast<float>();
  result.stats.prepare_ms = ms_since(t0);
  result.stats.points_in = scene.points.size();
  result.stats.points_drawn = points.size();

  t0 = Clock::now();
  splat.width = view.width;
  splat.height = view.height;
  splat_points(points, clip_from_local, view.point_size_px, params.round_points, splat);
  result.stats.splat_ms = ms_since(t0);

  t0 = Clock::now();
  ensure_framebuffer(view.width, view.height);
  glBindTexture(GL_TEXTURE_2D, points_tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, view.width, view.height, GL_RGBA, GL_UNSIGNED_BYTE,
                  splat.rgba.data());
  const std::size_t n_under = under.vertices().size();
  std::vector<LineVertex> lines = std::move(under.vertices());
  lines.insert(lines.end(), over.begin(), over.end());
  glBindBuffer(GL_ARRAY_BUFFER, line_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(lines.size() * sizeof(LineVertex)),
               lines.data(), GL_STREAM_DRAW);
  glFinish();
  result.stats.upload_ms = ms_since(t0);

  t0 = Clock::now();
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glViewport(0, 0, view.width, view.height);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glDisable(GL_DEPTH_TEST);
  glClearColor(view.background.r / 255.0f, view.background.g / 255.0f,
               view.background.b / 255.0f, view.background.a / 255.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  // 1. the grid, under everything
  glUseProgram(line_program);
  glBindVertexArray(line_vao);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(n_under));
  // 2. the map points
  glUseProgram(composite_program);
  glUniform1i(glGetUniformLocation(composite_program, "points"), 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, points_tex);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  // 3. frusta, trajectories and the pose marker on top (always visible, the Fig. 1 look)
  glUseProgram(line_program);
  glBindVertexArray(line_vao);
  glDrawArrays(GL_TRIANGLES, static_cast<GLint>(n_under),
               static_cast<GLsizei>(lines.size() - n_under));
  glFinish();
  gl::check_error("snapshot draw");
  result.stats.draw_ms = result.stats.splat_ms + ms_since(t0);

  t0 = Clock::now();
  result.image = Image(view.width, view.height, 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, view.width, view.height, GL_RGBA, GL_UNSIGNED_BYTE,
               result.image.pixels.data());
  gl::check_error("snapshot readback");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::flip_rows(result.image.pixels.data(), static_cast<std::size_t>(view.width) * 4,
                view.height);  // GL rows are bottom-up
  if (cam.orthographic && view.show_grid)
    draw_scale_bar(result.image, cam.meters_per_pixel, kScaleBarColor);
  result.stats.readback_ms = ms_since(t0);
  return result;
}

SnapshotRenderer::SnapshotRenderer(OffscreenContext& ctx, RenderParams params)
    : impl_(std::make_unique<Impl>(ctx, params)) {}
SnapshotRenderer::~SnapshotRenderer() = default;

SnapshotResult SnapshotRenderer::render(const Scene& scene, const View& view) {
  return impl_->render(scene, view);
}

const RenderParams& SnapshotRenderer::params() const { return impl_->params; }

Image render_snapshot(const Scene& scene, const View& view, const RenderParams& params) {
  OffscreenContext ctx;
  SnapshotRenderer renderer(ctx, params);
  return renderer.render(scene, view).image;
}

}  // namespace emvlio::render
