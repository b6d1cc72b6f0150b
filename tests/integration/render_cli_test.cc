// `spotter render` end to end: the real binary, the drawable fixture env and cartpole, a trained
// run folder, each output format, and every bad input as one line with exit status 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_util.h"

namespace {

using namespace spotter::testing;
using ::testing::HasSubstr;

const std::string kScene =
    std::string("--plugin-path '") + SPOTTER_FIXTURE_DIR + "/scene_env.so' --env fixture-scene ";
const std::string kGuarded = kScene + "--boundary ring-angle --intervention push ";

TEST(RenderCli, GifOfGuardedEpisodesIsTheSameBytesForTheSameSeed) {
  const fs::path dir = FreshDir("render-gif");
  fs::create_directories(dir);
  const auto a = Spotter("render " + kGuarded + "--episodes 2 --seed 3 --size 160x120 --out '" +
                         (dir / "a.gif").string() + "'");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_THAT(a.out, HasSubstr("episode 0: return "));
  EXPECT_THAT(a.out, HasSubstr("episode 1: return "));
  EXPECT_THAT(a.out, HasSubstr(", contacts "));
  EXPECT_THAT(a.out, HasSubstr("wrote " + (dir / "a.gif").string() + " ("));
  EXPECT_THAT(a.out, HasSubstr(" frames, 160x120)"));
  const auto b = Spotter("render " + kGuarded + "--episodes 2 --seed 3 --size 160x120 --out '" +
                         (dir / "b.gif").string() + "'");
  ASSERT_EQ(b.code, 0) << b.err;
  const std::string gif = Slurp(dir / "a.gif");
  EXPECT_EQ(gif.substr(0, 6), "GIF89a");
  EXPECT_EQ(gif, Slurp(dir / "b.gif"));
  const auto other = Spotter("render " + kGuarded + "--episodes 2 --seed 4 --size 160x120 --out '" +
                             (dir / "c.gif").string() + "'");
  ASSERT_EQ(other.code, 0) << other.err;
  EXPECT_NE(gif, Slurp(dir / "c.gif"));
  // Nothing but the outputs is left in the folder (no temporary files).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 3);
}

TEST(RenderCli, FramesAreTheResetStateAndOnePerStep) {
  const fs::path dir = FreshDir("render-count");
  fs::create_directories(dir);
  const auto o = Spotter("render " + kScene + "--episodes 2 --max-steps 7 --size 64x48 --out '" +
                         (dir / "a.gif").string() + "'");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("length 7, cut"));
  EXPECT_THAT(o.out, HasSubstr("(16 frames, 64x48)"));
}

TEST(RenderCli, PngIsTheLastFrameAndDeterministic) {
  const fs::path dir = FreshDir("render-png");
  fs::create_directories(dir);
  for (const char* name : {"a.png", "b.png"}) {
    const auto o =
        Spotter("render " + kGuarded + "--deterministic --out '" + (dir / name).string() + "'");
    ASSERT_EQ(o.code, 0) << o.err;
  }
  const std::string png = Slurp(dir / "a.png");
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(png, Slurp(dir / "b.png"));
}

TEST(RenderCli, Mp4ThroughFfmpeg) {
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) GTEST_SKIP() << "no ffmpeg";
  const fs::path dir = FreshDir("render-mp4");
  fs::create_directories(dir);
  const auto o = Spotter("render " + kScene + "--size 161x121 --fps 25 --out '" +
                         (dir / "a.mp4").string() + "'");
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string mp4 = Slurp(dir / "a.mp4");
  ASSERT_GT(mp4.size(), 100u);
  EXPECT_EQ(mp4.substr(4, 4), "ftyp");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(RenderCli, CartpoleWithRingAngleDrawsItsContacts) {
  const fs::path dir = FreshDir("render-cartpole");
  fs::create_directories(dir);
  const std::string args =
      "render --env cartpole --boundary ring-angle --set boundary.limit=6 "
      "--seed 2 --size 160x120 --out '";
  const auto a = Spotter(args + (dir / "a.gif").string() + "'");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_THAT(a.out, HasSubstr("episode 0: return "));
  EXPECT_THAT(a.out, ::testing::Not(HasSubstr("contacts 0,")));
  const auto b = Spotter(args + (dir / "b.gif").string() + "'");
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(Slurp(dir / "a.gif"), Slurp(dir / "b.gif"));
}

