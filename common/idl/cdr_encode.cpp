#include "common/idl/cdr_encode.hpp"

#include <yaml-cpp/yaml.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "common/core/error.hpp"

namespace argus::idl {
namespace {

using json = nlohmann::ordered_json;

class CdrWriter {
 public:
  CdrWriter() : out_{0x00, 0x01, 0x00, 0x00} {}  // CDR little endian, no options
  template <typename T>
  void put(T v) {
    align(sizeof(T));
    static_assert(std::endian::native == std::endian::little, "argus writes CDR on little-endian hosts");
    const size_t at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &v, sizeof(T));
  }
  void raw(const void* p, size_t n) {
    const size_t at = out_.size();
    out_.resize(at + n);
    if (n > 0) std::memcpy(out_.data() + at, p, n);
  }
  std::vector<uint8_t> take() { return std::move(out_); }

 private:
  // XCDR1: primitives align to their size, relative to the start of the body (after the
  // 4-byte encapsulation header).
  void align(size_t n) {
    const size_t a = std::min<size_t>(n, 8);
    const size_t body = out_.size() - 4;
    out_.resize(out_.size() + (a - body % a) % a, 0);
  }
  std::vector<uint8_t> out_;
};

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw usage_error((path.empty() ? std::string("the sample") : path) + ": " + what);
}

std::string kind_name(const Type& t) {
  switch (t.kind) {
    case Kind::kBool: return "boolean";
    case Kind::kChar: return "char";
    case Kind::kOctet: return "octet";
    case Kind::kInt8: return "int8";
    case Kind::kUInt8: return "uint8";
    case Kind::kInt16: return "short";
    case Kind::kUInt16: return "unsigned short";
    case Kind::kInt32: return "long";
    case Kind::kUInt32: return "unsigned long";
    case Kind::kInt64: return "long long";
    case Kind::kUInt64: return "unsigned long long";
    case Kind::kFloat: return "float";
    case Kind::kDouble: return "double";
    case Kind::kString: return "string";
    case Kind::kSequence: return "sequence";
    case Kind::kEnum: return "enum " + t.name;
    case Kind::kStruct: return "struct " + t.name;
  }
  return "?";
}

template <typename T>
T integer(const json& v, const std::string& path, const Type& t) {
  if (v.is_boolean() || !v.is_number()) fail(path, "expected a number for " + kind_name(t) + ", got " + v.dump());
  if (v.is_number_float()) {
    // Checked as a double before any conversion (an out-of-range double -> integer cast is UB).
    const double d = v.get<double>();
    if (!std::isfinite(d) || std::floor(d) != d) {
      fail(path, "expected a whole number for " + kind_name(t) + ", got " + v.dump());
    }
    if (d < static_cast<double>(std::numeric_limits<T>::min()) ||
        d >= std::ldexp(1.0, std::numeric_limits<T>::digits) ) {
      fail(path, v.dump() + " does not fit " + kind_name(t));
    }
    return static_cast<T>(d);
  }
  const bool fits = v.is_number_unsigned()
                        ? v.get<uint64_t>() <= static_cast<uint64_t>(std::numeric_limits<T>::max())
                        : v.get<int64_t>() >= static_cast<int64_t>(std::numeric_limits<T>::min()) &&
                              (v.get<int64_t>() < 0 ||
                               static_cast<uint64_t>(v.get<int64_t>()) <= static_cast<uint64_t>(std::numeric_limits<T>::max()));
  if (!fits) fail(path, v.dump() + " does not fit " + kind_name(t));
  return v.is_number_unsigned() ? static_cast<T>(v.get<uint64_t>()) : static_cast<T>(v.get<int64_t>());
}

void encode(const Type& t, const json* v, const std::string& path, CdrWriter& w);

