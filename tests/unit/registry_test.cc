// The loader against real libraries: the built-in plugins and the broken fixtures of
// tests/fixtures/plugins.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "spotter/registry.h"

namespace spotter {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kFixtures = SPOTTER_FIXTURE_DIR;

/// Why `file` cannot be used: at discovery or, for a file that passes it, when it is loaded.
std::string LoadError(const fs::path& file) {
  Registry registry;
  try {
    registry.AddFile(file);
    for (const auto* e : registry.List()) registry.Load(*e);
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
  // Discovery reads files only: a library that cannot be loaded is reported when it is used.
  EXPECT_THROW(registry.Find(PluginKind::kBoundary, "fixture-future"), PluginError);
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

TEST(Registry, OldStampLayoutIsRefusedWithTheVersionMessage) {
  const auto msg = LoadError(kFixtures / "abi_legacy.so");
  EXPECT_THAT(msg, HasSubstr("abi_legacy.so"));
  EXPECT_THAT(msg, HasSubstr("built for Spotter ABI 1 (SDK 0.1.0, PluginInfo 64 bytes, align 8)"));
  EXPECT_THAT(msg, HasSubstr("rebuild the plugin against the installed SDK"));
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line";
}

TEST(Registry, PluginBuiltWithMarchHaswellIsRefusedNamingEigensAlignment) {
  const auto msg = LoadError(kFixtures / "eigen_haswell.so");
  EXPECT_THAT(msg, HasSubstr("cannot load plugin '" + (kFixtures / "eigen_haswell.so").string()));
  EXPECT_THAT(msg, HasSubstr("built with EIGEN_MAX_ALIGN_BYTES=32 (-march flags?), the host with " +
                             std::to_string(EIGEN_MAX_ALIGN_BYTES)));
  EXPECT_THAT(msg, HasSubstr("rebuild the plugin without -march=..."));
  EXPECT_THAT(
      msg, HasSubstr("or define EIGEN_MAX_ALIGN_BYTES=" + std::to_string(EIGEN_MAX_ALIGN_BYTES)));
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line";
}

TEST(Registry, PluginWithAnotherEigenMaxAlignBytesIsRefused) {
  const auto msg = LoadError(kFixtures / "eigen_align64.so");
  EXPECT_THAT(msg, HasSubstr("built with EIGEN_MAX_ALIGN_BYTES=64 (-march flags?), the host with " +
                             std::to_string(EIGEN_MAX_ALIGN_BYTES)));
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line";
}

TEST(Registry, PluginBuiltWithAddressSanitizerIsRefusedByAHostWithout) {
  if (!fs::exists(kFixtures / "eigen_asan.so")) GTEST_SKIP() << "no -fsanitize=address here";
  if (SPOTTER_ABI_ASAN) {
    GTEST_SKIP() << "this test is built with ASan, so the fixture matches the host; the reverse "
                    "case is PluginBuiltWithoutAddressSanitizerIsRefusedByAHostWithIt";
  }
  const auto msg = LoadError(kFixtures / "eigen_asan.so");
  EXPECT_THAT(msg, HasSubstr("built with AddressSanitizer, the host without"));
  EXPECT_THAT(msg, HasSubstr("rebuild the plugin without -fsanitize=address"));
}

TEST(Registry, PluginBuiltWithoutAddressSanitizerIsRefusedByAHostWithIt) {
  if (!SPOTTER_ABI_ASAN) {
    GTEST_SKIP() << "this test is built without ASan (scripts/sanitize.sh builds it with ASan); "
                    "the reverse case is PluginBuiltWithAddressSanitizerIsRefusedByAHostWithout";
  }
  const auto msg = LoadError(kFixtures / "eigen_no_asan.so");
  EXPECT_THAT(msg, HasSubstr("built with no AddressSanitizer, the host with it"));
  EXPECT_THAT(msg, HasSubstr("rebuild the plugin with -fsanitize=address, as the host"));
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line";
}

TEST(Registry, DiscoveryRunsNoPluginCodeAndLoadsOnFirstUse) {
  Registry registry;
  registry.AddFolder(kFixtures);  // holds exits_at_load.so, whose static constructor exits
  const PluginEntry* exits = nullptr;
  for (const auto* e : registry.List(PluginKind::kBoundary)) {
    EXPECT_FALSE(e->loaded()) << e->name;
    if (e->name == "fixture-exits-at-load") exits = e;
  }
  ASSERT_NE(exits, nullptr);
  EXPECT_EQ(exits->summary, "calls exit(3) in a static constructor");
  EXPECT_EQ(exits->version, "0.0.1");
  const auto& good = registry.Find(PluginKind::kBoundary, "fixture-good");
  EXPECT_TRUE(good.loaded());
  EXPECT_FALSE(good.schema.specs().empty());
  EXPECT_EXIT(registry.Load(*exits), ::testing::ExitedWithCode(3),
              "plugin '.*exits_at_load.so' \\(a static constructor\\) called exit\\(\\) while "
              "being loaded");
}

/// A folder in a temp dir, removed at the end.
class TempFolder {
 public:
  TempFolder() {
    std::string pattern = (fs::temp_directory_path() / "spotter-registry-XXXXXX").string();
    path_ = mkdtemp(pattern.data());
  }
  ~TempFolder() {
    std::error_code ec;
    fs::permissions(path_ / "locked", fs::perms::owner_all, ec);
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

TEST(Registry, LoopsFifosDanglingLinksAndUnreadableEntriesAreOneWarningEach) {
  TempFolder dir;
  const fs::path d = dir.path();
  fs::create_symlink(kFixtures / "good.so", d / "good.so");
  fs::create_symlink(d / "loop.so", d / "loop.so");  // a link to itself
  fs::create_symlink(d / "ping.so", d / "pong.so");  // two links to each other
  fs::create_symlink(d / "pong.so", d / "ping.so");
  fs::create_symlink(d / "nowhere.so", d / "dangling.so");  // a link to nothing
  ASSERT_EQ(mkfifo((d / "fifo.so").c_str(), 0600), 0);      // opening it would block
  std::ofstream(d / "unreadable.so") << "x";
  fs::permissions(d / "unreadable.so", fs::perms::none);
  fs::create_directory(d / "locked");
  fs::create_symlink(d, d / "locked" / "back");
  fs::permissions(d / "locked", fs::perms::none);
  fs::create_symlink(d / "locked", d / "locked.so");  // a folder named .so: skipped silently

  Registry registry;
  registry.AddFolder(d);
  EXPECT_NO_THROW(registry.Find(PluginKind::kBoundary, "fixture-good"));
  EXPECT_THAT(ProblemFor(registry, "loop.so"), HasSubstr("Too many levels of symbolic links"));
  EXPECT_THAT(ProblemFor(registry, "ping.so"), HasSubstr("Too many levels of symbolic links"));
  EXPECT_THAT(ProblemFor(registry, "pong.so"), HasSubstr("Too many levels of symbolic links"));
  EXPECT_THAT(ProblemFor(registry, "dangling.so"), HasSubstr("a dangling symbolic link"));
  EXPECT_THAT(ProblemFor(registry, "fifo.so"), HasSubstr("a FIFO, not a regular file; not opened"));
  const bool root = geteuid() == 0;  // root reads files without read permission
  if (!root) {
    EXPECT_THAT(ProblemFor(registry, "unreadable.so"), HasSubstr("cannot read it"));
  } else {
    EXPECT_THAT(ProblemFor(registry, "unreadable.so"), HasSubstr("not a shared library"));
  }
  EXPECT_EQ(registry.problems().size(), 6u);
  for (const auto& p : registry.problems()) EXPECT_EQ(p.message.find('\n'), std::string::npos);
}

TEST(Registry, LoopsAndUnreadableFoldersInThePluginPathAreWarningsNotErrors) {
  TempFolder dir;
  const fs::path d = dir.path();
  fs::create_symlink(d / "spin", d / "spin");
  fs::create_directory(d / "locked");
  fs::permissions(d / "locked", fs::perms::none);
  const std::string path =
      (d / "spin").string() + ":" + (d / "locked").string() + ":" + kFixtures.string();
  setenv("SPOTTER_PLUGIN_PATH", path.c_str(), 1);
  Registry registry;
  EXPECT_NO_THROW(registry.AddDefaultLocations());
  unsetenv("SPOTTER_PLUGIN_PATH");
  EXPECT_NO_THROW(registry.Find(PluginKind::kBoundary, "fixture-good"));
  EXPECT_NO_THROW(registry.Find(PluginKind::kEnv, "cartpole"));
  EXPECT_THAT(ProblemFor(registry, "spin"), HasSubstr("Too many levels of symbolic links"));
  if (geteuid() != 0) {
    EXPECT_THAT(ProblemFor(registry, "locked"), HasSubstr("cannot be read (Permission denied)"));
  }
}

}  // namespace
}  // namespace spotter
