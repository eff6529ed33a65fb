// The local bus's packet (hal/local_bus/README.md, "The packet") against hand-written bytes, every
// rejection, and the bus folder's rules: where it is, which names are taken, who may own it.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <vector>

#include "local_bus_test_support.hpp"
#include "quv/hal/local_bus_dir.hpp"
#include "quv/hal/local_bus_wire.hpp"

namespace quv::hal {
namespace {

using local_bus::Decode;

TEST(LocalBusWire, EncodesAsTheReadmeSays) {
  CanFrame f;
  f.id = 0x1F01550A;  // NodeStatus of node 10
  f.extended = true;
  f.len = 3;
  f.data[0] = 0x01, f.data[1] = 0x02, f.data[2] = 0x03;
  uint8_t out[local_bus::kMaxPacketBytes];
  const size_t n = local_bus::encode(f, 0x01020304, out);
  const std::vector<uint8_t> expected = {'Q', 'L', 1, 0x01, 0x04, 0x03, 0x02, 0x01, 0x0A, 0x55, 0x01, 0x1F, 3, 1, 2, 3};
  EXPECT_EQ(std::vector<uint8_t>(out, out + n), expected);
}

TEST(LocalBusWire, EveryFlagAndLengthComesBackExactly) {
  for (int flags = 0; flags < 16; ++flags) {
    CanFrame f;
    f.extended = flags & 1;
    f.rtr = flags & 2;
    f.error = flags & 4;
    f.fd = flags & 8;
    f.id = f.extended ? 0x1ABCDE12u : 0x5A5u;
    for (uint8_t len : {0, 1, 8, 12, 64}) {
      if (len > (f.fd ? 64 : 8)) continue;
      f.len = len;
      for (int i = 0; i < len; ++i) f.data[i] = uint8_t(0xA0 + i * 3);
      uint8_t buf[local_bus::kMaxPacketBytes];
      const size_t n = local_bus::encode(f, 77u + flags, buf);
      ASSERT_EQ(n, local_bus::kHeaderBytes + len);
      CanFrame back;
      uint32_t seq = 0;
      ASSERT_EQ(local_bus::decode(buf, n, back, seq), Decode::kOk) << flags << " " << int(len);
      EXPECT_EQ(seq, 77u + flags);
      EXPECT_EQ(back.id, f.id);
      EXPECT_EQ(back.extended, f.extended);
      EXPECT_EQ(back.rtr, f.rtr);
      EXPECT_EQ(back.error, f.error);
      EXPECT_EQ(back.fd, f.fd);
      EXPECT_EQ(back.len, len);
      EXPECT_EQ(0, std::memcmp(back.data, f.data, len));
    }
  }
}

TEST(LocalBusWire, EachBadPacketHasItsReason) {
  const std::vector<uint8_t> good = {'Q', 'L', 1, 0x01, 0, 0, 0, 0, 0x0A, 0x55, 0x01, 0x1F, 2, 7, 8};
  CanFrame f;
  uint32_t seq = 0;
  ASSERT_EQ(local_bus::decode(good.data(), good.size(), f, seq), Decode::kOk);
  auto with = [&good](size_t at, uint8_t v) {
    std::vector<uint8_t> p = good;
    p[at] = v;
    return p;
  };
  struct Case {
    std::vector<uint8_t> bytes;
    Decode expected;
  };
  std::vector<uint8_t> standard_too_big = with(3, 0x00);  // 11-bit, ID 0x1F01550A
  std::vector<uint8_t> classic_nine = with(12, 9);
  classic_nine.resize(local_bus::kHeaderBytes + 9);
  std::vector<uint8_t> fd_65(local_bus::kHeaderBytes + 65, 0);
  std::memcpy(fd_65.data(), good.data(), local_bus::kHeaderBytes);
  fd_65[3] = 0x09, fd_65[12] = 65;
  const Case cases[] = {
      {std::vector<uint8_t>(good.begin(), good.begin() + 12), Decode::kBadSize},
      {fd_65, Decode::kBadSize},
      {with(0, 'X'), Decode::kBadMagic},
      {with(1, 'l'), Decode::kBadMagic},
      {with(2, 2), Decode::kBadVersion},
      {with(3, 0x11), Decode::kBadFlags},
      {with(12, 3), Decode::kBadLength},  // says 3 bytes, carries 2
      {with(12, 1), Decode::kBadLength},
      {classic_nine, Decode::kBadLength},
      {standard_too_big, Decode::kBadId},
      {with(11, 0x20), Decode::kBadId},  // beyond 29 bits
  };
  for (const Case& c : cases) EXPECT_EQ(local_bus::decode(c.bytes.data(), c.bytes.size(), f, seq), c.expected);
}

TEST(LocalBusDir, TheRuntimeFolderWhenSetElseOnePerUserInTmp) {
  EXPECT_EQ(local_bus::bus_root("/run/user/1000", 1000), "/run/user/1000/quv-can");
  EXPECT_EQ(local_bus::bus_root(nullptr, 1000), "/tmp/quv-can-1000");
  EXPECT_EQ(local_bus::bus_root("", 42), "/tmp/quv-can-42");
  EXPECT_EQ(local_bus::bus_root("relative/dir", 7), "/tmp/quv-can-7");  // the spec wants absolute
}

TEST(LocalBusDir, NamesThatCannotLeaveTheFolderOrOverflowAPath) {
  const std::string root = "/tmp/quv-can-0";
  EXPECT_EQ(local_bus::check_bus_name("quv", root), "");
  EXPECT_EQ(local_bus::check_bus_name("hil-helix_1.2", root), "");
  for (const char* bad : {"", "a/b", "../x", "..", ".", ".hidden", "a b", "tab\t", "é"}) {
    const std::string err = local_bus::check_bus_name(bad, root);
    EXPECT_NE(err, "") << bad;
    EXPECT_EQ(err.find('\n'), std::string::npos) << err;
  }
  EXPECT_NE(local_bus::check_bus_name("a/b", root).find("'/'"), std::string::npos);
  EXPECT_NE(local_bus::check_bus_name("..", root).find("starts with '.'"), std::string::npos);
  // sun_path holds 107 characters and the NUL: the folder, '/', NAME, '/' and the socket file.
  const size_t room = sizeof(sockaddr_un{}.sun_path) - 1 - root.size() - 2 - local_bus::kSocketFileNameMax;
  EXPECT_EQ(local_bus::check_bus_name(std::string(room, 'n'), root), "");
  const std::string err = local_bus::check_bus_name(std::string(room + 1, 'n'), root);
  EXPECT_NE(err.find("too long"), std::string::npos) << err;
  EXPECT_NE(err.find("108"), std::string::npos) << err;  // 107 + 1 bytes of path it would take
}

TEST(LocalBusDir, TheFolderIsCreatedPrivateAndAnyOtherIsRefused) {
  testing::TempRoot tmp;
  ASSERT_EQ(local_bus::make_private_root(tmp.root()), "");
  struct stat st {};
  ASSERT_EQ(lstat(tmp.root().c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700u);
  EXPECT_EQ(local_bus::make_private_root(tmp.root()), "") << "an existing private folder is taken";

  const std::string open_dir = tmp.top() + "/open";
  ASSERT_EQ(mkdir(open_dir.c_str(), 0700), 0);
  ASSERT_EQ(chmod(open_dir.c_str(), 0755), 0);
  EXPECT_NE(local_bus::make_private_root(open_dir).find("open to other users (mode 755)"), std::string::npos);

  const std::string link = tmp.top() + "/link";
  ASSERT_EQ(symlink(tmp.root().c_str(), link.c_str()), 0);
  EXPECT_NE(local_bus::make_private_root(link).find("not a folder"), std::string::npos);

  const std::string file = tmp.top() + "/file";
  std::ofstream(file) << "x";
  EXPECT_NE(local_bus::make_private_root(file).find("not a folder"), std::string::npos);

  EXPECT_NE(local_bus::make_private_root(tmp.top() + "/missing/parent").find("cannot create"), std::string::npos);
}

// Only root can give a folder to another user; elsewhere this one is skipped.
TEST(LocalBusDir, AFolderOfAnotherUserIsRefused) {
  testing::TempRoot tmp;
  ASSERT_EQ(mkdir(tmp.root().c_str(), 0700), 0);
  if (chown(tmp.root().c_str(), getuid() + 1, getgid()) != 0) GTEST_SKIP() << "not root: cannot chown";
  const std::string err = local_bus::make_private_root(tmp.root());
  EXPECT_NE(err.find("belongs to user " + std::to_string(getuid() + 1)), std::string::npos) << err;
}

}  // namespace
}  // namespace quv::hal
