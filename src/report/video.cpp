// `evogait video`: the best individual rendered by MuJoCo's own renderer into an offscreen
// buffer of a surfaceless EGL context (no X server), frames piped to ffmpeg.
#include "evogait/report/video.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "evogait/report/report.hpp"
#include "geom_groups.hpp"

namespace evogait {
namespace {

using Clock = std::chrono::steady_clock;

std::string FindOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    size_t end = dirs.find(':', start);
    if (end == std::string::npos) end = dirs.size();
    const std::string dir = dirs.substr(start, end - start);
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + program;
    if (access(candidate.c_str(), X_OK) == 0 && !std::filesystem::is_directory(candidate)) {
      return candidate;
    }
    start = end + 1;
  }
  return "";
}

// A surfaceless EGL context, current on this thread while it lives. MuJoCo's renderer then
// draws into its own framebuffer object (mjFB_OFFSCREEN).
class EglContext {
 public:
  // Empty on success, else why there is no context.
  std::string Open() {
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) return "EGL lacks eglGetPlatformDisplayEXT";
    // eglGetDisplay(EGL_DEFAULT_DISPLAY) fails with no X server (PLATFORM.md).
    display_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY) return "no surfaceless EGL display";
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) {
      display_ = EGL_NO_DISPLAY;
      return fmt::format("eglInitialize failed (EGL error 0x{:x})", eglGetError());
    }
    const EGLint attributes[] = {EGL_RED_SIZE,
                                 8,
                                 EGL_GREEN_SIZE,
                                 8,
                                 EGL_BLUE_SIZE,
                                 8,
                                 EGL_ALPHA_SIZE,
                                 8,
                                 EGL_DEPTH_SIZE,
                                 24,
                                 EGL_STENCIL_SIZE,
                                 8,
                                 EGL_COLOR_BUFFER_TYPE,
                                 EGL_RGB_BUFFER,
                                 EGL_SURFACE_TYPE,
                                 EGL_PBUFFER_BIT,
                                 EGL_RENDERABLE_TYPE,
                                 EGL_OPENGL_BIT,
                                 EGL_NONE};
    EGLConfig config;
    EGLint count = 0;
    if (!eglChooseConfig(display_, attributes, &config, 1, &count) || count < 1) {
      return "no EGL config with RGBA8, depth 24 and desktop OpenGL";
    }
    if (!eglBindAPI(EGL_OPENGL_API)) return "EGL cannot bind desktop OpenGL";
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, nullptr);
    if (context_ == EGL_NO_CONTEXT) {
      return fmt::format("eglCreateContext failed (EGL error 0x{:x})", eglGetError());
    }
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      return fmt::format("eglMakeCurrent failed (EGL error 0x{:x})", eglGetError());
    }
    return "";
  }
  ~EglContext() {
    if (display_ == EGL_NO_DISPLAY) return;
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

std::string FfmpegOrThrow() {
  const std::string ffmpeg = FindOnPath("ffmpeg");
  if (ffmpeg.empty()) {
    throw std::invalid_argument(
        "video: ffmpeg not found on PATH (install the Debian package ffmpeg: "
        "scripts/install-deps)");
  }
  return ffmpeg;
}

// ffmpeg reading raw RGB frames on its standard input.
class Encoder {
 public:
  Encoder(const std::string& ffmpeg, const VideoOptions& o, double fps, const std::string& out) {
    const std::string size = fmt::format("{}x{}", o.width, o.height);
    const std::string rate = fmt::format("{}", fps);
    // mjr_readPixels rows come bottom-up: vflip.
    std::vector<std::string> args = {ffmpeg,          "-hide_banner", "-loglevel",   "error",
                                     "-nostdin",      "-y",           "-f",          "rawvideo",
                                     "-pixel_format", "rgb24",        "-video_size", size,
                                     "-framerate",    rate,           "-i",          "-"};
    if (o.gif) {
      args.insert(args.end(), {"-vf",
                               "vflip,split[a][b];[a]palettegen=stats_mode=diff[p];"
                               "[b][p]paletteuse=dither=bayer:bayer_scale=3",
                               "-loop", "0", "-f", "gif", out});
    } else {
      args.insert(args.end(),
                  {"-vf", "vflip", "-c:v", "libx264", "-preset", "veryfast", "-crf", "23",
                   "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", out});
    }
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("video: cannot create a pipe to ffmpeg");
    pid_ = fork();
    if (pid_ < 0) {
      close(fds[0]);
      close(fds[1]);
      throw std::runtime_error("video: cannot start ffmpeg (fork failed)");
    }
    if (pid_ == 0) {
      dup2(fds[0], STDIN_FILENO);
      close(fds[0]);
      close(fds[1]);
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(fds[0]);
    fd_ = fds[1];
  }
  ~Encoder() {
    if (fd_ >= 0) close(fd_);
    if (pid_ > 0) waitpid(pid_, nullptr, 0);
  }
  // False when ffmpeg stopped reading.
  bool Write(const unsigned char* data, size_t size) {
    while (size > 0) {
      const ssize_t n = write(fd_, data, size);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      data += n;
      size -= static_cast<size_t>(n);
    }
    return true;
  }
  // ffmpeg's exit status (0: the file is complete).
  int Finish() {
    close(fd_);
    fd_ = -1;
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
};

// Frames go to ffmpeg from a thread of their own, so that rendering the next frame overlaps
// writing this one (the pipe holds 64 KiB, a 640x480 frame 900 KiB: a write blocks until ffmpeg
// has read most of it).
class FrameWriter {
 public:
  FrameWriter(Encoder& encoder, size_t bytes) : encoder_(encoder), pending_(bytes) {
    thread_ = std::thread([this] { Loop(); });
  }
  ~FrameWriter() { Close(); }
  // Waits for the previous frame to be written, then takes `frame` (swapped with a free
  // buffer of the same size). False once ffmpeg stopped reading.
  bool Put(std::vector<unsigned char>& frame) {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait(lock, [this] { return !full_; });
    if (failed_) return false;
    pending_.swap(frame);
    full_ = true;
    ready_.notify_all();
    return true;
  }
  // Writes what is left and stops the thread; false when a write failed.
  bool Close() {
    if (!thread_.joinable()) return !failed_;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      ready_.wait(lock, [this] { return !full_; });
      done_ = true;
      ready_.notify_all();
    }
    thread_.join();
    return !failed_;
  }

 private:
  void Loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      ready_.wait(lock, [this] { return full_ || done_; });
      if (!full_) return;
      lock.unlock();
      const bool ok = failed_ || encoder_.Write(pending_.data(), pending_.size());
      lock.lock();
      if (!ok) failed_ = true;
      full_ = false;
      ready_.notify_all();
    }
  }

  Encoder& encoder_;
  std::vector<unsigned char> pending_;
  std::mutex mutex_;
  std::condition_variable ready_;
  bool full_ = false, done_ = false, failed_ = false;
  std::thread thread_;
};