TEST(RenderCli, RunFolderDrawsItsEvaluationEpisodesOrItsBoundary) {
  const fs::path run = FreshDir("render-run");
  const auto t = Spotter(
      "train --env cartpole --agent random --boundary ring-angle --set boundary.limit=6 "
      "--steps 2048 --seed 5 --eval-every 1024 --eval-episodes 2 --out '" +
      run.string() + "'");
  ASSERT_EQ(t.code, 0) << t.err;
  const fs::path dir = FreshDir("render-run-out");
  fs::create_directories(dir);
  // The run's boundary acts by default, so that its band is drawn ...
  const auto plain =
      Spotter("render --run '" + run.string() + "' --episodes 2 --size 96x64 --out '" +
              (dir / "a.gif").string() + "'");
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_THAT(plain.out, HasSubstr("episode 1: return "));
  EXPECT_THAT(plain.out, HasSubstr(", contacts "));
  const auto guarded = Spotter("render --run '" + run.string() +
                               "' --with-boundary --episodes 2 --size 96x64 "
                               "--out '" +
                               (dir / "b.gif").string() + "'");
  ASSERT_EQ(guarded.code, 0) << guarded.err;
  EXPECT_EQ(Slurp(dir / "a.gif"), Slurp(dir / "b.gif"));
  // ... and --without-boundary plays the run's evaluation episodes, unguarded.
  const auto evaluations =
      Spotter("render --run '" + run.string() + "' --without-boundary --size 96x64 --out '" +
              (dir / "c.png").string() + "'");
  ASSERT_EQ(evaluations.code, 0) << evaluations.err;
  EXPECT_THAT(evaluations.out, ::testing::Not(HasSubstr("contacts")));
  const auto bad = Spotter("render --run '" + run.string() + "' --env cartpole --out '" +
                           (dir / "d.gif").string() + "'");
  EXPECT_EQ(bad.code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--env cannot go with --run"));
  // A run stopped before its end has no final checkpoint: one line naming it, exit 2.
  const fs::path stopped = FreshDir("render-run-stopped");
  ASSERT_EQ(Spotter(StoppedTrain(stopped)).code, 3);
  const auto none =
      Spotter("render --run '" + stopped.string() + "' --out '" + (dir / "e.gif").string() + "'");
  EXPECT_EQ(none.code, 2);
  EXPECT_THAT(none.err, HasSubstr("has no checkpoint 'final'"));
  EXPECT_EQ(Lines(none.err), 1) << none.err;
  EXPECT_FALSE(fs::exists(dir / "e.gif"));
}

TEST(RenderCli, BadInputIsOneLineAndExitStatusTwo) {
  const fs::path dir = FreshDir("render-bad");
  fs::create_directories(dir);
  const std::string gif = " --out '" + (dir / "a.gif").string() + "'";
  const std::pair<std::string, std::string> cases[] = {
      {kScene + "--out '" + (dir / "a.avi").string() + "'",
       "has an unknown extension; allowed: .png .gif .mp4"},
      {kScene + "--size 640" + gif, "--size '640' must be WIDTHxHEIGHT, each side 16 to 4096"},
      {kScene + "--size 10x10" + gif, "--size '10x10' must be WIDTHxHEIGHT"},
      {kScene + "--fps 0" + gif, "--fps 0 must be a number from 1 to 60"},
      {kScene + "--fps 500" + gif, "--fps 500 must be a number from 1 to 60"},
      {kScene + "--episodes 0" + gif, "--episodes 0 must be 1 to 1000"},
      {kScene + "--max-steps -1" + gif, "--max-steps -1 must be 0"},
      {kScene + "--out '" + (dir / "missing" / "a.gif").string() + "'",
       "--out: cannot write '" + (dir / "missing" / "a.gif").string() + "'"},
      {std::string("--plugin-path '") + SPOTTER_FIXTURE_DIR + "/plain_env.so' --env fixture-plain" +
           gif,
       "env 'fixture-plain' cannot render: it does not implement spotter::SceneSource"},
      {"--env fixture-scene", "--out"},
      {"--out a.gif", "give --env NAME (a fresh agent) or --run DIR (a run's)"},
  };
  for (const auto& [args, message] : cases) {
    const auto o = Spotter("render " + args);
    EXPECT_EQ(o.code, 2) << args << "\n" << o.err;
    EXPECT_THAT(o.err, HasSubstr(message)) << args;
    EXPECT_EQ(Lines(o.err), 1) << o.err;
  }
  EXPECT_FALSE(fs::exists(dir / "a.gif"));
}

}  // namespace
