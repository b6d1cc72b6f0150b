// Plugin registration: one SPOTTER_PLUGIN line per plugin library.
//
//     class RingAngle final : public spotter::Boundary {
//      public:
//       static spotter::ParamSchema Schema();
//       explicit RingAngle(const spotter::ParamValues& values);
//       ...
//     };
//     SPOTTER_PLUGIN(RingAngle, kBoundary, "ring-angle", "1.0.0", "Symmetric ring around an angle")
//
// The macro puts two plain-data symbols in the library's "spotter" section, which the host reads
// from the file without loading it: `spotter_abi`, the AbiStamp it checks first, and
// `spotter_meta`, the kind, name, version and summary `spotter list` prints. It also exports
// `spotter_plugin_info`, a function returning the PluginInfo (kind, name, version, summary,
// schema, factory), called once the library is loaded. The host validates parameters
// against the schema before it calls the factory, so a constructor sees only values of the
// declared type and range and checks only rules across parameters.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>

#include "spotter/abi.h"
#include "spotter/agent.h"
#include "spotter/boundary.h"
#include "spotter/env.h"
#include "spotter/export.h"
#include "spotter/intervention.h"
#include "spotter/params.h"

namespace spotter {

enum class PluginKind : std::uint32_t { kEnv = 1, kAgent = 2, kBoundary = 3, kIntervention = 4 };

/// "env", "agent", "boundary", "intervention".
SPOTTER_API const char* PluginKindName(PluginKind kind);
/// The kind named `name`, or nullopt.
SPOTTER_API std::optional<PluginKind> ParsePluginKind(const std::string& name);

/// The interface each kind implements.
template <PluginKind K>
struct KindInterface;
template <>
struct KindInterface<PluginKind::kEnv> {
  using type = Env;
};
template <>
struct KindInterface<PluginKind::kAgent> {
  using type = Agent;
};
template <>
struct KindInterface<PluginKind::kBoundary> {
  using type = Boundary;
};
template <>
struct KindInterface<PluginKind::kIntervention> {
  using type = Intervention;
};

/// What a plugin library tells the host about itself. Its size and alignment are part of the
/// AbiStamp.
struct PluginInfo {
  PluginKind kind;
  const char* name;         ///< Registered name, kebab-case ("ring-angle").
  const char* version;      ///< The plugin's own semantic version.
  const char* summary;      ///< One line.
  const char* sdk_version;  ///< kSdkVersion the plugin was built with.
  /// The parameter schema.
  ParamSchema (*schema)();
  /// Creates an object from validated values; returns a pointer to the kind's interface.
  void* (*create)(const ParamValues& values);
  /// Destroys what create() returned, inside the library that made it.
  void (*destroy)(void* object);
};

namespace plugin_detail {
template <class Class, PluginKind K>
void* Create(const ParamValues& values) {
  using Interface = typename KindInterface<K>::type;
  Interface* object = new Class(values);
  return object;
}
template <PluginKind K>
void Destroy(void* object) {
  delete static_cast<typename KindInterface<K>::type*>(object);
}
}  // namespace plugin_detail

}  // namespace spotter

/// Places a definition in the library's "spotter" ELF section, exported, kept even if unused.
#define SPOTTER_SECTION_DATA \
  __attribute__((section("spotter"), used, visibility("default"), aligned(8)))

/// Registers `Class` as the plugin of this library. `Kind` is one of kEnv, kAgent, kBoundary,
/// kIntervention; `Name`, `Version` and `Summary` are string literals.
///
/// It defines, in the "spotter" section, the AbiStamp `spotter_abi` and `spotter_meta`: the kind
/// (the token, "kEnv"), name, version and summary as NUL-separated text. The host reads both from
/// the file without loading it. The exported function `spotter_plugin_info` gives the full
/// PluginInfo once the library is loaded.
#define SPOTTER_PLUGIN(Class, Kind, Name, Version, Summary)                                  \
  static_assert(                                                                             \
      std::is_base_of_v<::spotter::KindInterface<::spotter::PluginKind::Kind>::type, Class>, \
      "SPOTTER_PLUGIN: " #Class " must derive from the interface of kind " #Kind);           \
  static_assert(std::is_constructible_v<Class, const ::spotter::ParamValues&>,               \
                "SPOTTER_PLUGIN: " #Class " needs a constructor taking const ParamValues&"); \
  static_assert(std::is_same_v<decltype(&Class::Schema), ::spotter::ParamSchema (*)()>,      \
                "SPOTTER_PLUGIN: " #Class " needs 'static spotter::ParamSchema Schema()'");  \
  extern "C" SPOTTER_SECTION_DATA const ::spotter::AbiStamp spotter_abi =                    \
      SPOTTER_ABI_STAMP(sizeof(::spotter::PluginInfo), alignof(::spotter::PluginInfo));      \
  extern "C" SPOTTER_SECTION_DATA const char spotter_meta[] =                                \
      #Kind "\0" Name "\0" Version "\0" Summary;                                             \
  extern "C" __attribute__((visibility("default"))) const ::spotter::PluginInfo*             \
  spotter_plugin_info() {                                                                    \
    static const ::spotter::PluginInfo info = {                                              \
        ::spotter::PluginKind::Kind,                                                         \
        Name,                                                                                \
        Version,                                                                             \
        Summary,                                                                             \
        SPOTTER_SDK_VERSION,                                                                 \
        &Class::Schema,                                                                      \
        &::spotter::plugin_detail::Create<Class, ::spotter::PluginKind::Kind>,               \
        &::spotter::plugin_detail::Destroy<::spotter::PluginKind::Kind>};                    \
    return &info;                                                                            \
  }
