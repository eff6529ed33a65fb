#include "param_file.hpp"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>

#include "quv/fw/fc_params.hpp"

namespace quv::fwhost {

namespace {

using dronecan::ParamValue;

std::string bounds_text(const fw::FcParam& p) {
  std::ostringstream s;
  if (p.type == fw::FcParamType::kReal) s << "[" << p.real_min << ", " << p.real_max << "]";
  else s << "[" << p.integer_min << ", " << p.integer_max << "] (an integer)";
  return s.str();
}

// One JSON number as the parameter's value: an integer for an integer parameter, any number for
// a real one (a float's range: 1e300 is out of range, not infinity).
bool to_value(const fw::FcParam& p, const nlohmann::json& j, ParamValue& v) {
  if (p.type == fw::FcParamType::kInteger) {
    if (j.is_number_unsigned() || j.is_number_integer()) {
      if (j.is_number_unsigned() && j.get<uint64_t>() > uint64_t(INT64_MAX)) return false;
      v.tag = ParamValue::Tag::kInteger;
      v.integer_value = j.get<int64_t>();
      return true;
    }
    return false;
  }
  if (!j.is_number()) return false;
  const double d = j.get<double>();
  v.tag = ParamValue::Tag::kReal;
  v.real_value = d > 3.0e38 ? 3.0e38f : d < -3.0e38 ? -3.0e38f : static_cast<float>(d);  // then out of range
  return true;
}

// The whole file, or "" and the reason (a directory opens, and fails at the first read).
bool read_text(const std::string& path, std::string& text, std::string& why) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    why = std::strerror(errno);
    return false;
  }
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  const bool ok = !std::ferror(f);
  if (!ok) why = std::strerror(errno);
  std::fclose(f);
  return ok;
}

}  // namespace

std::string load_param_file(const std::string& path, fw::FcConfig& cfg) {
  std::string text, why;
  if (!read_text(path, text, why)) return path + ": cannot read it (" + why + ")";
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return path + ": not JSON (or a number beyond double's range)";
  if (!j.is_object()) return path + ": not a JSON object of parameter names and values";
  fw::FcConfig next = cfg;
  for (const auto& [name, value] : j.items()) {
    const fw::FcParam* p = fw::find_fc_param(name.data(), name.size());
    if (!p) return path + ": unknown parameter '" + name + "' (quv-cmd param list names them)";
    ParamValue v;
    if (!to_value(*p, value, v)) return path + ": " + name + " = " + value.dump() + ": expected a number in " + bounds_text(*p);
    const fw::FcParamError e = fw::write_fc_param(*p, v, next);
    if (e != fw::FcParamError::kNone)
      return path + ": " + name + " = " + value.dump() + ": " + fw::fc_param_error_name(e) + ", expected " + bounds_text(*p);
  }
  cfg = next;
  return "";
}

std::string param_value_text(const ParamValue& v) {
  char b[32];
  std::to_chars_result r{b, {}};
  switch (v.tag) {
    case ParamValue::Tag::kReal: r = std::to_chars(b, b + sizeof b, v.real_value); break;
    case ParamValue::Tag::kInteger: r = std::to_chars(b, b + sizeof b, v.integer_value); break;
    case ParamValue::Tag::kBoolean: return v.boolean_value ? "true" : "false";
    case ParamValue::Tag::kString: return "\"" + std::string(v.string_value, v.string_len) + "\"";
    case ParamValue::Tag::kEmpty: return "(empty)";
  }
  return std::string(b, r.ptr);
}

std::string param_file_text(const fw::FcConfig& cfg) {
  std::string out = "{\n";
  for (size_t i = 0; i < fw::fc_param_count(); ++i) {
    const fw::FcParam& p = *fw::fc_param_at(i);
    const std::string value = param_value_text(fw::read_fc_param(p, cfg));
    out += "  \"" + std::string(p.name) + "\": " + value + (i + 1 < fw::fc_param_count() ? ",\n" : "\n");
  }
  return out + "}\n";
}

bool ParamFile::save(const fw::FcConfig& cfg) {
  const std::string tmp = path_ + ".tmp";
  const std::string text = param_file_text(cfg);
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) {
    error_ = tmp + ": " + std::strerror(errno);
    return false;
  }
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed || std::rename(tmp.c_str(), path_.c_str()) != 0) {
    error_ = path_ + ": not saved (" + std::strerror(errno) + ")";
    std::remove(tmp.c_str());
    return false;
  }
  error_.clear();
  return true;
}

bool ParamFile::erase() {
  if (std::remove(path_.c_str()) != 0 && errno != ENOENT) {
    error_ = path_ + ": not erased (" + std::strerror(errno) + ")";
    return false;
  }
  error_.clear();
  return true;
}

}  // namespace quv::fwhost
