#include "common/record/mcap_reader.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>

#include "common/core/error.hpp"
#include "common/record/mcap_format.hpp"
#include "common/record/mcap_writer.hpp"

namespace argus::record {
namespace {

std::string at(uint64_t offset) { return "at byte " + std::to_string(offset); }

// A read-only mapping of a whole file.
class MappedFile {
 public:
  explicit MappedFile(const std::string& path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw usage_error("recording '" + path + "' cannot be opened: " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd_);
      throw usage_error("recording '" + path + "' is not a regular file");
    }
    size_ = static_cast<size_t>(st.st_size);
    if (size_ > 0) {
      void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd_, 0);
      if (p == MAP_FAILED) {
        ::close(fd_);
        throw runtime_error("cannot map recording '" + path + "': " + std::strerror(errno));
      }
      data_ = static_cast<const uint8_t*>(p);
      ::madvise(p, size_, MADV_SEQUENTIAL);
    }
  }
  ~MappedFile() {
    if (data_ != nullptr) ::munmap(const_cast<uint8_t*>(data_), size_);
    if (fd_ >= 0) ::close(fd_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  [[nodiscard]] std::span<const uint8_t> bytes() const { return {data_, size_}; }

 private:
  int fd_ = -1;
  const uint8_t* data_ = nullptr;
  size_t size_ = 0;
};

// Refuses, before allocating, a claimed size the compressed bytes cannot give: a damaged
// chunk header must not make the reader allocate gigabytes (found by tests/fuzz).
void check_plausible(const std::string& compression, std::span<const uint8_t> in, uint64_t size) {
  if (compression == "zstd") {
    const unsigned long long declared = ZSTD_getFrameContentSize(in.data(), in.size());
    if (declared == ZSTD_CONTENTSIZE_ERROR) throw runtime_error("zstd: not a zstd frame");
    if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != size) throw runtime_error("zstd: size mismatch");
    // Without a declared size: at most one 128 KiB block per 4 bytes (an RLE block).
    if (declared == ZSTD_CONTENTSIZE_UNKNOWN && size / (uint64_t{128} << 10) > in.size() / 4) {
      throw runtime_error("zstd: size mismatch");
    }
  } else if (compression == "lz4") {
    // LZ4 expands at most about 255:1.
    if (size / 256 > in.size()) throw runtime_error("lz4: size mismatch");
  } else if (compression.empty()) {
    if (in.size() != size) throw runtime_error("uncompressed chunk size mismatch");
  }
}

std::vector<uint8_t> decompress(const std::string& compression, std::span<const uint8_t> in,
                                uint64_t size) {
  check_plausible(compression, in, size);
  std::vector<uint8_t> out(static_cast<size_t>(size));
  if (compression == "zstd") {
    const size_t n = ZSTD_decompress(out.data(), out.size(), in.data(), in.size());
    if (ZSTD_isError(n) != 0 || n != out.size()) {
      throw runtime_error(std::string("zstd: ") + (ZSTD_isError(n) != 0 ? ZSTD_getErrorName(n) : "size mismatch"));
    }
  } else if (compression == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)) != 0) {
      throw runtime_error("lz4: cannot create a context");
    }
    std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> guard(ctx, LZ4F_freeDecompressionContext);
    size_t dst = out.size(), src = in.size();
    const size_t r = LZ4F_decompress(ctx, out.data(), &dst, in.data(), &src, nullptr);
    if (LZ4F_isError(r) != 0 || dst != out.size()) {
      throw runtime_error(std::string("lz4: ") + (LZ4F_isError(r) != 0 ? LZ4F_getErrorName(r) : "size mismatch"));
    }
  } else if (compression.empty()) {
    if (in.size() != size) throw runtime_error("uncompressed chunk size mismatch");
    if (!in.empty()) std::memcpy(out.data(), in.data(), in.size());  // memcpy(nullptr, ..., 0) is UB
  } else {
    throw runtime_error("unsupported chunk compression '" + compression + "'");
  }
  return out;
}

SchemaRecord parse_schema(Cursor& c) {
  SchemaRecord s;
  s.id = c.u16();
  s.name = c.str();
  s.encoding = c.str();
  const auto d = c.bytes32();
  s.data.assign(d.begin(), d.end());
  return s;
}

ChannelRecord parse_channel(Cursor& c) {
  ChannelRecord ch;
  ch.id = c.u16();
  ch.schema_id = c.u16();
  ch.topic = c.str();
  ch.message_encoding = c.str();
  ch.metadata = c.string_map();
  return ch;
}

MessageView parse_message(Cursor& c) {
  MessageView m;
  m.channel_id = c.u16();
  m.sequence = c.u32();
  m.log_time_ns = c.u64();
  m.publish_time_ns = c.u64();
  m.data = c.take(c.left());
  return m;
}