void encode_member(const Member& m, const json* v, const std::string& path, CdrWriter& w) {
  if (m.array_dims.empty()) return encode(*m.type, v, path, w);
  // Fixed arrays: nested, outermost dimension first; left out = zeros.
  std::function<void(size_t, const json*, const std::string&)> dim = [&](size_t d, const json* a,
                                                                          const std::string& p) {
    const uint32_t n = m.array_dims[d];
    if (a != nullptr && (!a->is_array() || a->size() != n)) {
      fail(p, "expected an array of " + std::to_string(n) + ", got " +
                  (a->is_array() ? std::to_string(a->size()) + " elements" : a->dump()));
    }
    for (uint32_t i = 0; i < n; ++i) {
      const json* e = a != nullptr ? &(*a)[i] : nullptr;
      const std::string pi = p + "[" + std::to_string(i) + "]";
      if (d + 1 == m.array_dims.size()) {
        encode(*m.type, e, pi, w);
      } else {
        dim(d + 1, e, pi);
      }
    }
  };
  dim(0, v, path);
}

void encode(const Type& t, const json* v, const std::string& path, CdrWriter& w) {
  static const json kNull;
  const json& x = v != nullptr ? *v : kNull;
  const bool zero = v == nullptr;
  switch (t.kind) {
    case Kind::kBool:
      if (!zero && !x.is_boolean()) fail(path, "expected true or false, got " + x.dump());
      return w.put<uint8_t>(!zero && x.get<bool>() ? 1 : 0);
    case Kind::kChar: {
      if (!zero && (!x.is_string() || x.get<std::string>().size() != 1)) {
        fail(path, "expected a string of one character, got " + x.dump());
      }
      return w.put<uint8_t>(zero ? 0 : static_cast<uint8_t>(x.get<std::string>()[0]));
    }
    case Kind::kOctet:
    case Kind::kUInt8: return w.put<uint8_t>(zero ? 0 : integer<uint8_t>(x, path, t));
    case Kind::kInt8: return w.put<int8_t>(zero ? 0 : integer<int8_t>(x, path, t));
    case Kind::kInt16: return w.put<int16_t>(zero ? 0 : integer<int16_t>(x, path, t));
    case Kind::kUInt16: return w.put<uint16_t>(zero ? 0 : integer<uint16_t>(x, path, t));
    case Kind::kInt32: return w.put<int32_t>(zero ? 0 : integer<int32_t>(x, path, t));
    case Kind::kUInt32: return w.put<uint32_t>(zero ? 0 : integer<uint32_t>(x, path, t));
    case Kind::kInt64: return w.put<int64_t>(zero ? 0 : integer<int64_t>(x, path, t));
    case Kind::kUInt64: return w.put<uint64_t>(zero ? 0 : integer<uint64_t>(x, path, t));
    case Kind::kFloat:
    case Kind::kDouble: {
      double d = 0;
      if (!zero) {
        if (x.is_null()) {
          d = std::numeric_limits<double>::quiet_NaN();  // JSON's form of NaN/inf (argus bag export)
        } else if (x.is_number() && !x.is_boolean()) {
          d = x.get<double>();
        } else {
          fail(path, "expected a number for " + kind_name(t) + ", got " + x.dump());
        }
      }
      if (t.kind == Kind::kFloat) return w.put<float>(static_cast<float>(d));
      return w.put<double>(d);
    }
    case Kind::kString: {
      if (!zero && !x.is_string()) fail(path, "expected a string, got " + x.dump());
      const std::string s = zero ? std::string() : x.get<std::string>();
      if (t.bound > 0 && s.size() > t.bound) {
        fail(path, "a string of " + std::to_string(s.size()) + " bytes exceeds its bound " + std::to_string(t.bound));
      }
      w.put<uint32_t>(static_cast<uint32_t>(s.size() + 1));
      w.raw(s.c_str(), s.size() + 1);
      return;
    }
    case Kind::kSequence: {
      if (!zero && !x.is_array()) fail(path, "expected an array, got " + x.dump());
      const size_t n = zero ? 0 : x.size();
      if (t.bound > 0 && n > t.bound) {
        fail(path, "a sequence of " + std::to_string(n) + " exceeds its bound " + std::to_string(t.bound));
      }
      w.put<uint32_t>(static_cast<uint32_t>(n));
      for (size_t i = 0; i < n; ++i) encode(*t.element, &x[i], path + "[" + std::to_string(i) + "]", w);
      return;
    }
    case Kind::kEnum: {
      uint32_t e = 0;
      if (!zero && x.is_string()) {
        const auto& names = t.enumerators;
        const auto it = std::find(names.begin(), names.end(), x.get<std::string>());
        if (it == names.end()) {
          std::string all;
          for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
          fail(path, x.dump() + " is not an enumerator of " + t.name + " (" + all + ")");
        }
        e = static_cast<uint32_t>(it - names.begin());
      } else if (!zero) {
        e = integer<uint32_t>(x, path, t);
        if (e >= t.enumerators.size()) fail(path, std::to_string(e) + " is not a value of " + t.name);
      }
      return w.put<uint32_t>(e);
    }
    case Kind::kStruct: {
      if (!zero && !x.is_object()) fail(path, "expected an object for " + t.name + ", got " + x.dump());
      if (!zero) {
        for (const auto& [key, value] : x.items()) {
          const bool known = std::any_of(t.members.begin(), t.members.end(),
                                         [&](const Member& m) { return m.name == key; });
          if (!known) {
            std::string fields;
            for (const auto& m : t.members) fields += (fields.empty() ? "" : ", ") + m.name;
            fail(path.empty() ? key : path + "." + key, t.name + " has no field '" + key + "' (fields: " + fields + ")");
          }
        }
      }
      for (const auto& m : t.members) {
        const json* mv = !zero && x.contains(m.name) ? &x[m.name] : nullptr;
        encode_member(m, mv, path.empty() ? m.name : path + "." + m.name, w);
      }
      return;
    }
  }
}

