// subvoxel_study: the in-line array column (mkmedium --inline: 2-D circles or 3-D simple cubic
// spheres, no-flux side walls, three boundary layers at each end) solved steady under several
// boundary treatments at several dx, against the exact reference (2-D: Perrins, McKenzie &
// McPhedran; 3-D: --reference). One CSV row per porosity, treatment and dx: tau_ss, error,
// CG iterations, particles. Treatments, phi being a cell's exact fluid fraction:
//   staircase    today's medium: a site is fluid when its centre is (V = dx^d, D = 1)
//   volume       every site with phi >= 1e-3 a particle, V = phi dx^d, D = 1
//   volume_D     the same with D = phi
//   volume_invD  the same with D = 1 / phi (pair conductance 2 dx^2d H(phi_i, phi_j) F, H harmonic)
//   subvoxel     mkmedium --subvoxel on: V = phi dx^d and pair apertures (geom/subvoxel.hpp)
// The experiment of docs/RESULTS.md section 5.2 (its periodic-cell twin: subvoxel_cell).
//
//   subvoxel_study --dim 2 --porosity 0.6509,0.45 --dx 0.2,0.1,0.05
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "poresph/geom/emit_particles.hpp"
#include "poresph/geom/flood_fill.hpp"
#include "poresph/geom/inline_array.hpp"
#include "poresph/geom/subvoxel.hpp"
#include "poresph/geom/voxelise.hpp"
#include "poresph/steady.hpp"

namespace g = poresph::geom;

int main(int argc, char** argv) {
  CLI::App app{"sub-voxel boundary treatments on in-line array columns"};
  int dim = 2;
  std::vector<double> porosities{1.0 - 3.14159265358979323846 / 9.0, 0.45}, dxs{0.2, 0.1, 0.05};
  std::vector<std::string> treatments{"staircase", "volume", "volume_D", "volume_invD", "subvoxel"};
  double pitch_mm = 3.0, reference = 0.0;
  std::vector<double> size_mm{12.0, 12.0};
  app.add_option("--dim", dim);
  app.add_option("--porosity", porosities, "continuum porosities")->delimiter(',');
  app.add_option("--dx", dxs, "lattice spacings [mm]")->delimiter(',');
  app.add_option("--treatment", treatments)->delimiter(',');
  app.add_option("--pitch", pitch_mm, "[mm]");
  app.add_option("--size", size_mm, "column [mm]")->delimiter(',');
  app.add_option("--reference", reference, "the exact tau (3-D; 2-D uses PMM)");
  CLI11_PARSE(app, argc, argv);
  if (int(size_mm.size()) != dim) {
    std::fprintf(stderr, "subvoxel_study: --size: give %d lengths\n", dim);
    return 2;
  }
  std::printf("dim,treatment,porosity,dx_mm,r_over_dx,n_model,tau_ss,reference,error_pct,cg_iterations,particles,lattice_path,seconds\n");
  for (double n : porosities)
    for (const std::string& t : treatments)
      for (double dx_mm : dxs) {
        const double dx = dx_mm * 1e-3;
        const poresph::Vec3 size{size_mm[0] * 1e-3, size_mm[1] * 1e-3, dim == 3 ? size_mm[2] * 1e-3 : 0.0};
        g::InlineSettings is;
        is.dim = dim;
        is.size = size;
        is.pitch = pitch_mm * 1e-3;
        is.radius = g::inlineRadiusForPorosity(dim, is.pitch, n);
        poresph::SolidMask mask = g::makeLattice(dim, size, dx);
        const auto bodies = g::inlineArray(is);
        g::addSpheres(mask, dim, bodies);
        const std::vector<double> phi = g::cellFluidFractions(mask, dim, bodies);
        const poresph::SolidMask sites = t == "staircase" ? mask : g::cutCellMask(mask, phi);
        g::EmitSettings e;
        e.dim = dim;
        e.axis = dim - 1;
        poresph::Medium m = g::makeMedium(sites, g::floodFill(sites, dim, dim - 1), e);
        poresph::ParticleSet& p = m.particles;
        if (t == "subvoxel") {
          g::applySubvoxel(p, mask, phi, bodies);
        } else if (t != "staircase") {
          g::applySubvoxel(p, mask, phi, bodies);  // V = phi dx^d
          p.aperture.clear();
          for (std::size_t i = 0; i < p.size(); ++i) {
            if (p.kind[i] != poresph::Kind::Fluid) continue;
            const double f = p.volume[i] / std::pow(dx, dim);
            p.diffusivity[i] = t == "volume" ? 1.0 : t == "volume_D" ? f : 1.0 / f;
          }
          if (t != "volume" && t != "volume_D" && t != "volume_invD") {
            std::fprintf(stderr, "subvoxel_study: --treatment: unknown '%s'\n", t.c_str());
            return 2;
          }
        }
        poresph::SteadySettings s;
        s.threads = 1;
        const poresph::SteadyResult r = poresph::solveSteady(p, s);
        const double ref = dim == 2 ? g::squareArrayTortuosity(n) : reference;
        std::printf("%d,%s,%.4f,%.4g,%.2f,%.5f,%.5f,%.5f,%.3f,%d,%zu,%d,%.2f\n", dim, t.c_str(), n, dx_mm,
                    is.radius / dx, r.porosity_open, r.tau, ref, ref > 0 ? 100.0 * (r.tau / ref - 1.0) : 0.0,
                    r.iterations, p.size(), int(r.lattice_path), r.wall_seconds);
        std::fflush(stdout);
      }
}
