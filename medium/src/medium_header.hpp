#pragma once
// Internal to poresph::medium: what the whole-medium reader (medium_file.cpp) and the box reader
// (lattice_box.cpp) share: the grid names, one-line errors, the metadata section of a file and
// the voxel check of a mask grid. Keeps OpenVDB out of the public headers.
//
//   openvdb::io::File file(path);  file.open(false);
//   MediumHeader h = readHeader(file, path);   // throws MediumError naming the file and the fault
#include <openvdb/openvdb.h>

#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "poresph/medium_file.hpp"

namespace poresph::detail {

namespace vdb = openvdb;

constexpr const char* kSolidGrid = "solid";
constexpr const char* kParticleGrid = "particles";
constexpr const char* kFluidGrid = "fluid";
// The boundary layers a lattice medium's `fluid` grid implies at each end (docs/MEDIUM_FORMAT.md).
constexpr int kImpliedLayers = 3;

/// OpenVDB's type registry, once per process (what any read needs first).
void initialiseOpenVdb();

// A damaged file can put anything into a message (a type name of 100 MB, control bytes), so every
// message is cut to one printable line.
constexpr std::size_t kMaxWhat = 240;

inline std::string printable(const std::string& s, std::size_t limit) {
  std::string out;
  for (unsigned char c : s) {
    if (out.size() >= limit) {
      out += "...";
      break;
    }
    out += (c >= 0x20 && c < 0x7f) ? char(c) : '?';
  }
  return out;
}

[[noreturn]] inline void fail(const std::string& path, const std::string& what) {
  throw MediumError(printable(path, 4096) + ": " + printable(what, kMaxWhat));
}

template <typename MetaT>
auto requireMeta(const vdb::MetaMap& meta, const std::string& path, const std::string& key) {
  auto value = meta.getMetadata<MetaT>(key);
  if (!value) {
    if (meta[key]) fail(path, "metadata '" + key + "' has type " + meta[key]->typeName() + ", expected " + MetaT::staticTypeName());
    fail(path, "metadata '" + key + "' is missing");
  }
  return value->value();
}

// Calls fn(c) for each active voxel c of a mask grid, refusing tiles and voxels outside
// lattice_dims. Leaf by leaf, each leaf's mask word by word (a word is one x of the leaf, its bits
// y * 8 + z, as LeafNode::coordToOffset orders them): the order of cbeginValueOn at a tenth of its
// cost per voxel.
template <class Fn>
void forEachLatticeVoxel(const vdb::BoolGrid& grid, const vdb::Vec3i& dims, const std::string& path, Fn&& fn) {
  using Leaf = vdb::BoolTree::LeafNodeType;
  static_assert(Leaf::DIM == 8 && Leaf::NodeMaskType::WORD_COUNT == 8, "one 64-bit mask word per x of a leaf");
  if (grid.tree().hasActiveTiles()) fail(path, "grid '" + grid.getName() + "' has tile values; expected voxels only");
  auto outside = [&](const vdb::Coord& c) {
    return c.x() < 0 || c.y() < 0 || c.z() < 0 || c.x() >= dims[0] || c.y() >= dims[1] || c.z() >= dims[2];
  };
  for (auto leaf = grid.tree().cbeginLeaf(); leaf; ++leaf) {
    const vdb::Coord o = leaf->origin();
    const bool inside = !outside(o) && !outside(o.offsetBy(Leaf::DIM - 1));
    for (vdb::Index w = 0; w < Leaf::DIM; ++w) {
      for (vdb::Index64 bits = leaf->getValueMask().getWord<vdb::Index64>(w); bits != 0; bits &= bits - 1) {
        const int b = __builtin_ctzll(bits);
        const vdb::Coord c(o.x() + int(w), o.y() + (b >> 3), o.z() + (b & 7));
        if (!inside && outside(c)) fail(path, "grid '" + grid.getName() + "' has a voxel outside lattice_dims");
        fn(c);
      }
    }
  }
}

/// The file's metadata, checked (docs/MEDIUM_FORMAT.md): the medium's info and the frame of its
/// particle set (no particles), the lattice dims, and the metadata map for what comes after.
struct MediumHeader {
  Medium medium;
  vdb::Vec3i dims{0, 0, 0};
  vdb::MetaMap::Ptr meta;
};
/// Reads the metadata of an open file. Throws MediumError.
MediumHeader readHeader(vdb::io::File& file, const std::string& path);

// --- Reading in a child process (medium_file.cpp) -----------------------------------------------
// OpenVDB trusts the lengths and counts in a file, so a damaged one can abort the process, loop
// for ever or allocate gigabytes: every read of a medium runs in a forked child with bounded
// memory, CPU and wall time, which sends its result back through a pipe.

/// Throws MediumError unless `path` is an existing regular file; its size in bytes.
std::uintmax_t requireMediumFile(const std::string& path);

inline void writeAllTo(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) ::_exit(4);  // the parent is gone; nobody to tell
    p += w;
    n -= std::size_t(w);
  }
}

