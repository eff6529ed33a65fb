// quv-fc's parameter file (firmware/host/param_file.hpp): what a save writes reads back to the
// same configuration bit for bit, a file may set some parameters and leave the rest, and every
// bad file is refused whole with one line naming the problem.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <unistd.h>

#include "param_file.hpp"
#include "quv/fw/fc_params.hpp"

namespace quv::fwhost {
namespace {

class ParamFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/quv-param-file-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string p = dir_ + "/" + name;
    std::ofstream(p) << text;
    return p;
  }
  std::string dir_;
};

bool same_params(const fw::FcConfig& a, const fw::FcConfig& b) {
  for (size_t i = 0; i < fw::fc_param_count(); ++i) {
    const dronecan::ParamValue x = fw::read_fc_param(*fw::fc_param_at(i), a);
    const dronecan::ParamValue y = fw::read_fc_param(*fw::fc_param_at(i), b);
    if (x.tag != y.tag || x.integer_value != y.integer_value ||
        std::memcmp(&x.real_value, &y.real_value, sizeof(float)) != 0)
      return false;
  }
  return true;
}

TEST_F(ParamFileTest, ASaveReadsBackBitForBit) {
  fw::FcConfig c = fw::default_fc_config();
  c.controller.outer.k1 = 2.3456789f;  // needs 8 or 9 digits to come back
  c.controller.model.W = 300.1f;
  c.gains.ch[1].beta = 40.0f;
  c.nav_timeout_us = 150000;
  c.nodes.commanders[1] = 101;
  ParamFile f(dir_ + "/p.json");
  ASSERT_TRUE(f.save(c)) << f.error();
  fw::FcConfig back = fw::default_fc_config();
  ASSERT_EQ(load_param_file(f.path(), back), "");
  EXPECT_TRUE(same_params(back, c));
  EXPECT_EQ(back.controller.outer.k1, 2.3456789f);
  EXPECT_EQ(back.nodes.commanders[1], 101);
  std::ifstream tmp(f.path() + ".tmp");
  EXPECT_FALSE(tmp.good()) << "the temporary file is renamed, not left";
}

TEST_F(ParamFileTest, AFileSetsWhatItNamesAndLeavesTheRest) {
  const std::string p = write("p.json", R"({"controller.outer.k2": 1.5, "fc.nodes.navigation": 21, "controller.outer.k3": 2})");
  fw::FcConfig c = fw::default_fc_config();
  ASSERT_EQ(load_param_file(p, c), "");
  EXPECT_EQ(c.controller.outer.k2, 1.5f);
  EXPECT_EQ(c.controller.outer.k3, 2.0f) << "an integer for a real";
  EXPECT_EQ(c.nodes.navigation, 21);
  EXPECT_EQ(c.controller.outer.k1, 4.0f) << "not named: the build's";
}

TEST_F(ParamFileTest, EveryBadFileIsRefusedWholeWithItsReason) {
  struct Case {
    std::string text, reason;
  };
  const Case cases[] = {
      {"", "not JSON"},
      {"{\"controller.outer.k1\": 2.0,", "not JSON"},
      {"[1, 2]", "not a JSON object"},
      {R"({"controller.outer.k9": 1})", "unknown parameter 'controller.outer.k9'"},
      {R"({"controller.outer.k1": "2"})", "controller.outer.k1 = \"2\": expected a number in [0.01, 100]"},
      {R"({"controller.outer.k1": null})", "expected a number"},
      {R"({"controller.outer.k1": 1000})", "controller.outer.k1 = 1000: out-of-range, expected [0.01, 100]"},
      {R"({"controller.outer.k1": 1e300})", "out-of-range"},
      {R"({"controller.outer.k1": -1e300})", "out-of-range"},
      {R"({"fc.nav_timeout_us": 0.5})", "fc.nav_timeout_us = 0.5: expected a number in [1000, 10000000] (an integer)"},
      {R"({"fc.nav_timeout_us": 18446744073709551615})", "expected a number"},
      {R"({"fc.nodes.navigation": 128})", "out-of-range"},
      {R"({"fc.nodes.navigation": true})", "expected a number"},
  };
  for (const Case& k : cases) {
    // The first entry is good: a bad one after it must still leave the configuration alone.
    std::string text = k.text;
    if (text.size() > 2 && text[0] == '{') text = "{\"controller.outer.k2\": 1.0, " + text.substr(1);
    const std::string p = write("bad.json", text);
    fw::FcConfig c = fw::default_fc_config();
    const std::string err = load_param_file(p, c);
    EXPECT_NE(err.find(p + ": "), std::string::npos) << err;
    EXPECT_NE(err.find(k.reason), std::string::npos) << "for " << text << ": " << err;
    EXPECT_EQ(err.find('\n'), std::string::npos) << "one line";
    EXPECT_TRUE(same_params(c, fw::default_fc_config())) << text;
  }
}

TEST_F(ParamFileTest, MissingOrUnreadableFilesAreErrors) {
  fw::FcConfig c = fw::default_fc_config();
  EXPECT_NE(load_param_file(dir_ + "/none.json", c).find("cannot read it"), std::string::npos);
  EXPECT_NE(load_param_file(dir_, c).find(dir_ + ": "), std::string::npos) << "a directory";
  EXPECT_TRUE(same_params(c, fw::default_fc_config()));
}

TEST_F(ParamFileTest, EraseRemovesTheFileAndSaveIntoNowhereFails) {
  ParamFile f(dir_ + "/p.json");
  ASSERT_TRUE(f.save(fw::default_fc_config()));
  EXPECT_TRUE(f.erase());
  EXPECT_FALSE(std::ifstream(f.path()).good());
  EXPECT_TRUE(f.erase()) << "already gone is fine";
  ParamFile nowhere(dir_ + "/no/such/dir/p.json");
  EXPECT_FALSE(nowhere.save(fw::default_fc_config()));
  EXPECT_NE(nowhere.error().find("no/such/dir"), std::string::npos) << nowhere.error();
}

// The text of each kind of value, by hand: a float's shortest round trip (0.1f is "0.1", not
// 0.100000001), integers in decimal, and the kinds a parameter file never holds but a node may answer.
TEST(ParamValueText, EachKindByHand) {
  dronecan::ParamValue v;
  v.tag = dronecan::ParamValue::Tag::kReal;
  v.real_value = 0.1f;
  EXPECT_EQ(param_value_text(v), "0.1");
  v.real_value = -2.5e-7f;
  EXPECT_EQ(param_value_text(v), "-2.5e-07");
  v.tag = dronecan::ParamValue::Tag::kInteger;
  v.integer_value = -9007199254740993;
  EXPECT_EQ(param_value_text(v), "-9007199254740993");
  v.tag = dronecan::ParamValue::Tag::kBoolean;
  v.boolean_value = true;
  EXPECT_EQ(param_value_text(v), "true");
  v.tag = dronecan::ParamValue::Tag::kString;
  std::memcpy(v.string_value, "abc", 3);
  v.string_len = 3;
  EXPECT_EQ(param_value_text(v), "\"abc\"");
  v.tag = dronecan::ParamValue::Tag::kEmpty;
  EXPECT_EQ(param_value_text(v), "(empty)");
}

}  // namespace
}  // namespace quv::fwhost
