// The host's plugin registry: discovery, the ABI handshake, lookup and creation.
//
// Discovery order: the build's (or installation's) plugin folder, then each folder of
// SPOTTER_PLUGIN_PATH, then folders and files given on the command line. A file that cannot be
// loaded is reported as a LoadProblem and never stops the others. Objects come out as
// PluginPtr<T>, which keeps the library loaded for as long as the object lives.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spotter/error.h"
#include "spotter/export.h"
#include "spotter/params.h"
#include "spotter/plugin.h"

namespace spotter {

/// Deletes a plugin object inside its library, then releases the library.
template <class T>
class LibraryHoldingDeleter {
 public:
  LibraryHoldingDeleter() = default;
  LibraryHoldingDeleter(void (*destroy)(void*), std::shared_ptr<const void> library)
      : destroy_(destroy), library_(std::move(library)) {}
  void operator()(T* object) {
    if (object != nullptr && destroy_ != nullptr) destroy_(object);
    library_.reset();  // after the object: its code lives in the library
  }

 private:
  void (*destroy_)(void*) = nullptr;
  std::shared_ptr<const void> library_;
};

/// An object made by a plugin.
template <class T>
using PluginPtr = std::unique_ptr<T, LibraryHoldingDeleter<T>>;

/// One loaded plugin.
struct PluginEntry {
  PluginKind kind;
  std::string name;
  std::string version;
  std::string summary;
  std::string sdk_version;
  std::filesystem::path file;  ///< Canonical path of the library.
  ParamSchema schema;
  const PluginInfo* info = nullptr;
  std::shared_ptr<const void> library;  ///< Keeps the library loaded.
};

/// A file that could not be used, with a one-line reason.
struct LoadProblem {
  std::filesystem::path file;
  std::string message;  ///< Names the file and says why; may carry indented detail lines.
};

class SPOTTER_API Registry {
 public:
  Registry();
  ~Registry();
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  /// The folder of the plugins built or installed with this libspotter_core.
  static std::filesystem::path DefaultPluginDir();

  /// Scans the default folder, then SPOTTER_PLUGIN_PATH (':'-separated).
  void AddDefaultLocations();
  /// Loads every `*.so` in `dir` (not recursive, in name order). Problems are recorded, not
  /// thrown. @throws PluginError if `dir` is not a folder.
  void AddFolder(const std::filesystem::path& dir);
  /// Loads one library. @throws PluginError with the reason if it cannot be used.
  void AddFile(const std::filesystem::path& file);

  /// What could not be loaded, in discovery order.
  const std::vector<LoadProblem>& problems() const { return problems_; }

  /// Every plugin (of `kind`, if given), sorted by kind then name.
  std::vector<const PluginEntry*> List(std::optional<PluginKind> kind = std::nullopt) const;
  /// The plugin `name` of `kind`. @throws PluginError listing the available ones if unknown,
  /// or naming both files if two libraries provide it.
  const PluginEntry& Find(PluginKind kind, const std::string& name) const;
  /// Every plugin named `name`, of any kind.
  std::vector<const PluginEntry*> FindAnyKind(const std::string& name) const;

  /// Resolves `settings` against the plugin's schema. @throws ParamError.
  ParamValues Resolve(const PluginEntry& entry, const Settings& settings) const;

  /// Creates `name` of kind K with `settings`. @throws PluginError or ParamError.
  template <PluginKind K>
  PluginPtr<typename KindInterface<K>::type> Create(const std::string& name,
                                                    const Settings& settings = {}) const {
    const PluginEntry& entry = Find(K, name);
    return CreateFrom<K>(entry, Resolve(entry, settings));
  }

  /// Creates an object of `entry` from resolved values. @throws PluginError naming the file if
  /// the plugin's constructor throws.
  template <PluginKind K>
  static PluginPtr<typename KindInterface<K>::type> CreateFrom(const PluginEntry& entry,
                                                               const ParamValues& values) {
    using T = typename KindInterface<K>::type;
    void* raw = CreateRaw(entry, K, values);
    return PluginPtr<T>(static_cast<T*>(raw),
                        LibraryHoldingDeleter<T>(entry.info->destroy, entry.library));
  }

 private:
  static void* CreateRaw(const PluginEntry& entry, PluginKind kind, const ParamValues& values);
  /// Loads `file`; returns the problem instead of throwing.
  std::optional<LoadProblem> TryAdd(const std::filesystem::path& file);

  std::vector<std::unique_ptr<PluginEntry>> entries_;
  /// (kind, name) pairs provided by more than one file: the message naming both.
  std::vector<std::pair<std::pair<PluginKind, std::string>, std::string>> conflicts_;
  std::vector<LoadProblem> problems_;
};

/// "env 'cartpole'": how messages name a plugin.
SPOTTER_API std::string Who(PluginKind kind, const std::string& name);

}  // namespace spotter
