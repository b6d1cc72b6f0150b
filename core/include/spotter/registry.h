// The host's plugin registry: discovery, the ABI handshake, lookup and creation.
//
// Discovery order: the build's (or installation's) plugin folder, then each folder of
// SPOTTER_PLUGIN_PATH, then folders and files given on the command line. Discovery reads each
// file's ABI stamp and metadata (kind, name, version, summary) from its "spotter" ELF section
// without loading it: no code of a plugin runs until it is used. A library is loaded (dlopen) the
// first time Find() or Load() asks for it. A file that cannot be used is reported as a
// LoadProblem and never stops the others; anything odd in a plugin folder (symlink loops, dangling
// links, FIFOs, unreadable entries) is one problem each. Objects come out as PluginPtr<T>, which
// keeps the library loaded for as long as the object lives.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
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

/// One discovered plugin. The first fields come from the file's metadata; `schema`, `info` and
/// `library` are filled when the library is loaded (Registry::Find or Registry::Load).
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
  std::string load_error;               ///< Why loading failed, once it has.

  bool loaded() const { return info != nullptr; }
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
  /// Discovers every `*.so` in `dir` (not recursive, in name order). Problems are recorded, not
  /// thrown. @throws PluginError if `dir` is not a folder.
  void AddFolder(const std::filesystem::path& dir);
  /// Discovers one library (its stamp and metadata; it is loaded when used). @throws PluginError
  /// with the reason if it cannot be used.
  void AddFile(const std::filesystem::path& file);

  /// What could not be used, in discovery order, then what failed to load later.
  const std::vector<LoadProblem>& problems() const { return problems_; }

  /// Every plugin discovered (of `kind`, if given), sorted by kind then name. Loads nothing: the
  /// entries may not be loaded() yet.
  std::vector<const PluginEntry*> List(std::optional<PluginKind> kind = std::nullopt) const;
  /// The plugin `name` of `kind`, loaded. @throws PluginError listing the available ones if
  /// unknown, naming both files if two libraries provide it, or saying why it cannot be loaded.
  const PluginEntry& Find(PluginKind kind, const std::string& name) const;
  /// Every plugin named `name`, of any kind (not loaded: see Load).
  std::vector<const PluginEntry*> FindAnyKind(const std::string& name) const;
  /// Loads the library of `entry` (one of this registry's) if it is not loaded yet, and returns
  /// it. The library's static constructors run here. A failure is recorded in problems() once
  /// and thrown again on every later call. @throws PluginError naming the file and the reason.
  const PluginEntry& Load(const PluginEntry& entry) const;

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
    void* raw = CreateRaw(entry, K, values);  // throws unless `entry` is loaded()
    return PluginPtr<T>(static_cast<T*>(raw),
                        LibraryHoldingDeleter<T>(entry.info->destroy, entry.library));
  }

 private:
  static void* CreateRaw(const PluginEntry& entry, PluginKind kind, const ParamValues& values);
  /// Discovers `file`; returns the problem instead of throwing.
  std::optional<LoadProblem> TryAdd(const std::filesystem::path& file);

  std::vector<std::unique_ptr<PluginEntry>> entries_;
  /// (kind, name) pairs provided by more than one file: the message naming both.
  std::vector<std::pair<std::pair<PluginKind, std::string>, std::string>> conflicts_;
  mutable std::vector<LoadProblem> problems_;
  mutable std::mutex load_mutex_;
};

/// "env 'cartpole'": how messages name a plugin.
SPOTTER_API std::string Who(PluginKind kind, const std::string& name);

}  // namespace spotter
