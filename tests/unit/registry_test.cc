// The loader against real libraries: the built-in plugins and the broken fixtures of
// tests/fixtures/plugins.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "spotter/registry.h"

namespace spotter {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kFixtures = SPOTTER_FIXTURE_DIR;

std::string LoadError(const fs::path& file) {
  Registry registry;
  try {
    registry.AddFile(file);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "(loaded)";
}

std::string ProblemFor(const Registry& registry, const std::string& file_name) {
  for (const auto& p : registry.problems()) {
    if (p.file.filename() == file_name) return p.message;
  }
  return "(no problem reported for " + file_name + ")";
}

TEST(Registry, DefaultFolderHoldsTheBuiltInPluginsWithoutProblems) {
  Registry registry;
  registry.AddDefaultLocations();
  for (const auto& p : registry.problems()) ADD_FAILURE() << p.message;
  const auto& cartpole = registry.Find(PluginKind::kEnv, "cartpole");
  EXPECT_EQ(cartpole.file.parent_path(), fs::weakly_canonical(Registry::DefaultPluginDir()));
  EXPECT_FALSE(cartpole.version.empty());
  EXPECT_EQ(registry.Find(PluginKind::kAgent, "random").kind, PluginKind::kAgent);
}

TEST(Registry, NotALibrary) {
  const auto msg = LoadError(kFixtures / "not_a_library.so");
  EXPECT_THAT(msg, HasSubstr("cannot load plugin '" + (kFixtures / "not_a_library.so").string()));
  EXPECT_THAT(msg, HasSubstr("not a shared library"));
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line";
}

TEST(Registry, LibraryWithoutTheSymbols) {
  const auto msg = LoadError(kFixtures / "no_symbol.so");
  EXPECT_THAT(msg, HasSubstr("no_symbol.so"));
  EXPECT_THAT(msg, HasSubstr("not a Spotter plugin: it has no 'spotter' section (was it built "
                             "with SPOTTER_PLUGIN?)"));
}

TEST(Registry, NewerAndOlderAbiAreRefusedNamingBothVersions) {
  const auto newer = LoadError(kFixtures / "abi_newer.so");
  EXPECT_THAT(newer, HasSubstr("abi_newer.so"));
  EXPECT_THAT(newer, HasSubstr("built for Spotter ABI 99 (SDK 9.9.0"));
  EXPECT_THAT(newer, HasSubstr("this host uses ABI " + std::to_string(kAbiVersion) + " (SDK " +
                               kSdkVersion));
  EXPECT_THAT(newer, HasSubstr("rebuild the plugin against the installed SDK"));
  EXPECT_EQ(newer.find('\n'), std::string::npos) << "one line";
  const auto older = LoadError(kFixtures / "abi_older.so");
  EXPECT_THAT(older, HasSubstr("built for Spotter ABI 0 (SDK 0.0.1"));
}

TEST(Registry, UnresolvedSymbolFailsAtLoadNotAtFirstCall) {
  const auto msg = LoadError(kFixtures / "missing_dependency.so");
  EXPECT_THAT(msg, HasSubstr("missing_dependency.so"));
  EXPECT_THAT(msg, HasSubstr("undefined symbol: spotter_function_from_the_future"));
}

TEST(Registry, MissingFile) {
  EXPECT_THAT(LoadError(kFixtures / "does_not_exist.so"), HasSubstr("no such file"));
  Registry registry;
  EXPECT_THROW(registry.AddFolder(kFixtures / "no_such_folder"), PluginError);
}

TEST(Registry, ThrowingFactoryIsAnErrorNamingTheFile) {
  Registry registry;
  registry.AddFile(kFixtures / "throwing_factory.so");
  try {
    registry.Create<PluginKind::kBoundary>("fixture-throws");
    FAIL() << "expected an error";
  } catch (const PluginError& e) {
    EXPECT_THAT(e.what(), HasSubstr("boundary 'fixture-throws'"));
    EXPECT_THAT(e.what(), HasSubstr("throwing_factory.so"));
    EXPECT_THAT(e.what(),
                HasSubstr("constructor failed: fixture: deliberately broken constructor"));
  }
}

TEST(Registry, OneBadFileDoesNotStopTheOthersAndEachIsReported) {
  Registry registry;
  registry.AddFolder(kFixtures);
  EXPECT_NO_THROW(registry.Find(PluginKind::kBoundary, "fixture-good"));
  EXPECT_NO_THROW(registry.Find(PluginKind::kBoundary, "fixture-throws"));
  EXPECT_THAT(ProblemFor(registry, "not_a_library.so"), HasSubstr("not a shared library"));
  EXPECT_THAT(ProblemFor(registry, "no_symbol.so"), HasSubstr("not a Spotter plugin"));
  EXPECT_THAT(ProblemFor(registry, "abi_newer.so"), HasSubstr("ABI 99"));
  EXPECT_THAT(ProblemFor(registry, "abi_older.so"), HasSubstr("ABI 0"));
  EXPECT_THAT(ProblemFor(registry, "missing_dependency.so"), HasSubstr("undefined symbol"));
}

TEST(Registry, SameNameFromTwoFilesNamesBoth) {
  Registry registry;
  registry.AddFolder(kFixtures);
  const auto a = (kFixtures / "duplicate_a.so").string(),
             b = (kFixtures / "duplicate_b.so").string();
  const auto problem = ProblemFor(registry, "duplicate_b.so");
  EXPECT_THAT(problem, HasSubstr("boundary 'fixture-duplicate' is provided by two files"));
  EXPECT_THAT(problem, HasSubstr(a));
  EXPECT_THAT(problem, HasSubstr(b));
  try {
    registry.Find(PluginKind::kBoundary, "fixture-duplicate");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_THAT(e.what(), HasSubstr(a));
    EXPECT_THAT(e.what(), HasSubstr(b));
  }
}

TEST(Registry, TheSameFileTwiceIsLoadedOnce) {
  Registry registry;
  registry.AddFile(kFixtures / "good.so");
  registry.AddFile(kFixtures / "." / "good.so");
  EXPECT_EQ(registry.List(PluginKind::kBoundary).size(), 1u);
  EXPECT_TRUE(registry.problems().empty());
}

TEST(Registry, UnknownNameListsTheAvailableOnesOfThatKind) {
  Registry registry;
  registry.AddDefaultLocations();
  try {
    registry.Find(PluginKind::kEnv, "nope");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no env named 'nope'; available envs: cartpole"));
  }
  try {
    registry.Find(PluginKind::kEnv, "random");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_THAT(e.what(), HasSubstr("(there is agent 'random')"));
  }
}

TEST(Registry, ParametersAreValidatedBeforeTheConstructor) {
  Registry registry;
  registry.AddFile(kFixtures / "good.so");
  try {
    registry.Create<PluginKind::kBoundary>("fixture-good", {{"width", "5"}});
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_THAT(e.what(), HasSubstr("boundary 'fixture-good': parameter 'width' = '5' is out of "
                                    "range [0, 2] m"));
  }
}

TEST(Registry, ObjectsKeepTheirLibraryLoadedAfterTheRegistryIsGone) {
  PluginPtr<Boundary> boundary;
  {
    Registry registry;
    registry.AddFile(kFixtures / "good.so");
    boundary = registry.Create<PluginKind::kBoundary>("fixture-good");
  }
  // The registry and its handle are gone; the object's code must still be mapped.
  EXPECT_TRUE(boundary->default_interventions().empty());
  boundary.reset();
}

TEST(Registry, CreateDestroyAndReleaseInALoop) {
  for (int i = 0; i < 20; ++i) {
    Registry registry;
    registry.AddFile(kFixtures / "good.so");
    auto a = registry.Create<PluginKind::kBoundary>("fixture-good");
    auto b = registry.Create<PluginKind::kBoundary>("fixture-good", {{"width", "0.5"}});
    EXPECT_TRUE(a->default_interventions().empty());
  }
}

TEST(Registry, PluginPathEnvironmentVariableIsSearchedAfterTheDefaultFolder) {
  const std::string value = kFixtures.string() + "::/no/such/spotter/folder";
  ASSERT_EQ(setenv("SPOTTER_PLUGIN_PATH", value.c_str(), 1), 0);
  Registry registry;
  registry.AddDefaultLocations();
  unsetenv("SPOTTER_PLUGIN_PATH");
  EXPECT_NO_THROW(registry.Find(PluginKind::kBoundary, "fixture-good"));
  EXPECT_NO_THROW(registry.Find(PluginKind::kEnv, "cartpole"));
  EXPECT_THAT(ProblemFor(registry, "folder"),
              HasSubstr("SPOTTER_PLUGIN_PATH: folder '/no/such/spotter/folder' does not exist"));
}

}  // namespace
}  // namespace spotter
