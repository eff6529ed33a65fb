// --can local:NAME as every host program takes it: the spec, the help text, and open_can_port()
// joining two ports on one bus in the folder the environment gives.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>

#include "local_bus_test_support.hpp"
#include "quv/hal/host_can_port.hpp"

namespace quv::hal {
namespace {

// XDG_RUNTIME_DIR pointed at a throwaway folder for one test, and put back after it.
class RuntimeDirFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* old = getenv("XDG_RUNTIME_DIR");
    had_ = old != nullptr;
    if (had_) old_ = old;
    setenv("XDG_RUNTIME_DIR", tmp_.top().c_str(), 1);
  }
  void TearDown() override {
    if (had_) setenv("XDG_RUNTIME_DIR", old_.c_str(), 1);
    else unsetenv("XDG_RUNTIME_DIR");
  }
  testing::TempRoot tmp_;
  bool had_ = false;
  std::string old_;
};

using LocalCanPortSpec = RuntimeDirFixture;
using LocalOpenCanPort = RuntimeDirFixture;

TEST_F(LocalCanPortSpec, TheNameAfterThePrefix) {
  CanPortSpec spec;
  ASSERT_EQ(parse_can_port_spec("local:quv", spec), "");
  EXPECT_EQ(spec.kind, CanPortSpec::Kind::kLocal);
  EXPECT_EQ(spec.iface, "quv");
  ASSERT_EQ(parse_can_port_spec("local:hil-1234.a_b", spec), "");
  EXPECT_EQ(spec.iface, "hil-1234.a_b");
  EXPECT_NE(std::string(kCanPortSpecHelp).find("local:NAME"), std::string::npos);
}

TEST_F(LocalCanPortSpec, BadNamesGiveOneLineStartingWithTheSpec) {
  const std::string too_long = "local:" + std::string(100, 'x');
  const struct {
    std::string spec, says;
  } cases[] = {
      {"local:", "empty"},
      {"local:a/b", "'/'"},
      {"local:..", "starts with '.'"},
      {"local:../../tmp", "'/'"},
      {"local:a b", "' '"},
      {too_long, "too long"},
  };
  for (const auto& c : cases) {
    CanPortSpec spec;
    const std::string err = parse_can_port_spec(c.spec, spec);
    EXPECT_EQ(err.rfind(c.spec + ": ", 0), 0u) << err;
    EXPECT_NE(err.find(c.says), std::string::npos) << err;
    EXPECT_EQ(err.find('\n'), std::string::npos) << err;
  }
}

TEST_F(LocalOpenCanPort, TwoPortsOfTheSameNameShareABusAndOthersDoNot) {
  auto a = open_can_port("local:shared");
  auto b = open_can_port("local:shared");
  auto other = open_can_port("local:other");
  for (auto* p : {a.get(), b.get(), other.get()}) ASSERT_TRUE(p->ok()) << p->error();
  EXPECT_EQ(a->name(), "shared");
  EXPECT_GE(a->native_handle(), 0);
  CanFrame f;
  f.id = 0x0404060A;  // a RawCommand of node 10
  f.len = 1;
  f.data[0] = 0xC0;
  ASSERT_TRUE(a->send(f));
  CanFrame got;
  ASSERT_TRUE(b->receive(got)) << "delivered by the time send() returns";
  EXPECT_EQ(got.id, 0x0404060Au);
  EXPECT_FALSE(other->receive(got)) << "another name is another bus";
  EXPECT_EQ(a->link_counters(), "");
  EXPECT_TRUE(std::filesystem::exists(tmp_.top() + "/quv-can/shared"));
}

TEST_F(LocalOpenCanPort, AFailedOpenSaysWhyWithTheSpec) {
  auto p = open_can_port("local:a/b");
  EXPECT_FALSE(p->ok());
  EXPECT_EQ(p->error().rfind("local:a/b: ", 0), 0u) << p->error();
  chmod(tmp_.top().c_str(), 0755);
  ASSERT_EQ(mkdir((tmp_.top() + "/quv-can").c_str(), 0755), 0);
  chmod((tmp_.top() + "/quv-can").c_str(), 0755);
  auto q = open_can_port("local:fine");
  EXPECT_FALSE(q->ok());
  EXPECT_EQ(q->error().rfind("local:fine: ", 0), 0u) << q->error();
  EXPECT_NE(q->error().find("open to other users"), std::string::npos) << q->error();
}

}  // namespace
}  // namespace quv::hal
