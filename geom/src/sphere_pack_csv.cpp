// writeSpheresCsv: the sphere list with the packing's settings and statistics as '#' comments.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "poresph/geom/sphere_pack.hpp"

namespace poresph::geom {

void writeSpheresCsv(const std::string& path, const PackResult& r, const PackSettings& s) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path tmp = target.parent_path() / ("." + target.filename().string() + ".tmp");
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write sphere list: " + path);
    out.precision(17);
    out << "# poresph DEM sphere packing (docs/DEM.md)\n"
        << "# seed " << s.seed << ", count " << s.count << ", diameters " << s.distribution << " in [" << s.d_min
        << ", " << s.d_max << "] m\n"
        << "# box " << s.box_x << " x " << s.box_y << " m" << (s.periodic_sides ? " (periodic sides)" : "")
        << ", column z in [" << r.column_lo[2] << ", " << r.column_hi[2]
        << "] m, target porosity " << s.target_porosity << "\n"
        << "# friction " << s.friction << ", wall friction " << s.wall_friction << ", restitution " << s.restitution
        << ", k_n " << r.normal_stiffness << " N/m, dt " << r.time_step << " s\n";
    out.precision(6);
    out << "# porosity_column " << r.porosity_column << ", porosity_settled " << r.porosity_settled
        << ", mean_overlap " << r.mean_overlap << ", max_overlap " << r.max_overlap << ", coordination "
        << r.coordination << ", kinetic_energy_ratio " << r.kinetic_energy_ratio << ", plate_z " << r.plate_z
        << " m, plate_pressure " << r.plate_pressure << " Pa, steps " << r.steps << "\n"
        << "x,y,z,radius\n";
    out.precision(17);
    for (const auto& sp : r.spheres)
      out << sp.centre[0] << ',' << sp.centre[1] << ',' << sp.centre[2] << ',' << sp.radius << '\n';
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("cannot write sphere list: " + path);
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write sphere list: " + path + " (" + ec.message() + ")");
  }
}

}  // namespace poresph::geom
