// Surveillance tracker quality on video it was not tuned on (issue 23), beside the peer a
// user would pick instead, in the same run: OpenCV MOG2 + open/close + contours + a greedy
// IoU tracker (services/surveillance_tracker/eval/mog2_baseline.hpp).
//
// Clips come from services/surveillance_tracker/eval (real backgrounds of opencv-doc, people
// of several looks, crossings, meetings, pauses, entries and exits, flicker, noise, JPEG),
// rendered at 384x288, 10 Hz, and given to both trackers as grey frames, as the
// surveillance_vtest deployment's camera publishes them. argus-surveillance runs with that
// deployment's config (deploy/surveillance_vtest/surveillance.pbtxt unless --config).
// Scores: CLEAR-MOT and IDF1 on boxes, IoU > 0.3, confirmed tracks; frames/s of each tracker
// alone (rendering excluded), one thread.
//
//   build/bench/tracker_quality_bench [--sets tuned|held-out|all] [--write DIR] [--vtest]
//
// --sets tuned is what the defaults were chosen on; held-out sets are for reporting only.
// --write DIR writes the first clip of each set as PNG frames, the detector's masks, truth.csv and a contact sheet
// with the truth (green) and both trackers' boxes (ours red, MOG2 blue).
// --vtest also runs both on vtest.avi (no truth): counts that need none.
// ARGUS_DIAG=1 in the environment prints every argus box that is a part of a person beside
// that person's good box (what to look at when precision is low), and every person no
// confirmed box matched, with the frame's tracks and blobs (when recall is low).

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cstdlib>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "common/core/error.hpp"
#include "services/surveillance_tracker/config.hpp"
#include "services/surveillance_tracker/core/surveillance.hpp"
#include "services/surveillance_tracker/eval/clip_score.hpp"
#include "services/surveillance_tracker/eval/eval_sets.hpp"
#include "services/surveillance_tracker/eval/mog2_baseline.hpp"

