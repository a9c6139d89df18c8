// argus bag info | diff | record | recover | export | filter | merge | snapshot (common/record and, for
// snapshot, common/introspect do the work).

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <optional>

#include "common/core/error.hpp"
#include "common/core/install_paths.hpp"
#include "common/core/topic_filter.hpp"
#include "common/record/bag_diff.hpp"
#include "common/record/bag_edit.hpp"
#include "common/record/bag_export.hpp"
#include "common/record/bag_info.hpp"
#include "common/record/mcap_reader.hpp"
#include "common/dds/participant.hpp"
#include "common/introspect/topic_tools.hpp"
#include "services/argus/commands.hpp"

namespace argus::cli {

Command add_bag(CLI::App& app) {
  app.require_subcommand(1);
  struct Options {
    std::string file, out, other;
    bool json = false;
    std::vector<std::string> topics;
    std::string regex, exclude;
    std::string images = "png";
    bool images_json = false;
    double fps = 0;
    std::optional<double> start_s, end_s;
    std::string compression = "zstd";
    std::vector<std::string> inputs;
    std::optional<uint32_t> domain;
    introspect::SnapshotRequest snapshot;
  };
  auto o = std::make_shared<Options>();
  auto* info = app.add_subcommand("info", "Topics, types, counts, rates, duration, size, lost counts");
  info->add_option("file", o->file, "Recording (.mcap)")->required()->check(CLI::ExistingFile);
  info->add_flag("--json", o->json, "JSON output for scripts");
  auto* recover = app.add_subcommand(
      "recover", "Rebuild a valid, indexed file from a recording whose writer was killed or damaged");
  recover->add_option("file", o->file, "Damaged recording")->required()->check(CLI::ExistingFile);
  recover->add_option("-o,--output", o->out, "Recovered file")->required();
  auto* diff = app.add_subcommand(
      "diff", "Compare two recordings topic by topic, message by message (exit 0 only if identical)");
  diff->add_option("a", o->file, "First recording")->required()->check(CLI::ExistingFile);
  diff->add_option("b", o->other, "Second recording")->required()->check(CLI::ExistingFile);
  diff->add_option("--topics", o->topics, "Compare only these topics");
  diff->add_option("--regex", o->regex, "Compare also topics matching this expression");
  diff->add_option("--exclude", o->exclude, "Never compare topics matching this expression");
  auto* exp = app.add_subcommand(
      "export", "Images of a topic to PNG files or a video; any message to JSON lines");
  exp->add_option("file", o->file, "Recording (.mcap)")->required()->check(CLI::ExistingFile);
  exp->add_option("-o,--output", o->out, "Output folder (made if missing)")->required();
  exp->add_option("--topics", o->topics, "Topics to export (default: all)");
  exp->add_option("--regex", o->regex, "Export also topics matching this expression");
  exp->add_option("--exclude", o->exclude, "Never export topics matching this expression");
  exp->add_option("--images", o->images, "Image topics as: png (numbered files), video (MJPG .avi), json")
      ->check(CLI::IsMember({"png", "video", "json"}));
  exp->add_flag("--images-json", o->images_json, "Also write JSON lines for image topics (pixels summarised)");
  exp->add_option("--fps", o->fps, "Video frame rate (default: the recorded rate)")->check(CLI::NonNegativeNumber);
  exp->footer("Writes <output>/<topic>.jsonl (one JSON object per message: log_time_ns, publish_time_ns,\n"
              "sequence, message), <output>/<topic>/NNNNNN.png or <output>/<topic>.avi.");
  auto* filt = app.add_subcommand("filter", "A recording of chosen topics and a time range of another");
  filt->add_option("file", o->file, "Recording (.mcap)")->required()->check(CLI::ExistingFile);
  filt->add_option("-o,--output", o->out, "New recording")->required();
  filt->add_option("--topics", o->topics, "Keep these topics (default: all)");
  filt->add_option("--regex", o->regex, "Keep also topics matching this expression");
  filt->add_option("--exclude", o->exclude, "Drop topics matching this expression");
  filt->add_option("--start", o->start_s, "Keep from S seconds after the recording's first message")
      ->check(CLI::NonNegativeNumber);
  filt->add_option("--end", o->end_s, "Keep until E seconds after the recording's first message (exclusive)")
      ->check(CLI::NonNegativeNumber);
  filt->add_option("--compression", o->compression, "Chunk compression of the output")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}))->capture_default_str();
  filt->footer("Example: argus bag filter run.mcap -o cut.mcap --topics plaza/image surveillance/tracks "
                 "--start 2 --end 5\nSchemas, channel metadata and the file's metadata are kept.");
  auto* merge = app.add_subcommand("merge", "One recording of several, their messages in log-time order");
  merge->add_option("files", o->inputs, "Recordings (.mcap), two or more")->required()->check(CLI::ExistingFile);
  merge->add_option("-o,--output", o->out, "New recording")->required();
  merge->add_option("--compression", o->compression, "Chunk compression of the output")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}))->capture_default_str();
  merge->footer("Example: argus bag merge camera.mcap tracks.mcap -o both.mcap\n"
                "A topic in several files is one channel; it must have one type.");
  auto* snap = app.add_subcommand("snapshot", "Ask the recorders in snapshot mode to write what they hold now");
  snap->add_option("--domain", o->domain, "DDS domain (default: ARGUS_DOMAIN, else 0)")->check(CLI::Range(0, 232));
  snap->add_option("--recorder", o->snapshot.recorder, "Only this recorder (its name; default: every one)");
  snap->add_option("--reason", o->snapshot.reason, "Kept in the snapshot's metadata")->capture_default_str();
  snap->add_option("--wait", o->snapshot.wait_s, "Seconds to wait for a recorder")->capture_default_str();
  snap->footer("Example: argus-record -o run.mcap --snapshot-seconds 30 &  ...  argus bag snapshot --reason "
               "'lost the walker'\n-> run_snapshot_000.mcap with the last 30 s (kill -USR1 <pid> does the same).");
  auto* rec = app.add_subcommand("record", "Same as argus-record (all its options pass through)");
  rec->allow_extras();
  rec->prefix_command();
  return [o, info, diff, rec, exp, filt, merge, snap]() -> int {
    if (snap->parsed()) {
      o->snapshot.domain = dds::resolve_domain(o->domain, 0);
      return introspect::request_snapshot(o->snapshot, std::cout);
    }
    if (filt->parsed()) {
      record::FilterOptions fo;
      fo.topics = TopicFilter(o->topics, o->regex, o->exclude);
      fo.start_s = o->start_s;
      fo.end_s = o->end_s;
      fo.compression = record::parse_compression(o->compression);
      std::cout << record::format_edit(record::filter_recording(o->file, o->out, fo), o->out);
      return 0;
    }
    if (merge->parsed()) {
      std::cout << record::format_edit(
          record::merge_recordings(o->inputs, o->out, record::parse_compression(o->compression)), o->out);
      return 0;
    }
    if (rec->parsed()) {
      // The recorder is its own process (it has its own signals, DDS participants and exit
      // code): run it in this process' place.
      const std::string binary = paths::binary_dir() + "/argus-record";
      std::vector<std::string> args{binary};
      for (const auto& a : rec->remaining()) args.push_back(a);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(binary.c_str(), argv.data());
      throw runtime_error("cannot start " + binary + ": " + std::strerror(errno));
    }
    if (diff->parsed()) {
      const TopicFilter filter(o->topics, o->regex, o->exclude);
      const record::DiffResult d = record::diff_recordings(o->file, o->other, filter);
      std::cout << record::format_diff(d, o->file, o->other);
      return d.identical() ? 0 : 1;
    }
    if (exp->parsed()) {
      record::ExportOptions eo;
      eo.out_dir = o->out;
      eo.filter = TopicFilter(o->topics, o->regex, o->exclude);
      eo.images = o->images == "png" ? record::ImageExport::kPng
                  : o->images == "video" ? record::ImageExport::kVideo : record::ImageExport::kNone;
      eo.images_as_json = o->images_json || o->images == "json";
      eo.video_fps = o->fps;
      eo.progress = [](uint64_t n) {
        if (n % 4096 == 0) std::cerr << "  " << n << " messages exported\n";
      };
      const record::ExportReport r = record::export_recording(o->file, eo);
      std::cout << record::format_export(r, o->out);
      return 0;
    }
    if (info->parsed()) {
      const record::BagInfo bi = record::bag_info(o->file);
      std::cout << (o->json ? record::bag_info_json(bi).dump(2) + "\n" : record::format_bag_info(bi));
      return 0;
    }
    if (o->out == o->file) throw usage_error("recover: the output must be another file than the input");
    const record::ScanReport r = record::recover_mcap(o->file, o->out);
    std::cout << "recovered " << r.messages << " messages in " << r.chunks.size() << " chunks from "
              << o->file << " into " << o->out << "\n";
    for (const auto& p : r.problems) std::cout << "  skipped: " << p << "\n";
    return 0;
  };
}

}  // namespace argus::cli
