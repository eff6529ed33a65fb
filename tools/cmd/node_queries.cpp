#include "node_queries.hpp"

#include <cstdio>
#include <map>
#include <string>

#include "quv/dronecan/services/get_node_info.hpp"
#include "quv/hal/posix_time.hpp"

namespace quv::cmd {

using namespace quv::dronecan;

namespace {

int fail(const std::string& msg) {
  std::fprintf(stderr, "quv-cmd: error: %s\n", msg.c_str());
  return 1;
}

const char* health_name(unsigned h) {
  static const char* const names[] = {"ok", "warning", "error", "critical"};
  return h < 4 ? names[h] : "?";
}
const char* uavcan_mode_name(unsigned m) {
  static const char* const names[] = {"operational", "initialization", "maintenance", "software_update",
                                      "?",           "?",              "?",           "offline"};
  return m < 8 ? names[m] : "?";
}
std::string node_name(const GetNodeInfoResponse& r) { return std::string(r.name, r.name_len); }
std::string unique_id_hex(const GetNodeInfoResponse& r) {
  std::string s;
  char b[3];
  for (uint8_t x : r.hardware_version.unique_id) {
    std::snprintf(b, sizeof b, "%02x", x);
    s += b;
  }
  return s;
}
std::string software_version(const SoftwareVersion& v) {
  char b[48];
  if (v.optional_field_flags & SoftwareVersion::kOptionalFieldFlagVcsCommit)
    std::snprintf(b, sizeof b, "%u.%u commit %08x", v.major, v.minor, unsigned(v.vcs_commit));
  else
    std::snprintf(b, sizeof b, "%u.%u commit unknown", v.major, v.minor);
  return b;
}

}  // namespace

int print_node_info(Link& link, uint8_t node, double timeout_s) {
  GetNodeInfoResponse r;
  if (!link.call(GetNodeInfoRequest{}, node, timeout_s, r))
    return fail("no GetNodeInfo response from node " + std::to_string(node) + " within " + std::to_string(timeout_s) +
                " s (is quv-fc running?)");
  std::printf("node %u: %s\n", node, node_name(r).c_str());
  std::printf("software: %s\n", software_version(r.software_version).c_str());
  std::printf("unique_id: %s\n", unique_id_hex(r).c_str());
  std::printf("health=%s mode=%s uptime=%us vendor_status=0x%04x\n", health_name(r.status.health),
              uavcan_mode_name(r.status.mode), unsigned(r.status.uptime_sec), unsigned(r.status.vendor_specific_status_code));
  return 0;
}

int print_nodes(Link& link, double listen_s, double timeout_s) {
  struct Asked {
    RequestKey key;
    uint64_t at_us = 0;
  };
  std::map<uint8_t, Asked> asked;                 // node -> its latest request
  std::map<uint8_t, GetNodeInfoResponse> known;  // node -> its answer
  // Asks every node heard and not known yet, again a second after the last time.
  auto ask_new = [&] {
    for (const auto& [id, status] : link.nodes()) {
      if (known.count(id)) continue;
      auto a = asked.find(id);
      if (a != asked.end() && link.now_us() - a->second.at_us < 1'000'000) continue;
      Asked next;
      if (!link.ask(GetNodeInfoRequest{}, id, next.key)) return false;
      next.at_us = link.now_us();
      asked[id] = next;
    }
    return true;
  };
  auto take_answers = [&] {
    Link::Transfer t;
    for (const auto& [id, a] : asked) {
      GetNodeInfoResponse r;
      if (!known.count(id) && link.answer(a.key, t) && decode_transfer(t, r)) known[id] = r;
    }
  };
  const uint64_t listen_end = link.now_us() + uint64_t(listen_s * 1e6);
  while (link.now_us() < listen_end && !hal::stop_requested()) {
    link.pump(20);
    if (!ask_new()) return fail("could not send a GetNodeInfo request");
    take_answers();
  }
  if (link.nodes().empty()) return fail("no NodeStatus heard within " + std::to_string(listen_s) + " s");
  const uint64_t answers_end = link.now_us() + uint64_t(timeout_s * 1e6);
  while (known.size() < link.nodes().size() && link.now_us() < answers_end && !hal::stop_requested()) {
    link.pump(20);
    if (!ask_new()) return fail("could not send a GetNodeInfo request");
    take_answers();
  }
  std::printf("%-4s %-8s %-15s %10s  %s\n", "node", "health", "mode", "uptime_s", "name");
  for (const auto& [id, s] : link.nodes()) {
    const auto k = known.find(id);
    std::printf("%-4u %-8s %-15s %10u  %s\n", id, health_name(s.health), uavcan_mode_name(s.mode), unsigned(s.uptime_sec),
                k != known.end() ? node_name(k->second).c_str() : "(no GetNodeInfo answer)");
  }
  return 0;
}

}  // namespace quv::cmd
