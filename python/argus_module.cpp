// The `argus` Python module (compiled part, `argus._argus`): recordings and live topics
// decoded with the IDL schemas argus stores, images as numpy arrays that share the reader's
// memory. The C++ does the reading (common/record/recording_reader), the decoding
// (common/idl/cdr_walk) and the DDS tap (common/introspect): this file only maps them to Python.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/core/error.hpp"
#include "common/core/install_paths.hpp"
#include "common/dds/reader.hpp"
#include "common/idl/cdr_walk.hpp"
#include "common/idl/idl_types.hpp"
#include "common/introspect/topic_tools.hpp"
#include "common/record/bag_info.hpp"
#include "common/record/recording_reader.hpp"

namespace py = pybind11;
using namespace std::chrono_literals;

namespace argus::python {
namespace {

using Owner = std::shared_ptr<const void>;

// Python exception types, created in PYBIND11_MODULE and kept for the interpreter's life
// (handles: no reference is dropped after the interpreter has gone).
py::handle g_recording_error, g_damaged_error, g_decode_error, g_damage_warning;

[[noreturn]] void raise(py::handle type, const std::string& message,
                        const std::vector<std::string>& problems = {}) {
  py::object e = type(message);
  e.attr("problems") = py::cast(problems);
  PyErr_SetObject(type.ptr(), e.ptr());
  throw py::error_already_set();
}

// A read-only 1-D numpy view of `bytes`, keeping `owner` alive (the chunk or mapped file).
py::array byte_view(const py::dtype& dtype, std::span<const uint8_t> bytes, const Owner& owner) {
  auto* keep = new Owner(owner);
  py::capsule base(keep, [](void* p) { delete static_cast<Owner*>(p); });
  py::array a(dtype, {static_cast<py::ssize_t>(bytes.size())}, {py::ssize_t{1}}, bytes.data(), base);
  // The bytes may be a read-only mapping of the file: numpy must never write there.
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::str utf8(std::string_view s) {
  return py::reinterpret_steal<py::str>(
      PyUnicode_DecodeUTF8(s.data(), static_cast<py::ssize_t>(s.size()), "replace"));
}

/// walk_cdr's builder for Python: structs as dicts, enums as their names, byte sequences as
/// numpy views (no copy), char sequences and strings as str.
struct PyBuilder {
  using Value = py::object;
  const Owner& owner;

  Value scalar(bool v) { return py::bool_(v); }
  template <typename T>
  Value scalar(T v) {
    if constexpr (std::is_floating_point_v<T>) {
      return py::float_(static_cast<double>(v));
    } else {
      return py::int_(v);
    }
  }
  Value string(std::string_view s) { return utf8(s); }
  Value enumerator(const idl::Type& e, uint32_t v) {
    return v < e.enumerators.size() ? Value(py::str(e.enumerators[v])) : Value(py::int_(v));
  }
  Value bytes(const idl::Type& element, std::span<const uint8_t> run) {
    if (element.kind == idl::Kind::kChar) {
      return utf8(std::string_view(reinterpret_cast<const char*>(run.data()), run.size()));
    }
    return byte_view(py::dtype(element.kind == idl::Kind::kInt8 ? "int8" : "uint8"), run, owner);
  }
  Value list(size_t /*n*/) { return py::list(); }
  void push(Value& l, Value&& item) { l.cast<py::list>().append(std::move(item)); }
  Value object(const idl::Type& /*t*/) { return py::dict(); }
  void set(Value& o, const std::string& name, Value&& v) { o.cast<py::dict>()[py::str(name)] = std::move(v); }
};

py::object decode(const idl::Type& type, std::span<const uint8_t> data, const Owner& owner) {
  try {
    idl::CdrReader reader = idl::CdrReader::of_payload(data);
    PyBuilder builder{owner};
    return idl::walk_cdr(type, reader, builder);
  } catch (const Error& e) {
    raise(g_decode_error, std::string("the message does not decode as ") + type.name + ": " + e.what());
  }
}

/// The pixels of an image-shaped message (width_px, height_px, encoding, step_bytes, data:
/// argus::msg::Image) as an array of shape (h, w) or (h, w, c) over the message's bytes;
/// None for other types.
py::object image_of(const py::object& message) {
  if (!py::isinstance<py::dict>(message)) return py::none();
  const auto d = message.cast<py::dict>();
  for (const char* k : {"width_px", "height_px", "encoding", "step_bytes", "data"}) {
    if (!d.contains(k)) return py::none();
  }
  const auto w = d["width_px"].cast<py::ssize_t>();
  const auto h = d["height_px"].cast<py::ssize_t>();
  const auto step = d["step_bytes"].cast<py::ssize_t>();
  const auto encoding = d["encoding"].cast<std::string>();
  // The pixels must be one contiguous run of bytes (a message's own, or a user's array as
  // numpy gives it): never a strided view that the image's strides would read past.
  if (!py::isinstance<py::array_t<uint8_t>>(d["data"])) {
    raise(g_decode_error, "the image's data is not an array of bytes");
  }
  const py::array data = d["data"].cast<py::array>();
  if ((data.flags() & py::array::c_style) == 0 || data.ndim() != 1) {
    raise(g_decode_error, "the image's data is not one contiguous run of bytes");
  }
  struct Layout {
    const char* dtype;
    py::ssize_t channels, size;
  };
  static const std::map<std::string, Layout> layouts = {
      {"mono8", {"uint8", 1, 1}},  {"8UC1", {"uint8", 1, 1}},    {"rgb8", {"uint8", 3, 1}},
      {"bgr8", {"uint8", 3, 1}},   {"8UC3", {"uint8", 3, 1}},    {"rgba8", {"uint8", 4, 1}},
      {"bgra8", {"uint8", 4, 1}},  {"mono16", {"uint16", 1, 2}}, {"16UC1", {"uint16", 1, 2}},
      {"32FC1", {"float32", 1, 4}},
  };
  const auto it = layouts.find(encoding);
  if (it == layouts.end()) {
    raise(g_decode_error, "image encoding '" + encoding + "' is not one the module knows (mono8, rgb8, bgr8, "
                          "rgba8, bgra8, mono16, 32FC1): use .message['data']");
  }
  const Layout& l = it->second;
  // Compared by division: the product of two recorded 32-bit values must not overflow.
  const py::ssize_t have = data.nbytes();
  if (w < 0 || h < 0 || step < w * l.channels * l.size || (h > 0 && step > have / h)) {
    raise(g_decode_error, "image of " + std::to_string(w) + "x" + std::to_string(h) + " " + encoding + ", step " +
                              std::to_string(step) + " does not fit its " + std::to_string(have) +
                              " data bytes");
  }
  std::vector<py::ssize_t> shape = {h, w}, strides = {step, l.channels * l.size};
  if (l.channels > 1) {
    shape.push_back(l.channels);
    strides.push_back(l.size);
  }
  // Based on `data`, whose flags (read-only) and owner it inherits.
  return py::array(py::dtype(l.dtype), shape, strides, data.data(), data);
}

/// One recorded message. Decoded on first access of .message / .image.
struct Message {
  std::shared_ptr<const record::RecordedTopic> topic;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0, publish_time_ns = 0;
  std::span<const uint8_t> bytes;
  Owner owner;
  bool raw = false;
  py::object decoded;  // cache

  py::object message() {
    if (raw) return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    return decoded_message();
  }
  py::object decoded_message() {
    if (!decoded) {
      if (!topic->model) {
        raise(g_decode_error, "'" + topic->topic + "' (" + topic->type + ") cannot be decoded: " +
                                  topic->schema_problem + " (raw=True gives the CDR bytes)");
      }
      decoded = decode(*topic->model, bytes, owner);
    }
    return decoded;
  }
  py::object image() { return topic->model ? image_of(decoded_message()) : py::object(py::none()); }
  py::array data() const { return byte_view(py::dtype("uint8"), bytes, owner); }
};

enum class OnDamage { kWarn, kRaise, kIgnore };

/// Iterates a recording's messages in log-time order.
class MessageIterator {
 public:
  MessageIterator(const std::string& path, record::ReadOptions options, bool raw, OnDamage on_damage)
      : path_(path), reader_(path, std::move(options)), raw_(raw), on_damage_(on_damage) {}

  Message next() {
    // The reader is released from the GIL while it reads: a second thread must not enter.
    if (busy_) throw std::runtime_error("this iterator is already being read in another thread");
    busy_ = true;
    record::RecordedMessage m;
    bool got = false;
    {
      py::gil_scoped_release release;  // reading and decompressing need no Python
      got = reader_.next(m);
    }
    busy_ = false;
    if (!got) {
      finish();
      throw py::stop_iteration();
    }
    Message out;
    out.topic = m.topic;
    out.sequence = m.sequence;
    out.log_time_ns = m.log_time_ns;
    out.publish_time_ns = m.publish_time_ns;
    out.bytes = m.data;
    out.owner = std::move(m.owner);
    out.raw = raw_;
    return out;
  }
  [[nodiscard]] const record::ScanReport& report() const { return reader_.report(); }
  [[nodiscard]] bool busy() const { return busy_; }

 private:
  void finish() {
    if (finished_) return;
    finished_ = true;
    const auto& r = reader_.report();
    if (r.problems.empty() || on_damage_ == OnDamage::kIgnore) return;
    const std::string what = "'" + path_ + "' is damaged: " + std::to_string(r.bad_chunks) +
                             " chunk(s) skipped, " + std::to_string(r.problems.size()) +
                             " problem(s); the intact messages were read. First: " + r.problems.front();
    if (on_damage_ == OnDamage::kRaise) raise(g_damaged_error, what, r.problems);
    if (PyErr_WarnEx(g_damage_warning.ptr(), what.c_str(), 2) != 0) throw py::error_already_set();
  }

  std::string path_;
  record::RecordingReader reader_;
  bool raw_;
  OnDamage on_damage_;
  bool finished_ = false;
  bool busy_ = false;  // guarded by the GIL
};

OnDamage parse_on_damage(const std::string& s) {
  if (s == "warn") return OnDamage::kWarn;
  if (s == "raise") return OnDamage::kRaise;
  if (s == "ignore") return OnDamage::kIgnore;
  throw py::value_error("on_damage must be 'warn', 'raise' or 'ignore', not '" + s + "'");
}

/// A recording (MCAP file written by argus-record, or any MCAP with omgidl schemas and CDR).
class Recording {
 public:
  explicit Recording(const std::string& path) : path_(path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      PyErr_SetObject(PyExc_FileNotFoundError,
                      py::make_tuple(2, "no recording at '" + path + "'", path).ptr());
      throw py::error_already_set();
    }
    try {
      // A quick look at the records outside chunks (argus writers put schemas and channels
      // there): the topics and their types, without decompressing anything.
      record::ScanVisitor v;
      v.skip_chunks = true;
      std::map<uint16_t, std::string> schema_names;
      v.on_schema = [&](const record::SchemaRecord& s) { schema_names[s.id] = s.name; };
      v.on_channel = [&](const record::ChannelRecord& c) {
        const auto it = c.metadata.find("dds_type");
        types_[c.topic] = it != c.metadata.end() ? it->second : schema_names[c.schema_id];
      };
      (void)record::scan_mcap(path, v);
      if (types_.empty()) {
        // Another writer's file may keep its channels inside the chunks: read them all.
        v.skip_chunks = false;
        (void)record::scan_mcap(path, v);
      }
    } catch (const Error& e) {
      raise(g_recording_error, e.what());
    }
  }

  std::unique_ptr<MessageIterator> messages(const std::optional<std::vector<std::string>>& topics, std::optional<int64_t> start,
                           std::optional<int64_t> end, bool raw, const std::string& on_damage) {
    record::ReadOptions o;
    if (topics) {
      if (topics->empty()) throw py::value_error("topics is empty: leave it out to read every topic");
      for (const auto& t : *topics) {
        if (types_.count(t) == 0) {
          std::string known;
          for (const auto& [name, type] : types_) known += (known.empty() ? "" : ", ") + name;
          throw py::key_error("no topic '" + t + "' in '" + path_ + "'; it has: " + known);
        }
      }
      o.topics = TopicFilter(*topics, "", "");
    }
    if (start && *start < 0) throw py::value_error("start must be a log time in ns >= 0");
    if (end && *end < 0) throw py::value_error("end must be a log time in ns >= 0");
    if (start && end && *end < *start) throw py::value_error("end is before start");
    if (start) o.start_ns = static_cast<uint64_t>(*start);
    if (end) o.end_ns = static_cast<uint64_t>(*end);
    try {
      return std::make_unique<MessageIterator>(path_, o, raw, parse_on_damage(on_damage));
    } catch (const Error& e) {
      raise(g_recording_error, e.what());
    }
  }

  const record::BagInfo& info() {
    if (!info_) {
      std::optional<record::BagInfo> got;
      std::string error;
      {
        py::gil_scoped_release release;  // the reading needs no Python; info_ is set with the GIL
        try {
          got = record::bag_info(path_);
        } catch (const Error& e) {
          error = e.what();
        }
      }
      if (!got) raise(g_recording_error, error);
      if (!info_) info_ = std::move(got);
    }
    return *info_;
  }
  py::dict topics() {
    const auto& i = info();
    py::dict out;
    for (const auto& t : i.topics) {
      py::dict d;
      d["type"] = t.type;
      d["messages"] = t.messages;
      d["bytes"] = t.bytes;
      d["first_log_time_ns"] = t.first_log_ns;
      d["last_log_time_ns"] = t.last_log_ns;
      d["rate_hz"] = t.rate_hz();
      d["lost"] = t.lost >= 0 ? py::object(py::int_(t.lost)) : py::object(py::none());
      d["stored"] = t.stored >= 0 ? py::object(py::int_(t.stored)) : py::object(py::none());
      out[py::str(t.topic)] = d;
    }
    return out;
  }
  const std::map<std::string, std::string>& types() const { return types_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::map<std::string, std::string> types_;
  std::optional<record::BagInfo> info_;
};

py::dict report_dict(const record::ScanReport& r) {
  py::dict d;
  d["complete"] = r.complete;
  d["messages"] = r.messages;
  d["chunks"] = r.chunks.size();
  d["bad_chunks"] = r.bad_chunks;
  d["problems"] = r.problems;
  return d;
}

/// Live samples of one topic of a running system.
class Subscriber {
 public:
  Subscriber(const std::string& topic, uint32_t domain, double wait_s, bool raw) : topic_(topic), raw_(raw) {
    if (wait_s < 0) throw py::value_error("wait must be >= 0 seconds");
    registry_.load_folder(paths::idl_dir());
    try {
      py::gil_scoped_release release;
      tap_ = std::make_unique<introspect::TopicTap>(domain, topic, wait_s, "argus-python");
    } catch (const Error& e) {
      PyErr_SetString(PyExc_TimeoutError, e.what());
      throw py::error_already_set();
    }
    type_ = registry_.find(tap_->type_name());
    if (!type_ && !raw_) {
      raise(g_decode_error, "type " + tap_->type_name() + " of '" + topic + "' is not described by the IDL in " +
                                paths::idl_dir() + " (raw=True gives the CDR bytes)");
    }
  }
  /// The next sample (dict, or bytes when raw), or None after `timeout` seconds.
  py::object take(double timeout_s) {
    if (timeout_s < 0) throw py::value_error("timeout must be >= 0 seconds");
    if (busy_) throw std::runtime_error("this subscriber is already taking in another thread");
    busy_ = true;
    struct Done {
      bool& b;
      ~Done() { b = false; }
    } done{busy_};
    auto bytes = std::make_shared<std::vector<uint8_t>>();
    dds::SampleMeta meta;
    bool got = false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (!got) {
      {
        py::gil_scoped_release release;
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
        got = tap_->take(*bytes, std::clamp(left, 0ms, 100ms), &meta);
      }
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C in a notebook
      if (!got && std::chrono::steady_clock::now() >= deadline) return py::none();
    }
    ++taken_;
    if (raw_) return py::bytes(reinterpret_cast<const char*>(bytes->data()), bytes->size());
    Owner owner = bytes;
    return decode(*type_, *bytes, owner);
  }
  const std::string& type_name() const { return tap_->type_name(); }
  const std::string& topic() const { return topic_; }
  uint64_t lost() const { return tap_->lost(); }
  uint64_t taken() const { return taken_; }

 private:
  std::string topic_;
  bool raw_;
  idl::TypeRegistry registry_;
  idl::TypePtr type_;
  std::unique_ptr<introspect::TopicTap> tap_;
  uint64_t taken_ = 0;
  bool busy_ = false;  // guarded by the GIL
};

}  // namespace
}  // namespace argus::python

PYBIND11_MODULE(_argus, m) {
  using namespace argus::python;
  m.doc() = "argus recordings and live topics, decoded with the IDL schemas argus stores.";

  g_recording_error = PyErr_NewExceptionWithDoc("argus.RecordingError",
                                                "A recording cannot be read (not MCAP, unreadable).",
                                                PyExc_RuntimeError, nullptr);
  g_damaged_error = PyErr_NewExceptionWithDoc(
      "argus.RecordingDamaged",
      "Raised at the end of messages(on_damage='raise') when parts of the file were skipped; "
      "the intact messages were yielded before. .problems lists what was skipped and why.",
      g_recording_error.ptr(), nullptr);
  g_decode_error = PyErr_NewExceptionWithDoc("argus.DecodeError",
                                             "A message's bytes do not fit its type, or its type is unknown.",
                                             PyExc_ValueError, nullptr);
  g_damage_warning = PyErr_NewExceptionWithDoc("argus.RecordingDamageWarning",
                                               "Parts of a recording were skipped (messages(on_damage='warn')).",
                                               PyExc_UserWarning, nullptr);
  if (!g_recording_error || !g_damaged_error || !g_decode_error || !g_damage_warning) throw py::error_already_set();
  m.attr("RecordingError") = g_recording_error;
  m.attr("RecordingDamaged") = g_damaged_error;
  m.attr("DecodeError") = g_decode_error;
  m.attr("RecordingDamageWarning") = g_damage_warning;

  py::class_<Message>(m, "Message", "One recorded message (items of Recording.messages()).")
      .def_property_readonly("topic", [](const Message& s) { return s.topic->topic; })
      .def_property_readonly("type", [](const Message& s) { return s.topic->type; }, "DDS type name")
      .def_readonly("log_time_ns", &Message::log_time_ns, "when the recorder received it [ns]")
      .def_readonly("publish_time_ns", &Message::publish_time_ns, "the writer's source time [ns]")
      .def_readonly("sequence", &Message::sequence)
      .def_property_readonly("message", &Message::message,
                             "The decoded message: dicts for structs, enum names as str, byte sequences as "
                             "read-only numpy arrays over the recording's memory. With raw=True: the CDR bytes.")
      .def_property_readonly("image", &Message::image,
                             "For image messages (argus::msg::Image): the pixels as a read-only numpy array "
                             "(h, w) or (h, w, channels) in the recorded channel order, without a copy; else None.")
      .def_property_readonly("data", &Message::data,
                             "The CDR bytes (encapsulation header included) as a read-only uint8 array.")
      .def("__repr__", [](const Message& s) {
        return "<argus.Message " + s.topic->topic + " " + s.topic->type + " @" + std::to_string(s.log_time_ns) +
               " ns, " + std::to_string(s.bytes.size()) + " bytes>";
      });

  py::class_<MessageIterator>(m, "MessageIterator", "Messages in log-time order.")
      .def("__iter__", [](MessageIterator& it) -> MessageIterator& { return it; })
      .def("__next__", &MessageIterator::next)
      .def_property_readonly("report",
                             [](const MessageIterator& it) {
                               if (it.busy()) throw std::runtime_error("the iterator is being read in another thread");
                               return report_dict(it.report());
                             },
                             "What was read and skipped so far: complete, messages, chunks, bad_chunks, problems.");

  py::class_<Recording>(m, "Recording",
                        "An MCAP recording. Recording(path) raises FileNotFoundError for a missing file and "
                        "argus.RecordingError for one that is not MCAP.")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("path", &Recording::path)
      .def_property_readonly("types", &Recording::types, "topic -> DDS type name (no full read needed)")
      .def_property_readonly("topics", &Recording::topics,
                             "topic -> dict(type, messages, bytes, first/last_log_time_ns, rate_hz, stored, "
                             "lost); stored/lost are the recorder's counts (None when not recorded). Reads "
                             "the whole file once.")
      .def_property_readonly("start_ns", [](Recording& r) { return r.info().first_log_ns; })
      .def_property_readonly("end_ns", [](Recording& r) { return r.info().last_log_ns; })
      .def_property_readonly("duration_s", [](Recording& r) { return r.info().duration_s(); })
      .def_property_readonly("metadata", [](Recording& r) { return r.info().scan.metadata; },
                             "metadata records: name -> {key: value}")
      .def_property_readonly("complete", [](Recording& r) { return r.info().scan.complete; },
                             "False for a file whose writer did not finish (argus bag recover mends it)")
      .def_property_readonly("problems", [](Recording& r) { return r.info().scan.problems; })
      .def("messages", &Recording::messages, py::arg("topics") = py::none(), py::arg("start") = py::none(),
           py::arg("end") = py::none(), py::arg("raw") = false, py::arg("on_damage") = "warn",
           "Iterates messages in log-time order. topics: names to read (default all; an unknown name raises "
           "KeyError). start/end: log times in ns, [start, end). raw: .message gives the CDR bytes. "
           "on_damage: 'warn' (RecordingDamageWarning at the end), 'raise' (RecordingDamaged at the end, "
           "after every intact message) or 'ignore'.")
      .def("__repr__", [](const Recording& r) {
        return "<argus.Recording " + r.path() + ", " + std::to_string(r.types().size()) + " topics>";
      });

  py::class_<Subscriber>(m, "Subscriber",
                         "Live samples of a topic of a running system, taken with a best-effort reader (it "
                         "never slows the system). Subscriber(topic, domain=0, wait=10.0, raw=False) waits "
                         "up to `wait` s for a writer (TimeoutError otherwise).")
      .def(py::init<const std::string&, uint32_t, double, bool>(), py::arg("topic"), py::arg("domain") = 0,
           py::arg("wait") = 10.0, py::arg("raw") = false)
      .def("take", &Subscriber::take, py::arg("timeout") = 1.0,
           "The next sample as a dict (bytes when raw), or None after `timeout` seconds.")
      .def_property_readonly("topic", &Subscriber::topic)
      .def_property_readonly("type", &Subscriber::type_name)
      .def_property_readonly("taken", &Subscriber::taken)
      .def_property_readonly("lost", &Subscriber::lost, "samples dropped because they were taken too slowly");
  m.def("image_of", &image_of, py::arg("message"),
        "The pixels of a decoded image message (a dict from Subscriber.take() or Message.message), or None.");
}
