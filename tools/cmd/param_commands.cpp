#include "param_commands.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "param_file.hpp"
#include "quv/dronecan/services/param_execute_opcode.hpp"
#include "quv/dronecan/services/param_get_set.hpp"
#include "quv/dronecan/services/restart_node.hpp"

namespace quv::cmd {

using namespace quv::dronecan;

namespace {

int fail(int code, const std::string& msg) {
  std::fprintf(stderr, "quv-cmd: error: %s\n", msg.c_str());
  return code;
}
std::string no_answer(const char* what, uint8_t node, double timeout_s) {
  char b[160];
  std::snprintf(b, sizeof b, "no %s response from node %u within %g s (is quv-fc running?)", what, node, timeout_s);
  return b;
}

std::string text_of(const ParamValue& v) { return fwhost::param_value_text(v); }
std::string text_of(const ParamNumericValue& v) {
  ParamValue p;
  if (v.tag == ParamNumericValue::Tag::kEmpty) return "-";
  p.tag = v.tag == ParamNumericValue::Tag::kReal ? ParamValue::Tag::kReal : ParamValue::Tag::kInteger;
  p.real_value = v.real_value;
  p.integer_value = v.integer_value;
  return text_of(p);
}
std::string name_of(const ParamGetSetResponse& r) { return std::string(r.name, r.name_len); }

ParamGetSetRequest named(const std::string& name) {
  ParamGetSetRequest q;
  q.name_len = static_cast<uint8_t>(name.size());
  std::memcpy(q.name, name.data(), name.size());
  return q;
}

// VALUE as the parameter's type: an integer for an integer parameter, a finite number for a real.
bool parse_value(const std::string& text, ParamValue::Tag tag, ParamValue& v) {
  const char* end = text.data() + text.size();
  if (tag == ParamValue::Tag::kInteger) {
    int64_t x = 0;
    const std::from_chars_result r = std::from_chars(text.data(), end, x);
    if (r.ec != std::errc() || r.ptr != end) return false;
    v.tag = tag;
    v.integer_value = x;
    return true;
  }
  char* stop = nullptr;
  const double d = std::strtod(text.c_str(), &stop);
  if (text.empty() || stop != text.c_str() + text.size() || !std::isfinite(d)) return false;
  v.tag = ParamValue::Tag::kReal;
  v.real_value = static_cast<float>(d);
  return std::isfinite(v.real_value);
}

bool within(const ParamValue& v, const ParamGetSetResponse& r) {
  const double x = v.tag == ParamValue::Tag::kReal ? double(v.real_value) : double(v.integer_value);
  auto bound = [](const ParamNumericValue& b, double fallback) {
    return b.tag == ParamNumericValue::Tag::kReal      ? double(b.real_value)
           : b.tag == ParamNumericValue::Tag::kInteger ? double(b.integer_value)
                                                       : fallback;
  };
  return x >= bound(r.min_value, -INFINITY) && x <= bound(r.max_value, INFINITY);
}

bool same_value(const ParamValue& a, const ParamValue& b) {
  if (a.tag != b.tag) return false;
  if (a.tag == ParamValue::Tag::kReal) return std::memcmp(&a.real_value, &b.real_value, sizeof(float)) == 0;
  return a.integer_value == b.integer_value;
}

bool get(Link& link, uint8_t node, const std::string& name, double timeout_s, ParamGetSetResponse& r, int& rc) {
  if (name.empty() || name.size() > ParamGetSetRequest::kMaxNameLen) {
    rc = fail(2, "a parameter name is 1 to 92 characters");
    return false;
  }
  if (!link.call(named(name), node, timeout_s, r)) {
    rc = fail(1, no_answer("param.GetSet", node, timeout_s));
    return false;
  }
  if (r.name_len == 0) {
    rc = fail(1, "node " + std::to_string(node) + " has no parameter '" + name + "' (quv-cmd param list names them)");
    return false;
  }
  return true;
}

}  // namespace

int param_list(Link& link, uint8_t node, double timeout_s) {
  std::printf("%-45s %14s %14s %14s %14s\n", "name", "value", "default", "min", "max");
  for (uint16_t i = 0; i < 8192; ++i) {
    ParamGetSetRequest q;
    q.index = i;
    ParamGetSetResponse r;
    if (!link.call(q, node, timeout_s, r)) return fail(1, no_answer("param.GetSet", node, timeout_s));
    if (r.name_len == 0) return i == 0 ? fail(1, "node " + std::to_string(node) + " lists no parameters") : 0;
    std::printf("%-45s %14s %14s %14s %14s\n", name_of(r).c_str(), text_of(r.value).c_str(),
                text_of(r.default_value).c_str(), text_of(r.min_value).c_str(), text_of(r.max_value).c_str());
  }
  return 0;
}

int param_get(Link& link, uint8_t node, const std::string& name, double timeout_s) {
  ParamGetSetResponse r;
  int rc = 0;
  if (!get(link, node, name, timeout_s, r, rc)) return rc;
  std::printf("%s = %s (default %s, range [%s, %s])\n", name_of(r).c_str(), text_of(r.value).c_str(),
              text_of(r.default_value).c_str(), text_of(r.min_value).c_str(), text_of(r.max_value).c_str());
  return 0;
}

int param_set(Link& link, uint8_t node, const std::string& name, const std::string& value, double timeout_s) {
  // Read first: the type decides how VALUE is read, and the bounds explain a refusal.
  ParamGetSetResponse now;
  int rc = 0;
  if (!get(link, node, name, timeout_s, now, rc)) return rc;
  ParamGetSetRequest q = named(name);
  if (!parse_value(value, now.value.tag, q.value))
    return fail(2, "'" + value + "' is not " + (now.value.tag == ParamValue::Tag::kInteger ? "an integer" : "a finite number") +
                       " (" + name + " is " + (now.value.tag == ParamValue::Tag::kInteger ? "an integer" : "a real") + ")");
  if (!within(q.value, now))
    return fail(2, name + " = " + value + " is outside its range [" + text_of(now.min_value) + ", " +
                       text_of(now.max_value) + "]");
  ParamGetSetResponse r;
  if (!link.call(q, node, timeout_s, r)) return fail(1, no_answer("param.GetSet", node, timeout_s));
  if (!same_value(r.value, q.value)) {
    const FcStatus& s = link.fc_status();
    const std::string why = s.seen && s.mode() != 0 && node == link.fc_node()
                                ? std::string("the flight controller is ") + fc_mode_name(s.mode()) + " (disarm first)"
                                : "refused by the node";
    return fail(1, name + " stays " + text_of(r.value) + ": " + why);
  }
  std::printf("%s = %s\n", name.c_str(), text_of(r.value).c_str());
  return 0;
}

int param_save(Link& link, uint8_t node, bool erase, double timeout_s) {
  ParamExecuteOpcodeRequest q;
  q.opcode = erase ? ParamExecuteOpcode::kOpcodeErase : ParamExecuteOpcode::kOpcodeSave;
  ParamExecuteOpcodeResponse r;
  if (!link.call(q, node, timeout_s, r)) return fail(1, no_answer("param.ExecuteOpcode", node, timeout_s));
  if (!r.ok)
    return fail(1, std::string("node ") + std::to_string(node) + " did not " + (erase ? "erase" : "save") +
                       " its parameters (armed, or no parameter file: quv-fc --params FILE; its console says which)");
  std::printf(erase ? "parameters erased: the next start takes the defaults\n" : "parameters saved\n");
  return 0;
}

int restart_node(Link& link, uint8_t node, double timeout_s) {
  RestartNodeRequest q;
  q.magic_number = RestartNode::kMagicNumber;
  RestartNodeResponse r;
  if (!link.call(q, node, timeout_s, r)) return fail(1, no_answer("RestartNode", node, timeout_s));
  if (!r.ok) return fail(1, "node " + std::to_string(node) + " refused to restart (it restarts only disarmed)");
  std::printf("node %u is restarting\n", node);
  return 0;
}

}  // namespace quv::cmd