struct ModelCopy {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};

// The robot's size at the first frame (m): the largest extent of its bodies and geoms, for the
// camera's distance (the model's own extent includes the floor).
double RobotSpan(const mjModel* m, mjData* d, const std::vector<double>& qpos) {
  std::copy(qpos.begin(), qpos.end(), d->qpos);
  mj_kinematics(m, d);
  double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == 0) continue;
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], d->geom_xpos[3 * g + k] - m->geom_rbound[g]);
      hi[k] = std::max(hi[k], d->geom_xpos[3 * g + k] + m->geom_rbound[g]);
    }
  }
  const double span = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  return span > 0 && span < 1e8 ? std::max(span, 0.1) : 1.0;
}

// What a video shows around the robot, where the model leaves it bare: a checker floor in
// place of a plane without a texture, a sky where nothing is drawn, a sun that casts the
// robot's shadow when no light of the model does, and fog that fades the floor into the
// horizon. A model's own textured floor and lights are kept.
class Stage {
 public:
  static constexpr float kHorizon[3] = {0.86f, 0.90f, 0.95f};
  static constexpr float kZenith[3] = {0.42f, 0.62f, 0.88f};

  Stage(mjModel* m, double span) {
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_type[g] != mjGEOM_PLANE || m->geom_bodyid[g] != 0) continue;
      const int mat = m->geom_matid[g];
      if (mat >= 0 && m->mat_texid[mat] >= 0) continue;  // the model's own floor
      if (planes_.empty()) {
        floor_z_ = m->geom_pos[3 * g + 2];
        half_[0] = m->geom_size[3 * g] > 0 ? m->geom_size[3 * g] : 1e9;
        half_[1] = m->geom_size[3 * g + 1] > 0 ? m->geom_size[3 * g + 1] : 1e9;
        center_[0] = m->geom_pos[3 * g];
        center_[1] = m->geom_pos[3 * g + 1];
      }
      planes_.push_back(g);
    }
    // Squares a robot's stride or so, out to where the fog has hidden them: one light square
    // under it all, the dark ones on it (each a geom to draw, twice with shadows: as few as
    // a floor that reads as one can have).
    tile_ = span > 0.6 ? 0.5 : 0.25;
    radius_ = std::max(3.0, 8.0 * span);
    const int across = static_cast<int>(std::ceil(2 * radius_ / tile_)) + 1;
    max_tiles_ = planes_.empty() ? 0 : across * across / 2 + 2;
    for (int l = 0; l < m->nlight; ++l) own_shadow_ = own_shadow_ || m->light_castshadow[l];
    // Fog in units of the model's extent, the sky's horizon colour, so the floor's edge melts
    // into the sky.
    const double extent = m->stat.extent > 0 ? m->stat.extent : 1.0;
    m->vis.map.fogstart = static_cast<float>(0.35 * radius_ / extent);
    m->vis.map.fogend = static_cast<float>(0.95 * radius_ / extent);
    std::copy(kHorizon, kHorizon + 3, m->vis.rgba.fog);
    m->vis.rgba.fog[3] = 1;
  }

  int extra_geoms() const { return max_tiles_; }

  // Into a scene just updated: the bare planes out, the squares around `look` in, the sun.
  void Dress(mjvScene& scene, const double look[3]) const {
    scene.flags[mjRND_FOG] = 1;
    if (!planes_.empty()) {
      int kept = 0;
      for (int i = 0; i < scene.ngeom; ++i) {
        const mjvGeom& g = scene.geoms[i];
        const bool bare = g.objtype == mjOBJ_GEOM &&
                          std::find(planes_.begin(), planes_.end(), g.objid) != planes_.end();
        if (!bare) scene.geoms[kept++] = g;
      }
      scene.ngeom = kept;
      // Squares fixed to the floor (not to the camera), so the floor is seen to pass by.
      const int i0 = static_cast<int>(std::floor((look[0] - radius_) / tile_));
      const int j0 = static_cast<int>(std::floor((look[1] - radius_) / tile_));
      const int n = static_cast<int>(std::ceil(2 * radius_ / tile_)) + 1;
      const float light[4] = {0.80f, 0.83f, 0.86f, 1}, dark[4] = {0.58f, 0.63f, 0.69f, 1};
      auto add = [&](const mjtNum size[3], const mjtNum pos[3], const float rgba[4]) {
        if (scene.ngeom >= scene.maxgeom) return;
        mjvGeom* g = scene.geoms + scene.ngeom++;
        mjv_initGeom(g, mjGEOM_BOX, size, pos, nullptr, rgba);
        g->category = mjCAT_DECOR;
        g->shininess = 0.1f;
        g->specular = 0.1f;
      };
      // The light square: the plane's extent within the radius (its top at the floor).
      const double start[2] = {i0 * tile_, j0 * tile_};
      double lo[2], hi[2];
      for (int k = 0; k < 2; ++k) {
        lo[k] = std::max(start[k], center_[k] - half_[k]);
        hi[k] = std::min(start[k] + n * tile_, center_[k] + half_[k]);
      }
      if (hi[0] <= lo[0] || hi[1] <= lo[1]) return;
      const mjtNum base_size[3] = {(hi[0] - lo[0]) / 2, (hi[1] - lo[1]) / 2, 0.001};
      const mjtNum base_pos[3] = {(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, floor_z_ - 0.001};
      add(base_size, base_pos, light);
      // The dark squares just above it.
      const mjtNum size[3] = {tile_ / 2, tile_ / 2, 0.0005};
      for (int i = i0; i < i0 + n; ++i) {
        for (int j = j0 + ((i + j0) & 1 ? 0 : 1); j < j0 + n; j += 2) {  // (i + j) odd
          const mjtNum pos[3] = {(i + 0.5) * tile_, (j + 0.5) * tile_, floor_z_ - 0.0004};
          if (pos[0] - tile_ / 2 < lo[0] - 1e-9 || pos[0] + tile_ / 2 > hi[0] + 1e-9 ||
              pos[1] - tile_ / 2 < lo[1] - 1e-9 || pos[1] + tile_ / 2 > hi[1] + 1e-9) {
            continue;
          }
          add(size, pos, dark);
        }
      }
    }
    if (!own_shadow_ && scene.nlight < mjMAXLIGHT) {
      mjvLight& sun = scene.lights[scene.nlight++];
      sun = mjvLight{};
      const float offset[3] = {0.6f, -0.5f, 2.0f};
      const float norm =
          std::sqrt(offset[0] * offset[0] + offset[1] * offset[1] + offset[2] * offset[2]);
      for (int k = 0; k < 3; ++k) {
        sun.pos[k] = static_cast<float>(look[k]) + offset[k];
        sun.dir[k] = -offset[k] / norm;
        sun.ambient[k] = 0.1f;
        sun.diffuse[k] = 0.55f;
        sun.specular[k] = 0.2f;
      }
      sun.attenuation[0] = 1;
      sun.cutoff = 180;
      sun.directional = 1;
      sun.castshadow = 1;
    }
  }

  // Pixels nothing was drawn on (depth 1, rows bottom-up) get the sky, from the horizon colour
  // at the bottom of the picture to the zenith's at its top.
  static void Sky(std::vector<unsigned char>& rgb, const std::vector<float>& depth, int width,
                  int height) {
    for (int y = 0; y < height; ++y) {
      const float t = height > 1 ? static_cast<float>(y) / static_cast<float>(height - 1) : 0;
      unsigned char c[3];
      for (int k = 0; k < 3; ++k) {
        c[k] = static_cast<unsigned char>(255 * (kHorizon[k] + t * t * (kZenith[k] - kHorizon[k])));
      }
      for (int x = 0; x < width; ++x) {
        const size_t i = static_cast<size_t>(y) * width + x;
        if (depth[i] < 1.0f) continue;
        std::copy(c, c + 3, rgb.begin() + 3 * i);
      }
    }
  }

 private:
  std::vector<int> planes_;  // the floor planes drawn as squares instead
  double floor_z_ = 0, tile_ = 0.25, radius_ = 4;
  double half_[2] = {1e9, 1e9}, center_[2] = {0, 0};
  int max_tiles_ = 0;
  bool own_shadow_ = false;
};

}  // namespace

