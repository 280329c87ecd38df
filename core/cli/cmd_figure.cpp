// gesturegen figure: the paper's Fig. 5/6 stick-figure strips of clips, as PNG or OpenEXR.
#include <algorithm>
#include <filesystem>

#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/common/input_error.h"
#include "core/data/clip.h"
#include "core/figure/stick_figure_strip.h"
#include "core/image/exr_writer.h"
#include "core/image/png_writer.h"

namespace gesturegen::cli {

namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

}  // namespace

void add_figure_command(CLI::App& app) {
  struct Options {
    std::vector<std::string> clips;
    std::string out, frames;
    bool stacked = false;
    int cell_height = 200;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "figure",
      "Stick-figure strips of clips (the paper's Fig. 5/6): one row per clip, selected frames left to "
      "right with frame numbers, optional stacked view; PNG (8-bit sRGB on white) or OpenEXR "
      "(linear, premultiplied, transparent background)");
  sub->add_option("--clip", options->clips, "Clip files (.clip.json), one row each, top to bottom")->required();
  sub->add_option("--out", options->out, "Output image: FIG.png or FIG.exr")->required();
  sub->add_option("--frames", options->frames,
                  "Frames a:b:step (b exclusive, like a Python slice; default: the whole shortest clip, "
                  "at most 8 poses)");
  sub->add_flag("--stacked", options->stacked,
                "Add a cell per row with every pose of the range a:b overlaid, translucent");
  sub->add_option("--cell-height", options->cell_height, "Height of one stick-figure cell in pixels")
      ->check(CLI::Range(40, 2000));
  sub->callback([options] {
    const std::filesystem::path out = options->out;
    const std::string extension = lower_extension(out);
    if (extension != ".png" && extension != ".exr")
      throw InputError(options->out, "--out", "must end in .png or .exr");
    std::vector<figure::StripRow> rows;
    std::vector<Eigen::Index> lengths;
    for (const std::string& path : options->clips) {
      const Clip clip = read_clip(path);
      rows.push_back(figure::strip_row(clip, clip_stem(path)));  // "talk.clip.json" → "talk"
      lengths.push_back(clip.frame_count());
    }
    const figure::FrameRange range =
        options->frames.empty()
            ? figure::whole_clip_range(static_cast<int>(*std::min_element(lengths.begin(), lengths.end())))
            : figure::parse_frame_range(options->frames, "--frames");
    for (std::size_t i = 0; i < rows.size(); ++i) figure::check_range_fits(range, lengths[i], options->clips[i]);

    figure::StripStyle style;
    style.cell_height = options->cell_height;
    style.stacked = options->stacked;
    const image::RgbaImage strip = figure::draw_stick_figure_strips(rows, range, style);
    if (extension == ".png")
      image::write_png(out, image::flattened(strip, image::srgb8(255, 255, 255)));
    else
      image::write_exr(out, strip);
    fmt::print("wrote {} ({}×{} px, {} rows, {} frames{})\n", out.string(), strip.width, strip.height,
               rows.size(), range.frames().size(), options->stacked ? " + stacked view" : "");
  });
}

}  // namespace gesturegen::cli
