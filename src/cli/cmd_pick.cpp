// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs pick INPUT --out DIR`: the contact sheet for the human-assisted baseline. Every frame's
// sharpness (image_sharpness, the measure the sharpness selector uses), the gait half-cycles
// and phase read off it (eval/gait_phase.hpp), thumbnails grouped by half-cycle with
// checkboxes that build the keyframe list `ifs run --selector manual --keyframes` reads, and
// that list as the documented rule imitates a person (the sharpest frame of each half-cycle).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <ifs/core/error.hpp>
#include <ifs/eval/gait_phase.hpp>
#include <ifs/io/atomic_write.hpp>
#include <ifs/opencv/image_codec.hpp>
#include <ifs/opencv/feature_extractor.hpp>

#include "checks.hpp"
#include "commands.hpp"
#include "source_options.hpp"
#include "svg_plot.hpp"

namespace ifs::cli {

namespace {

namespace fs = std::filesystem;

struct PickArgs {
  std::string input;
  std::string out_dir;
  SourceOptions source;
  int thumb_width = 160;
  GaitPhaseSettings gait;
};

struct PickedFrame {
  std::size_t index = 0;
  double timestamp_s = 0.0;
  double sharpness = 0.0;
  std::string thumb;  ///< relative to DIR
};

const char* kRule =
    "the sharpest frame (ifs's image sharpness) of each gait half-cycle, a half-cycle being the frames from one "
    "minimum of the lightly smoothed log sharpness to the next";

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// The frame's color as a small BGR JPEG (thumb_width wide, the aspect kept).
std::vector<unsigned char> thumbnail_jpeg(const Frame& f, int thumb_width) {
  const ImageView<const std::uint8_t>& c = f.color;
  const int type = c.channels == 3 ? CV_8UC3 : CV_8UC1;
  const cv::Mat wrapped(c.height, c.width, type, const_cast<std::uint8_t*>(c.data), std::size_t(c.row_stride));
  cv::Mat small, bgr;
  const int w = std::min(thumb_width, c.width), h = std::max(1, int(std::lround(double(c.height) * w / c.width)));
  cv::resize(wrapped, small, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  if (c.channels == 3 && f.color_order == ColorOrder::kRGB)
    cv::cvtColor(small, bgr, cv::COLOR_RGB2BGR);
  else
    bgr = small;
  return encode_jpeg(bgr, 80);
}

std::string plot_svg(const std::vector<PickedFrame>& frames, const GaitPhases& g) {
  std::vector<std::pair<double, double>> s, picked;
  for (const PickedFrame& f : frames) s.emplace_back(double(f.index), f.sharpness);
  for (std::size_t i : g.picks()) picked.push_back(s[i]);
  SvgPlot plot(960, 320, "Sharpness over the frames, gait half-cycles", "frame", "sharpness");
  plot.fit({s});
  double lo = 1e300, hi = -1e300;
  for (const auto& p : s) lo = std::min(lo, p.second), hi = std::max(hi, p.second);
  for (std::size_t k = 0; k < g.boundaries.size(); ++k) {
    const double x = s[g.boundaries[k]].first;
    plot.line({{x, lo}, {x, hi}}, "#bbbbbb", 1.0, k == 0 ? "half-cycle boundary" : "", true);
  }
  plot.line(s, series_color(0), 1.5, "sharpness");
  plot.markers(picked, series_color(1), 3.5, "imitated pick");
  return plot.str();
}

std::string frames_csv(const std::vector<PickedFrame>& frames, const GaitPhases& g) {
  std::vector<bool> picked(frames.size(), false);
  for (std::size_t i : g.picks()) picked[i] = true;
  std::string csv = "frame_index,timestamp,sharpness,half_cycle,phase,picked\n";
  for (std::size_t i = 0; i < frames.size(); ++i) {
    char line[160];
    std::snprintf(line, sizeof line, "%zu,%.6f,%.3f,%zu,%.3f,%d\n", frames[i].index, frames[i].timestamp_s,
                  frames[i].sharpness, g.half_cycle[i], g.phase[i], int(picked[i]));
    csv += line;
  }
  return csv;
}

std::string gait_summary(const GaitPhases& g) {
  const std::string why = "periodicity " + fmt("%.2f", g.periodicity) + ", spread " + fmt("%.2f", g.modulation);
  if (!g.periodic)
    return "no gait found in the sharpness (" + why + "): groups of " + fmt("%.0f", g.half_cycle_frames) + " frames";
  return "gait half-cycle " + fmt("%.2f", g.half_cycle_frames) + " frames (" + why + ")";
}

std::string picked_txt(const PickArgs& a, const std::vector<PickedFrame>& frames, const GaitPhases& g) {
  std::string t = "# ifs pick: the IMITATED human pick (chosen by a rule, not by a person): " + std::string(kRule) +
                  ".\n# input: " + a.input + "\n# " + gait_summary(g) + "; " + std::to_string(g.half_cycles.size()) +
                  " half-cycles, " + std::to_string(g.picks().size()) +
                  " picked\n# for: ifs run INPUT --selector manual --keyframes THIS_FILE\n";
  for (std::size_t i : g.picks()) t += std::to_string(frames[i].index) + "\n";
  return t;
}

const char* kStyle = R"(body{font-family:sans-serif;margin:1.5em;color:#222}
h2{font-size:1em;margin:1.2em 0 .3em}
.row{display:flex;flex-wrap:wrap;gap:6px}
.thumb{display:flex;flex-direction:column;border:3px solid #ddd;padding:2px;font-size:11px;cursor:pointer}
.thumb.on{border-color:#d62728;background:#fde8e8}
.thumb.rule span b{color:#d62728}
.thumb input{margin:0 0 2px}
#list-box{position:sticky;top:0;background:#fff;padding:.5em 0;border-bottom:1px solid #ccc;z-index:1}
textarea{font-family:monospace}
)";

// The page's script: the ticked boxes make the list (with its header comment), which can be
// downloaded or copied; "thumbs-loaded" counts the thumbnails the browser could decode.
const char* kScript = R"(<script>
(function () {
  var boxes = Array.prototype.slice.call(document.querySelectorAll('input.pick'));
  var list = document.getElementById('list');
  function update() {
    var idx = boxes.filter(function (b) { return b.checked; }).map(function (b) { return +b.value; });
    idx.sort(function (x, y) { return x - y; });
    list.value = list.dataset.header + idx.join('\n') + (idx.length ? '\n' : '');
    document.getElementById('count').textContent = idx.length + ' frames ticked';
    boxes.forEach(function (b) { b.parentNode.classList.toggle('on', b.checked); });
  }
  boxes.forEach(function (b) { b.addEventListener('change', update); });
  document.getElementById('download').addEventListener('click', function () {
    var a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([list.value], {type: 'text/plain'}));
    a.download = 'keyframes.txt';
    document.body.appendChild(a);
    a.click();
    a.remove();
  });
  document.getElementById('copy').addEventListener('click', function () {
    if (navigator.clipboard) navigator.clipboard.writeText(list.value);
    else { list.select(); document.execCommand('copy'); }
  });
  document.getElementById('clear').addEventListener('click', function () {
    boxes.forEach(function (b) { b.checked = false; });
    update();
  });
  document.getElementById('rule').addEventListener('click', function () {
    boxes.forEach(function (b) { b.checked = b.dataset.rule === '1'; });
    update();
  });
  update();
  window.addEventListener('load', function () {
    var ok = 0;
    for (var i = 0; i < document.images.length; ++i)
      if (document.images[i].complete && document.images[i].naturalWidth > 0) ++ok;
    document.getElementById('loaded').textContent = ok;
    document.body.setAttribute('data-thumbs-loaded', String(ok));
  });
})();
</script>
)";

std::string index_html(const PickArgs& a, const std::vector<PickedFrame>& frames, const GaitPhases& g) {
  std::vector<bool> picked(frames.size(), false);
  for (std::size_t i : g.picks()) picked[i] = true;
  const std::string header = "# keyframes picked by hand on the contact sheet of " + a.input +
                             " (ifs pick)\n# for: ifs run INPUT --selector manual --keyframes THIS_FILE\n";
  std::string h = "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>ifs pick: " + html_escape(a.input) +
                  "</title>\n<style>" + kStyle + "</style></head>\n<body data-thumbs=\"" +
                  std::to_string(frames.size()) + "\">\n";
  h += "<h1>Contact sheet: " + html_escape(a.input) + "</h1>\n<p>" + std::to_string(frames.size()) + " frames; " +
       html_escape(gait_summary(g)) + "; " + std::to_string(g.half_cycles.size()) +
       " half-cycles. The sharpness rises and falls with the gait (sharp where the sensor's roll turns, blurred "
       "midway). Tick the frames to use as keyframes: the box below is the list <code>ifs run INPUT --selector "
       "manual --keyframes FILE</code> reads. Ticked at first (<b>bold</b> sharpness): the imitated pick, " +
       html_escape(kRule) + " (also in picked.txt).</p>\n";
  h += "<div id=\"plot\">" + plot_svg(frames, g) + "</div>\n";
  h += "<div id=\"list-box\"><textarea id=\"list\" rows=\"6\" cols=\"60\" readonly data-header=\"" +
       html_escape(header) +
       "\"></textarea><br><button id=\"download\">Download keyframes.txt</button> <button id=\"copy\">Copy</button> "
       "<button id=\"clear\">Untick all</button> <button id=\"rule\">Tick the imitated pick</button> <span "
       "id=\"count\"></span> &middot; thumbnails loaded: <span id=\"loaded\">0</span> of " +
       std::to_string(frames.size()) + "</div>\n";
  for (std::size_t k = 0; k < g.half_cycles.size(); ++k) {
    const HalfCycle& c = g.half_cycles[k];
    h += "<section class=\"half-cycle\" id=\"hc-" + std::to_string(k) + "\"><h2>half-cycle " + std::to_string(k) +
         ": frames " + std::to_string(frames[c.first].index) + "&ndash;" + std::to_string(frames[c.last].index) +
         (c.complete ? "" : " (end part)") + "</h2><div class=\"row\">\n";
    for (std::size_t i = c.first; i <= c.last; ++i) {
      const PickedFrame& f = frames[i];
      const std::string idx = std::to_string(f.index);
      const std::string s = fmt("%.1f", f.sharpness);
      h += std::string("<label class=\"thumb") + (picked[i] ? " rule on" : "") +
           "\"><input type=\"checkbox\" class=\"pick\" value=\"" + idx + "\" data-rule=\"" +
           (picked[i] ? "1\" checked" : "0\"") + "><img src=\"" + f.thumb + "\" alt=\"frame " + idx +
           "\"><span>#" + idx + " &middot; sharpness " + (picked[i] ? "<b>" + s + "</b>" : s) +
           "<br>half-cycle " + std::to_string(k) + " &middot; phase " + fmt("%.2f", g.phase[i]) +
           "</span></label>\n";
    }
    h += "</div></section>\n";
  }
  h += kScript;
  h += "</body></html>\n";
  return h;
}

void run_pick(const PickArgs& a) {
  std::unique_ptr<FrameSource> src = open_input(a.input, a.source);
  for (const std::string& n : src->notes()) std::fprintf(stderr, "ifs: note: %s\n", n.c_str());
  const fs::path out(a.out_dir), thumbs = out / "thumbs";
  for (const fs::path& d : {out, thumbs}) {
    std::error_code ec;
    fs::create_directories(d, ec);
    if (ec || !fs::is_directory(d)) throw OutputError(d.string(), "cannot create output folder");
  }

  std::vector<PickedFrame> frames;
  Progress progress("reading frames", src->size());
  while (auto f = src->next()) {
    PickedFrame p;
    p.index = f->index;
    p.timestamp_s = f->timestamp_s;
    try {
      p.sharpness = image_sharpness(*f);
    } catch (const InvalidArgument& e) {
      throw InputError(a.input, "frame " + std::to_string(f->index) + ": " + e.what());
    }
    char name[40];
    std::snprintf(name, sizeof name, "thumbs/%06zu.jpg", f->index);
    p.thumb = name;
    const std::vector<unsigned char> jpeg = thumbnail_jpeg(*f, a.thumb_width);
    write_file(out / p.thumb, [&](std::ostream& o) { o.write(reinterpret_cast<const char*>(jpeg.data()), std::streamsize(jpeg.size())); });
    frames.push_back(std::move(p));
    progress.update(frames.size());
  }
  progress.finish();
  if (frames.empty()) throw InputError(a.input, "holds no frames in the range given");

  std::vector<double> sharpness;
  for (const PickedFrame& f : frames) sharpness.push_back(f.sharpness);
  const GaitPhases g = gait_phases(sharpness, a.gait);
  write_file(out / "frames.csv", [&](std::ostream& o) { o << frames_csv(frames, g); });
  write_file(out / "picked.txt", [&](std::ostream& o) { o << picked_txt(a, frames, g); });
  write_file(out / "index.html", [&](std::ostream& o) { o << index_html(a, frames, g); });
  std::printf("%zu frames, %s, %zu half-cycles, %zu picked\nwrote %s (index.html, picked.txt, frames.csv, thumbs/)\n",
              frames.size(), gait_summary(g).c_str(), g.half_cycles.size(), g.picks().size(), a.out_dir.c_str());
}

}  // namespace

void add_pick_command(CLI::App& app) {
  auto a = std::make_shared<PickArgs>();
  CLI::App* cmd = app.add_subcommand(
      "pick",
      "A contact sheet for picking keyframes by hand (the human-assisted baseline): thumbnails with sharpness and gait "
      "phase, and the list of the imitated pick (the sharpest frame of each gait half-cycle)");
  cmd->add_option("INPUT", a->input, "Data-set folder or .oni file")->required();
  cmd->add_option("--out", a->out_dir,
                  "Output folder (index.html: the sheet; picked.txt: the imitated pick, the list "
                  "--selector manual --keyframes reads; frames.csv; thumbs/)")
      ->required();
  cmd->add_option("--thumb-width", a->thumb_width, "Thumbnail width [px]")->capture_default_str()->check(whole(16, 1280));
  cmd->add_option("--min-half-cycle", a->gait.min_half_cycle_frames,
                  "Shortest gait half-cycle searched in the sharpness [frames]")
      ->capture_default_str()
      ->check(whole(2, 10000));
  cmd->add_option("--max-half-cycle", a->gait.max_half_cycle_frames,
                  "Longest gait half-cycle searched in the sharpness [frames]")
      ->capture_default_str()
      ->check(whole(2, 10000));
  cmd->add_option("--min-spread", a->gait.min_modulation,
                  "Spread (standard deviation) of the detrended log sharpness below which there is no gait")
      ->capture_default_str()
      ->check(non_negative(100.0));
  cmd->add_option("--no-gait-group", a->gait.fallback_half_cycle_frames,
                  "Where the sharpness shows no gait: frames per group (one pick each)")
      ->capture_default_str()
      ->check(whole(1, 10000));
  add_source_options(*cmd, a->source);
  cmd->callback([a] {
    if (a->gait.max_half_cycle_frames < a->gait.min_half_cycle_frames)
      throw InvalidArgument("--max-half-cycle must be at least --min-half-cycle");
    run_pick(*a);
  });
}

}  // namespace ifs::cli