void CheckVideoAvailable() {
  FfmpegOrThrow();
  EglContext egl;
  const std::string why = egl.Open();
  if (!why.empty()) {
    throw std::invalid_argument("video: no offscreen OpenGL here (" + why +
                                "; install libegl1 and libgl1-mesa-dri: scripts/install-deps)");
  }
}

VideoStats RenderVideo(const RecordedRun& run, const VideoOptions& options,
                       const std::string& path) {
  if (options.width < 16 || options.height < 16 || options.width % 2 || options.height % 2 ||
      options.width > 4096 || options.height > 4096) {
    throw std::invalid_argument(
        fmt::format("--size: width and height must be even numbers from 16 to 4096, got {}x{}",
                    options.width, options.height));
  }
  if (options.seconds < 0) {
    throw std::invalid_argument(fmt::format("--seconds must be > 0, got {}", options.seconds));
  }
  if (options.fps < 0) {
    throw std::invalid_argument(fmt::format("--fps must be > 0, got {}", options.fps));
  }
  const std::string ffmpeg = FfmpegOrThrow();
  const Clock::time_point start = Clock::now();

  // Frames fall on control steps, so that they are evenly spaced: the control rate divided by
  // a whole number, nearest to 30 frames/s (25 for the usual 50 Hz; GIFs half that).
  const double control_dt = run.resolved.setup.task.episode.control_dt;
  double fps = options.fps;
  if (fps <= 0) {
    const double target = options.gif ? 15.0 : 30.0;
    const double rate = 1.0 / control_dt;
    fps = rate / std::max(1.0, std::round(rate / target));
  }
  ReplaySettings rs;
  rs.seconds = options.seconds;
  rs.frame_dt = 1.0 / fps;
  rs.stop_on_fall = false;  // a video of the asked length, falls included
  const Replay replay = ReplayBest(run, rs);
  const double seconds =
      options.seconds > 0 ? options.seconds : run.resolved.setup.task.episode.duration;
  const size_t wanted = static_cast<size_t>(std::lround(seconds * fps));
  const size_t frames = std::min(wanted, replay.trajectory.qpos.size());
  if (frames == 0) throw std::runtime_error("video: the replay recorded no frame");

  EglContext egl;
  const std::string why = egl.Open();
  if (!why.empty()) {
    throw std::invalid_argument("video: no offscreen OpenGL here (" + why +
                                "; install libegl1 and libgl1-mesa-dri: scripts/install-deps)");
  }
  // A private copy of the model sized for the asked offscreen buffer.
  std::unique_ptr<mjModel, ModelCopy> m(mj_copyModel(nullptr, replay.robot->model()));
  if (!m) throw std::runtime_error("video: MuJoCo could not copy the model");
  m->vis.global.offwidth = options.width;
  m->vis.global.offheight = options.height;
  // Under Mesa's software rasterizers resolving a multisampled buffer and a 4096-pixel shadow
  // map cost most of a frame (docs/results.md, bench/report_bench.sh). H.264 softens the edges;
  // the shadows look the same at this size. A GPU keeps MuJoCo's own.
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const std::string gl = renderer ? renderer : "";
  if (gl.find("llvmpipe") != std::string::npos || gl.find("softpipe") != std::string::npos ||
      gl.find("Software") != std::string::npos) {
    m->vis.quality.offsamples = 0;
    m->vis.quality.shadowsize = std::min(m->vis.quality.shadowsize, 2048);
  }
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m.get()), mj_deleteData);
  if (!d) throw std::runtime_error("video: MuJoCo could not allocate mjData");

  const Stage stage(m.get(), RobotSpan(m.get(), d.get(), replay.trajectory.qpos[0]));
  mjvScene scene;
  mjv_defaultScene(&scene);
  mjv_makeScene(m.get(), &scene, 2000 + stage.extra_geoms());
  mjrContext context;
  mjr_defaultContext(&context);
  mjr_makeContext(m.get(), &context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context);
  struct Cleanup {
    mjvScene* s;
    mjrContext* c;
    ~Cleanup() {
      mjr_freeContext(c);
      mjv_freeScene(s);
    }
  } cleanup{&scene, &context};
  if (context.currentBuffer != mjFB_OFFSCREEN) {
    throw std::runtime_error("video: MuJoCo has no offscreen framebuffer in this GL context");
  }
  mjvOption option;
  mjv_defaultOption(&option);
  for (int group = 3; group <= 5; ++group) {
    option.geomgroup[group] = report::DrawsGroup(m.get(), group) ? 1 : 0;
  }
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  camera.type = mjCAMERA_FREE;
  camera.distance = 3.0 * RobotSpan(m.get(), d.get(), replay.trajectory.qpos[0]);
  camera.azimuth = 150;  // from the front left
  camera.elevation = -18;
  const mjrRect viewport = {0, 0, options.width, options.height};
  const int torso = replay.robot->torso_body();

  namespace fs = std::filesystem;
  const std::string tmp = path + ".tmp";
  const size_t pixels = static_cast<size_t>(options.width) * options.height;
  std::vector<unsigned char> rgb(3 * pixels);
  std::vector<float> depth(pixels);

  VideoStats stats;
  stats.fps = fps;
  // A dead ffmpeg must not kill this process through SIGPIPE: Write() reports it instead.
  struct sigaction ignore = {}, previous = {};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ignore, &previous);
  int status = 0;
  bool written = true;
  {
    Encoder encoder(ffmpeg, options, fps, tmp);
    FrameWriter writer(encoder, rgb.size());
    double look_z = 0, last_x = 0, speed = 0;
    for (size_t f = 0; f < frames && written; ++f) {
      const Clock::time_point t0 = Clock::now();
      const std::vector<double>& qpos = replay.trajectory.qpos[f];
      std::copy(qpos.begin(), qpos.end(), d->qpos);
      mj_forward(m.get(), d.get());  // before the first frame too, or it is black
      // Follow the torso across the floor; its height only slowly, so the ground stays put.
      const double* p = d->xpos + 3 * torso;
      // The overlay's speed: the torso's forward progress since the last frame.
      const double dt = f > 0 ? replay.trajectory.time[f] - replay.trajectory.time[f - 1] : 0;
      if (dt > 0) speed = (p[0] - last_x) / dt;
      last_x = p[0];
      look_z = f == 0 ? p[2] : 0.9 * look_z + 0.1 * p[2];
      camera.lookat[0] = p[0];
      camera.lookat[1] = p[1];
      camera.lookat[2] = look_z;
      mjv_updateScene(m.get(), d.get(), &option, nullptr, &camera, mjCAT_ALL, &scene);
      stage.Dress(scene, camera.lookat);
      mjr_render(viewport, &scene, &context);
      mjr_readPixels(rgb.data(), depth.data(), viewport, &context);
      Stage::Sky(rgb, depth, options.width, options.height);
      mjr_drawPixels(rgb.data(), nullptr, viewport, &context);
      const bool fallen = f < replay.trajectory.fallen.size() && replay.trajectory.fallen[f] != 0;
      const std::string values =
          fmt::format("{}\n{:.2f} s\n{:.2f} m/s\n{}", run.label, replay.trajectory.time[f], speed,
                      fallen ? "fallen" : "standing");
      mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, "run\ntime\nspeed\nstate",
                  values.c_str(), &context);
      mjr_readPixels(rgb.data(), nullptr, viewport, &context);
      stats.render_s += std::chrono::duration<double>(Clock::now() - t0).count();
      written = writer.Put(rgb);
      ++stats.frames;
    }
    written = writer.Close() && written;
    status = encoder.Finish();
  }
  sigaction(SIGPIPE, &previous, nullptr);
  if (!written || status != 0) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error(fmt::format("video: ffmpeg failed (exit status {})", status));
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::invalid_argument(fmt::format("cannot write '{}'", path));
  }
  stats.total_s = std::chrono::duration<double>(Clock::now() - start).count();
  return stats;
}

}  // namespace evogait