// Records of a chunk's (decompressed) body into `out`; throws on malformed content (the
// caller then drops the whole chunk: no message of a damaged chunk is handed over).
uint64_t parse_chunk_records(std::span<const uint8_t> body, RecordBatch& out) {
  Cursor c(body);
  uint64_t messages = 0;
  while (c.left() > 0) {
    const auto op = static_cast<Opcode>(c.u8());
    Cursor rec(c.take(c.u64()));
    switch (op) {
      case Opcode::kSchema: out.schemas.push_back(parse_schema(rec)); break;
      case Opcode::kChannel: out.channels.push_back(parse_channel(rec)); break;
      case Opcode::kMessage:
        out.messages.push_back(parse_message(rec));
        ++messages;
        break;
      default:
        throw runtime_error("record 0x" + std::to_string(static_cast<int>(op)) + " not allowed in a chunk");
    }
  }
  return messages;
}

}  // namespace

void RecordBatch::clear() {
  owner.reset();
  schemas.clear();
  channels.clear();
  messages.clear();
  start_time_ns = 0;
  chunk = false;
}

struct McapScanner::Impl {
  ScannerOptions options;
  std::shared_ptr<const MappedFile> mapped;
  std::span<const uint8_t> file;
  uint64_t pos = 8;
  bool data_end = false;
  bool finished = false;
  ScanReport report;

  void finish() {
    if (finished) return;
    finished = true;
    if (!report.complete && report.problems.empty()) report.problems.push_back("the file ends without a footer");
  }

  // One top-level record; true when it filled `batch` with something for the caller.
  bool read_record(RecordBatch& batch) {
    if (file.size() - pos < 9) {
      report.problems.push_back(std::to_string(file.size() - pos) + " stray bytes " + at(pos) + " (torn record)");
      pos = file.size();
      return false;
    }
    const auto op = static_cast<Opcode>(file[pos]);
    uint64_t len = 0;
    for (int i = 0; i < 8; ++i) len |= static_cast<uint64_t>(file[pos + 1 + static_cast<uint64_t>(i)]) << (8 * i);
    if (len > file.size() - pos - 9) {
      report.problems.push_back("record 0x" + std::to_string(static_cast<int>(op)) + " " + at(pos) + " claims " +
                                std::to_string(len) + " bytes, only " + std::to_string(file.size() - pos - 9) +
                                " left (torn end: the writer did not finish)");
      pos = file.size();
      return false;
    }
    Cursor rec(file.subspan(pos + 9, len));
    const uint64_t record_start = pos;
    pos += 9 + len;
    bool filled = false;
    try {
      switch (op) {
        case Opcode::kHeader:
          report.profile = rec.str();
          report.library = rec.str();
          report.header_ok = true;
          break;
        case Opcode::kSchema:
          if (!data_end) {
            batch.schemas.push_back(parse_schema(rec));
            filled = true;
          }
          break;
        case Opcode::kChannel:
          if (!data_end) {
            batch.channels.push_back(parse_channel(rec));
            filled = true;
          }
          break;
        case Opcode::kMessage: {
          batch.messages.push_back(parse_message(rec));
          batch.start_time_ns = batch.messages.back().log_time_ns;
          batch.owner = mapped;
          ++report.messages;
          filled = true;
          break;
        }
        case Opcode::kChunk: {
          if (options.skip_chunks) break;
          ChunkInfo ci;
          ci.offset = record_start;
          ci.start_time_ns = rec.u64();
          ci.end_time_ns = rec.u64();
          ci.uncompressed_size = rec.u64();
          const uint32_t crc = rec.u32();
          ci.compression = rec.str();
          const auto body = rec.take(rec.u64());
          ci.compressed_size = body.size();
          if (ci.uncompressed_size > (uint64_t{1} << 34)) throw runtime_error("implausible chunk size");
          auto raw = std::make_shared<std::vector<uint8_t>>(decompress(ci.compression, body, ci.uncompressed_size));
          if (crc != 0 && crc32(*raw) != crc) throw runtime_error("chunk CRC mismatch");
          RecordBatch parsed;  // the whole chunk is validated before any of it is handed over
          ci.messages = parse_chunk_records(*raw, parsed);
          batch = std::move(parsed);
          batch.owner = std::move(raw);
          batch.start_time_ns = ci.start_time_ns;
          batch.chunk = true;
          report.messages += ci.messages;
          report.chunks.push_back(ci);
          filled = true;
          break;
        }
        case Opcode::kMetadata: {
          const std::string name = rec.str();
          report.metadata[name] = rec.string_map();
          break;
        }
        case Opcode::kDataEnd:
          data_end = true;
          break;
        case Opcode::kFooter: {
          const uint64_t summary_start = rec.u64();
          (void)rec.u64();
          const uint32_t crc = rec.u32();
          const bool magic = file.size() - pos == 8 && std::memcmp(file.data() + pos, kMagic, 8) == 0;
          report.complete = data_end && magic;
          if (summary_start > 0 && summary_start <= record_start) {
            const auto covered = file.subspan(summary_start, record_start + 9 + 16 - summary_start);
            report.summary_crc_ok = crc == 0 || crc32(covered) == crc;
          }
          if (!magic) report.problems.push_back("no trailing magic after the footer");
          pos = file.size();
          break;
        }
        default:
          break;  // summary records, indexes: checked through the footer CRC
      }
    } catch (const Error& e) {
      batch.clear();
      filled = false;
      if (op == Opcode::kChunk) {
        ++report.bad_chunks;
        report.problems.push_back("chunk " + at(record_start) + " skipped: " + e.what());
      } else {
        report.problems.push_back("record 0x" + std::to_string(static_cast<int>(op)) + " " + at(record_start) +
                                  " skipped: " + e.what());
      }
    }
    report.end_offset = pos;
    return filled;
  }
};