namespace {

using namespace argus::surveillance;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// A set's clips (or all sets of a split) scored as one, and the trackers' time on them.
struct Totals {
  std::vector<MotSummary> clips;
  double ms = 0;
  uint64_t frames = 0;
  void add(const MotSummary& s, double clip_ms, uint64_t clip_frames) {
    clips.push_back(s);
    ms += clip_ms;
    frames += clip_frames;
  }
  [[nodiscard]] MotSummary sum() const { return combined(clips); }
  [[nodiscard]] double fps() const { return ms > 0 ? 1000.0 * static_cast<double>(frames) / ms : 0.0; }
};

void print_header() {
  std::printf("%-12s %-6s %-14s %6s %6s %6s %6s %5s %7s %6s %6s %8s\n", "set", "", "tracker", "MOTA", "IDF1", "prec",
              "recall", "idsw", "idsw/100", "FP", "miss", "frames/s");
}

void print_row(const std::string& set, const char* split, const char* tracker, const Totals& t) {
  const MotSummary s = t.sum();
  std::printf("%-12s %-6s %-14s %6.3f %6.3f %6.3f %6.3f %5llu %7.1f %6llu %6llu %8.0f\n", set.c_str(), split, tracker,
              s.mota, s.idf1, s.precision, s.recall, static_cast<unsigned long long>(s.id_switches),
              s.id_switches_per_100_tracks(), static_cast<unsigned long long>(s.false_positives),
              static_cast<unsigned long long>(s.misses), t.fps());
}

void draw(cv::Mat& img, const cv::Rect2d& r, const cv::Scalar& colour, uint64_t id) {
  cv::rectangle(img, r, colour, 1);
  cv::putText(img, std::to_string(id), {static_cast<int>(r.x), static_cast<int>(r.y) - 2}, cv::FONT_HERSHEY_PLAIN, 0.8,
              colour, 1);
}

struct Coverage {
  uint64_t people = 0, by_blob = 0, by_track = 0;
  void add(const Coverage& c) {
    people += c.people;
    by_blob += c.by_blob;
    by_track += c.by_track;
  }
};

struct ClipOutput {
  MotSummary ours, base;
  Coverage coverage;
  double ours_ms = 0, base_ms = 0;
};

// Where argus' boxes that match no truth are (printed after the table): on a person but too small or
// too large (0 < IoU <= 0.3 with the best truth), or on nobody (a ghost, a shadow, noise).
struct FalseBoxes {
  uint64_t on_person = 0, on_nobody = 0;
  uint64_t smaller = 0, larger = 0, beside_a_match = 0;
  void add(const std::vector<eval::TruthBox>& truth, const std::vector<MotBox>& hyps) {
    for (const auto& h : hyps) {
      double best = 0;
      const eval::TruthBox* who = nullptr;
      for (const auto& t : truth) {
        const double v = iou(t.box_px, h.box_px);
        if (v > best) {
          best = v;
          who = &t;
        }
      }
      if (best > eval::kMinIou) continue;
      if (who == nullptr) {
        ++on_nobody;
        continue;
      }
      ++on_person;
      (h.box_px.area() < who->box_px.area() ? smaller : larger) += 1;
      for (const auto& other : hyps) {
        if (&other != &h && iou(who->box_px, other.box_px) > eval::kMinIou) {
          ++beside_a_match;  // that person has a good box too: this one is a part or a double
          if (std::getenv("ARGUS_DIAG")) {
            const double in = (h.box_px & other.box_px).area() / h.box_px.area();
            std::printf("part: box %.0fx%.0f at (%.0f,%.0f) id %llu, %.0f%% inside the good %.0fx%.0f, truth %.0fx%.0f\n",
                        h.box_px.width, h.box_px.height, h.box_px.x, h.box_px.y, static_cast<unsigned long long>(h.id),
                        100 * in, other.box_px.width, other.box_px.height, who->box_px.width, who->box_px.height);
          }
          break;
        }
      }
    }
  }
};


ClipOutput run_clip(const eval::Scene& scene, const SurveillanceParams& params, const std::string& write_dir,
                    FalseBoxes& false_boxes) {
  SurveillanceTracker ours(params);
  eval::Mog2IouTracker base;
  auto acc_ours = MotAccumulator::for_boxes(eval::kMinIou), acc_base = MotAccumulator::for_boxes(eval::kMinIou);
  ClipOutput out;
  std::vector<MotBox> base_boxes;
  std::vector<cv::Mat> sheet;
  std::ofstream truth_csv;
  if (!write_dir.empty()) {
    std::filesystem::create_directories(write_dir);
    truth_csv.open(write_dir + "/truth.csv");
    truth_csv << "frame,stamp_ns,id,x,y,width,height,visible,paused\n";
  }
  cv::Mat grey;
  for (int k = 0; k < scene.frames; ++k) {
    const eval::Frame f = eval::render(scene, k);
    cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
    auto t0 = Clock::now();
    const FrameResult& r = ours.step(grey, f.stamp_ns);
    out.ours_ms += ms_since(t0);
    t0 = Clock::now();
    base.step(grey, base_boxes);
    out.base_ms += ms_since(t0);
    const std::vector<MotBox> ours_boxes = eval::confirmed_boxes(r.tracks);
    eval::score_frame(acc_ours, f.truth, ours_boxes);
    false_boxes.add(f.truth, ours_boxes);
    // The detector's ceiling: people a blob covers (IoU > 0.3), beside people a confirmed track covers.
    for (const auto& t : f.truth) {
      if (t.visible < eval::kMinVisible) continue;
      double bb = 0, bt = 0;
      for (const auto& b : r.blobs) bb = std::max(bb, iou(t.box_px, cv::Rect2d(b.bounding_box)));
      for (const auto& h : ours_boxes) bt = std::max(bt, iou(t.box_px, h.box_px));
      ++out.coverage.people;
      out.coverage.by_blob += bb > eval::kMinIou;
      out.coverage.by_track += bt > eval::kMinIou;
    }
    if (std::getenv("ARGUS_DIAG")) {  // every person no confirmed box matched, with the tracks and blobs of the frame
      for (const auto& t : f.truth) {
        if (t.visible < eval::kMinVisible) continue;
        double best = 0;
        for (const auto& h : ours_boxes) best = std::max(best, iou(t.box_px, h.box_px));
        if (best > eval::kMinIou) continue;
        std::printf("miss: frame %d id %llu %.0fx%.0f at (%.0f,%.0f) vis %.2f paused %d best iou %.2f blobs %zu tracks %zu\n", k,
                    static_cast<unsigned long long>(t.id), t.box_px.width, t.box_px.height, t.box_px.x, t.box_px.y,
                    t.visible, t.paused ? 1 : 0, best, r.blobs.size(), r.tracks.size());
        {
          for (const auto& tr : r.tracks) {
            std::printf("   track %llu %s %.0fx%.0f at (%.0f,%.0f) misses %u group %d\n", static_cast<unsigned long long>(tr.id),
                        to_string(tr.state), tr.box_px.width, tr.box_px.height, tr.box_px.x, tr.box_px.y, tr.misses, tr.in_group ? 1 : 0);
          }
          for (const auto& b : r.blobs) {
            std::printf("   blob %dx%d at (%d,%d) area %d moving %d\n", b.bounding_box.width, b.bounding_box.height, b.bounding_box.x,
                        b.bounding_box.y, b.area_px, b.moving_px);
          }
        }
      }
    }
    eval::score_frame(acc_base, f.truth, base_boxes);
    if (!write_dir.empty()) {
      char name[64];
      std::snprintf(name, sizeof name, "/frame_%04d.png", k);
      cv::imwrite(write_dir + name, f.bgr);
      std::snprintf(name, sizeof name, "/mask_%04d.png", k);  // the detector's foreground
      cv::imwrite(write_dir + name, ours.detector().mask());
      for (const auto& t : f.truth) {
        truth_csv << k << ',' << f.stamp_ns << ',' << t.id << ',' << t.box_px.x << ',' << t.box_px.y << ','
                  << t.box_px.width << ',' << t.box_px.height << ',' << t.visible << ',' << t.paused << '\n';
      }
      if (k % 25 == 12) {
        cv::Mat img = f.bgr.clone();
        for (const auto& t : f.truth) draw(img, t.box_px, {0, 200, 0}, t.id);
        for (const auto& b : ours_boxes) draw(img, b.box_px, {0, 0, 255}, b.id);
        for (const auto& b : base_boxes) draw(img, b.box_px, {255, 80, 0}, b.id);
        cv::putText(img, "frame " + std::to_string(k), {4, 14}, cv::FONT_HERSHEY_PLAIN, 1.0, {255, 255, 255}, 1);
        sheet.push_back(img);
      }
    }
  }
  out.ours = acc_ours.summary();
  out.base = acc_base.summary();
  if (!sheet.empty()) {
    const int cols = 4;
    std::vector<cv::Mat> rows;
    for (std::size_t i = 0; i < sheet.size(); i += cols) {
      std::vector<cv::Mat> row(sheet.begin() + static_cast<std::ptrdiff_t>(i),
                               sheet.begin() + static_cast<std::ptrdiff_t>(std::min(sheet.size(), i + cols)));
      while (row.size() < cols) row.push_back(cv::Mat::zeros(sheet[0].size(), sheet[0].type()));
      cv::Mat r;
      cv::hconcat(row, r);
      rows.push_back(r);
    }
    cv::Mat all;
    cv::vconcat(rows, all);
    cv::imwrite(write_dir + "/contact_sheet.png", all);
  }
  return out;
}

// vtest.avi has no truth: what can be counted without it.
void vtest_stats(const std::string& data, const SurveillanceParams& params) {
  cv::VideoCapture cap(data + "/vtest.avi");
  if (!cap.isOpened()) {
    std::printf("vtest.avi not found: skipped\n");
    return;
  }
  SurveillanceTracker ours(params);
  eval::Mog2IouTracker base;
  std::map<uint64_t, int> ours_len, base_len;
  std::map<uint64_t, double> ours_aspect;
  uint64_t ours_boxes = 0, base_boxes_n = 0, ours_person_like = 0, base_person_like = 0;
  cv::Mat f, small, grey;
  std::vector<MotBox> base_boxes;
  int k = 0;
  const auto person_like = [](const cv::Rect2d& r) { return r.height >= 1.3 * r.width && r.height <= 4.5 * r.width; };
  while (cap.read(f)) {
    cv::resize(f, small, {384, 288}, 0, 0, cv::INTER_AREA);
    cv::cvtColor(small, grey, cv::COLOR_BGR2GRAY);
    const FrameResult& r = ours.step(grey, static_cast<int64_t>(k) * 100'000'000);
    for (const auto& b : eval::confirmed_boxes(r.tracks)) {
      ++ours_len[b.id];
      ++ours_boxes;
      ours_person_like += person_like(b.box_px);
    }
    base.step(grey, base_boxes);
    for (const auto& b : base_boxes) {
      ++base_len[b.id];
      ++base_boxes_n;
      base_person_like += person_like(b.box_px);
    }
    ++k;
  }
  const auto describe = [&](const char* name, const std::map<uint64_t, int>& len, uint64_t boxes, uint64_t like) {
    std::vector<int> v;
    for (const auto& [id, n] : len) v.push_back(n);
    std::sort(v.begin(), v.end());
    const auto q = [&](double p) { return v.empty() ? 0 : v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))]; };
    const auto long_ones = std::count_if(v.begin(), v.end(), [](int n) { return n >= 30; });
    std::printf("%-14s %5zu ids, %3ld of >= 30 frames, length p10/p50/p90 %d/%d/%d frames, %.2f boxes/frame, "
                "%.0f %% person-shaped (1.3 <= h/w <= 4.5)\n",
                name, v.size(), static_cast<long>(long_ones), q(0.1), q(0.5), q(0.9),
                static_cast<double>(boxes) / std::max(1, k), boxes ? 100.0 * static_cast<double>(like) / static_cast<double>(boxes) : 0.0);
  };
  std::printf("\nvtest.avi (%d frames, 384x288 grey, no truth):\n", k);
  describe("argus", ours_len, ours_boxes, ours_person_like);
  describe("MOG2+IoU", base_len, base_boxes_n, base_person_like);
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = OPENCV_DATA_DIR;
  std::string config_path = ARGUS_SOURCE_DIR "/deploy/surveillance_vtest/surveillance.pbtxt";
  std::string which = "all";
  std::string write_dir;
  bool vtest = false;
  int frames = 0;
  CLI::App app("Surveillance tracker quality (CLEAR-MOT, IDF1) and speed on generated clips, beside MOG2 + IoU");
  app.add_option("--data", data, "opencv-doc example data (backgrounds, vtest.avi)")->capture_default_str();
  app.add_option("--config", config_path, "argus-surveillance config")->capture_default_str();
  app.add_option("--sets", which, "tuned, held-out or all")->check(CLI::IsMember({"tuned", "held-out", "all"}))->capture_default_str();
  app.add_option("--write", write_dir, "Write the first clip of each set (frames, truth.csv, contact sheet) here");
  app.add_option("--frames", frames, "Frames per clip (0: the recipe's 300; the scripted events keep their times)");
  app.add_flag("--vtest", vtest, "Also count tracks on vtest.avi (no truth)");
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(1);
  try {
    argus::config::SurveillanceTrackerConfig cfg;
    argus::config::LoadedConfig loaded;
    argus::config::load(config_path, {}, &cfg, &loaded);
    check_config(cfg, loaded);
    SurveillanceParams params = params_of(cfg);
    params.ground = {};  // the clips have their own cameras: image boxes only, no zones
    params.zones = {};
    std::printf("argus-surveillance config: %s; clips 384x288 grey at 10 Hz; one thread\n\n", config_path.c_str());
    print_header();
    Totals all_ours[2], all_base[2];
    Coverage coverage[2];
    FalseBoxes false_boxes;
    for (const auto& set : eval::standard_sets(data)) {
      if ((which == "tuned" && set.held_out) || (which == "held-out" && !set.held_out)) continue;
      Totals ours, base;
      bool first = true;
      for (const uint64_t seed : set.seeds) {
        eval::Scene scene = eval::make_scene(set.recipe, seed);
        if (frames > 0) scene.frames = frames;
        const ClipOutput c =
            run_clip(scene, params, first && !write_dir.empty() ? write_dir + "/" + set.name : "", false_boxes);
        first = false;
        ours.add(c.ours, c.ours_ms, static_cast<uint64_t>(scene.frames));
        base.add(c.base, c.base_ms, static_cast<uint64_t>(scene.frames));
        all_ours[set.held_out].add(c.ours, c.ours_ms, static_cast<uint64_t>(scene.frames));
        coverage[set.held_out].add(c.coverage);
        all_base[set.held_out].add(c.base, c.base_ms, static_cast<uint64_t>(scene.frames));
      }
      const char* split = set.held_out ? "unseen" : "tuned";
      print_row(set.name, split, "argus", ours);
      print_row(set.name, split, "MOG2+IoU", base);
      std::fflush(stdout);
    }
    std::printf("\n");
    for (int h = 0; h < 2; ++h) {
      if (all_ours[h].frames == 0) continue;
      print_row(h ? "ALL unseen" : "ALL tuned", "", "argus", all_ours[h]);
      print_row(h ? "ALL unseen" : "ALL tuned", "", "MOG2+IoU", all_base[h]);
      const Coverage& c = coverage[h];
      std::printf("  people (>= %.0f %% visible) a blob covers (IoU > %.1f, the detector's ceiling): %.3f; a confirmed argus track: %.3f\n",
                  100 * eval::kMinVisible, eval::kMinIou, static_cast<double>(c.by_blob) / static_cast<double>(std::max<uint64_t>(1, c.people)),
                  static_cast<double>(c.by_track) / static_cast<double>(std::max<uint64_t>(1, c.people)));
      std::printf("  speed argus / MOG2+IoU: %.1fx; targets: MOTA >= 0.85 and above MOG2, >= 500 frames/s, >= 2x MOG2\n",
                  all_ours[h].fps() / std::max(1e-9, all_base[h].fps()));
    }
    std::printf("argus boxes with IoU <= %.1f to every person: %llu on a person (%llu beside a good box; %llu smaller, "
                "%llu larger), %llu on nobody\n",
                eval::kMinIou, static_cast<unsigned long long>(false_boxes.on_person),
                static_cast<unsigned long long>(false_boxes.beside_a_match),
                static_cast<unsigned long long>(false_boxes.smaller), static_cast<unsigned long long>(false_boxes.larger),
                static_cast<unsigned long long>(false_boxes.on_nobody));
    if (vtest) vtest_stats(data, params);
  } catch (const argus::Error& e) {
    std::fprintf(stderr, "tracker_quality_bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
