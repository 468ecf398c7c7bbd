#pragma once
// Writing a plugin: one C entry point, written by this macro.
//
//   #include <visatec/engine/plugin.hpp>
//   VISATEC_PLUGIN(registry) { registry.add<MyNode>(); }
//
// Build it with `visatec_add_plugin(NAME SOURCES...)` after `find_package(visatec)`.
#include "visatec/engine/registry.hpp"

// Bumped whenever Node, NodeSpec, Value or Registry change layout.
#define VISATEC_PLUGIN_ABI_VERSION 2
#define VISATEC_PLUGIN_ENTRY_NAME "visatec_plugin_entry"

#define VISATEC_PLUGIN(registry_name)                                                        \
  static void visatec_plugin_register(::visatec::Registry& registry_name);                  \
  extern "C" __attribute__((visibility("default"))) int visatec_plugin_entry(               \
      ::visatec::Registry* registry, int abi_version) {                                     \
    if (abi_version != VISATEC_PLUGIN_ABI_VERSION) return VISATEC_PLUGIN_ABI_VERSION;       \
    visatec_plugin_register(*registry);                                                      \
    return 0;                                                                                \
  }                                                                                          \
  static void visatec_plugin_register(::visatec::Registry& registry_name)
