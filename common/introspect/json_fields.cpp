#include "common/introspect/json_fields.hpp"

#include <cctype>

#include "common/core/error.hpp"

namespace argus::introspect {
namespace {

// "tracks[0].id" and "tracks.0.id" -> {"tracks", "0", "id"}.
std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (const char c : path) {
    if (c == '.' || c == '[' || c == ']') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  if (parts.empty()) throw usage_error("--field: the path is empty");
  return parts;
}

bool is_index(const std::string& s) {
  return !s.empty() && s.size() < 10 &&
         std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

bool is_bytes_summary(const json& v) {
  return v.is_object() && v.size() == 2 && v.contains("bytes") && v.contains("fnv1a");
}

void flatten_into(const json& v, const std::string& name, std::vector<std::pair<std::string, json>>& out) {
  if (v.is_object() && !is_bytes_summary(v)) {
    for (const auto& [k, x] : v.items()) flatten_into(x, name.empty() ? k : name + "." + k, out);
  } else if (v.is_array()) {
    for (size_t i = 0; i < v.size(); ++i) flatten_into(v[i], name + "[" + std::to_string(i) + "]", out);
  } else if (is_bytes_summary(v)) {
    out.emplace_back(name + ".bytes", v["bytes"]);
  } else {
    out.emplace_back(name, v);
  }
}

}  // namespace

void check_field_path(const idl::Type& type, const std::string& path) {
  const idl::Type* t = &type;
  std::vector<uint32_t> dims;  // fixed-array dimensions still to index
  std::string done;
  for (const auto& part : split_path(path)) {
    if (!dims.empty() || t->kind == idl::Kind::kSequence) {
      if (!is_index(part)) {
        throw usage_error("--field " + path + ": " + done + " is an array: '" + part + "' is not an index (0 to 999999999)");
      }
      if (!dims.empty()) {
        if (std::stoul(part) >= dims.front()) {
          throw usage_error("--field " + path + ": " + done + " has " + std::to_string(dims.front()) + " elements");
        }
        dims.erase(dims.begin());
      } else {
        t = t->element.get();
      }
      done += "[" + part + "]";
      continue;
    }
    if (t->kind != idl::Kind::kStruct) {
      throw usage_error("--field " + path + ": " + (done.empty() ? type.name : done) + " has no fields ('" + part + "')");
    }
    const auto m = std::find_if(t->members.begin(), t->members.end(), [&](const idl::Member& x) { return x.name == part; });
    if (m == t->members.end()) {
      std::string fields;
      for (const auto& x : t->members) fields += (fields.empty() ? "" : ", ") + x.name;
      throw usage_error("--field " + path + ": " + t->name + " has no field '" + part + "' (fields: " + fields + ")");
    }
    done += (done.empty() ? "" : ".") + part;
    t = m->type.get();
    dims = m->array_dims;
  }
}

json select_field(const json& sample, const std::string& path) {
  const json* v = &sample;
  for (const auto& part : split_path(path)) {
    if (v->is_array()) {
      if (!is_index(part)) return nullptr;
      const size_t i = std::stoul(part);
      if (i >= v->size()) return nullptr;
      v = &(*v)[i];
    } else if (v->is_object() && v->contains(part)) {
      v = &(*v)[part];
    } else {
      return nullptr;
    }
  }
  return *v;
}

json without_arrays(const json& sample) {
  if (!sample.is_object()) return sample.is_array() || is_bytes_summary(sample) ? json() : sample;
  json out = json::object();
  for (const auto& [k, v] : sample.items()) {
    if (v.is_array() || is_bytes_summary(v)) continue;
    out[k] = v.is_object() ? without_arrays(v) : v;
  }
  return out;
}

std::vector<std::pair<std::string, json>> flatten(const json& sample, const std::string& name) {
  std::vector<std::pair<std::string, json>> out;
  flatten_into(sample, sample.is_object() && !is_bytes_summary(sample) ? std::string() : name, out);
  return out;
}

std::string csv_field(const json& v) {
  if (v.is_null()) return "";
  if (!v.is_string()) return v.dump();
  const std::string s = v.get<std::string>();
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace argus::introspect
