// The ABI handshake between the host and a plugin library.
//
// A plugin carries, in its "spotter" ELF section, a plain-old-data AbiStamp under the symbol
// `spotter_abi`. The host reads it from the file, before it loads the library or runs any of its
// code, and refuses the library unless every field matches its own. The first four fields keep
// their place in every ABI, so a stamp of any version can at least be read for its version.
// Bump kAbiVersion whenever a public SDK header changes the layout of a type or the vtable of an
// interface (see docs/abi.md).
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace spotter {

/// Version of the binary interface between the host and plugins.
inline constexpr std::uint32_t kAbiVersion = 2;

/// Version of the SDK (and of Spotter), semantic versioning.
#define SPOTTER_SDK_VERSION "0.1.0"
inline constexpr const char* kSdkVersion = SPOTTER_SDK_VERSION;

/// What a plugin was compiled against. Plain data: readable whatever else changed.
struct AbiStamp {
  // Since ABI 1, in this place in every version.
  std::uint32_t abi_version;  ///< kAbiVersion of the SDK the plugin was built with.
  std::uint32_t info_size;    ///< sizeof(PluginInfo) in that SDK.
  std::uint32_t info_align;   ///< alignof(PluginInfo) in that SDK.
  char sdk_version[16];       ///< kSdkVersion of that SDK, NUL-terminated.
  // Since ABI 2: what makes Eigen objects and standard-library types incompatible across the
  // boundary even when the SDK is the same (an Eigen vector allocated on one side is freed on
  // the other).
  std::uint32_t stamp_size;              ///< sizeof(AbiStamp).
  std::uint32_t eigen_max_align_bytes;   ///< EIGEN_MAX_ALIGN_BYTES (-march flags change it).
  std::uint32_t eigen_max_static_align;  ///< EIGEN_MAX_STATIC_ALIGN_BYTES.
  std::uint32_t eigen_version[3];        ///< EIGEN_WORLD_, MAJOR_ and MINOR_VERSION.
  std::uint32_t cxx11_abi;               ///< _GLIBCXX_USE_CXX11_ABI (2: not libstdc++).
  std::uint32_t address_sanitizer;       ///< 1 when built with -fsanitize=address.
};

}  // namespace spotter

#if defined(__SANITIZE_ADDRESS__)
#define SPOTTER_ABI_ASAN 1u
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SPOTTER_ABI_ASAN 1u
#endif
#endif
#ifndef SPOTTER_ABI_ASAN
#define SPOTTER_ABI_ASAN 0u
#endif
#ifdef _GLIBCXX_USE_CXX11_ABI
#define SPOTTER_ABI_CXX11 static_cast<std::uint32_t>(_GLIBCXX_USE_CXX11_ABI)
#else
#define SPOTTER_ABI_CXX11 2u
#endif

/// The AbiStamp of the translation unit that expands it, for a PluginInfo of `InfoSize` bytes
/// aligned to `InfoAlign`: the host and SPOTTER_PLUGIN both use it, each with its own flags.
#define SPOTTER_ABI_STAMP(InfoSize, InfoAlign)                                              \
  {                                                                                         \
    ::spotter::kAbiVersion, static_cast<std::uint32_t>(InfoSize),                           \
        static_cast<std::uint32_t>(InfoAlign), SPOTTER_SDK_VERSION,                         \
        static_cast<std::uint32_t>(sizeof(::spotter::AbiStamp)),                            \
        static_cast<std::uint32_t>(EIGEN_MAX_ALIGN_BYTES),                                  \
        static_cast<std::uint32_t>(EIGEN_MAX_STATIC_ALIGN_BYTES),                           \
        {EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION}, SPOTTER_ABI_CXX11, \
        SPOTTER_ABI_ASAN                                                                    \
  }
