/* ----------------------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.

   pair_style sph/solid axisymmetric yes: the axis images (sph_axis.h).
   Each step, after the records are packed, the atoms within a kernel
   support of the axis get an image, and every pair (a, b') of an atom and
   an image within the cutoff is listed once: from each pair (i, j) of the
   half list the two pairs (i, j') and (j, i'), and (b, b') for each owned
   atom.  The passes evaluate each listed pair with the image as the
   neighbour (pair_sph_solid_passes.cpp).
------------------------------------------------------------------------- */

#include "pair_sph_solid.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "neigh_list.h"
#include "update.h"

#include "sph_state.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace SPHDSPH;

static constexpr const char *STYLE = "Pair sph/solid";

const int *PairSPHSolid::pass_types() const
{
  return plan_.rz ? axis_.types.data() : atom->type;
}

double *const *PairSPHSolid::state_rows() const
{
  return plan_.rz ? axis_.rows.data() : fix_state();
}

double PairSPHSolid::pair_mass(int i) const
{
  return plan_.rz ? atoms_.mass[i] / std::sqrt(TWO_PI * atom->x[i][0])
                  : atoms_.mass[i];
}

/* ----------------------------------------------------------------------
   every owned atom at R > 0 (the hoop terms divide by R), or an ERROR on
   every rank naming the first offending atom
------------------------------------------------------------------------- */

void PairSPHSolid::check_axis_positions()
{
  double **x = atom->x;
  double first = HUGE_VAL, where[2] = {0.0, 0.0};
  for (int i = 0; i < atom->nlocal; ++i)
    if (!(x[i][0] > 0.0) && (double) atom->tag[i] < first) {
      first = (double) atom->tag[i];
      where[0] = x[i][0];
      where[1] = x[i][1];
    }
  struct {
    double tag;
    int rank;
  } mine = {first, comm->me}, lowest;
  MPI_Allreduce(&mine, &lowest, 1, MPI_DOUBLE_INT, MPI_MINLOC, world);
  if (lowest.tag == HUGE_VAL) return;
  MPI_Bcast(where, 2, MPI_DOUBLE, lowest.rank, world);
  error->all(FLERR,
             "{} axisymmetric: atom {} is at x = R = {} (y = z = {}); every atom must have "
             "R > 0 (x is the distance from the axis: put the first layer at R = dx/2){}",
             STYLE, (bigint) lowest.tag, where[0], where[1],
             update->setupflag ? "" : "; an atom crossed the axis: the run is unstable");
}

/* ----------------------------------------------------------------------
   the images of this step, their records and the pairs they enter
------------------------------------------------------------------------- */

void PairSPHSolid::build_axis_images()
{
  check_axis_positions();
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int *type = atom->type;
  const bool newton = force->newton_pair;
  const double rmax = cutforce;    // no image pair beyond: R_a + R_b < cutoff
  const SolidAtom *rec = solid_atoms_.data();

  axis_.clear();
  axis_.image_of.assign(nall, -1);
  for (int b = 0; b < nall; ++b)
    if (rec[b].x[0] < rmax) {
      axis_.image_of[b] = nall + (int) axis_.source.size();
      axis_.source.push_back(b);
    }
  const int nimg = (int) axis_.source.size();
  grow_peratom(nall + nimg);
  solid_atoms_.resize((size_t) nall + nimg);
  axis_.types.assign(type, type + nall);
  for (int b : axis_.source) axis_.types.push_back(type[b]);
  double **state = fix_state();
  axis_.rows.assign(state, state + nall);
  axis_.image_state.resize((size_t) nimg * STATE_COLUMNS);
  for (int k = 0; k < nimg; ++k) axis_.rows.push_back(&axis_.image_state[(size_t) k * STATE_COLUMNS]);

  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  const double *const *x = atom->x;
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = ilist[ii];
    if (x[i][0] >= rmax) continue;
    for (int jj = 0; jj < numneigh[i]; ++jj) {
      const int j = firstneigh[i][jj] & NEIGHMASK;
      const double sr = x[i][0] + x[j][0], dz = x[i][1] - x[j][1];
      if (sr * sr + dz * dz >= cutsq[type[i]][type[j]]) continue;
      axis_.pairs.push_back({i, axis_.image_of[j]});
      if (newton || j < nlocal) axis_.pairs.push_back({j, axis_.image_of[i]});
    }
    if (4.0 * x[i][0] * x[i][0] < cutsq[type[i]][type[i]])
      axis_.pairs.push_back({i, axis_.image_of[i]});
  }
  axis_.contact.assign(axis_.pairs.size(), 0);
  axis_.dwr.assign(axis_.pairs.size(), 0.0);
  refresh_axis_records();
}

/* ----------------------------------------------------------------------
   the images' records from their atoms' (after each packing) and their
   state rows (the velocity gradients of the hourglass term, the limited
   viscosity and the riemann reconstruction)
------------------------------------------------------------------------- */

void PairSPHSolid::refresh_axis_records()
{
  const int nall = atom->nlocal + atom->nghost;
  SolidAtom *rec = solid_atoms_.data();
  for (size_t k = 0; k < axis_.source.size(); ++k) {
    const int b = axis_.source[k], m = nall + (int) k;
    rec[m] = rec[b];
    reflect_vector(rec[m].x);
    reflect_vector(rec[m].v);
    reflect_vector(rec[m].vw);
    // axis consistent: the odd continuation of t = R sigma; conservative: the even one
    const bool even = plan_.axis_conservative;
    if (even)
      reflect_symmetric(rec[m].t);
    else
      reflect_weighted(rec[m].t);
    if (plan_.astress) {
      std::memcpy(atoms_.rstress[m], atoms_.rstress[b], 6 * sizeof(double));
      if (even)
        reflect_symmetric(atoms_.rstress[m]);
      else
        reflect_weighted(atoms_.rstress[m]);
    }
    // the state the passes read of a neighbour: its last L (riemann reconstruction); its
    // L (hourglass, limited viscosity) follows in refresh_axis_gradients()
    if (plan_.reconstruct) {
      double *last = axis_.rows[m] + column(LAST_VELGRAD);
      std::memcpy(last, axis_.rows[b] + column(LAST_VELGRAD), 9 * sizeof(double));
      reflect_gradient(last);
    }
  }
}

/* ----------------------------------------------------------------------
   after the forward communication of B, L and the viscosity switch
------------------------------------------------------------------------- */

void PairSPHSolid::refresh_axis_gradients()
{
  const int nall = atom->nlocal + atom->nghost;
  for (size_t k = 0; k < axis_.source.size(); ++k) {
    const int b = axis_.source[k], m = nall + (int) k;
    if (plan_.correction) {
      std::memcpy(atoms_.bmat[m], atoms_.bmat[b], 6 * sizeof(double));
      reflect_symmetric(atoms_.bmat[m]);
    }
    if (plan_.vswitch > 0) atoms_.vswitch[m] = atoms_.vswitch[b];
    if (plan_.ghost_velgrad) {
      double *l = axis_.rows[m] + column(VELGRAD);
      std::memcpy(l, axis_.rows[b] + column(VELGRAD), 9 * sizeof(double));
      reflect_gradient(l);
    }
  }
}
