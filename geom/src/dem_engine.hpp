#pragma once
// Internal: the soft-sphere DEM engine behind packSpheres (docs/DEM.md).
//
// Linear spring-dashpot normal force, tangential spring with Coulomb slip (Cundall-Strack), rigid
// floor z = 0, side walls x = 0, box_x, y = 0, box_y (unbounded in height) and an optional
// horizontal plate moving along z. With periodic_sides the box is periodic in x and y instead of
// walled: centres are kept in [0, box), pairs interact through the nearest image. Semi-implicit (symplectic) Euler integration, Verlet neighbour
// list built from a cell list. Strictly serial with pairs in a fixed order, so runs are
// bit-reproducible.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <array>
#include <vector>

namespace poresph::geom::dem {

using V3 = Eigen::Vector3d;

struct Params {
  double kn = 0, kt = 0;         // normal / tangential stiffness [N/m]
  double mu = 0, mu_wall = 0;    // Coulomb friction, sphere-sphere and sphere-wall
  double zeta = 0;               // damping ratio (from the restitution coefficient)
  double dt = 0;                 // time step [s]
  double gravity = 0;            // [m/s^2] along -z
  double box_x = 0, box_y = 0;   // side walls at 0 and box_x / box_y
  double skin = 0;               // Verlet skin [m]
  double local_damping = 0;      // Cundall's local (non-viscous) damping coefficient, as in PFC
  bool periodic_sides = false;   // x, y periodic (periods box_x, box_y, each > 2 (2 r_max + skin)): no side walls
};

// Overlap statistics over the current contacts; overlaps relative to the smaller radius.
struct ContactStats {
  long sphere_contacts = 0, wall_contacts = 0;
  double mean_overlap = 0, max_overlap = 0;
  double coordination = 0;  // 2 * sphere_contacts / N
};

class Engine {
 public:
  Engine(const std::vector<V3>& centre, const std::vector<double>& radius, double density, const Params& p);

  void step();  // advance one time step

  // The plate: a horizontal rigid wall at height plate_z facing down, moving at plate_v (m/s).
  bool plate_on = false;
  double plate_z = 0, plate_v = 0;
  double plateForce() const { return plate_force_; }  // upward force of the bed on the plate [N]

  void setFriction(double mu, double mu_wall) {
    p_.mu = mu;
    p_.mu_wall = mu_wall;
  }
  double stiffness() const { return p_.kn; }
  double timeStep() const { return p_.dt; }
  double kineticEnergy() const;   // translational [J]: see docs/DEM.md, spin about a contact normal is undamped
  double energyScale() const;     // sum m g r: the unit of the kinetic-energy ratio [J]
  ContactStats contactStats() const;
  double maxTop() const;          // highest sphere top [m]

  std::size_t size() const { return r_.size(); }
  const std::vector<V3>& positions() const { return x_; }
  const std::vector<double>& radii() const { return r_; }
  double time() const { return time_; }
  long steps() const { return steps_; }

 private:
  struct Pair {
    int i, j;
    double gn, gt;  // dashpot coefficients for this pair's effective mass
    V3 xi;          // tangential spring elongation (contact history)
  };
  // Wall slots per sphere: 0 x-, 1 x+, 2 y-, 3 y+, 4 floor, 5 plate.
  static constexpr int kWalls = 6;

  void rebuild();
  // b - a, through the nearest image along x and y when the sides are periodic.
  V3 separation(const V3& a, const V3& b) const;
  // Overlap of sphere i with each wall (<= 0: no contact); the side walls are absent when periodic.
  void wallOverlaps(std::size_t i, double (&delta)[kWalls]) const;
  void pairForces();
  void wallForces();
  // Shared contact law: force on sphere s from a contact with outward unit normal n (sphere ->
  // partner), overlap delta, relative contact-point velocity vrel; updates spring xi.
  V3 contactForce(const V3& n, double delta, const V3& vrel, double gn, double gt, double mu, V3& xi,
                  double& fn) const;

  Params p_;
  std::vector<V3> x_, v_, w_, f_, t_, x_built_;
  std::vector<double> r_, m_, inertia_, gn_wall_, gt_wall_;
  std::vector<Pair> pairs_;
  std::vector<std::array<V3, kWalls>> wall_xi_;
  double time_ = 0, plate_force_ = 0;
  long steps_ = 0;
};

}  // namespace poresph::geom::dem
