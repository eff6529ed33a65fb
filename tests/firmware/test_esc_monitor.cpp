// EscMonitor against its rules written out by hand (esc_monitor.hpp): when an ESC counts as silent,
// as failing with errors, or as missing its commanded speed, and what restart() forgets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "quv/fw/esc_monitor.hpp"

namespace quv::fw {
namespace {

constexpr uint64_t kMs = 1000;

struct MonitorRig {
  // tau_s < 0: the configured motor lag; 0: an ideal motor (expected speed = the command).
  explicit MonitorRig(double tau_s = -1.0) : cfg(config(tau_s)), monitor(cfg.escs, cfg.thrusters) {}
  static FcConfig config(double tau_s) {
    FcConfig c = default_fc_config();
    if (tau_s >= 0) c.thrusters.tau_m = Scalar(tau_s);
    return c;
  }
  FcConfig cfg;
  EscMonitor monitor;
  int16_t raw[4] = {0, 0, 0, 0};

  // The rpm of a speed commanded by `r` RawCommand steps: r / 8191 * omega_max in rad/s.
  int32_t rpm_of_raw(int r) const {
    return int32_t(std::lround(double(r) / cfg.thrusters.raw_max * cfg.thrusters.omega_max * 60.0 / (2.0 * M_PI)));
  }
  void report(uint8_t esc, uint64_t t, int32_t rpm, uint32_t errors = 0) {
    dronecan::EscStatus m;
    m.esc_index = esc;
    m.rpm = rpm;
    m.error_count = errors;
    monitor.on_command(raw, t);  // the flight controller sends every period
    monitor.on_status(m, t);
  }
  // All four at the speed they are commanded, as a healthy set reports.
  void report_all(uint64_t t, uint32_t errors = 0) {
    for (uint8_t i = 0; i < 4; ++i) report(i, t, rpm_of_raw(raw[i]), errors);
  }
};

TEST(EscMonitor, SilentOnlyAfterHavingReportedAndOnlyPastTheTimeout) {
  MonitorRig r;
  EXPECT_FALSE(r.monitor.check(10'000 * kMs)) << "never reported: not seen, not silent";
  EXPECT_EQ(r.monitor.seen_mask(), 0);
  r.report_all(0);
  EXPECT_EQ(r.monitor.seen_mask(), 0xF);
  for (uint64_t t = 100 * kMs; t <= 1000 * kMs; t += 100 * kMs) r.report_all(t);  // 10 Hz
  for (uint8_t i = 0; i < 3; ++i) r.report(i, 1100 * kMs, 0);                    // ESC 3 stops at 1.0 s
  EXPECT_FALSE(r.monitor.check(1000 * kMs + r.cfg.escs.status_timeout_us));      // exactly the timeout
  const EscFault f = r.monitor.check(1000 * kMs + r.cfg.escs.status_timeout_us + 1);
  EXPECT_EQ(f.kind, EscFaultKind::kSilent);
  EXPECT_EQ(f.esc, 3);
  EXPECT_EQ(f.detail, r.cfg.escs.status_timeout_us + 1);
  EXPECT_EQ(r.monitor.silent(1000 * kMs + r.cfg.escs.status_timeout_us + 1).kind, EscFaultKind::kSilent);
  r.report_all(1600 * kMs);  // ESC 3 back
  EXPECT_FALSE(r.monitor.silent(1601 * kMs));
}

TEST(EscMonitor, ErrorsRisingPastTheLimitWithinTheWindow) {
  MonitorRig r;
  const uint32_t limit = r.cfg.escs.max_new_errors;
  r.report_all(0, 1000);  // errors before the first report do not count
  EXPECT_FALSE(r.monitor.check(1 * kMs));
  r.report(2, 100 * kMs, 0, 1000 + limit);  // exactly the limit: allowed
  EXPECT_FALSE(r.monitor.check(101 * kMs));
  r.report(2, 200 * kMs, 0, 1000 + limit + 1);
  const EscFault f = r.monitor.check(201 * kMs);
  EXPECT_EQ(f.kind, EscFaultKind::kErrors);
  EXPECT_EQ(f.esc, 2);
  EXPECT_EQ(f.detail, limit + 1);
  // Slowly rising counts never trip it: half the limit every 0.6 s, so no second holds more than it.
  MonitorRig slow;
  uint32_t errors = 0;
  for (uint64_t t = 0; t <= 10'000 * kMs; t += 100 * kMs) {
    if (t % (600 * kMs) == 0) errors += limit / 2;
    slow.report_all(t, errors);
    EXPECT_FALSE(slow.monitor.check(t + 1)) << t;
  }
  // An ESC that restarts counts from zero again.
  slow.report(1, 10'100 * kMs, 0, 0);
  slow.report(1, 10'200 * kMs, 0, 3);
  EXPECT_FALSE(slow.monitor.check(10'201 * kMs));
}

TEST(EscMonitor, SpeedOffTheCommandForLongerThanTheFaultTime) {
  MonitorRig r;
  for (int16_t& v : r.raw) v = 6000;
  const double omega_max = r.cfg.thrusters.omega_max, tol = r.cfg.escs.speed_tolerance;
  const int32_t cmd_rpm = r.rpm_of_raw(6000);
  const int32_t band_rpm = int32_t(tol * omega_max * 60.0 / (2.0 * M_PI));
  // Within the band: fine for ever.
  for (uint64_t t = 0; t <= 2000 * kMs; t += 100 * kMs) {
    for (uint8_t i : {0, 2, 3}) r.report(i, t, cmd_rpm);
    r.report(1, t, cmd_rpm - band_rpm + 5);
    EXPECT_FALSE(r.monitor.check(t + 1));
  }
  // ESC 1 stuck at zero from 2.1 s: a fault once that has lasted longer than speed_fault_us.
  uint64_t t = 2100 * kMs;
  for (; t <= 2100 * kMs + r.cfg.escs.speed_fault_us; t += 100 * kMs) {
    for (uint8_t i : {0, 2, 3}) r.report(i, t, cmd_rpm);
    r.report(1, t, 0);
    EXPECT_FALSE(r.monitor.check(t)) << t;
  }
  const EscFault f = r.monitor.check(2100 * kMs + r.cfg.escs.speed_fault_us + 1);
  EXPECT_EQ(f.kind, EscFaultKind::kSpeed);
  EXPECT_EQ(f.esc, 1);
  EXPECT_NEAR(double(f.detail), double(cmd_rpm), 2.0);
  // Back on its speed: the deviation is over.
  r.report(1, t, cmd_rpm);
  EXPECT_FALSE(r.monitor.check(t + 1));
  // A spin-down that lasts less than the fault time (a lagging motor) is not a fault.
  MonitorRig lag;
  for (int16_t& v : lag.raw) v = 8191;
  for (uint64_t k = 0; k < 10; ++k) {
    const double t_s = 0.1 * double(k);
    const double speed = omega_max * (1.0 - std::exp(-t_s / lag.cfg.thrusters.tau_m));  // from rest
    for (uint8_t i = 0; i < 4; ++i) lag.report(i, k * 100 * kMs, int32_t(speed * 60.0 / (2.0 * M_PI)));
    EXPECT_FALSE(lag.monitor.check(k * 100 * kMs + 1)) << t_s;
  }
}

TEST(EscMonitor, RestartForgetsDeviationsAndErrorsButNotSilence) {
  MonitorRig r;
  for (int16_t& v : r.raw) v = 6000;
  r.report_all(0, 0);
  for (uint8_t i = 0; i < 4; ++i) r.report(i, 100 * kMs, 0, 50);  // all off speed, 50 errors
  EXPECT_EQ(r.monitor.check(101 * kMs).kind, EscFaultKind::kErrors);
  r.monitor.restart(200 * kMs);
  EXPECT_FALSE(r.monitor.check(201 * kMs));
  for (uint8_t i = 0; i < 4; ++i) r.report(i, 300 * kMs, 0, 50);  // still off speed, but only since 300 ms
  for (uint8_t i = 0; i < 4; ++i) r.report(i, 700 * kMs, 0, 50);
  EXPECT_FALSE(r.monitor.check(300 * kMs + r.cfg.escs.speed_fault_us));
  EXPECT_EQ(r.monitor.check(300 * kMs + r.cfg.escs.speed_fault_us + 1).kind, EscFaultKind::kSpeed);
  // Silence is the ESC's, not the flight's: restart does not hide it.
  EXPECT_EQ(r.monitor.check(700 * kMs + r.cfg.escs.status_timeout_us + 1).kind, EscFaultKind::kSilent);
}

// check() at random times between random reports (silence and speed; the error window has its
// tests above) against the rules of esc_monitor.hpp applied afresh at every check: the monitor
// skips its scan until the first deadline, and must not miss one by a microsecond.
TEST(EscMonitor, RandomReportsAndChecksFollowTheRules) {
  MonitorRig r(/*tau_s=*/0.0);  // the rules below compare with the command itself
  std::mt19937 g(20261219);
  const uint64_t T = r.cfg.escs.status_timeout_us, F = r.cfg.escs.speed_fault_us;
  const double tol_rpm = r.cfg.escs.speed_tolerance * r.cfg.thrusters.omega_max * 60.0 / (2.0 * M_PI);
  struct Model {
    bool seen = false, deviating = false;
    uint64_t last = 0, since = 0;
  } m[4];
  uint64_t t = 0;
  int fired = 0, checks = 0;
  for (int k = 0; k < 20000; ++k) {
    t += g() % 100000;  // up to 0.1 s between events
    if (g() % 3 != 0) {  // a report
      const uint8_t i = uint8_t(g() % 4);
      r.raw[i] = int16_t(int(g() % 16383) - 8191);
      const bool off = g() % 8 == 0;
      const int32_t rpm = r.rpm_of_raw(r.raw[i]) + (off ? int32_t(tol_rpm) + 50 : 0);
      r.report(i, t, rpm);
      if (off && !m[i].deviating) m[i].since = t;
      m[i].deviating = off, m[i].seen = true, m[i].last = t;
      continue;
    }
    // A check, at a random time up to 0.2 s ahead, or exactly at or just past a deadline.
    uint64_t at = t + g() % 200000;
    const uint8_t j = uint8_t(g() % 4);
    if (g() % 2 == 0 && m[j].seen) at = std::max(t, m[j].last + T + g() % 2);
    if (g() % 4 == 0 && m[j].deviating) at = std::max(t, m[j].since + F + g() % 2);
    EscFaultKind want = EscFaultKind::kNone;
    int want_esc = -1;
    for (int i = 0; i < 4 && want_esc < 0; ++i)
      if (m[i].seen && at > m[i].last + T) want = EscFaultKind::kSilent, want_esc = i;
    for (int i = 0; i < 4 && want_esc < 0; ++i)
      if (m[i].deviating && at > m[i].since + F) want = EscFaultKind::kSpeed, want_esc = i;
    const EscFault f = r.monitor.check(at);
    ++checks;
    ASSERT_EQ(f.kind, want) << "k=" << k << " at=" << at;
    if (want_esc >= 0) {
      ++fired;
      ASSERT_EQ(f.esc, want_esc) << "k=" << k;
    }
  }
  EXPECT_GT(fired, checks / 10) << "the faults were reached often";
  EXPECT_LT(fired, checks - checks / 10) << "and often not";
}

// The expected speed is the commands through the motor's first-order lag, in closed form: from
// rest toward w1 for 30 ms, then toward w2.
TEST(EscMonitor, ExpectedSpeedFollowsTheCommandsOnTheMotorLag) {
  MonitorRig r;
  const double tau = r.cfg.thrusters.tau_m, wmax = r.cfg.thrusters.omega_max;
  EXPECT_EQ(r.monitor.expected_speed(0, 0), 0.0f) << "before any command";
  const int16_t a[4] = {8191, -4000, 0, 2000};
  r.monitor.on_command(a, 1000 * kMs);
  const double w1[4] = {wmax, -4000 * wmax / 8191, 0, 2000 * wmax / 8191};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(r.monitor.expected_speed(i, 1000 * kMs), 0.0, 1e-6);
    EXPECT_NEAR(r.monitor.expected_speed(i, 1030 * kMs), w1[i] * (1 - std::exp(-0.030 / tau)), 1e-3 * wmax);
  }
  const int16_t b[4] = {0, 0, 8191, 0};
  r.monitor.on_command(b, 1030 * kMs);
  const double w2[4] = {0, 0, wmax, 0};
  for (int i = 0; i < 4; ++i) {
    const double at_switch = w1[i] * (1 - std::exp(-0.030 / tau));
    const double want = w2[i] + (at_switch - w2[i]) * std::exp(-0.045 / tau);
    EXPECT_NEAR(r.monitor.expected_speed(i, 1075 * kMs), want, 1e-3 * wmax) << i;
  }
  // A chattering command (full forward and back every 10 ms), which the motor cannot follow: a
  // motor that does what its lag allows is no fault (it was, judged against the last command).
  MonitorRig chatter;
  double w = 0;
  for (uint64_t k = 0; k < 300; ++k) {
    const int16_t v = k % 2 ? 8191 : -8191;
    for (int16_t& x : chatter.raw) x = v;
    const double target = v * wmax / 8191;
    if (k % 10 == 0)
      for (uint8_t i = 0; i < 4; ++i) chatter.report(i, k * 10 * kMs, int32_t(std::lround(w * 60 / (2 * M_PI))));
    else
      chatter.monitor.on_command(chatter.raw, k * 10 * kMs);
    w = target + (w - target) * std::exp(-0.010 / tau);  // the motor over the next period
    EXPECT_FALSE(chatter.monitor.check(k * 10 * kMs + 1)) << k;
  }
}

TEST(EscMonitor, ZeroTimesTurnChecksOff) {
  FcConfig cfg = default_fc_config();
  cfg.escs.status_timeout_us = cfg.escs.error_window_us = cfg.escs.speed_fault_us = 0;
  EscMonitor m(cfg.escs, cfg.thrusters);
  const int16_t raw[4] = {8000, 8000, 8000, 8000};
  m.on_command(raw, 0);
  dronecan::EscStatus s;
  s.error_count = 1000000;
  m.on_status(s, 0);
  s.error_count = 0;
  m.on_status(s, 1);
  s.error_count = 1000000;
  m.on_status(s, 2);
  EXPECT_FALSE(m.check(3'600'000'000ull));
  EXPECT_STREQ(esc_fault_name(EscFaultKind::kSilent), "silent");
  EXPECT_STREQ(esc_fault_name(EscFaultKind::kErrors), "errors");
  EXPECT_STREQ(esc_fault_name(EscFaultKind::kSpeed), "speed");
  EXPECT_STREQ(esc_fault_name(EscFaultKind::kNone), "none");
}

}  // namespace
}  // namespace quv::fw
