// .npy and raw readers and writers (the NumPy format:
// numpy.org/doc/stable/reference/generated/numpy.lib.format.html) and the column mask built from an image.
#include "poresph/geom/image_io.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <regex>
#include <stdexcept>

#include "poresph/geom/memory_budget.hpp"
#include "poresph/npy.hpp"
#include "image_samples.hpp"

namespace poresph::geom {

namespace {

using detail::fail;
using detail::Sample;

// The file's bytes, or only its first `limit` (a header) when it is longer.
std::vector<unsigned char> slurp(const std::string& path, std::size_t limit = std::size_t(-1)) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open the image");
  std::vector<unsigned char> bytes;
  for (std::istreambuf_iterator<char> it(in), end; it != end && bytes.size() < limit; ++it) bytes.push_back((unsigned char)*it);
  return bytes;
}

// The samples of `bytes` (starting at `offset`) as a pore image; `fortran`: the first index is
// fastest in memory, else the last.
PoreImage decodeAll(const std::vector<unsigned char>& bytes, std::size_t offset, const std::vector<long>& shape,
                    const Sample& s, bool fortran, const PoreRule& rule, const std::string& path) {
  double count = 1.0;
  for (long n : shape) count *= double(std::max(n, 0L));
  refuseBeyondMemory(path, count);
  const double need = count * s.bytes;
  if (bytes.size() < offset || double(bytes.size() - offset) != need)
    fail(path, "holds " + std::to_string(bytes.size() - std::min(bytes.size(), offset)) + " bytes of samples, its shape needs " +
                   std::to_string(std::size_t(need)));
  std::vector<long> strides(shape.size());
  long stride = s.bytes;
  for (std::size_t k = 0; k < shape.size(); ++k) {
    const std::size_t a = fortran ? k : shape.size() - 1 - k;
    strides[a] = stride;
    stride *= shape[a];
  }
  return poreImage(bytes.data() + offset, s, shape, strides, rule, path);
}

}  // namespace

PoreImage poreImage(const void* samples, const SampleType& s, const std::vector<long>& shape,
                    const std::vector<long>& strides, const PoreRule& rule, const std::string& path) {
  if (shape.size() != 2 && shape.size() != 3)
    fail(path, "the image has " + std::to_string(shape.size()) + " dimensions; 2 or 3 are read");
  if (strides.size() != shape.size()) fail(path, "the strides do not match the shape");
  const bool known = (s.kind == 'b' && s.bytes == 1) ||
                     ((s.kind == 'u' || s.kind == 'i') && (s.bytes == 1 || s.bytes == 2 || s.bytes == 4 || s.bytes == 8)) ||
                     (s.kind == 'f' && (s.bytes == 4 || s.bytes == 8));
  if (!known) fail(path, std::string("samples of kind '") + s.kind + "' and " + std::to_string(s.bytes) + " bytes are not read");
  PoreImage im;
  im.dim = int(shape.size());
  double count = 1.0;
  for (std::size_t a = 0; a < shape.size(); ++a) {
    if (shape[a] < 1) fail(path, "the image has an empty axis");
    im.dims[a] = shape[a];
    count *= double(shape[a]);
  }
  refuseBeyondMemory(path, count);
  const long nx = im.dims[0], ny = im.dims[1], nz = im.dims[2];
  const long sx = strides[0], sy = strides[1], sz = im.dim == 3 ? strides[2] : 0;
  const auto* base = static_cast<const unsigned char*>(samples);
  im.pore.resize(std::size_t(count));
  for (long z = 0; z < nz; ++z)
    for (long y = 0; y < ny; ++y)
      for (long x = 0; x < nx; ++x)
        im.pore[std::size_t(x + nx * (y + ny * z))] =
            detail::isPore(detail::decode(base + x * sx + y * sy + z * sz, s), s, rule, path, x, y, z);
  detail::refuseNoPore(im, path);
  return im;
}

