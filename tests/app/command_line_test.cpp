// The programs' one option parser (app/command_line.h): both value spellings, "--", flags, typed
// values refused with the option named, generated help, --version.
#include "command_line.h"

#include <gtest/gtest.h>

#include "standee/standee.h"

namespace standee::app {
namespace {

CommandLine parsed(std::vector<std::string_view> args, bool expectOk = true) {
  CommandLine line("prog", {{"--azimuth", "DEG", "the azimuth"},
                            {"--mode", "orbit|walk", "navigation"},
                            {"--size", "WxH", "window size"},
                            {"--count", "N", ""},
                            {"--stereo", "", "two eyes"}});
  EXPECT_EQ(line.parse(args), expectOk);
  return line;
}

TEST(CommandLine, ValuesFlagsAndPositionals) {
  const CommandLine line = parsed({"scene.json", "--azimuth", "-30", "--mode=walk", "--stereo", "--", "--odd-name"});
  ASSERT_EQ(line.positional().size(), 2u);
  EXPECT_EQ(line.positional()[0], "scene.json");
  EXPECT_EQ(line.positional()[1], "--odd-name") << "after --, nothing is an option";
  ASSERT_NE(line.value("--azimuth"), nullptr);
  EXPECT_EQ(*line.value("--azimuth"), "-30") << "a value may start with '-'";
  EXPECT_EQ(*line.value("--mode"), "walk");
  EXPECT_TRUE(line.flag("--stereo"));
  EXPECT_FALSE(line.has("--count"));
  double azimuth = 0;
  EXPECT_TRUE(line.number("--azimuth", -360, 360, azimuth));
  EXPECT_EQ(azimuth, -30);
  std::string mode;
  EXPECT_TRUE(line.choice("--mode", {"orbit", "walk"}, mode));
  EXPECT_EQ(mode, "walk");
  const CommandLine again = parsed({"--count", "1", "--count=2"});
  EXPECT_EQ(*again.value("--count"), "2") << "the last one counts";
  EXPECT_EQ(again.values().size(), 2u) << "and every one is kept, in order";
}

TEST(CommandLine, BadArgumentsAreRefusedWithTheOptionNamed) {
  parsed({"--unknown"}, false);
  parsed({"--azimuth"}, false);     // no value
  parsed({"--stereo=yes"}, false);  // a flag takes none
  const CommandLine line = parsed({"--azimuth", "abc", "--mode", "fly", "--size", "10x", "--count", "2.5"});
  double azimuth = 7;
  testing::internal::CaptureStderr();
  EXPECT_FALSE(line.number("--azimuth", -360, 360, azimuth));
  std::string mode;
  EXPECT_FALSE(line.choice("--mode", {"orbit", "walk"}, mode));
  int w = 0, h = 0, count = 0;
  EXPECT_FALSE(line.size("--size", 16, 16, 8192, w, h));
  EXPECT_FALSE(line.integer("--count", 0, 10, count));
  const std::string said = testing::internal::GetCapturedStderr();
  EXPECT_EQ(azimuth, 7) << "a refused value changes nothing";
  EXPECT_NE(said.find("prog: --azimuth expects a number from -360 to 360, not 'abc'"), std::string::npos) << said;
  EXPECT_NE(said.find("--mode expects one of orbit, walk, not 'fly'"), std::string::npos) << said;
  EXPECT_NE(said.find("--size expects WxH"), std::string::npos) << said;
  EXPECT_NE(said.find("--count expects a whole number from 0 to 10, not '2.5'"), std::string::npos) << said;
}

TEST(CommandLine, HelpAndVersion) {
  const CommandLine line = parsed({"--help", "--version"});
  EXPECT_TRUE(line.helpRequested());
  EXPECT_TRUE(line.versionRequested());
  const std::string help = line.optionsHelp();
  EXPECT_NE(help.find("  --azimuth DEG"), std::string::npos) << help;
  EXPECT_NE(help.find("the azimuth"), std::string::npos) << help;
  EXPECT_EQ(help.find("--count"), std::string::npos) << "options without help are not listed";
  EXPECT_EQ(versionLine("prog"),
            "prog " + std::to_string(STANDEE_VERSION_MAJOR) + "." + std::to_string(STANDEE_VERSION_MINOR) + "." +
                std::to_string(STANDEE_VERSION_PATCH) + " (C ABI " + std::to_string(STANDEE_ABI_VERSION) + ")");
}

}  // namespace
}  // namespace standee::app
