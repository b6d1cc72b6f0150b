// Symbol visibility for the SDK. Everything is built with -fvisibility=hidden; the SDK's
// interfaces and libspotter_core's functions are marked visible so that their vtables, type
// info and exception types have exactly one home, shared by the host and every plugin.
#pragma once

#define SPOTTER_API __attribute__((visibility("default")))
