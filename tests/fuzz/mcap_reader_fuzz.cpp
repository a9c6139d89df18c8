// libFuzzer harness: the bytes as an .mcap file through every read path of common/record.
// The reader maps a file (no in-memory API), so the bytes go to a scratch file in /dev/shm
// unique to this process. Not MCAP at all (usage error) is fine; anything else that throws,
// crashes, or breaks the invariants below is a bug.

#include <cstdio>
#include <map>
#include <memory>
#include <set>

#include "common/core/error.hpp"
#include "common/idl/cdr_json.hpp"
#include "common/idl/idl_types.hpp"
#include "common/record/bag_info.hpp"
#include "common/record/mcap_reader.hpp"
#include "tests/fuzz/harness.hpp"

namespace argus::fuzz {
namespace {

struct Channel {
  record::ChannelRecord record;
  std::shared_ptr<idl::TypeRegistry> schema;  // null: no omgidl schema that parses
  idl::TypePtr type;
};

// A full scan the way `argus bag export` reads: omgidl schemas parsed, CDR messages decoded
// to JSON. Returns how many messages had a channel record before them (what recovery keeps).
uint64_t full_scan(const std::string& path, record::ScanReport* report) {
  std::map<uint16_t, record::SchemaRecord> schemas;
  std::map<uint16_t, Channel> channels;
  uint64_t with_channel = 0;
  record::ScanVisitor v;
  v.on_schema = [&](const record::SchemaRecord& s) { schemas.emplace(s.id, s); };
  v.on_channel = [&](const record::ChannelRecord& c) {
    if (channels.count(c.id) != 0) return;
    Channel ch;
    ch.record = c;
    const auto s = schemas.find(c.schema_id);
    if (s != schemas.end() && s->second.encoding == "omgidl") {
      std::string type = s->second.name;
      if (const auto t = c.metadata.find("dds_type"); t != c.metadata.end()) type = t->second;
      try {
        auto reg = std::make_shared<idl::TypeRegistry>();
        reg->load_text(c.topic, std::string(s->second.data.begin(), s->second.data.end()));
        ch.type = reg->find(type);
        ch.schema = reg;
        (void)reg->names();
        (void)reg->schema_text(type);
      } catch (const Error&) {
        // a schema that does not parse: no JSON, like bag export
      }
    }
    channels.emplace(c.id, std::move(ch));
  };
  v.on_message = [&](const record::MessageView& m) {
    const auto it = channels.find(m.channel_id);
    if (it == channels.end()) return;
    ++with_channel;
    if (it->second.type == nullptr) return;
    try {
      (void)idl::cdr_to_json(*it->second.type, m.data).dump();
    } catch (const Error&) {
      // bytes that do not fit the type: skipped, like bag export
    }
  };
  *report = record::scan_mcap(path, v);
  return with_channel;
}

void check_report(const record::ScanReport& r, size_t size, const char* which) {
  const std::string w = which;
  if (r.file_size != size) fail(w + ": file_size differs from the bytes written");
  if (r.end_offset > r.file_size) fail(w + ": end_offset past the end of the file");
  for (const auto& c : r.chunks) {
    if (c.offset >= r.file_size) fail(w + ": a chunk starts past the end of the file");
  }
  if (!r.complete && r.problems.empty()) fail(w + ": incomplete file without a problem");
}

}  // namespace

int mcap_reader(const uint8_t* data, size_t size) {
  const std::string in = scratch_path("in.mcap");
  const std::string out = scratch_path("recovered.mcap");
  write_file(in, data, size);
  struct Cleanup {
    std::string a, b;
    ~Cleanup() {
      std::remove(a.c_str());
      std::remove(b.c_str());
    }
  } cleanup{in, out};

  record::ScanReport full;
  uint64_t kept = 0;
  try {
    kept = full_scan(in, &full);
  } catch (const Error& e) {
    if (e.code() == ExitCode::kUsage) return 0;  // not MCAP at all
    throw;
  }
  check_report(full, size, "scan");

  // The quick look (chunks skipped) and a scan stopped after the first message.
  record::ScanVisitor quick;
  quick.skip_chunks = true;
  const record::ScanReport q = record::scan_mcap(in, quick);
  check_report(q, size, "quick scan");
  if (!q.chunks.empty()) fail("quick scan: chunks listed although skipped");

  uint64_t seen = 0;
  record::ScanVisitor stop;
  stop.on_message = [&](const record::MessageView&) { ++seen; };
  stop.keep_going = [&] { return seen == 0; };
  (void)record::scan_mcap(in, stop);
  if (seen > 0 && full.messages == 0) fail("early stop: messages a full scan does not see");

  // What `argus bag info` prints.
  const record::BagInfo info = record::bag_info(in);
  (void)record::format_bag_info(info);
  (void)record::bag_info_json(info).dump();
  if (info.scan.messages != full.messages) fail("bag info counts other messages than the scan");

  // Recovery must always give a valid, complete file with every message that had a channel.
  const record::ScanReport rr = record::recover_mcap(in, out);
  if (rr.messages != full.messages) fail("recovery scan counts other messages than the scan");
  record::ScanReport again;
  const uint64_t kept_again = full_scan(out, &again);
  if (!again.header_ok || !again.complete || !again.summary_crc_ok || !again.problems.empty()) {
    fail("the recovered file is not a clean MCAP: " +
         (again.problems.empty() ? std::string("flags") : again.problems.front()));
  }
  if (again.messages != kept || kept_again != kept) {
    fail("the recovered file has " + std::to_string(again.messages) + " messages, expected " +
         std::to_string(kept));
  }
  return 0;
}

}  // namespace argus::fuzz

ARGUS_FUZZ_TARGET(argus::fuzz::mcap_reader)
