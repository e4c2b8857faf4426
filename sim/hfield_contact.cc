// Sphere against a C1 (Catmull-Rom) interpolation of a MuJoCo height field.
#include "sim/hfield_contact.h"

#include <algorithm>
#include <cmath>
#include <mutex>

namespace galio {
namespace {

// The samples of one hfield in its geom frame: column c at x = -rx + c * 2 rx / (ncol - 1),
// row r at y = -ry + r * 2 ry / (nrow - 1), height data * top (MuJoCo's layout).
struct Grid {
  const float* data;
  int nrow, ncol;
  double rx, ry, top;

  Grid(const mjModel* m, int hfield)
      : data(m->hfield_data + m->hfield_adr[hfield]),
        nrow(m->hfield_nrow[hfield]),
        ncol(m->hfield_ncol[hfield]),
        rx(m->hfield_size[4 * hfield]),
        ry(m->hfield_size[4 * hfield + 1]),
        top(m->hfield_size[4 * hfield + 2]) {}

  double At(int r, int c) const {
    r = std::clamp(r, 0, nrow - 1);
    c = std::clamp(c, 0, ncol - 1);
    return top * data[r * ncol + c];
  }
};

// Catmull-Rom weights of the samples at -1, 0, 1, 2 for parameter t, and their derivatives.
void Weights(double t, double w[4], double dw[4]) {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = 0.5 * (-t + 2 * t2 - t3);
  w[1] = 0.5 * (2 - 5 * t2 + 3 * t3);
  w[2] = 0.5 * (t + 4 * t2 - 3 * t3);
  w[3] = 0.5 * (-t2 + t3);
  dw[0] = 0.5 * (-1 + 4 * t - 3 * t2);
  dw[1] = 0.5 * (-10 * t + 9 * t2);
  dw[2] = 0.5 * (1 + 8 * t - 9 * t2);
  dw[3] = 0.5 * (-2 * t + 3 * t2);
}

// Height and gradient in the geom frame; beyond the grid the border samples continue flat.
double LocalHeight(const Grid& g, double x, double y, double* dhdx, double* dhdy) {
  const double sx = (g.ncol - 1) / (2 * g.rx), sy = (g.nrow - 1) / (2 * g.ry);
  const double fx = std::clamp((x + g.rx) * sx, 0.0, g.ncol - 1.0);
  const double fy = std::clamp((y + g.ry) * sy, 0.0, g.nrow - 1.0);
  const int c = std::min(static_cast<int>(fx), g.ncol - 2);
  const int r = std::min(static_cast<int>(fy), g.nrow - 2);
  double wx[4], dwx[4], wy[4], dwy[4];
  Weights(fx - c, wx, dwx);
  Weights(fy - r, wy, dwy);
  double h = 0, hu = 0, hv = 0;
  for (int b = 0; b < 4; ++b) {
    double row = 0, row_du = 0;
    for (int a = 0; a < 4; ++a) {
      const double z = g.At(r - 1 + b, c - 1 + a);
      row += wx[a] * z;
      row_du += dwx[a] * z;
    }
    h += wy[b] * row;
    hu += wy[b] * row_du;
    hv += dwy[b] * row;
  }
  *dhdx = hu * sx;
  *dhdy = hv * sy;
  return h;
}

void LocalToWorld(const mjtNum* mat, const mjtNum local[3], mjtNum world[3]) {
  for (int i = 0; i < 3; ++i) {
    world[i] = mat[3 * i] * local[0] + mat[3 * i + 1] * local[1] + mat[3 * i + 2] * local[2];
  }
}

// Surface point and unit normal (geom frame) nearest to the local point p: a few steps of
// "project onto the tangent plane" converge fast on terrain much flatter than the sphere.
void NearestSurface(const Grid& g, const mjtNum p[3], mjtNum s[3], mjtNum n[3]) {
  double x = p[0], y = p[1];
  for (int iter = 0; iter < 4; ++iter) {
    double gx, gy;
    const double h = LocalHeight(g, x, y, &gx, &gy);
    const double inv = 1.0 / std::sqrt(gx * gx + gy * gy + 1.0);
    n[0] = -gx * inv;
    n[1] = -gy * inv;
    n[2] = inv;
    s[0] = x;
    s[1] = y;
    s[2] = h;
    const double along = (p[0] - x) * n[0] + (p[1] - y) * n[1] + (p[2] - h) * n[2];
    x = p[0] - along * n[0];
    y = p[1] - along * n[1];
  }
}

// MuJoCo orders the pair by geom type: g1 is the hfield, g2 the sphere.
int SphereOnHfield(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2,
                   mjtNum margin) {
  const Grid grid(m, m->geom_dataid[g1]);
  const mjtNum* pos = d->geom_xpos + 3 * g1;
  const mjtNum* mat = d->geom_xmat + 9 * g1;
  const mjtNum* center = d->geom_xpos + 3 * g2;
  const double radius = m->geom_size[3 * g2];
  mjtNum p[3];
  for (int i = 0; i < 3; ++i) {
    p[i] = mat[i] * (center[0] - pos[0]) + mat[3 + i] * (center[1] - pos[1]) +
           mat[6 + i] * (center[2] - pos[2]);
  }
  mjtNum s[3], n[3];
  NearestSurface(grid, p, s, n);
  const double dist = (p[0] - s[0]) * n[0] + (p[1] - s[1]) * n[1] + (p[2] - s[2]) * n[2] - radius;
  if (dist >= margin) return 0;

  // Contact point midway between the surface and the sphere; frame rows: normal, two tangents.
  mjtNum mid[3] = {s[0] + 0.5 * dist * n[0], s[1] + 0.5 * dist * n[1], s[2] + 0.5 * dist * n[2]};
  LocalToWorld(mat, mid, con->pos);
  for (int i = 0; i < 3; ++i) con->pos[i] += pos[i];
  mjtNum* normal = con->frame;
  LocalToWorld(mat, n, normal);
  mjtNum* t1 = con->frame + 3;
  mjtNum* t2 = con->frame + 6;
  // First tangent: the world x axis made orthogonal to the normal (normals are near +z here).
  const double nx = normal[0];
  t1[0] = 1 - nx * normal[0];
  t1[1] = -nx * normal[1];
  t1[2] = -nx * normal[2];
  const double len = std::sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]);
  if (len < 1e-9) {
    t1[0] = 0;
    t1[1] = 1;
    t1[2] = 0;
  } else {
    for (int i = 0; i < 3; ++i) t1[i] /= len;
  }
  t2[0] = normal[1] * t1[2] - normal[2] * t1[1];
  t2[1] = normal[2] * t1[0] - normal[0] * t1[2];
  t2[2] = normal[0] * t1[1] - normal[1] * t1[0];
  con->dist = dist;
  return 1;
}

}  // namespace

