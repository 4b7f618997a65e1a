// The hydrodynamic wrench on a moving hull (thesis (2.46)–(2.47)): F = −∫ p n dS and
// M = −∫ (x − x_G) × p n dS over the wetted hull surface, pressure only (as the thesis; the
// shear of a 1e-6 m²/s water on a ship-scale hull is orders smaller and not added).
// The hull surface in each cell is taken from the exact clip of the cell with each body piece
// (the faces that come from the piece's planes), its wet part cut by the cell's PLIC plane; the
// pressure on it is a linear reconstruction about the cell centre, p_c + G·(x − x_c), whose
// gradient G is ρg plus a least-squares fit of the departure from hydrostatics to the pressures
// of the neighbouring unknowns and the interface values of the cell's Dirichlet faces (the fit
// reproduces any linear field, so a hull at rest gets ρ g ∇ exactly). Surface cells whose centre
// is dry take the hydrostatic pressure below their PLIC plane. On each triangle of the wet
// polygons the edge-midpoint rule integrates p and p (x − x_G) exactly for a linear p.
#include "solver/surface/free_surface_detail.hpp"
#include "solver/surface/free_surface_flow.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>

namespace sl {

using fs_detail::wrap_index;

namespace {

// Keep the part of polygon `in` with phi <= 0 (Sutherland–Hodgman against one plane).
template <class Phi>
void clip_polygon(const std::vector<Vec3>& in, Phi phi, std::vector<Vec3>& out) {
  out.clear();
  const std::size_t n = in.size();
  for (std::size_t a = 0; a < n; ++a) {
    const Vec3& p = in[a];
    const Vec3& q = in[(a + 1) % n];
    const double fp = phi(p), fq = phi(q);
    if (fp <= 0.0) out.push_back(p);
    if ((fp < 0.0 && fq > 0.0) || (fp > 0.0 && fq < 0.0)) out.push_back(p + (fp / (fp - fq)) * (q - p));
  }
}

// The PLIC plane of cell (i,j,k) in physical coordinates: phi(x) <= 0 below it (in the water).
struct CellPlane {
  vof::PlicPlane pl;
  Vec3 lo, h;  // the cell's low corner and size
  CellPlane(const Grid& g, const Vof& vof, int i, int j, int k)
      : pl(vof.plane(i, j, k)), lo(g.x().face(i), g.y().face(j), g.z().face(k)), h(g.x().h(i), g.y().h(j), g.z().h(k)) {}
  double operator()(const Vec3& x) const {
    double s = -pl.alpha;
    for (int e = 0; e < 3; ++e) s += pl.n[static_cast<std::size_t>(e)] * (x[e] - lo[e]) / h[e];
    return s;
  }
};

}  // namespace

HullWrench FreeSurfaceFlow::hull_wrench(const Vec3& about, bool commit) {
  HullWrench out;
  if (!builder_) return out;
  phase(FreeSurfacePhase::Wrench);
  const double tol = vof_.opt.plane_tol, minFb = vof_.opt.min_Fb;
  const double rho = fluid_.rho;
  const Vec3 rg = rho * fluid_.g;
  const std::array<int, 3> n{g_.nx(), g_.ny(), g_.nz()};
  const std::array<bool, 3> per{g_.x().periodic(), g_.y().periodic(), g_.z().periodic()};
  const std::size_t n_static = builder_->static_pieces().size();
  const bool filter = opt_.pressure_filter;
  const double sliver = opt_.wrench_min_Fb;
  const Field* Af[3] = {&ap_.Ax, &ap_.Ay, &ap_.Az};

  // filtered pressure of cell c: median of p^{n−1}, p^n, p^{n+1} once two earlier values exist
  std::unordered_map<std::size_t, std::array<double, 2>> next_hist;
  auto pressure = [&](std::size_t c, bool filtered) {
    const double p = s_.p[c];
    if (!filter) return p;
    next_hist.try_emplace(c, std::array<double, 2>{0.0, 0.0});
    if (!filtered) return p;
    const auto it = p_hist_.find(c);
    if (it == p_hist_.end()) return p;
    const double a = it->second[0], b = it->second[1];
    return std::max(std::min(a, b), std::min(std::max(a, b), p));
  };
  auto centre = [&](const std::array<int, 3>& q) {
    return Vec3(g_.x().centre(q[0]), g_.y().centre(q[1]), g_.z().centre(q[2]));
  };
  // Linear model of an unknown cell: p_c, the gradient ρg + dG, and the range [lo, hi] of the
  // departures from hydrostatics its stencil saw. The fit's weights are 1/d² times the open
  // fraction of the face a point is seen through (1 for the neighbour cells, the face aperture
  // for an interface point): an interface a sliver face meets at θ ~ θ_min constrains p_c in the
  // solve only as much as that face's coefficient A_f/θ does, and at full weight it would set a
  // gradient ~ p_c/(θ h) that the cell's hull polygons, up to a cell away, turn into spurious
  // forces of hundreds of times the cell's share (seen as one-step kicks of the 2D 2a hull). The
  // departure dG·(x − x_c) is then clamped to [lo, hi] (Barth & Jespersen 1989), so the wet
  // surface never sees a pressure its stencil does not bracket; a linear field, whose in-cell
  // values its neighbours bracket, is reproduced exactly.
  auto fit = [&](const std::array<int, 3>& id, bool filtered, double& pc, Vec3& dGout, double& lo, double& hi) {
    const std::size_t c = g_.idx(id[0], id[1], id[2]);
    pc = pressure(c, filtered);
    const Vec3 xc = centre(id);
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    lo = 0.0;
    hi = 0.0;
    auto add = [&](const Vec3& d, double r, double open) {
      const double w = open / d.squaredNorm();
      M += w * d * d.transpose();
      b += w * r * d;
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    };
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          if (di == 0 && dj == 0 && dk == 0) continue;
          const std::array<int, 3> off{di, dj, dk};
          std::array<int, 3> q = id, qu = id;
          bool ok = true;
          for (std::size_t e = 0; e < 3 && ok; ++e) {
            if (off[e] != 0 && n[e] == 1) ok = false;
            qu[e] = id[e] + off[e];
            q[e] = wrap_index(qu[e], n[e], per[e]);
            if (q[e] < 0 || q[e] >= n[e]) ok = false;
          }
          if (!ok) continue;
          const std::size_t nb = g_.idx(q[0], q[1], q[2]);
          if (!op_.active[nb] || ap_.Fb[nb] < sliver) continue;
          const Vec3 d = centre(qu) - xc;
          add(d, pressure(nb, filtered) - pc - rg.dot(d), 1.0);
        }
    for (int d = 0; d < 3; ++d) {
      if (n[static_cast<std::size_t>(d)] == 1) continue;
      const Field& A = *Af[d];
      for (int side = 0; side < 2; ++side) {
        std::array<int, 3> f = id;
        if (!side) f[static_cast<std::size_t>(d)] -= 1;
        const double th = dirichlet_theta(d, f[0], f[1], f[2]);
        if (!(th > 0.0)) continue;
        std::array<int, 3> fw = f;
        for (std::size_t e = 0; e < 3; ++e) fw[e] = wrap_index(fw[e], n[e], per[e]);
        const double open = A(fw[0], fw[1], fw[2]);
        if (!(open > 0.0)) continue;
        Vec3 dv = Vec3::Zero();
        dv[d] = (side ? 1.0 : -1.0) * th * g_.axis(d).dc(f[static_cast<std::size_t>(d)]);
        add(dv, interface_pressure(c) - pc - rg.dot(dv), open);
      }
    }
    const double tr = M.trace();
    M += (1e-9 * tr + 1e-300) * Eigen::Matrix3d::Identity();  // axes without neighbours: hydrostatic
    const Eigen::Vector3d dG = M.ldlt().solve(b);
    dGout = Vec3(dG[0], dG[1], dG[2]);
  };
  // A sliver's stand-in: the active face-neighbour with F_b >= wrench_min_Fb and the largest open
  // face (-1 if none).
  auto sliver_target = [&](const std::array<int, 3>& id) -> long {
    const std::size_t c = g_.idx(id[0], id[1], id[2]);
    long best = -1;
    double best_w = 0.0;
    for (int d = 0; d < 3; ++d) {
      if (n[static_cast<std::size_t>(d)] == 1) continue;
      const Field& A = *Af[d];
      const std::size_t sd = g_.stride(d);
      for (int side = 0; side < 2; ++side) {
        if (side == 0 ? id[static_cast<std::size_t>(d)] == 0 : id[static_cast<std::size_t>(d)] == n[static_cast<std::size_t>(d)] - 1) continue;
        const std::size_t nb = side ? c + sd : c - sd;
        if (!op_.active[nb] || ap_.Fb[nb] < sliver) continue;
        const double w = A[side ? c : c - sd];
        if (w > best_w) {
          best_w = w;
          best = static_cast<long>(nb);
        }
      }
    }
    return best;
  };
  // pressure at x in cell id, for a wet point: the cell's model
  auto merged_target = [&](std::size_t c) -> long {
    for (std::size_t a = 0; a < merged_.size(); ++a)
      if (merged_[a] == c) return static_cast<long>(merged_into_[a]);
    return -1;
  };
  const Vec3 up = fluid_.g.norm() > 0.0 ? Vec3(-fluid_.g / fluid_.g.norm()) : Vec3(0.0, 0.0, 1.0);
  // Is cell (i,j,k) wet on the hull, and is it a mixed (interface) cell?
  auto wet_cell = [&](int i, int j, int k, bool& mixed) {
    const std::size_t c = g_.idx(i, j, k);
    if (ap_.Fb[c] < minFb) return false;
    const double cc = vof_.c[c];
    // an interface cell none of whose neighbours is empty is water with a deficit the hull left
    // (classify_cells), e.g. a cell it uncovered that is still filling: its hull face is wet
    mixed = cc > tol && cc < 1.0 - tol && !(pcell_[c] && submerged(i, j, k));
    const bool wet_all = !mixed && (pcell_[c] || cc >= 1.0 - tol);
    return mixed || wet_all;
  };
  // Is the polygon's centroid inside a static piece (hull surface resting on the sleigh or quay)?
  auto buried = [&](const std::vector<Vec3>& poly) {
    Vec3 cen = Vec3::Zero();
    for (const Vec3& v : poly) cen += v;
    cen /= static_cast<double>(poly.size());
    for (std::size_t s = 0; s < n_static; ++s)
      if (pieces_now_[s].bounds.contains(cen) && pieces_now_[s].inside(cen)) return true;
    return false;
  };
  std::vector<Vec3> wet;
  // The wet hull surface of cell (i,j,k) from its hull polygons `polys` (each oriented out of
  // the hull), appended to `dst`: in an interface cell the part below its PLIC plane; none of
  // the surface inside a static solid (a hull resting on the sleigh carries no water there).
  auto wet_polygons = [&](int i, int j, int k, bool mixed, const std::vector<const std::vector<Vec3>*>& polys,
                          WrenchPolys& dst) {
    const CellPlane phi(g_, vof_, i, j, k);
    for (const std::vector<Vec3>* face : polys) {
      const std::vector<Vec3>* poly = face;
      if (mixed) {
        clip_polygon(*face, phi, wet);
        if (wet.size() < 3) continue;
        poly = &wet;
      }
      if (buried(*poly)) continue;
      dst.add(*poly);
    }
  };
  // The wet polygons [q0, q1) of P in wet cell (i,j,k), integrated with the cell's pressure
  // model into W and area.
  auto integrate = [&](int i, int j, int k, bool mixed, const WrenchPolys& P, std::size_t q0, std::size_t q1,
                       bool filtered, Wrench& W, double& area) {
    const std::size_t c = g_.idx(i, j, k);
    const std::array<int, 3> id{i, j, k};
    double pc = interface_pressure(c), r_lo = 0.0, r_hi = 0.0;
    Vec3 dG = Vec3::Zero(), xc = centre(id);
    bool hydro_plane = false;
    long tgt = op_.active[c] ? -1 : merged_target(c);
    if (op_.active[c] && ap_.Fb[c] < sliver) tgt = sliver_target(id);
    if (op_.active[c] && tgt < 0) {
      fit(id, filtered, pc, dG, r_lo, r_hi);
    } else if (tgt >= 0) {
      const std::array<int, 3> t = g_.ijk(static_cast<std::size_t>(tgt));
      fit(t, filtered, pc, dG, r_lo, r_hi);
      xc = centre(t);
    } else if (mixed) {
      hydro_plane = true;
    } else {
      return;  // wet but outside the system (no open face): no pressure to apply
    }
    const CellPlane phi(g_, vof_, i, j, k);
    const vof::PlicPlane& pl = phi.pl;
    const Vec3& h = phi.h;
    Vec3 Nphys(pl.n[0] / h[0], pl.n[1] / h[1], pl.n[2] / h[2]);
    const double nup = Nphys.dot(up);
    auto p_at = [&](const Vec3& x) {
      if (!hydro_plane) return pc + rg.dot(x - xc) + std::clamp(dG.dot(x - xc), r_lo, r_hi);
      const double depth = nup > 0.0 ? -phi(x) / nup : 0.0;  // distance below the plane along up
      return interface_pressure(c) + rho * fluid_.g.norm() * std::max(depth, 0.0);
    };
    for (std::size_t q = q0; q < q1; ++q) {
      const Vec3* poly = P.v.data() + P.start[q];
      const std::size_t nv = P.start[q + 1] - P.start[q];
      const Vec3& v0 = poly[0];
      for (std::size_t t = 1; t + 1 < nv; ++t) {
        const Vec3& v1 = poly[t];
        const Vec3& v2 = poly[t + 1];
        const Vec3 a = 0.5 * (v1 - v0).cross(v2 - v0);  // area vector, out of the hull
        const Vec3 m[3] = {0.5 * (v0 + v1), 0.5 * (v1 + v2), 0.5 * (v2 + v0)};
        double ps = 0.0;
        Vec3 mom = Vec3::Zero();
        for (const Vec3& x : m) {
          const double p = p_at(x);
          ps += p;
          mom += p * (x - about);
        }
        W.force -= (ps / 3.0) * a;
        W.torque -= (mom / 3.0).cross(a);
        area += a.norm();
      }
    }
  };
  // A plane of a hull piece that lies on a grid plane (normal along an axis, at a face
  // coordinate up to geo::kOnPlane of the cell size) puts its surface on cell faces, where the
  // clip of a cell sees no area, or a sliver on either side of the face. Such a plane's surface
  // is integrated face by face in the wet cell on its outer side, and the cells' clips skip it.
  struct GridPlane {
    int axis = -1, face = 0, wet = 0;  // face index (coordinate face(face)), wet cell index
  };
  auto grid_plane = [&](const geo::Plane& pl) {
    GridPlane gp;
    const double nn = pl.n.norm();
    int axis = -1;
    for (int a = 0; a < 3; ++a)
      if (std::abs(pl.n[a]) >= nn * (1.0 - 1e-14)) axis = a;
    if (axis < 0 || n[static_cast<std::size_t>(axis)] == 1) return gp;
    const Axis& ax = g_.axis(axis);
    const double xa = pl.d / pl.n[axis];
    const int ic = std::clamp(ax.locate(xa), 0, ax.n() - 1);
    for (int f : {ic, ic + 1}) {
      if (std::abs(ax.face(f) - xa) > geo::kOnPlane * ax.h(ic)) continue;
      const int w = pl.n[axis] > 0.0 ? f : f - 1;
      if (w < 0 || w >= ax.n()) return gp;  // on a domain wall
      gp.axis = axis;
      gp.face = f;
      gp.wet = w;
    }
    return gp;
  };
  std::vector<const std::vector<Vec3>*> polys;
  std::vector<Vec3> rect, rect_clipped;
  std::vector<GridPlane> on_grid;
  // the raw wrench (pass 0) and, with the filter, the filtered one (pass 1) from one clip of
  // each cell
  const int passes = filter ? 2 : 1;
  std::array<Wrench, 2> W;
  std::array<double, 2> area{0.0, 0.0};
  // the coupled step's generalised normals of the pressure cells: the whole hull surface in the
  // cell (not only its wet part: the cell's open volume changes by all of it), out of the hull
  std::unordered_map<std::size_t, Vec6> normals;
  auto collect = [&](int i, int j, int k) {
    const std::size_t c = g_.idx(i, j, k);
    if (!op_.active[c]) return;
    Vec6 G = Vec6::Zero();
    for (const std::vector<Vec3>* poly : polys) {
      if (buried(*poly)) continue;
      const Vec3& v0 = (*poly)[0];
      for (std::size_t t = 1; t + 1 < poly->size(); ++t) {
        const Vec3& v1 = (*poly)[t];
        const Vec3& v2 = (*poly)[t + 1];
        const Vec3 a = 0.5 * (v1 - v0).cross(v2 - v0);
        const Vec3 x = (v0 + v1 + v2) / 3.0;  // exact for the linear integrand (x − x_G) × n
        G.head<3>() += a;
        G.tail<3>() += (x - about).cross(a);
      }
    }
    auto [it, fresh] = normals.try_emplace(c, G);
    if (!fresh) it->second += G;
  };
  // Within the coupled step's window the first call (solve_pressure's, the one that collects the
  // normals) clips and keeps each cell's wet polygons, and the later ones integrate them again
  // (the same polygons in the same order: the same sums).
  const bool keep = keep_wrench_polys_ && opt_.reuse_wrench_polygons;
  const bool reuse = keep && !collect_normals_;
  WrenchPolys cell_polys;
  auto integrate_all = [&](int i, int j, int k, bool mixed) {
    if (collect_normals_) collect(i, j, k);
    WrenchPolys& P = keep ? wrench_polys_ : cell_polys;
    if (!keep) P.clear();
    const std::size_t q0 = P.size();
    wet_polygons(i, j, k, mixed, polys, P);
    const std::size_t q1 = P.size();
    if (keep) wrench_cells_.push_back({i, j, k, mixed, static_cast<std::uint32_t>(q0), static_cast<std::uint32_t>(q1 - q0)});
    for (int pass = 0; pass < passes; ++pass)
      integrate(i, j, k, mixed, P, q0, q1, pass == 1, W[static_cast<std::size_t>(pass)], area[static_cast<std::size_t>(pass)]);
  };
  if (keep && !reuse) {
    wrench_cells_.clear();
    wrench_polys_.clear();
  }
  if (reuse)
    for (const WrenchCell& wc : wrench_cells_)
      for (int pass = 0; pass < passes; ++pass)
        integrate(wc.i, wc.j, wc.k, wc.mixed, wrench_polys_, wc.first, wc.first + wc.count, pass == 1,
                  W[static_cast<std::size_t>(pass)], area[static_cast<std::size_t>(pass)]);
  for (std::size_t pi = n_static; pi < pieces_now_.size() && !reuse; ++pi) {
    const geo::ConvexPiece& piece = pieces_now_[pi];
    const CellRange r = cells_overlapping(g_, piece.bounds);
    if (r.empty()) continue;
    on_grid.clear();
    for (const geo::Plane& pl : piece.planes) on_grid.push_back(grid_plane(pl));
    for (int k = r.lo[2]; k <= r.hi[2]; ++k)
      for (int j = r.lo[1]; j <= r.hi[1]; ++j)
        for (int i = r.lo[0]; i <= r.hi[0]; ++i) {
          bool mixed = false;
          if (!wet_cell(i, j, k, mixed)) continue;
          const geo::Aabb box{Vec3(g_.x().face(i), g_.y().face(j), g_.z().face(k)),
                              Vec3(g_.x().face(i + 1), g_.y().face(j + 1), g_.z().face(k + 1))};
          const geo::Polyhedron P = geo::clip_box(box, piece);
          if (P.empty()) continue;
          polys.clear();
          for (std::size_t f = 0; f < P.faces.size(); ++f) {
            const int tag = P.tags[f];
            if (tag < 0 || tag >= static_cast<int>(piece.planes.size())) continue;  // a face of the cell
            if (!piece.surface(tag)) continue;  // shared with another piece of the hull: inside it
            if (on_grid[static_cast<std::size_t>(tag)].axis >= 0) continue;          // on a grid plane: below
            polys.push_back(&P.faces[f]);
          }
          if (!polys.empty()) integrate_all(i, j, k, mixed);
        }
    // the planes on grid planes: each cell face of the piece's extent, clipped by its other planes
    for (std::size_t q = 0; q < on_grid.size(); ++q) {
      const GridPlane& gp = on_grid[q];
      if (gp.axis < 0 || !piece.surface(static_cast<int>(q))) continue;
      const int a = gp.axis, b = (a + 1) % 3, e = (a + 2) % 3;
      const double xa = g_.axis(a).face(gp.face);
      for (int ib = r.lo[static_cast<std::size_t>(b)]; ib <= r.hi[static_cast<std::size_t>(b)]; ++ib)
        for (int ie = r.lo[static_cast<std::size_t>(e)]; ie <= r.hi[static_cast<std::size_t>(e)]; ++ie) {
          std::array<int, 3> id{};
          id[static_cast<std::size_t>(a)] = gp.wet;
          id[static_cast<std::size_t>(b)] = ib;
          id[static_cast<std::size_t>(e)] = ie;
          bool mixed = false;
          if (!wet_cell(id[0], id[1], id[2], mixed)) continue;
          // the face rectangle, counter-clockwise seen from the wet side (out of the hull)
          const double b0 = g_.axis(b).face(ib), b1 = g_.axis(b).face(ib + 1);
          const double e0 = g_.axis(e).face(ie), e1 = g_.axis(e).face(ie + 1);
          rect.assign(4, Vec3::Zero());
          const double cb[4] = {b0, b1, b1, b0}, ce[4] = {e0, e0, e1, e1};
          for (int v = 0; v < 4; ++v) {
            rect[static_cast<std::size_t>(v)][a] = xa;
            rect[static_cast<std::size_t>(v)][b] = cb[v];
            rect[static_cast<std::size_t>(v)][e] = ce[v];
          }
          if (piece.planes[q].n[a] < 0.0) std::reverse(rect.begin(), rect.end());
          for (std::size_t o = 0; o < piece.planes.size() && rect.size() >= 3; ++o) {
            if (o == q) continue;
            const geo::Plane& po = piece.planes[o];
            clip_polygon(rect, [&](const Vec3& x) { return po.eval(x); }, rect_clipped);
            rect.swap(rect_clipped);
          }
          if (rect.size() < 3) continue;
          polys.assign(1, &rect);
          integrate_all(id[0], id[1], id[2], mixed);
        }
    }
  }
  out.raw = W[0];
  out.filtered = W[static_cast<std::size_t>(passes - 1)];
  out.wetted_area = area[0];
  if (collect_normals_) {
    collect_normals_->clear();
    for (const auto& [c, G] : normals) collect_normals_->push_back({c, G});
    std::sort(collect_normals_->begin(), collect_normals_->end(),
              [](const CellNormal& a, const CellNormal& b) { return a.cell < b.cell; });
  }
  if (filter && commit) {
    for (auto& [c, h] : next_hist) {
      const auto it = p_hist_.find(c);
      h = {it == p_hist_.end() ? s_.p[c] : it->second[1], s_.p[c]};
    }
    p_hist_.swap(next_hist);
  }
  st_.wrench = out;
  return out;
}

}  // namespace sl
