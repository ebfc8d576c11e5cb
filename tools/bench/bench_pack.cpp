// bench_pack: time one DEM packing (settle + compress) and print its statistics.
//   bench_pack [key=value ...]   keys: count box_mm column_mm target seed friction compression_friction plate_pressure friction_step
//              restitution local_damping dt_fraction impact_overlap cloud_fraction threshold plate_speed
//              d_min_mm d_max_mm distribution
// Defaults: the paper's 12 mm box and 17.5 mm column at n = 0.45 with 480 spheres (400 are too few
// for that column; see docs/DEM.md). Not a test: run by hand for the figures in docs/DEM.md.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

#include "poresph/geom/sphere_pack.hpp"

int main(int argc, char** argv) {
  poresph::geom::PackSettings s;
  s.count = 480;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    const auto eq = arg.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "bench_pack: expected key=value, got %s\n", argv[a]);
      return 2;
    }
    const std::string key = arg.substr(0, eq), val = arg.substr(eq + 1);
    const double v = std::atof(val.c_str());
    if (key == "count") s.count = static_cast<int>(v);
    else if (key == "box_mm") s.box_x = s.box_y = v * 1e-3;
    else if (key == "column_mm") s.column_height = v * 1e-3;
    else if (key == "target") s.target_porosity = v;
    else if (key == "seed") s.seed = std::strtoull(val.c_str(), nullptr, 10);
    else if (key == "friction") s.friction = s.wall_friction = v;
    else if (key == "compression_friction") s.compression_friction = v;
    else if (key == "plate_pressure") s.plate_pressure = v;
    else if (key == "friction_step") s.friction_step = v;
    else if (key == "restitution") s.restitution = v;
    else if (key == "local_damping") s.local_damping = v;
    else if (key == "dt_fraction") s.time_step_fraction = v;
    else if (key == "impact_overlap") s.impact_overlap = v;
    else if (key == "cloud_fraction") s.cloud_fraction = v;
    else if (key == "threshold") s.settle_threshold = v;
    else if (key == "plate_speed") s.plate_speed = v;
    else if (key == "d_min_mm") s.d_min = v * 1e-3;
    else if (key == "d_max_mm") s.d_max = v * 1e-3;
    else if (key == "distribution") s.distribution = val;
    else {
      std::fprintf(stderr, "bench_pack: unknown key %s\n", key.c_str());
      return 2;
    }
  }
  try {
    const auto r = poresph::geom::packSpheres(s, [](const std::string& m) { std::cerr << m << '\n'; });
    std::printf("count %d box %.4g mm column %.4g mm: porosity %.5f (settled %.5f), overlap mean %.3g max %.3g "
                "(settled max %.3g), coordination %.3f, KE ratio %.3g, plate %.5g mm, pressure %.4g Pa, %ld steps "
                "(settle %ld, compress %ld), %.2f s\n",
                s.count, s.box_x * 1e3, s.column_height * 1e3, r.porosity_column, r.porosity_settled,
                r.mean_overlap, r.max_overlap, r.max_overlap_settled, r.coordination, r.kinetic_energy_ratio,
                r.plate_z * 1e3, r.plate_pressure, r.steps, r.settle_steps, r.compress_steps, r.wall_seconds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_pack: %s\n", e.what());
    return 1;
  }
}
