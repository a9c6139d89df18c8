// argus bag info | recover (common/record does the work).

#include <iostream>

#include "common/core/error.hpp"
#include "common/record/bag_info.hpp"
#include "common/record/mcap_reader.hpp"
#include "services/argus/commands.hpp"

namespace argus::cli {

Command add_bag(CLI::App& app) {
  app.require_subcommand(1);
  struct Options {
    std::string file, out;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* info = app.add_subcommand("info", "Topics, types, counts, rates, duration, size, lost counts");
  info->add_option("file", o->file, "Recording (.mcap)")->required()->check(CLI::ExistingFile);
  info->add_flag("--json", o->json, "JSON output for scripts");
  auto* recover = app.add_subcommand(
      "recover", "Rebuild a valid, indexed file from a recording whose writer was killed or damaged");
  recover->add_option("file", o->file, "Damaged recording")->required()->check(CLI::ExistingFile);
  recover->add_option("-o,--output", o->out, "Recovered file")->required();
  return [o, info]() -> int {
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