void InstallSmoothHfieldContact() {
  static std::once_flag once;
  std::call_once(once, [] { mjCOLLISIONFUNC[mjGEOM_HFIELD][mjGEOM_SPHERE] = SphereOnHfield; });
}

double HfieldSurfaceHeight(const mjModel* m, const mjData* d, int geom, double x, double y,
                           mjtNum normal[3]) {
  const Grid grid(m, m->geom_dataid[geom]);
  const mjtNum* pos = d->geom_xpos + 3 * geom;
  const mjtNum* mat = d->geom_xmat + 9 * geom;
  // Local point of the vertical line through (x, y); height fields are drawn z-up, so the
  // geom frame's z is taken as world z (true for every hfield galio builds).
  const double lx = mat[0] * (x - pos[0]) + mat[3] * (y - pos[1]);
  const double ly = mat[1] * (x - pos[0]) + mat[4] * (y - pos[1]);
  double gx, gy;
  const double h = LocalHeight(grid, lx, ly, &gx, &gy);
  if (normal) {
    const double inv = 1.0 / std::sqrt(gx * gx + gy * gy + 1.0);
    const mjtNum n[3] = {-gx * inv, -gy * inv, inv};
    LocalToWorld(mat, n, normal);
  }
  return pos[2] + h;
}

}  // namespace galio
