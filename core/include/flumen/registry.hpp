// The registry a plugin library fills with its components, and the plugin entry points.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "flumen/component.hpp"
#include "flumen/equation_of_state.hpp"
#include "flumen/kernel.hpp"
#include "flumen/parameters.hpp"
#include "flumen/version.hpp"

namespace flumen {

// A key (or one value of a key) a component no longer accepts, and what replaces it: a
// scene that still sets it gets an error that says so, naming the replacement.
struct RetiredSetting {
  std::string key;
  std::string value;  // empty: the key itself is retired; else only this value of it
  std::string replacement;
};

// Self-description of a component: what `flumen plugins` and `describe` print.
struct ComponentInfo {
  std::string name;       // registered name, e.g. "kernel.cubic_spline"
  std::string kind;       // kernel, eos, integrator, fluid, viscosity, boundary, probe, ...
  std::string summary;    // one line
  std::string reference;  // papers and docs/physics sections
  std::string equation;   // what it computes, in plain-text notation (docs/components.md)
  Schema schema;
  std::vector<RetiredSetting> retired = {};
};

using KernelFactory =
    std::function<std::unique_ptr<Kernel>(const Parameters&, const SceneConstants&)>;
using EosFactory =
    std::function<std::unique_ptr<EquationOfState>(const Parameters&, const SceneConstants&)>;
template <int D>
using ComponentFactory = std::function<std::unique_ptr<Component<D>>(const Parameters&)>;

struct RegistryEntry {
  ComponentInfo info;
  KernelFactory make_kernel;
  EosFactory make_eos;
  ComponentFactory<2> make_2d;
  ComponentFactory<3> make_3d;
};

// Filled by a plugin's registration function in plain code.
class Registry {
 public:
  void add_kernel(ComponentInfo info, KernelFactory factory);
  void add_equation_of_state(ComponentInfo info, EosFactory factory);
  void add_component(ComponentInfo info, ComponentFactory<2> make_2d, ComponentFactory<3> make_3d);
  // For a class template C<D> constructible from Parameters.
  template <template <int> class C>
  void add_component(ComponentInfo info) {
    add_component(
        std::move(info), [](const Parameters& p) { return std::make_unique<C<2>>(p); },
        [](const Parameters& p) { return std::make_unique<C<3>>(p); });
  }
  const std::vector<RegistryEntry>& entries() const { return entries_; }
  const RegistryEntry* find(const std::string& name) const;

 private:
  void add(RegistryEntry entry);
  std::vector<RegistryEntry> entries_;
};

// Plain C description a plugin returns before any C++ object crosses the boundary.
struct FlumenPluginInfo {
  int abi;
  const char* build_tag;
  const char* library_name;
};

}  // namespace flumen

#define FLUMEN_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

// Defines the two entry points of a plugin library: its ABI/build tag, and the
// function that registers its components. Use once per library:
//   FLUMEN_PLUGIN(my_plugin, registry) { registry.add_kernel(...); }
#define FLUMEN_PLUGIN(library, registry_name)                                                    \
  FLUMEN_PLUGIN_EXPORT const ::flumen::FlumenPluginInfo* flumen_plugin_info() {                  \
    static const ::flumen::FlumenPluginInfo info{FLUMEN_PLUGIN_ABI, FLUMEN_BUILD_TAG, #library}; \
    return &info;                                                                                \
  }                                                                                              \
  static void flumen_register_impl(::flumen::Registry& registry_name);                           \
  FLUMEN_PLUGIN_EXPORT void flumen_plugin_register(::flumen::Registry& registry) {               \
    flumen_register_impl(registry);                                                              \
  }                                                                                              \
  static void flumen_register_impl(::flumen::Registry& registry_name)
