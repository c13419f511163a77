// `evogait video RUN -o best.mp4 [--rank K]`: a run's best (or K-th best) individual rendered
// offscreen by MuJoCo, encoded by ffmpeg. RUN: a run id of the database or a learn output folder.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/core/files.hpp"
#include "evogait/report/video.hpp"
#include "evogait/store/store.hpp"

namespace evogait::cli {

VideoOptions ParseVideoSize(const std::string& size, VideoOptions o) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X')) {
    throw std::invalid_argument(fmt::format("--size: expected WxH (e.g. 640x480), got '{}'", size));
  }
  o.width = w;
  o.height = h;
  return o;
}

void AddVideo(CLI::App& app, int& status) {
  struct Options {
    std::string run;
    std::string out;
    std::string db = kDefaultDbFile;
    int64_t rank = 1;
    double seconds = 0;
    double fps = 0;
    std::string size;
    bool gif = false;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "video",
      "Render the best individual of a run (or with --rank K its K-th best) walking, with "
      "MuJoCo's renderer offscreen (EGL, no X server) and a camera tracking the torso, into an "
      "H.264 MP4 (or an animated GIF with --gif) through ffmpeg. Falls are shown: the replay "
      "does not stop at one. RUN is a run id of the database or an output folder of evogait "
      "learn (which keeps only the best individual).");
  cmd->add_option("run", o->run, "Run id, or output folder of evogait learn (--out)")->required();
  AddDbOption(*cmd, o->db);
  cmd->add_option("--rank", o->rank,
                  "The K-th best individual of the run (1: the best; ties: the earliest); needs "
                  "a run id")
      ->capture_default_str();
  cmd->add_option("-o,--out", o->out,
                  "The file to write (default best.mp4, or best.gif with --gif)");
  cmd->add_option("--seconds", o->seconds, "Length in seconds (default: the run's episode)");
  cmd->add_option("--size", o->size,
                  "WxH in pixels, even numbers (default 640x480; 320x240 for GIF)");
  cmd->add_option("--fps", o->fps,
                  "Frames per second (default: the control rate over a whole number nearest 30, "
                  "25 at 50 Hz; nearest 15 for GIF)");
  cmd->add_flag("--gif", o->gif, "A small animated GIF (ffmpeg palettegen/paletteuse)");
  cmd->add_flag("--json", o->json,
                "Print {\"path\", \"frames\", \"fps\", \"width\", \"height\", \"rank\", "
                "\"fitness\" (the individual's), \"render_fps\", \"total_s\"} on stdout");
  cmd->footer(
      "Examples:\n"
      "  # best.mp4 of run 3\n"
      "  evogait video 3\n"
      "  # the second best\n"
      "  evogait video 3 --rank 2 -o second.mp4");
  cmd->callback([o, cmd, &status] {
    VideoOptions v;
    v.gif = o->gif;
    if (o->gif) {
      v.width = 320;
      v.height = 240;
    }
    if (!o->size.empty()) v = ParseVideoSize(o->size, v);
    // A frame buffer per frame of the clip is held until it is encoded: an hour is the ceiling.
    if (cmd->count("--seconds") && !(o->seconds > 0 && o->seconds <= 3600)) {
      throw std::invalid_argument(
          fmt::format("--seconds must be in (0, 3600] (an hour), got {}", o->seconds));
    }
    if (cmd->count("--fps") && !(o->fps > 0 && o->fps <= 240)) {
      throw std::invalid_argument(fmt::format("--fps must be in (0, 240], got {}", o->fps));
    }
    v.seconds = o->seconds;
    v.fps = o->fps;
    const std::string out = !o->out.empty() ? o->out : o->gif ? "best.gif" : "best.mp4";
    try {
      CheckWritable(out);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("--out: {}", e.what()));
    }
    const RecordedRun run = LoadRunWithBest(o->run, o->db, o->rank);
    const VideoStats stats = RenderVideo(run, v, out);
    std::cerr << fmt::format(
        "wrote {} ({} frames, {}x{}; rendered {:.1f} frames/s, {:.1f} s in all)\n", out,
        stats.frames, v.width, v.height, stats.render_fps(), stats.total_s);
    if (o->json) {
      std::cout << nlohmann::json{{"path", out},
                                  {"frames", stats.frames},
                                  {"fps", stats.fps},
                                  {"width", v.width},
                                  {"height", v.height},
                                  {"rank", o->rank},
                                  {"fitness", run.record.best->fitness},
                                  {"render_fps", stats.render_fps()},
                                  {"total_s", stats.total_s}}
                       .dump(2)
                << "\n";
    }
    status = 0;
  });
}

}  // namespace evogait::cli
