// Registry of the components one plugin library provides.
#include "flumen/registry.hpp"

#include "flumen/error.hpp"

namespace flumen {

void Registry::add(RegistryEntry entry) {
  if (find(entry.info.name))
    throw InputError("component '" + entry.info.name + "' is registered twice in one library");
  entries_.push_back(std::move(entry));
}

void Registry::add_kernel(ComponentInfo info, KernelFactory factory) {
  RegistryEntry e;
  e.info = std::move(info);
  e.info.kind = "kernel";
  e.make_kernel = std::move(factory);
  add(std::move(e));
}

void Registry::add_equation_of_state(ComponentInfo info, EosFactory factory) {
  RegistryEntry e;
  e.info = std::move(info);
  e.info.kind = "eos";
  e.make_eos = std::move(factory);
  add(std::move(e));
}

void Registry::add_component(ComponentInfo info, ComponentFactory<2> make_2d,
                             ComponentFactory<3> make_3d) {
  RegistryEntry e;
  e.info = std::move(info);
  e.make_2d = std::move(make_2d);
  e.make_3d = std::move(make_3d);
  add(std::move(e));
}

const RegistryEntry* Registry::find(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.info.name == name) return &e;
  return nullptr;
}

}  // namespace flumen
