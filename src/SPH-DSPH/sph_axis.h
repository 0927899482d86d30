/* -*- c++ -*- ----------------------------------------------------------
   SPH-DSPH package for LAMMPS: discontinuous SPH for solids.

   The axis images of the axisymmetric (r-z) mode of pair_style sph/solid.
   The meridional plane is x = R >= 0, y = z.  An atom b within a kernel
   support of the axis has an image b' at (-R_b, z_b): the same ring seen
   from the other side of the axis.  Every field of b' is b's reflected by
   R = diag(-1, 1, 1): v_r, sigma_rz and the r-z parts of L change sign;
   the weighted stress t = R sigma of the pair force, odd in R, becomes
   -R t R.  An image acts on its target atom a as an ordinary neighbour;
   nothing is summed onto the image.  With the images the kernel sums near
   the axis are complete (no spurious traction on r = 0), and since the pair
   (a, b') mirrors the pair (b, a'), the axial momentum stays conserved.
------------------------------------------------------------------------- */

#ifndef LMP_SPH_AXIS_H
#define LMP_SPH_AXIS_H

#include <vector>

namespace LAMMPS_NS {
namespace SPHDSPH {

constexpr double TWO_PI = 6.283185307179586476925286766559;

struct AxisImagePair {
  int target;    // the atom the image acts on (owned, or a ghost with newton on)
  int image;     // the image's index in the passes' arrays: nall + k
};

struct AxisImages {
  std::vector<int> source;           // the atom of image k (index nall + k)
  std::vector<int> image_of;         // per atom: the index of its image, or -1
  std::vector<AxisImagePair> pairs;  // each (target, image) within the cutoff, once
  std::vector<char> contact;         // per pair: a contact pair of the gradient pass
  std::vector<double> dwr;           // per pair: dW/dr / r
  std::vector<int> types;            // atom types of the atoms, then of the images
  std::vector<double *> rows;        // fix sph/solid's state rows, then the images'
  std::vector<double> image_state;   // the images' reflected state rows
  void clear()
  {
    source.clear();
    pairs.clear();
    contact.clear();
    dwr.clear();
  }
};

// R v for a vector
inline void reflect_vector(double *v) { v[0] = -v[0]; }
// R s R for a symmetric tensor (xx, yy, zz, xy, xz, yz)
inline void reflect_symmetric(double *s)
{
  s[3] = -s[3];
  s[4] = -s[4];
}
// -R t R for the weighted stress t = R sigma of the pair force
inline void reflect_weighted(double *t)
{
  t[0] = -t[0];
  t[1] = -t[1];
  t[2] = -t[2];
  t[5] = -t[5];
}
// R L R for a velocity gradient (3x3, row-major)
inline void reflect_gradient(double *l)
{
  l[1] = -l[1];
  l[2] = -l[2];
  l[3] = -l[3];
  l[6] = -l[6];
}

}    // namespace SPHDSPH
}    // namespace LAMMPS_NS

#endif
