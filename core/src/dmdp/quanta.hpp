#pragma once
// The lattice quanta derived from the parameters (internal to the planner; the tests may
// include it).
#include "merge/dmdp/lattice_params.hpp"

namespace merge::dmdp {

/// Quantities derived from the parameters (docs/model.md §1.1).
struct Quanta {
  double qa_mps2 = 0;  // acceleration quantum dj*dt
  double qv_mps = 0;   // speed quantum dj*dt^2/2
  double ql_m = 0;     // position quantum dj*dt^3/6
  int n_j = 0;         // actions are i_j*dj for i_j in [-n_j, n_j]
  int n_g = 0;         // floor(a_max / qa): the acceleration normaliser of r_s is n_g*qa
  int thinning = 1;    // position quanta per stored cell
};

/// The quanta of valid parameters (call validate first).
Quanta quanta_of(const LatticeParams& params);

}  // namespace merge::dmdp
