// Discovery, the ABI handshake and creation of plugin objects (see registry.h).
//
// Loading one file goes: read its ELF sections without running any of its code (a file without a
// "spotter" section is not a plugin), dlopen it with RTLD_NOW so an unresolved symbol fails here
// and not at the first call, read the plain-data AbiStamp and compare it with the host's, and
// only then call into the library for its PluginInfo.
#include "spotter/registry.h"

#include <algorithm>
#include <boost/dll/library_info.hpp>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "spotter/error.h"

namespace spotter {
namespace fs = std::filesystem;
namespace {

std::string Quoted(const fs::path& p) { return "'" + p.string() + "'"; }

std::string CannotLoad(const fs::path& file) { return "cannot load plugin " + Quoted(file) + ": "; }

/// The dlerror() text inside a Boost.DLL exception message, without Boost's wrapping.
std::string DlErrorText(const std::string& what) {
  const std::string marker = "dlerror system message: ";
  auto begin = what.find(marker);
  if (begin == std::string::npos) return what;
  begin += marker.size();
  auto end = what.rfind("): ");
  if (end == std::string::npos || end < begin) end = what.size();
  return what.substr(begin, end - begin);
}

std::string StampSdkVersion(const AbiStamp& stamp) {
  return std::string(stamp.sdk_version, strnlen(stamp.sdk_version, sizeof stamp.sdk_version));
}

bool HasElfMagic(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  return in && magic[0] == 0x7f && magic[1] == 'E' && magic[2] == 'L' && magic[3] == 'F';
}

bool ValidKind(PluginKind kind) {
  const auto k = static_cast<std::uint32_t>(kind);
  return k >= 1 && k <= 4;
}

bool ValidName(const char* name) {
  if (name == nullptr || *name == '\0') return false;
  for (const char* p = name; *p; ++p) {
    const char c = *p;
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_')) return false;
  }
  return true;
}

/// 1. The sections, read from the file without running any of its code.
std::optional<LoadProblem> ReadSections(const fs::path& file) {
  if (!HasElfMagic(file)) {
    return LoadProblem{file, CannotLoad(file) + "not a shared library (no ELF header)"};
  }
  try {
    boost::dll::library_info elf(file);
    const auto sections = elf.sections();
    if (std::find(sections.begin(), sections.end(), "spotter") == sections.end()) {
      return LoadProblem{file, CannotLoad(file) +
                                   "not a Spotter plugin: it has no 'spotter' section (was it "
                                   "built with SPOTTER_PLUGIN?)"};
    }
    const auto symbols = elf.symbols("spotter");
    for (const char* wanted : {"spotter_abi", "spotter_plugin_info"}) {
      if (std::find(symbols.begin(), symbols.end(), wanted) == symbols.end()) {
        return LoadProblem{file, CannotLoad(file) + "not a Spotter plugin: symbol '" + wanted +
                                     "' is missing (was it built with SPOTTER_PLUGIN?)"};
      }
    }
  } catch (const std::exception& e) {
    return LoadProblem{file, CannotLoad(file) + "not a shared library (" + e.what() + ")"};
  }
  return std::nullopt;
}

/// 2. Loads the library, resolving every symbol now.
std::optional<LoadProblem> LoadLibrary(const fs::path& file, boost::dll::shared_library& library) {
  try {
    library.load(file, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  } catch (const std::exception& e) {
    std::string reason = DlErrorText(e.what());
    const std::string prefix = file.string() + ": ";
    if (reason.rfind(prefix, 0) == 0) reason.erase(0, prefix.size());
    return LoadProblem{file, CannotLoad(file) + reason};
  }
  return std::nullopt;
}

/// 3. The ABI handshake: the plain-data stamp, before anything else of the library is used.
std::optional<LoadProblem> CheckAbiStamp(const fs::path& file,
                                         const boost::dll::shared_library& library) {
  const AbiStamp* stamp = nullptr;
  try {
    stamp = &library.get_alias<const AbiStamp>("spotter_abi");
  } catch (const std::exception& e) {
    return LoadProblem{file, CannotLoad(file) + "symbol 'spotter_abi': " + DlErrorText(e.what())};
  }
  if (stamp->abi_version == kAbiVersion && stamp->info_size == sizeof(PluginInfo) &&
      stamp->info_align == alignof(PluginInfo)) {
    return std::nullopt;
  }
  std::ostringstream msg;
  msg << CannotLoad(file) << "built for Spotter ABI " << stamp->abi_version << " (SDK "
      << StampSdkVersion(*stamp) << ", PluginInfo " << stamp->info_size << " bytes, align "
      << stamp->info_align << "); this host uses ABI " << kAbiVersion << " (SDK " << kSdkVersion
      << ", PluginInfo " << sizeof(PluginInfo) << " bytes, align " << alignof(PluginInfo)
      << "); rebuild the plugin against the installed SDK";
  return LoadProblem{file, msg.str()};
}

bool InfoIsComplete(const PluginInfo* info) {
  return info != nullptr && ValidKind(info->kind) && ValidName(info->name) &&
         info->version != nullptr && info->schema != nullptr && info->create != nullptr &&
         info->destroy != nullptr;
}

/// 4. The plugin's info and schema, copied into `entry`.
std::optional<LoadProblem> ReadInfo(const fs::path& file, const boost::dll::shared_library& library,
                                    PluginEntry& entry) {
  try {
    auto& info_fn = library.get_alias<const PluginInfo*()>("spotter_plugin_info");
    const PluginInfo* info = info_fn();
    if (!InfoIsComplete(info)) {
      return LoadProblem{file, CannotLoad(file) +
                                   "its plugin info is incomplete (kind, a lowercase name, "
                                   "version, schema, create and destroy are required)"};
    }
    entry.info = info;
    entry.kind = info->kind;
    entry.name = info->name;
    entry.version = info->version;
    entry.summary = info->summary ? info->summary : "";
    entry.sdk_version = info->sdk_version ? info->sdk_version : "";
    entry.schema = info->schema();
    (void)entry.schema.Defaults();  // a default outside its own range is a plugin bug
  } catch (const std::exception& e) {
    return LoadProblem{file, CannotLoad(file) + "its plugin info threw: " + e.what()};
  } catch (...) {
    return LoadProblem{file, CannotLoad(file) + "its plugin info threw an unknown exception"};
  }
  return std::nullopt;
}

}  // namespace

std::string Who(PluginKind kind, const std::string& name) {
  return std::string(PluginKindName(kind)) + " '" + name + "'";
}

Registry::Registry() = default;
Registry::~Registry() = default;

fs::path Registry::DefaultPluginDir() {
  // libspotter_core lives in <prefix>/lib (or <build>/lib); its plugins in lib/spotter/plugins.
  const fs::path core = boost::dll::this_line_location();
  return core.parent_path() / "spotter" / "plugins";
}

void Registry::AddDefaultLocations() {
  const fs::path builtin = DefaultPluginDir();
  if (fs::is_directory(builtin)) {
    AddFolder(builtin);
  } else {
    problems_.push_back({builtin, "built-in plugin folder " + Quoted(builtin) + " does not exist"});
  }
  if (const char* env = std::getenv("SPOTTER_PLUGIN_PATH")) {
    std::stringstream list(env);
    std::string dir;
    while (std::getline(list, dir, ':')) {
      if (dir.empty()) continue;
      if (fs::is_directory(dir)) {
        AddFolder(dir);
      } else {
        problems_.push_back(
            {dir, "SPOTTER_PLUGIN_PATH: folder " + Quoted(dir) + " does not exist"});
      }
    }
  }
}

void Registry::AddFolder(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw PluginError("plugin folder " + Quoted(dir) + " does not exist or is not a folder");
  }
  std::vector<fs::path> files;
  for (const auto& item : fs::directory_iterator(dir, ec)) {
    if (item.path().extension() == ".so" && !item.is_directory()) files.push_back(item.path());
  }
  if (ec) throw PluginError("plugin folder " + Quoted(dir) + ": " + ec.message());
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    if (auto problem = TryAdd(file)) problems_.push_back(std::move(*problem));
  }
}

