// Structure-of-arrays particle store: built-in columns plus columns registered on demand.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "flumen/types.hpp"

namespace flumen {

// Handles to registered columns; resolve them to spans once per stage call.
struct ScalarField {
  int index = -1;
};
struct VectorField {
  int index = -1;
};

// All particles of a run, one array per field. Built-in: position, velocity,
// acceleration (vectors), density, pressure, mass, density_rate (scalars), kind, id,
// group (index of the scene's geometry object the particle came from).
// Other columns exist only if a loaded component registers them. Spans are valid
// until the next reorder (between steps).
template <int D>
class ParticleStore {
 public:
  using VecD = Vec<D>;
  static constexpr ScalarField kDensity{0}, kPressure{1}, kMass{2}, kDensityRate{3};
  static constexpr VectorField kPosition{0}, kVelocity{1}, kAcceleration{2};

  ParticleStore();

  std::size_t size() const { return kind_.size(); }
  void resize(std::size_t n);

  // Registers (or finds) a column; `owner` names the component providing it ("" for a
  // stage that only reads it by name: the provider may be set up after the reader).
  ScalarField add_scalar(const std::string& name, const std::string& owner, double initial = 0);
  VectorField add_vector(const std::string& name, const std::string& owner);
  bool has_field(const std::string& name) const;
  // True when a component registered the field (not only a stage that reads it by name,
  // which registers it with an empty owner until its provider does).
  bool provided(const std::string& name) const;
  ScalarField find_scalar(const std::string& name) const;  // index -1 if absent
  VectorField find_vector(const std::string& name) const;
  const std::string& scalar_name(ScalarField f) const { return scalar_names_[f.index]; }
  const std::string& vector_name(VectorField f) const { return vector_names_[f.index]; }

  std::span<double> scalar(ScalarField f) { return scalars_[f.index]; }
  std::span<const double> scalar(ScalarField f) const { return scalars_[f.index]; }
  std::span<VecD> vector(VectorField f) { return vectors_[f.index]; }
  std::span<const VecD> vector(VectorField f) const { return vectors_[f.index]; }

  std::span<VecD> position() { return vector(kPosition); }
  std::span<VecD> velocity() { return vector(kVelocity); }
  std::span<VecD> acceleration() { return vector(kAcceleration); }
  std::span<double> density() { return scalar(kDensity); }
  std::span<double> pressure() { return scalar(kPressure); }
  std::span<double> mass() { return scalar(kMass); }
  std::span<double> density_rate() { return scalar(kDensityRate); }
  std::span<std::uint8_t> kind() { return kind_; }
  std::span<std::uint64_t> id() { return id_; }
  std::span<std::uint32_t> group() { return group_; }
  std::span<const VecD> position() const { return vector(kPosition); }
  std::span<const VecD> velocity() const { return vector(kVelocity); }
  std::span<const VecD> acceleration() const { return vector(kAcceleration); }
  std::span<const double> density() const { return scalar(kDensity); }
  std::span<const double> pressure() const { return scalar(kPressure); }
  std::span<const double> mass() const { return scalar(kMass); }
  std::span<const std::uint8_t> kind() const { return kind_; }
  std::span<const std::uint64_t> id() const { return id_; }
  std::span<const std::uint32_t> group() const { return group_; }

  // Keeps only the particles `kept` (indices, ascending), in that order: new[i] =
  // old[kept[i]]; the store then holds kept.size() particles (outflow through an open
  // face). Between steps only, like permute.
  void keep(std::span<const std::uint32_t> kept);
  // Reorders every column: new[i] = old[order[i]]. Uses preallocated scratch.
  void permute(std::span<const std::uint32_t> order);

  // Names of all columns with their owners, in registration order.
  struct FieldInfo {
    std::string name, owner;
    bool vector;
  };
  const std::vector<FieldInfo>& fields() const { return info_; }
  std::size_t bytes_per_particle() const;

 private:
  std::vector<std::vector<double>> scalars_;
  std::vector<std::vector<VecD>> vectors_;
  std::vector<double> scalar_initial_;
  std::vector<std::uint8_t> kind_;
  std::vector<std::uint64_t> id_;
  std::vector<std::uint32_t> group_;
  std::vector<FieldInfo> info_;
  std::vector<std::string> scalar_names_, vector_names_;
  std::vector<double> scratch_scalar_;
  std::vector<VecD> scratch_vector_;
  std::vector<std::uint64_t> scratch_id_;
};

extern template class ParticleStore<2>;
extern template class ParticleStore<3>;

}  // namespace flumen
