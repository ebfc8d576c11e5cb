#pragma once
/// \file npy.hpp
/// The header of a NumPy `.npy` file (format version 1.0), for writers of arrays that other tools
/// read with numpy.load: magic, version, length and the dict, padded so the data start on a
/// 64-byte boundary.
///
/// \code
///   std::string file = poresph::npyHeader("<f8", {nx, ny, nz}, true) + bytes;  // Fortran order: x fastest
/// \endcode
#include <string>
#include <vector>

namespace poresph {

inline std::string npyHeader(const std::string& descr, const std::vector<long>& shape, bool fortran_order) {
  std::string dims;
  for (long n : shape) dims += std::to_string(n) + ", ";
  if (shape.size() > 1) dims.resize(dims.size() - 2);  // a 1-tuple keeps its comma
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': " + (fortran_order ? "True" : "False") +
                     ", 'shape': (" + dims + "), }";
  while ((10 + dict.size() + 1) % 64 != 0) dict += ' ';
  dict += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += char(dict.size() & 0xff);
  out += char(dict.size() >> 8);
  return out + dict;
}

}  // namespace poresph
