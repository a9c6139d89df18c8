#pragma once
// The one config loader of argus (DESIGN.md rule 4).
//
// A service config is one protobuf message stored as text format. load() parses the file,
// applies `--set field.path=value` overrides, then checks every field generically: no NaN or
// infinity, numbers inside the (argus.config.min/max) range declared in the .proto. Service
// code adds its consistency checks through LoadedConfig::check(), which reports the location
// of the offending field. Every error names the file, line, column and field:
//
//   deploy/demo/camera.pbtxt:7:3: field 'rate_hz': 5000 is above the maximum 1000

#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace argus::config {

/// What a load remembers to locate fields in later error messages.
class LoadedConfig {
 public:
  LoadedConfig() = default;
  LoadedConfig(const LoadedConfig&) = delete;
  LoadedConfig& operator=(const LoadedConfig&) = delete;

  /// "file:line:col" of a field given by its dotted path ("output.width_px"), "--set ..." for
  /// an overridden field, or "file" / "defaults" when the field is not written anywhere.
  [[nodiscard]] std::string locate(const std::string& field_path) const;
  /// Throws a usage error (exit 2) naming the field's location unless `ok`.
  void check(bool ok, const std::string& field_path, const std::string& message) const;
  /// The file the config came from ("" for defaults only).
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  friend void load(const std::string&, const std::vector<std::string>&,
                   google::protobuf::Message*, LoadedConfig*);
  std::string path_;
  const google::protobuf::Message* message_ = nullptr;
  std::unique_ptr<google::protobuf::TextFormat::ParseInfoTree> tree_;
  std::map<std::string, std::string> overrides_;  // field path -> "--set a.b=v"
};

/// Loads `path` (empty: defaults only) into `msg`, applies `overrides` ("a.b=value", in
/// order), and runs the generic checks. Throws argus::Error(kUsage) on any problem.
void load(const std::string& path, const std::vector<std::string>& overrides,
          google::protobuf::Message* msg, LoadedConfig* loaded);

/// Parses `text` as text format into `msg` (for tests and tools); errors name `origin`.
void parse_text(const std::string& text, const std::string& origin,
                google::protobuf::Message* msg);

/// The message in text format, fields in declaration order (deterministic).
[[nodiscard]] std::string to_text(const google::protobuf::Message& msg);

/// The message with every unset singular field written out at its default, in text format:
/// the effective config a service runs with (--print-config).
[[nodiscard]] std::string to_text_with_defaults(const google::protobuf::Message& msg);

}  // namespace argus::config