PoreImage readNpy(const std::string& path, const PoreRule& rule) {
  const std::vector<unsigned char> bytes = slurp(path, 12 + 65536);  // the header; the samples once it is checked
  if (bytes.size() < 10 || std::memcmp(bytes.data(), "\x93NUMPY", 6) != 0) fail(path, "not a NumPy .npy file");
  const int major = bytes[6];
  std::size_t header_len = 0, start = 0;
  if (major == 1) {
    header_len = bytes[8] | std::size_t(bytes[9]) << 8;
    start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) fail(path, "truncated .npy header");
    header_len = bytes[8] | std::size_t(bytes[9]) << 8 | std::size_t(bytes[10]) << 16 | std::size_t(bytes[11]) << 24;
    start = 12;
  } else {
    fail(path, ".npy format version " + std::to_string(major) + " is not read");
  }
  if (header_len > 65536 || start + header_len > bytes.size()) fail(path, "truncated .npy header");
  const std::string header(bytes.begin() + long(start), bytes.begin() + long(start + header_len));
  std::smatch m;
  if (!std::regex_search(header, m, std::regex("'descr'\\s*:\\s*'([<>|=])([buif])([0-9]+)'")))
    fail(path, "its dtype is not a boolean, integer or float scalar");
  Sample s;
  s.big_endian = m[1] == ">";
  s.kind = m[2].str()[0];
  s.bytes = std::stoi(m[3]);
  const bool ok = (s.kind == 'b' && s.bytes == 1) || ((s.kind == 'u' || s.kind == 'i') && (s.bytes == 1 || s.bytes == 2 || s.bytes == 4 || s.bytes == 8)) ||
                  (s.kind == 'f' && (s.bytes == 4 || s.bytes == 8));
  if (!ok) fail(path, "dtype " + m[0].str() + " is not read (bool, u1-u8, i1-i8, f4, f8 are)");
  if (!std::regex_search(header, m, std::regex("'fortran_order'\\s*:\\s*(True|False)"))) fail(path, "no fortran_order in the header");
  const bool fortran = m[1] == "True";
  if (!std::regex_search(header, m, std::regex("'shape'\\s*:\\s*\\(([0-9,\\s]*)\\)"))) fail(path, "no shape in the header");
  std::vector<long> shape;
  const std::string dims = m[1];
  const std::regex number("[0-9]+");
  for (auto it = std::sregex_iterator(dims.begin(), dims.end(), number); it != std::sregex_iterator(); ++it) {
    if (it->str().size() > 12) fail(path, "an axis of the shape is too long");
    shape.push_back(std::stol(it->str()));
  }
  double count = 1.0;
  for (long n : shape) count *= double(n);
  refuseBeyondMemory(path, count);  // before reading the samples
  return decodeAll(slurp(path), start + header_len, shape, s, fortran, rule, path);
}

PoreImage readRaw(const std::string& path, const std::array<long, 3>& dims, RawType type, bool big_endian,
                  const PoreRule& rule) {
  Sample s;
  s.big_endian = big_endian;
  switch (type) {
    case RawType::U8: s = {'u', 1, big_endian}; break;
    case RawType::U16: s = {'u', 2, big_endian}; break;
    case RawType::I16: s = {'i', 2, big_endian}; break;
    case RawType::U32: s = {'u', 4, big_endian}; break;
    case RawType::I32: s = {'i', 4, big_endian}; break;
    case RawType::F32: s = {'f', 4, big_endian}; break;
    case RawType::F64: s = {'f', 8, big_endian}; break;
  }
  std::vector<long> shape{dims[0], dims[1]};
  if (dims[2] > 1) shape.push_back(dims[2]);
  refuseBeyondMemory(path, double(dims[0]) * double(dims[1]) * double(dims[2]));  // before reading the file
  return decodeAll(slurp(path), 0, shape, s, true, rule, path);
}

PoreImage crop(const PoreImage& im, const std::array<long, 3>& lo, const std::array<long, 3>& hi) {
  PoreImage out;
  out.dim = im.dim;
  for (std::size_t a = 0; a < 3; ++a) {
    if (lo[a] < 0 || hi[a] > im.dims[a] || hi[a] <= lo[a])
      throw std::invalid_argument(std::string("crop: ") + "xyz"[a] + " range " + std::to_string(lo[a]) + ":" +
                                  std::to_string(hi[a]) + " is empty or outside the image's 0:" + std::to_string(im.dims[a]));
    out.dims[a] = hi[a] - lo[a];
  }
  out.pore.resize(std::size_t(out.dims[0] * out.dims[1] * out.dims[2]));
  for (long z = 0; z < out.dims[2]; ++z)
    for (long y = 0; y < out.dims[1]; ++y)
      for (long x = 0; x < out.dims[0]; ++x)
        out.pore[std::size_t(x + out.dims[0] * (y + out.dims[1] * z))] =
            im.pore[std::size_t(x + lo[0] + im.dims[0] * (y + lo[1] + im.dims[1] * (z + lo[2])))];
  return out;
}