McapScanner::McapScanner(const std::string& path, ScannerOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  // Mapped, not read: a recording can be larger than memory; pages come and go as needed.
  impl_->mapped = std::make_shared<const MappedFile>(path);
  impl_->file = impl_->mapped->bytes();
  impl_->report.file_size = impl_->file.size();
  if (impl_->file.size() < 8 || std::memcmp(impl_->file.data(), kMagic, 8) != 0) {
    throw usage_error("'" + path + "' is not an MCAP file (no MCAP magic at its start)");
  }
}

McapScanner::~McapScanner() = default;

bool McapScanner::next(RecordBatch& batch) {
  batch.clear();
  while (impl_->pos < impl_->file.size()) {
    if (impl_->read_record(batch)) return true;
  }
  impl_->finish();
  return false;
}

const ScanReport& McapScanner::report() const { return impl_->report; }

ScanReport scan_mcap_by_topic(const std::string& path,
                              const std::function<void(const std::string& topic, const MessageView&)>& on_message) {
  std::map<uint16_t, std::string> topic_of;
  ScanVisitor v;
  v.on_channel = [&](const ChannelRecord& c) { topic_of[c.id] = c.topic; };
  v.on_message = [&](const MessageView& m) {
    const auto it = topic_of.find(m.channel_id);
    if (it != topic_of.end()) on_message(it->second, m);
  };
  return scan_mcap(path, v);
}

ScanReport scan_mcap(const std::string& path, const ScanVisitor& v) {
  McapScanner scanner(path, ScannerOptions{v.skip_chunks});
  RecordBatch batch;
  bool stopped = false;
  while (!(stopped = v.keep_going && !v.keep_going()) && scanner.next(batch)) {
    for (const auto& s : batch.schemas) {
      if (v.on_schema) v.on_schema(s);
    }
    for (const auto& c : batch.channels) {
      if (v.on_channel) v.on_channel(c);
    }
    for (const auto& m : batch.messages) {
      if (v.on_message) v.on_message(m);
    }
  }
  ScanReport r = scanner.report();
  if (stopped && !r.complete && r.problems.empty()) r.problems.push_back("the file ends without a footer");
  return r;
}

ScanReport recover_mcap(const std::string& in_path, const std::string& out_path) {
  WriterOptions wo;
  wo.library = "argus (recovered)";
  McapWriter out(out_path, wo);
  std::map<uint16_t, uint16_t> schema_map, channel_map;
  ScanVisitor v;
  v.on_schema = [&](const SchemaRecord& s) {
    if (schema_map.count(s.id) == 0) schema_map[s.id] = out.add_schema(s.name, s.encoding, s.data);
  };
  v.on_channel = [&](const ChannelRecord& c) {
    if (channel_map.count(c.id) != 0) return;
    const auto sid = schema_map.count(c.schema_id) != 0 ? schema_map[c.schema_id] : uint16_t{0};
    channel_map[c.id] = out.add_channel(sid, c.topic, c.message_encoding, c.metadata);
  };
  v.on_message = [&](const MessageView& m) {
    const auto it = channel_map.find(m.channel_id);
    if (it == channel_map.end()) return;  // its channel record was lost
    out.write(it->second, m.sequence, m.log_time_ns, m.publish_time_ns, m.data);
  };
  ScanReport r = scan_mcap(in_path, v);
  for (const auto& [name, values] : r.metadata) out.add_metadata(name, values);
  out.close();
  return r;
}

}  // namespace argus::record
