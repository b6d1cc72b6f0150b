// The ABI handshake between the host and a plugin library.
//
// A plugin exports a plain-old-data AbiStamp under the symbol `spotter_abi`. The host reads it
// before it touches any other symbol of the library and refuses the library unless all three
// numbers match its own. Bump kAbiVersion whenever a public SDK header changes the layout of a
// type or the vtable of an interface (see docs/abi.md).
#pragma once

#include <cstdint>

namespace spotter {

/// Version of the binary interface between the host and plugins.
inline constexpr std::uint32_t kAbiVersion = 1;

/// Version of the SDK (and of Spotter), semantic versioning.
#define SPOTTER_SDK_VERSION "0.1.0"
inline constexpr const char* kSdkVersion = SPOTTER_SDK_VERSION;

/// What a plugin was compiled against. Plain data: readable whatever else changed.
struct AbiStamp {
  std::uint32_t abi_version;  ///< kAbiVersion of the SDK the plugin was built with.
  std::uint32_t info_size;    ///< sizeof(PluginInfo) in that SDK.
  std::uint32_t info_align;   ///< alignof(PluginInfo) in that SDK.
  char sdk_version[16];       ///< kSdkVersion of that SDK, NUL-terminated.
};

}  // namespace spotter