struct ChildWriter {
  int fd;
  template <typename T>
  void pod(const T& v) { writeAllTo(fd, &v, sizeof v); }
  void str(const std::string& s) {
    pod(std::uint64_t(s.size()));
    writeAllTo(fd, s.data(), s.size());
  }
  template <typename T>
  void vec(const std::vector<T>& v) {
    pod(std::uint64_t(v.size()));
    writeAllTo(fd, v.data(), v.size() * sizeof(T));
  }
};

class ParentReader {
 public:
  ParentReader(int fd, const std::string& path) : fd_(fd), path_(path) {}
  bool bytes(void* data, std::size_t n) {
    char* p = static_cast<char*>(data);
    while (n > 0) {
      const ssize_t r = ::read(fd_, p, n);
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) return false;
      p += r;
      n -= std::size_t(r);
    }
    return true;
  }
  template <typename T>
  void pod(T& v) { need(bytes(&v, sizeof v)); }
  void str(std::string& s) {
    std::uint64_t n = 0;
    pod(n);
    s.resize(n);
    need(bytes(s.data(), n));
  }
  template <typename T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    v.resize(n);
    need(bytes(v.data(), n * sizeof(T)));
  }

 private:
  void need(bool ok) {
    if (!ok) fail(path_, "the reader process stopped while sending the medium");
  }
  int fd_;
  const std::string& path_;
};

/// Runs read() in a forked child (output silenced, a memory limit of a few times the file, a CPU
/// limit for its size), then send() there to pipe the result to receive() here, which both must
/// transfer field by field in one order. What read() throws comes back as MediumError, a child
/// that dies as a MediumError naming the damage.
void readInChild(const std::string& path, std::uintmax_t fileBytes, const std::function<void()>& read,
                 const std::function<void(ChildWriter&)>& send, const std::function<void(ParentReader&)>& receive);

/// In the child: room for what reading `sites` lattice sites of a file of fileBytes needs.
void limitChildAddressSpace(std::uintmax_t fileBytes, std::size_t sites);

/// The metadata and the particle set's frame, field by field (a field added must be added here).
template <typename Io, typename Info>
void transferInfo(Io& io, Info& i) {
  io.pod(i.schema_version), io.pod(i.porosity), io.pod(i.porosity_open), io.pod(i.closed_pore_fraction);
  io.pod(i.closed_pore_count), io.pod(i.flood_filled), io.pod(i.seed);
  io.str(i.generator), io.str(i.generator_version), io.str(i.generator_params);
}
template <typename Io, typename Set>
void transferFrame(Io& io, Set& p) {
  io.pod(p.dim), io.pod(p.axis), io.pod(p.dx), io.pod(p.lo), io.pod(p.hi), io.pod(p.periodic);
}

}  // namespace poresph::detail
