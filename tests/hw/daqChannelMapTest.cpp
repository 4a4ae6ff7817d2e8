// The channel map's TOML form: the shipped resources/comedi.toml is the nominal map, a map can
// live in a section of a larger file, optional signals left out are not connected, and bad files
// are refused naming the file and key.
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hw/daqChannelMap.h"

namespace rigbench::hw {
namespace {

using ::testing::HasSubstr;

void expectSameChannel(const DaqAnalogChannel& a, const DaqAnalogChannel& b, const char* what) {
  EXPECT_EQ(a.subdevice, b.subdevice) << what;
  EXPECT_EQ(a.channel, b.channel) << what;
  EXPECT_EQ(a.range, b.range) << what;
  EXPECT_EQ(a.gain, b.gain) << what;
  EXPECT_EQ(a.offset, b.offset) << what;
}

std::string parseError(const std::string& text, const std::string& section = "") {
  try {
    parseDaqChannelMap(text, section, "map.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(DaqChannelMap, TheShippedFileIsTheNominalMap) {
  const DaqChannelMap file = loadDaqChannelMap(defaultDaqChannelMapFile());
  const DaqChannelMap nominal;
  std::string error;
  EXPECT_TRUE(file.isValid(&error)) << error;
  EXPECT_EQ(file.device, "/dev/comedi0");
  EXPECT_EQ(file.reference, AnalogReference::Ground);
  for (std::size_t i = 0; i < 2; ++i) {
    expectSameChannel(file.lvdt[i], nominal.lvdt[i], "lvdt");
    expectSameChannel(file.loadCell[i], nominal.loadCell[i], "loadCell");
    expectSameChannel(file.forceCommand[i], nominal.forceCommand[i], "forceCommand");
    EXPECT_FALSE(file.valveCurrent[i].connected());
  }
  EXPECT_EQ(file.minForceCommand, nominal.minForceCommand);
  EXPECT_EQ(file.maxForceCommand, nominal.maxForceCommand);
  EXPECT_EQ(file.arm.subdevice, nominal.arm.subdevice);
  EXPECT_EQ(file.arm.channel, nominal.arm.channel);
  EXPECT_EQ(file.arm.activeHigh, nominal.arm.activeHigh);
}

TEST(DaqChannelMap, NominalScalesGiveTheThesisResolutionsOnATwelveBitConverter) {
  // 20 V over 4095 counts: LVDT 1.78e-5 m, load cell 0.37 N (model-sheet.md "Sensors"); the
  // D/A command 0.49 N.
  const DaqChannelMap m;
  EXPECT_NEAR(m.lvdt[0].gain * 20.0 / 4095.0, 1.78e-5, 1e-12);
  EXPECT_NEAR(m.loadCell[0].gain * 20.0 / 4095.0, 0.37, 1e-9);
  EXPECT_NEAR(m.forceCommand[0].gain * 20.0 / 4095.0, 0.488, 1e-3);
  // The LVDT span covers the 73 mm stroke (rig.toml [actuator_limits]) to a count.
  EXPECT_NEAR(m.lvdt[0].gain * 20.0, 0.073, 1.78e-4);
}

TEST(DaqChannelMap, AMapCanBeASectionOfALargerFile) {
  const DaqChannelMap m = parseDaqChannelMap(R"(
    [rig.comedi]
    device = "/dev/comedi1"
    analogReference = "differential"
    [rig.comedi.lvdt1]
    channel = 7
    gain = 0.01
    offset = -0.002
    [rig.comedi.valveCurrent2]
    subdevice = 0
    channel = 9
    gain = 0.1
  )",
                                             "rig.comedi");
  EXPECT_EQ(m.device, "/dev/comedi1");
  EXPECT_EQ(m.reference, AnalogReference::Differential);
  EXPECT_EQ(m.lvdt[0].channel, 7);
  EXPECT_EQ(m.lvdt[0].subdevice, 0);  // kept from the defaults
  EXPECT_EQ(m.lvdt[0].gain, 0.01);
  EXPECT_EQ(m.lvdt[0].offset, -0.002);
  EXPECT_FALSE(m.valveCurrent[0].connected());
  EXPECT_TRUE(m.valveCurrent[1].connected());
  EXPECT_EQ(m.valveCurrent[1].channel, 9);
  EXPECT_FALSE(m.arm.connected());  // left out: not connected
  std::string error;
  EXPECT_TRUE(m.isValid(&error)) << error;
}

TEST(DaqChannelMap, UnknownKeysWrongTypesAndBadNamesAreRefusedNamingTheKey) {
  EXPECT_EQ(parseError("[lvdt1]\ngian = 2.0\n"), "map.toml: lvdt1.gian: unknown key");
  EXPECT_EQ(parseError("[lvdt1]\ngain = \"2\"\n"),
            "map.toml: lvdt1.gain: expected a number, got string");
  EXPECT_EQ(parseError("[arm]\nchannel = 1.5\n"),
            "map.toml: arm.channel: expected an integer, got number");
  EXPECT_EQ(parseError("lvdt3 = 1\n"), "map.toml: lvdt3: unknown key");
  EXPECT_EQ(parseError("analogReference = \"earth\"\n"),
            "map.toml: analogReference: 'earth' must be one of ground, common, differential, "
            "other");
  EXPECT_EQ(parseError("schema = \"rigbench-rig/1\"\n"),
            "map.toml: schema: 'rigbench-rig/1' is not rigbench-comedi/1");
  EXPECT_EQ(parseError("device = 3\n"), "map.toml: device: expected a string, got integer");
  EXPECT_EQ(parseError("", "comedi"), "map.toml: comedi: no such table");
  EXPECT_THAT(parseError("[lvdt1\n"), HasSubstr("map.toml:1: "));
}

TEST(DaqChannelMap, AMissingFileIsRefusedNamingIt) {
  try {
    loadDaqChannelMap("/nonexistent/comedi.toml");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "DaqChannelMap: cannot read '/nonexistent/comedi.toml'");
  }
}

TEST(DaqChannelMap, SignalNamesAreThoseOfTheFile) {
  EXPECT_EQ(daqSignalName("lvdt", 0), "lvdt1");
  EXPECT_EQ(daqSignalName("forceCommand", 1), "forceCommand2");
}

}  // namespace
}  // namespace rigbench::hw
