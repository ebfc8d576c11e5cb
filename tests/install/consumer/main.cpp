// Feeds a particle set built outside poresph (here from a small 2-D image) to the installed
// solver and checks that a centred block slows diffusion: 1 < tau_ss < infinity.
#include <poresph/mask_particles.hpp>
#include <poresph/steady.hpp>

#include <cmath>
#include <iostream>

int main() {
  poresph::SolidMask image = poresph::openMask({20, 30, 1}, 1e-4);
  for (int j = 10; j < 20; ++j)
    for (int i = 5; i < 15; ++i) image.solid[image.index(i, j, 0)] = 1;
  const poresph::SteadyResult r = poresph::solveSteady(poresph::particlesFromMask(image, 2, 1), {});
  std::cout << "tau_ss = " << r.tau << "\n";
  return r.connected && r.tau > 1.0 && std::isfinite(r.tau) ? 0 : 1;
}
