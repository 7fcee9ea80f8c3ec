// Structure-of-arrays particle store (explicitly instantiated for 2D and 3D).
#include "flumen/particle_store.hpp"

#include "flumen/error.hpp"

namespace flumen {

template <int D>
ParticleStore<D>::ParticleStore() {
  for (const char* name : {"density", "pressure", "mass", "density_rate"}) add_scalar(name, "core");
  for (const char* name : {"position", "velocity", "acceleration"}) add_vector(name, "core");
  info_.push_back({"kind", "core", false});
  info_.push_back({"id", "core", false});
  info_.push_back({"group", "core", false});
}

template <int D>
void ParticleStore<D>::resize(std::size_t n) {
  for (std::size_t k = 0; k < scalars_.size(); ++k) scalars_[k].resize(n, scalar_initial_[k]);
  for (auto& v : vectors_) v.resize(n, VecD::Zero());
  kind_.resize(n, kFluid);
  id_.resize(n, 0);
  group_.resize(n, 0);
  scratch_scalar_.resize(n);
  scratch_vector_.resize(n);
  scratch_id_.resize(n);
}

template <int D>
ScalarField ParticleStore<D>::add_scalar(const std::string& name, const std::string& owner,
                                         double initial) {
  if (auto f = find_scalar(name); f.index >= 0) return f;
  if (find_vector(name).index >= 0)
    throw InputError("field '" + name + "' requested as scalar by " + owner + " is a vector");
  scalars_.emplace_back(size(), initial);
  scalar_initial_.push_back(initial);
  scalar_names_.push_back(name);
  info_.push_back({name, owner, false});
  return ScalarField{static_cast<int>(scalars_.size()) - 1};
}

template <int D>
VectorField ParticleStore<D>::add_vector(const std::string& name, const std::string& owner) {
  if (auto f = find_vector(name); f.index >= 0) {
    // A field a stage asked for by name before its provider registered it: now provided.
    for (auto& i : info_)
      if (i.name == name && i.owner.empty()) i.owner = owner;
    return f;
  }
  if (find_scalar(name).index >= 0)
    throw InputError("field '" + name + "' requested as vector by " + owner + " is a scalar");
  vectors_.emplace_back(size(), VecD::Zero());
  vector_names_.push_back(name);
  info_.push_back({name, owner, true});
  return VectorField{static_cast<int>(vectors_.size()) - 1};
}

template <int D>
bool ParticleStore<D>::has_field(const std::string& name) const {
  if (name == "kind" || name == "id" || name == "group") return true;
  return find_scalar(name).index >= 0 || find_vector(name).index >= 0;
}

template <int D>
bool ParticleStore<D>::provided(const std::string& name) const {
  for (const auto& i : info_)
    if (i.name == name) return !i.owner.empty();
  return false;
}

template <int D>
ScalarField ParticleStore<D>::find_scalar(const std::string& name) const {
  for (std::size_t k = 0; k < scalar_names_.size(); ++k)
    if (scalar_names_[k] == name) return ScalarField{static_cast<int>(k)};
  return ScalarField{-1};
}

template <int D>
VectorField ParticleStore<D>::find_vector(const std::string& name) const {
  for (std::size_t k = 0; k < vector_names_.size(); ++k)
    if (vector_names_[k] == name) return VectorField{static_cast<int>(k)};
  return VectorField{-1};
}

template <int D>
void ParticleStore<D>::permute(std::span<const std::uint32_t> order) {
  const std::size_t n = size();
  for (auto& col : scalars_) {
    for (std::size_t i = 0; i < n; ++i) scratch_scalar_[i] = col[order[i]];
    col.swap(scratch_scalar_);
  }
  for (auto& col : vectors_) {
    for (std::size_t i = 0; i < n; ++i) scratch_vector_[i] = col[order[i]];
    col.swap(scratch_vector_);
  }
  for (std::size_t i = 0; i < n; ++i) scratch_id_[i] = id_[order[i]];
  id_.swap(scratch_id_);
  // kind and group go through the id scratch (both fit in 64 bits).
  for (std::size_t i = 0; i < n; ++i) scratch_id_[i] = kind_[order[i]];
  for (std::size_t i = 0; i < n; ++i) kind_[i] = static_cast<std::uint8_t>(scratch_id_[i]);
  for (std::size_t i = 0; i < n; ++i) scratch_id_[i] = group_[order[i]];
  for (std::size_t i = 0; i < n; ++i) group_[i] = static_cast<std::uint32_t>(scratch_id_[i]);
}

template <int D>
void ParticleStore<D>::keep(std::span<const std::uint32_t> kept) {
  // In place: kept is ascending, so kept[i] >= i and no value is overwritten before use.
  const std::size_t m = kept.size();
  for (auto& col : scalars_)
    for (std::size_t i = 0; i < m; ++i) col[i] = col[kept[i]];
  for (auto& col : vectors_)
    for (std::size_t i = 0; i < m; ++i) col[i] = col[kept[i]];
  for (std::size_t i = 0; i < m; ++i) {
    id_[i] = id_[kept[i]];
    kind_[i] = kind_[kept[i]];
    group_[i] = group_[kept[i]];
  }
  resize(m);
}

template <int D>
std::size_t ParticleStore<D>::bytes_per_particle() const {
  return scalars_.size() * sizeof(double) + vectors_.size() * sizeof(VecD) + 1 +
         sizeof(std::uint64_t) + sizeof(std::uint32_t);
}

template class ParticleStore<2>;
template class ParticleStore<3>;

}  // namespace flumen