json from_yaml(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined: return nullptr;
    case YAML::NodeType::Sequence: {
      json a = json::array();
      for (const auto& e : n) a.push_back(from_yaml(e));
      return a;
    }
    case YAML::NodeType::Map: {
      json o = json::object();
      for (const auto& kv : n) o[kv.first.as<std::string>()] = from_yaml(kv.second);
      return o;
    }
    case YAML::NodeType::Scalar: {
      const std::string s = n.Scalar();
      if (n.Tag() == "!") return s;  // quoted: a string, whatever it looks like
      if (s == "true" || s == "True") return true;
      if (s == "false" || s == "False") return false;
      // A number if the whole scalar is one (JSON's grammar decides), else a string.
      try {
        size_t used = 0;
        if (s.find_first_of(".eE") == std::string::npos) {
          if (!s.empty() && s[0] == '-') {
            const long long v = std::stoll(s, &used);
            if (used == s.size()) return v;
          } else {
            const unsigned long long v = std::stoull(s, &used);
            if (used == s.size()) return v;
          }
        } else {
          const double v = std::stod(s, &used);
          if (used == s.size()) return v;
        }
      } catch (const std::exception&) {
      }
      return s;
    }
  }
  return nullptr;
}

}  // namespace

std::vector<uint8_t> json_to_cdr(const Type& type, const nlohmann::ordered_json& value) {
  CdrWriter w;
  encode(type, &value, "", w);
  return w.take();
}

nlohmann::ordered_json parse_sample_text(const std::string& text) {
  try {
    return json::parse(text);
  } catch (const json::parse_error&) {
  }
  try {
    return from_yaml(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    throw usage_error("the sample is neither JSON nor YAML: " + e.msg + " at line " + std::to_string(e.mark.line + 1) +
                      ", column " + std::to_string(e.mark.column + 1) + " of '" + text + "'");
  }
}

}  // namespace argus::idl
