// The run folder as a user meets it: its format and provenance, folders of the previous format,
// plugins found from what config.json recorded, a plugin that changed or that throws.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "spotter/run_folder.h"

namespace {

using namespace spotter::testing;
using json = nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;

const fs::path kFixtures = SPOTTER_FIXTURE_DIR;

fs::path RunDir(const std::string& name) { return FreshDir("run_folder_" + name); }

std::string Train(const fs::path& out, const std::string& extra) {
  return "train --env cartpole --agent random --steps 4000 --eval-every 1000 --seed 5 --out '" +
         out.string() + "' " + extra;
}

void EditConfig(const fs::path& run, const std::function<void(json&)>& edit) {
  json j = json::parse(Slurp(run / "config.json"));
  edit(j);
  std::ofstream(run / "config.json") << j.dump(2) << '\n';
}

TEST(RunFolder, ConfigRecordsFormatAndProvenance) {
  const auto out = RunDir("provenance");
  ASSERT_EQ(Spotter(Train(out, "")).code, 0);
  const json j = json::parse(Slurp(out / "config.json"));
  EXPECT_EQ(j["format"], 2);
  EXPECT_FALSE(j["provenance"]["commit"].get<std::string>().empty());
  EXPECT_THAT(std::vector<std::string>({"avx512", "avx2", "generic"}),
              ::testing::Contains(j["provenance"]["cpu_isa"].get<std::string>()));
  for (const char* kind : {"env", "agent"}) {
    const std::string hash = j[kind]["file_hash"];
    EXPECT_EQ(hash, spotter::LibraryHash(j[kind]["file"].get<std::string>())) << kind;
    EXPECT_EQ(hash.size(), 18u) << hash;  // "w:" and 16 hex digits
  }
}

TEST(RunFolder, AFolderThatRecordedTheBytewiseHashResumesWithoutAWarning) {
  const auto out = RunDir("bytewise");
  ASSERT_EQ(Spotter(Train(out, "--stop-at-step 2000")).code, 3);
  EditConfig(out, [](json& j) {  // what config.json held before LibraryHash
    for (const char* kind : {"env", "agent"}) {
      j[kind]["file_hash"] = spotter::FileHash(j[kind]["file"].get<std::string>());
    }
  });
  const auto r = Spotter("train --resume '" + out.string() + "'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.err, Not(HasSubstr("changed since the run began")));
}

TEST(RunFolder, FoldersOfTheFirstFormatResumeToTheSameNumbers) {
  const auto whole = RunDir("whole"), old = RunDir("old");
  ASSERT_EQ(Spotter(Train(whole, "")).code, 0);
  ASSERT_EQ(Spotter(Train(old, "--stop-at-step 2000")).code, 3);
  EditConfig(old, [](json& j) {  // what a folder written before format 2 holds
    for (const char* k : {"format", "provenance", "plugin_files"}) j.erase(k);
    j["env"].erase("file_hash");
    j["agent"].erase("file_hash");
  });
  const auto r = Spotter("train --resume '" + old.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"episodes.csv", "eval.csv", "updates.csv"}) {
    EXPECT_EQ(Slurp(old / f), Slurp(whole / f)) << f;
  }
  const auto e = Spotter("eval '" + old.string() + "' --episodes 2");
  EXPECT_EQ(e.code, 0) << e.err;
  EXPECT_THAT(e.out, HasSubstr("over 2 episodes"));
}

TEST(RunFolder, AFormatFromTheFutureIsRefusedByName) {
  const auto out = RunDir("future");
  ASSERT_EQ(Spotter(Train(out, "")).code, 0);
  EditConfig(out, [](json& j) { j["format"] = 99; });
  for (const std::string& command :
       {"eval '" + out.string() + "'", "train --resume '" + out.string() + "'"}) {
    const auto o = Spotter(command);
    EXPECT_EQ(o.code, 2) << command;
    EXPECT_EQ(Lines(o.err), 1) << o.err;
    EXPECT_THAT(o.err, HasSubstr("has run folder format 99; this spotter reads formats 1 to 3"));
  }
}

TEST(RunFolder, NotARunFolderIsTheSameMessageEverywhere) {
  const auto empty = RunDir("empty");
  fs::create_directories(empty);
  for (const std::string& command :
       {"eval '" + empty.string() + "'", "train --resume '" + empty.string() + "'",
        "compare '" + empty.string() + "'"}) {
    const auto o = Spotter(command);
    EXPECT_EQ(o.code, 2) << command;
    EXPECT_THAT(o.err, HasSubstr("'" + empty.string() + "' is not a run folder (no config.json)"))
        << command;
  }
}

TEST(RunFolder, ResumeRefusesAPluginThatChangedUnlessAllowed) {
  const auto out = RunDir("changed");
  ASSERT_EQ(Spotter(Train(out, "--stop-at-step 2000")).code, 3);
  EditConfig(out, [](json& j) { j["env"]["file_hash"] = "w:0000000000000000"; });
  const auto refused = Spotter("train --resume '" + out.string() + "'");
  EXPECT_EQ(refused.code, 2);
  EXPECT_EQ(Lines(refused.err), 1) << refused.err;
  EXPECT_THAT(refused.err, HasSubstr("env 'cartpole' changed since the run began"));
  EXPECT_THAT(refused.err, HasSubstr("--allow-changed-plugins"));
  const auto allowed = Spotter("train --resume '" + out.string() + "' --allow-changed-plugins");
  EXPECT_EQ(allowed.code, 0) << allowed.err;
  EXPECT_THAT(allowed.err, HasSubstr("warning: env 'cartpole' changed since the run began"));
}

TEST(RunFolder, EvalAndResumeLoadThePluginsTheRunRecorded) {
  const auto out = RunDir("recorded");
  const std::string plugin = "--plugin-path '" + (kFixtures / "good.so").string() + "'";
  ASSERT_EQ(Spotter(Train(out, "--boundary fixture-good --stop-at-step 2000 " + plugin)).code, 3);
  const auto r = Spotter("train --resume '" + out.string() + "'");  // no --plugin-path
  EXPECT_EQ(r.code, 0) << r.err;
  const auto e = Spotter("eval '" + out.string() + "' --episodes 1");
  EXPECT_EQ(e.code, 0) << e.err;
}

TEST(RunFolder, APluginFileThatMovedIsNamed) {
  const auto out = RunDir("moved"), copy = RunDir("moved_plugin");
  fs::create_directories(copy);
  fs::copy_file(kFixtures / "good.so", copy / "good.so");
  const std::string plugin = "--plugin-path '" + (copy / "good.so").string() + "'";
  ASSERT_EQ(Spotter(Train(out, "--boundary fixture-good --stop-at-step 2000 " + plugin)).code, 3);
  fs::remove_all(copy);
  const auto o = Spotter("train --resume '" + out.string() + "'");
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(Lines(o.err), 1) << o.err;
  EXPECT_THAT(o.err, HasSubstr("boundary 'fixture-good' of run"));
  EXPECT_THAT(o.err, HasSubstr("no longer exists; give its new place with --plugin-path"));
}

TEST(RunFolder, APluginThatThrowsIsNamedWithItsCallAndStep) {
  const std::string plugin = "--plugin-path '" + (kFixtures / "throwing_check.so").string() + "'";
  const auto out = RunDir("throws");
  const auto o = Spotter(Train(out, "--boundary fixture-throws-in-check " + plugin));
  EXPECT_EQ(o.code, 1);
  EXPECT_EQ(Lines(o.err), 1) << o.err;
  EXPECT_THAT(
      o.err,
      HasSubstr(
          "boundary 'fixture-throws-in-check' threw in Check at step 99: deliberate failure"));
  const auto plain = RunDir("throws_int");
  const auto p =
      Spotter(Train(plain, "--boundary fixture-throws-in-check --set boundary.what=int " + plugin));
  EXPECT_EQ(p.code, 1);
  EXPECT_THAT(p.err, HasSubstr("threw in Check at step 99: an exception that is not a "
                               "std::exception"));
}

}  // namespace