void Registry::AddFile(const fs::path& file) {
  if (auto problem = TryAdd(file)) throw PluginError(problem->message);
}

std::optional<LoadProblem> Registry::TryAdd(const fs::path& given) {
  std::error_code ec;
  const fs::path file = fs::weakly_canonical(fs::absolute(given), ec);
  if (ec || !fs::is_regular_file(file)) {
    return LoadProblem{given, CannotLoad(given) + "no such file"};
  }
  for (const auto& e : entries_) {
    if (e->file == file) return std::nullopt;  // the same file reached twice: already loaded
  }
  auto library = std::make_shared<boost::dll::shared_library>();
  auto entry = std::make_unique<PluginEntry>();
  if (auto problem = ReadSections(file)) return problem;
  if (auto problem = LoadLibrary(file, *library)) return problem;
  if (auto problem = CheckAbiStamp(file, *library)) return problem;
  if (auto problem = ReadInfo(file, *library, *entry)) return problem;
  entry->file = file;
  entry->library = std::shared_ptr<const void>(library, library.get());

  // 5. One (kind, name), one file.
  for (const auto& e : entries_) {
    if (e->kind == entry->kind && e->name == entry->name) {
      const std::string msg = Who(entry->kind, entry->name) +
                              " is provided by two files: " + Quoted(e->file) + " and " +
                              Quoted(file) + "; remove one of them from the plugin path";
      conflicts_.push_back({{entry->kind, entry->name}, msg});
      return LoadProblem{file, msg};
    }
  }
  entries_.push_back(std::move(entry));
  return std::nullopt;
}