PoreImage coarsen(const PoreImage& im, int factor) {
  if (factor < 1) throw std::invalid_argument("coarsen: the factor must be a whole number >= 1, got " + std::to_string(factor));
  PoreImage out;
  out.dim = im.dim;
  for (std::size_t a = 0; a < std::size_t(im.dim); ++a) {
    if (im.dims[a] % factor != 0)
      throw std::invalid_argument(std::string("coarsen: the image's ") + "xyz"[a] + " extent " + std::to_string(im.dims[a]) +
                                  " is not a multiple of " + std::to_string(factor) + " (crop it to one)");
    out.dims[a] = im.dims[a] / factor;
  }
  if (im.dx) out.dx = *im.dx * factor;
  const long fz = im.dim == 3 ? factor : 1;
  const long block = long(factor) * factor * fz;
  out.pore.resize(std::size_t(out.dims[0] * out.dims[1] * out.dims[2]));
  for (long z = 0; z < out.dims[2]; ++z)
    for (long y = 0; y < out.dims[1]; ++y)
      for (long x = 0; x < out.dims[0]; ++x) {
        long pore = 0;
        for (long k = 0; k < fz; ++k)
          for (long j = 0; j < factor; ++j)
            for (long i = 0; i < factor; ++i)
              pore += im.pore[std::size_t(x * factor + i + im.dims[0] * (y * factor + j + im.dims[1] * (z * fz + k)))] != 0;
        out.pore[std::size_t(x + out.dims[0] * (y + out.dims[1] * z))] = 2 * pore >= block;
      }
  return out;
}

SolidMask columnMask(const PoreImage& im, double dx, int axis) {
  if (axis < 0 || axis >= im.dim)
    throw std::invalid_argument("axis: a " + std::to_string(im.dim) + "-D image has no axis " + "xyz"[axis < 0 ? 0 : axis]);
  // New axis a takes old axis order[a]: the others in order, then the gradient axis.
  std::array<int, 3> order{0, 1, 2};
  int k = 0;
  for (int a = 0; a < im.dim; ++a)
    if (a != axis) order[std::size_t(k++)] = a;
  order[std::size_t(im.dim - 1)] = axis;
  SolidMask m;
  m.dx = dx;
  for (std::size_t a = 0; a < 3; ++a) m.dims[a] = int(im.dims[std::size_t(order[a])]);
  m.solid.resize(m.sites());
  std::array<long, 3> c{0, 0, 0};
  for (c[2] = 0; c[2] < im.dims[2]; ++c[2])
    for (c[1] = 0; c[1] < im.dims[1]; ++c[1])
      for (c[0] = 0; c[0] < im.dims[0]; ++c[0]) {
        const std::uint8_t pore = im.pore[std::size_t(c[0] + im.dims[0] * (c[1] + im.dims[1] * c[2]))];
        m.solid[m.index(int(c[std::size_t(order[0])]), int(c[std::size_t(order[1])]), int(c[std::size_t(order[2])]))] = !pore;
      }
  return m;
}

std::string poreMaskRaw(const SolidMask& mask) {
  std::string bytes(mask.solid.size(), '\0');
  for (std::size_t i = 0; i < mask.solid.size(); ++i) bytes[i] = char(mask.solid[i] ? 0 : 1);
  return bytes;
}

std::string poreMaskNpy(const SolidMask& mask, int dim) {
  std::vector<long> shape{mask.dims[0], mask.dims[1]};
  if (dim == 3) shape.push_back(mask.dims[2]);
  return npyHeader("|u1", shape, true) + poreMaskRaw(mask);
}

}  // namespace poresph::geom
