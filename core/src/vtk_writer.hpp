// VTK XML PolyData (.vtp) frames and the ParaView .pvd collection that lists them.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "flumen/particle_store.hpp"

namespace flumen {

// A further column of the particle store written to the frames under its own name.
struct FrameField {
  std::string name;
  bool vector = false;
  int index = -1;  // ScalarField / VectorField index
};

// Writes particles as vertices with position, velocity, density, pressure, kind, id,
// group and the `extra` fields (base64-encoded binary arrays). Writes to a temporary
// name and renames, so a frame on disk is always complete.
template <int D>
void write_vtp_frame(const std::string& path, const ParticleStore<D>& particles, double time,
                     const std::vector<FrameField>& extra = {});

// A .pvd collection, rewritten in full after each frame so it is always valid.
class PvdCollection {
 public:
  using Entries = std::vector<std::pair<double, std::string>>;  // time, file
  explicit PvdCollection(std::string path, Entries frames = {})
      : path_(std::move(path)), frames_(std::move(frames)) {}
  void add(double time, const std::string& relative_file);
  const Entries& frames() const { return frames_; }
  // Writes the collection as it is (atomically); add() calls it.
  void write() const;

 private:
  std::string path_;
  std::vector<std::pair<double, std::string>> frames_;
};

std::string base64_encode(const std::uint8_t* data, std::size_t size);

}  // namespace flumen