std::vector<const PluginEntry*> Registry::List(std::optional<PluginKind> kind) const {
  std::vector<const PluginEntry*> out;
  for (const auto& e : entries_) {
    if (!kind || e->kind == *kind) out.push_back(e.get());
  }
  std::sort(out.begin(), out.end(), [](const PluginEntry* a, const PluginEntry* b) {
    if (a->kind != b->kind) return a->kind < b->kind;
    return a->name < b->name;
  });
  return out;
}

std::vector<const PluginEntry*> Registry::FindAnyKind(const std::string& name) const {
  std::vector<const PluginEntry*> out;
  for (const auto* e : List()) {
    if (e->name == name) out.push_back(e);
  }
  return out;
}

const PluginEntry& Registry::Find(PluginKind kind, const std::string& name) const {
  for (const auto& [key, msg] : conflicts_) {
    if (key.first == kind && key.second == name) throw PluginError(msg);
  }
  for (const auto& e : entries_) {
    if (e->kind == kind && e->name == name) return *e;
  }
  const std::string kinds =
      kind == PluginKind::kBoundary ? "boundaries" : std::string(PluginKindName(kind)) + "s";
  std::string msg = "no " + std::string(PluginKindName(kind)) + " named '" + name + "'";
  for (const auto* other : FindAnyKind(name)) {
    msg += " (there is " + Who(other->kind, other->name) + ")";
  }
  msg += "; available " + kinds + ": ";
  const auto available = List(kind);
  if (available.empty()) msg += "(none)";
  for (std::size_t i = 0; i < available.size(); ++i) {
    msg += (i ? ", " : "") + available[i]->name;
  }
  throw PluginError(msg);
}

ParamValues Registry::Resolve(const PluginEntry& entry, const Settings& settings) const {
  return entry.schema.Resolve(Who(entry.kind, entry.name), settings);
}

void* Registry::CreateRaw(const PluginEntry& entry, PluginKind kind, const ParamValues& values) {
  if (entry.kind != kind) {
    throw ContractError(Who(entry.kind, entry.name) + " created as a " + PluginKindName(kind));
  }
  const std::string who = Who(entry.kind, entry.name) + " (" + entry.file.string() + ")";
  void* object = nullptr;
  // Messages are copied into host-owned exceptions while the library is still loaded.
  try {
    object = entry.info->create(values);
  } catch (const ParamError& e) {
    throw ParamError(e.what());
  } catch (const CompatibilityError& e) {
    throw CompatibilityError(e.what());
  } catch (const std::exception& e) {
    throw PluginError(who + ": constructor failed: " + e.what());
  } catch (...) {
    throw PluginError(who + ": constructor failed with an unknown exception");
  }
  if (object == nullptr) throw PluginError(who + ": constructor returned nothing");
  return object;
}

}  // namespace spotter
