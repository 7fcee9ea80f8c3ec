// VTK XML PolyData writer (binary arrays, base64 inline, UInt32 size headers).
#include "vtk_writer.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "flumen/error.hpp"

namespace flumen {
namespace {

// One DataArray: header (byte count as UInt32) followed by the data, base64-encoded.
template <class T>
void data_array(std::ofstream& out, const char* type, const char* name, int components,
                const std::vector<T>& values) {
  const std::uint32_t bytes = static_cast<std::uint32_t>(values.size() * sizeof(T));
  std::vector<std::uint8_t> buf(sizeof(bytes) + bytes);
  std::memcpy(buf.data(), &bytes, sizeof(bytes));
  if (bytes) std::memcpy(buf.data() + sizeof(bytes), values.data(), bytes);
  out << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\""
      << components << "\" format=\"binary\">\n          " << base64_encode(buf.data(), buf.size())
      << "\n        </DataArray>\n";
}

template <int D>
std::vector<double> padded(std::span<const Vec<D>> v) {
  std::vector<double> out(3 * v.size(), 0.0);
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < D; ++k) out[3 * i + k] = v[i][k];
  return out;
}

}  // namespace

std::string base64_encode(const std::uint8_t* data, std::size_t size) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t k = 0; k < size; k += 3) {
    const std::uint32_t b0 = data[k];
    const std::uint32_t b1 = k + 1 < size ? data[k + 1] : 0;
    const std::uint32_t b2 = k + 2 < size ? data[k + 2] : 0;
    const std::uint32_t triple = (b0 << 16) | (b1 << 8) | b2;
    out += table[(triple >> 18) & 63];
    out += table[(triple >> 12) & 63];
    out += k + 1 < size ? table[(triple >> 6) & 63] : '=';
    out += k + 2 < size ? table[triple & 63] : '=';
  }
  return out;
}

template <int D>
void write_vtp_frame(const std::string& path, const ParticleStore<D>& p, double time,
                     const std::vector<FrameField>& extra) {
  const std::size_t n = p.size();
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw SimulationError(path + ": cannot write frame");
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt32\">\n"
        << "  <PolyData>\n"
        << "    <FieldData>\n";
    data_array(out, "Float64", "TimeValue", 1, std::vector<double>{time});
    out << "    </FieldData>\n"
        << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
        << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
        << "      <Points>\n";
    data_array(out, "Float64", "position", 3, padded<D>(p.position()));
    out << "      </Points>\n      <PointData Scalars=\"density\" Vectors=\"velocity\">\n";
    data_array(out, "Float64", "velocity", 3, padded<D>(p.velocity()));
    data_array(out, "Float64", "density", 1,
               std::vector<double>(p.density().begin(), p.density().end()));
    data_array(out, "Float64", "pressure", 1,
               std::vector<double>(p.pressure().begin(), p.pressure().end()));
    data_array(out, "UInt8", "kind", 1,
               std::vector<std::uint8_t>(p.kind().begin(), p.kind().end()));
    data_array(out, "UInt64", "id", 1, std::vector<std::uint64_t>(p.id().begin(), p.id().end()));
    data_array(out, "UInt32", "group", 1,
               std::vector<std::uint32_t>(p.group().begin(), p.group().end()));
    for (const auto& f : extra) {
      if (f.vector) {
        data_array(out, "Float64", f.name.c_str(), 3, padded<D>(p.vector(VectorField{f.index})));
      } else {
        const auto v = p.scalar(ScalarField{f.index});
        data_array(out, "Float64", f.name.c_str(), 1, std::vector<double>(v.begin(), v.end()));
      }
    }
    out << "      </PointData>\n      <Verts>\n";
    std::vector<std::int64_t> conn(n), offs(n);
    for (std::size_t i = 0; i < n; ++i)
      conn[i] = static_cast<std::int64_t>(i), offs[i] = static_cast<std::int64_t>(i + 1);
    data_array(out, "Int64", "connectivity", 1, conn);
    data_array(out, "Int64", "offsets", 1, offs);
    out << "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
    out.close();
    if (!out) {
      const std::string reason = std::strerror(errno);
      std::error_code ec;
      std::filesystem::remove(tmp, ec);  // no partial frame is left to fill the disk
      throw SimulationError(path + ": cannot write the frame (" + reason + ")");
    }
  }
  std::filesystem::rename(tmp, path);
}

void PvdCollection::add(double time, const std::string& relative_file) {
  frames_.emplace_back(time, relative_file);
  write();
}

void PvdCollection::write() const {
  const std::string tmp = path_ + ".tmp";
  {
    std::ofstream out(tmp);
    out.precision(12);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
           "byte_order=\"LittleEndian\">\n  <Collection>\n";
    for (const auto& [t, f] : frames_)
      out << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << f << "\"/>\n";
    out << "  </Collection>\n</VTKFile>\n";
    out.close();
    if (!out) {
      const std::string reason = std::strerror(errno);
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw SimulationError(path_ + ": cannot write the collection (" + reason + ")");
    }
  }
  std::filesystem::rename(tmp, path_);
}

template void write_vtp_frame<2>(const std::string&, const ParticleStore<2>&, double,
                                 const std::vector<FrameField>&);
template void write_vtp_frame<3>(const std::string&, const ParticleStore<3>&, double,
                                 const std::vector<FrameField>&);

}  // namespace flumen
