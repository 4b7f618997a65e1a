// Volume aperture F_b and edge apertures A_x, A_y, A_z of the cut-cell grid (thesis 3.2.1,
// eqs. 3.9–3.10) by exact clipping of cells and faces with the union of convex solid pieces,
// overlaps between pieces removed pairwise (inclusion–exclusion); geometry labels F/B/X.
#include "solver/apertures.hpp"

#include "solver/apertures_builder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace sl {

using geo::Aabb;
using geo::ConvexPiece;

// The pieces' cell ranges and overlapping pairs: a function of the pieces and the grid only, so
// every clip of a cell or face against the same pieces gives bitwise the same number, whichever
// region it is computed for.
struct PreparedPieces {
  // A pair of pieces whose bounds overlap: their intersection, subtracted from the sum of their
  // clipped volumes/areas. `volume` is false when the intersection has no volume (pieces that
  // only touch, e.g. adjacent canal columns); such a pair still matters for faces lying in the
  // contact.
  struct PiecePair {
    int a, b;
    ConvexPiece both;
    CellRange cells;
    bool volume;
  };
  std::vector<CellRange> cells;  // cells overlapping each piece's bounds
  std::vector<PiecePair> pairs;
  // Bins of kBin³ cells (and their faces): the pieces and pairs whose ranges reach into each, in
  // ascending order, so that a cell or face scans only its bin's candidates — a sectioned hull
  // has hundreds of pieces — and sums them in the same order as a scan of all of them.
  static constexpr int kBin = 8;
  std::array<int, 3> nbin{1, 1, 1};
  std::vector<std::vector<int>> bin_pieces, bin_pairs;
  // Bin of cell or face index idx (a face index runs from −1 to n−1 along its axis).
  std::size_t bin_of(const std::array<int, 3>& idx) const {
    std::size_t b = 0;
    for (int d = 2; d >= 0; --d) {
      const int i = std::clamp((idx[static_cast<std::size_t>(d)] + 1) / kBin, 0, nbin[static_cast<std::size_t>(d)] - 1);
      b = b * static_cast<std::size_t>(nbin[static_cast<std::size_t>(d)]) + static_cast<std::size_t>(i);
    }
    return b;
  }
  // Register item `id` of a range (its cells, and the faces one below them) in its bins.
  void register_range(const CellRange& r, int id, std::vector<std::vector<int>>& bins) const {
    if (r.empty()) return;
    std::array<int, 3> lo{}, hi{};
    for (std::size_t d = 0; d < 3; ++d) {
      lo[d] = std::clamp(r.lo[d] / kBin, 0, nbin[d] - 1);  // face r.lo − 1 maps to (r.lo − 1 + 1)/kBin
      hi[d] = std::clamp((r.hi[d] + 1) / kBin, 0, nbin[d] - 1);
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i)
          bins[(static_cast<std::size_t>(k) * static_cast<std::size_t>(nbin[1]) + static_cast<std::size_t>(j)) *
                   static_cast<std::size_t>(nbin[0]) +
               static_cast<std::size_t>(i)]
              .push_back(id);
  }
};

namespace {

using Prepared = PreparedPieces;

// Do a and b lie on opposite sides of one plane (a plane of a's equal to the reverse of one of
// b's), not normal to an axis?
bool share_oblique_plane(const ConvexPiece& a, const ConvexPiece& b) {
  for (const geo::Plane& p : a.planes) {
    const double n = p.n.norm();
    if (n == 0.0) continue;
    const Vec3 u = p.n / n;
    int zeros = 0;
    for (int k = 0; k < 3; ++k) zeros += std::abs(u[k]) <= 1e-14 ? 1 : 0;
    if (zeros >= 2) continue;  // a grid plane's orientation: keep the pair (faces may lie in it)
    for (const geo::Plane& q : b.planes) {
      const double m = q.n.norm();
      if (m == 0.0 || (q.n / m + u).norm() > 1e-12) continue;
      if (std::abs(q.d / m + p.d / n) <= 1e-12 * (1.0 + std::abs(p.d / n))) return true;
    }
  }
  return false;
}

Prepared prepare(const Grid& g, const std::vector<ConvexPiece>& pieces) {
  Prepared P;
  P.cells.reserve(pieces.size());
  for (const auto& p : pieces) P.cells.push_back(cells_overlapping(g, p.bounds));
  for (std::size_t a = 0; a < pieces.size(); ++a)
    for (std::size_t b = a + 1; b < pieces.size(); ++b) {
      if (P.cells[a].empty() || P.cells[b].empty() || !pieces[a].bounds.overlaps(pieces[b].bounds)) continue;
      // Neighbours across a plane that is not a grid plane (a sectioned hull's pieces) meet in a
      // polygon of that plane, which no grid face (axis-aligned) holds an area of: no pair.
      if (share_oblique_plane(pieces[a], pieces[b])) continue;
      Prepared::PiecePair pp;
      pp.a = static_cast<int>(a);
      pp.b = static_cast<int>(b);
      pp.both.planes = pieces[a].planes;
      pp.both.planes.insert(pp.both.planes.end(), pieces[b].planes.begin(), pieces[b].planes.end());
      pp.both.bounds = Aabb{pieces[a].bounds.lo.cwiseMax(pieces[b].bounds.lo), pieces[a].bounds.hi.cwiseMin(pieces[b].bounds.hi)};
      const geo::Polyhedron I = geo::clip(pp.both);
      if (I.empty()) continue;  // disjoint (not even touching)
      pp.both.bounds = I.bounds();  // tight bounds of the intersection
      pp.cells = cells_overlapping(g, pp.both.bounds);
      pp.volume = I.volume() > 1e-13 * std::max(pp.both.bounds.volume(), 0.0) && I.volume() > 0.0;
      P.pairs.push_back(std::move(pp));
    }
  std::size_t nb = 1;
  for (int d = 0; d < 3; ++d) {
    P.nbin[static_cast<std::size_t>(d)] = g.n(d) / Prepared::kBin + 1;  // face indices −1 … n−1
    nb *= static_cast<std::size_t>(P.nbin[static_cast<std::size_t>(d)]);
  }
  P.bin_pieces.assign(nb, {});
  P.bin_pairs.assign(nb, {});
  for (std::size_t p = 0; p < pieces.size(); ++p) P.register_range(P.cells[p], static_cast<int>(p), P.bin_pieces);
  for (std::size_t q = 0; q < P.pairs.size(); ++q) P.register_range(P.pairs[q].cells, static_cast<int>(q), P.bin_pairs);
  return P;
}

// Is cell/face index idx inside range r? For a face of axis `axis` (>= 0) the face joins cells
// idx and idx + e_axis, so the range is widened by one cell below along that axis.
inline bool in_range(const CellRange& r, const std::array<int, 3>& idx, int axis) {
  for (int d = 0; d < 3; ++d) {
    const int lo = r.lo[d] - (d == axis ? 1 : 0);
    if (idx[d] < lo || idx[d] > r.hi[d]) return false;
  }
  return true;
}

// Solid measure (volume if axis < 0, else area of the face of that axis) of the union of the
// pieces inside `box`: Σ_i |box ∩ P_i| − Σ_{i<j} |box ∩ P_i ∩ P_j| (exact for up to two
// mutually overlapping solids, each a union of pieces with disjoint interiors).
double solid_measure(const Aabb& box, int axis, const std::array<int, 3>& idx, const std::vector<ConvexPiece>& pieces,
                     const Prepared& P) {
  thread_local std::vector<double> val;
  thread_local std::vector<int> touched;
  if (val.size() < pieces.size()) val.assign(pieces.size(), 0.0);
  touched.clear();
  double s = 0.0;
  const std::size_t bin = P.bin_of(idx);
  for (const int pi : P.bin_pieces[bin]) {
    const auto p = static_cast<std::size_t>(pi);
    if (!in_range(P.cells[p], idx, axis)) continue;
    const double v = axis < 0 ? geo::clipped_volume(box, pieces[p]) : geo::clipped_area(axis, box, pieces[p]);
    if (v > 0.0) {
      val[p] = v;
      touched.push_back(static_cast<int>(p));
      s += v;
    }
  }
  if (touched.size() > 1) {
    for (const int qi : P.bin_pairs[bin]) {
      const auto& pp = P.pairs[static_cast<std::size_t>(qi)];
      if (axis < 0 && !pp.volume) continue;
      if (val[static_cast<std::size_t>(pp.a)] <= 0.0 || val[static_cast<std::size_t>(pp.b)] <= 0.0) continue;
      if (!in_range(pp.cells, idx, axis)) continue;
      s -= axis < 0 ? geo::clipped_volume(box, pp.both) : geo::clipped_area(axis, box, pp.both);
    }
  }
  for (int p : touched) val[static_cast<std::size_t>(p)] = 0.0;
  return s;
}

Aabb cell_box(const Grid& g, int i, int j, int k) {
  return Aabb{Vec3(g.x().face(i), g.y().face(j), g.z().face(k)), Vec3(g.x().face(i + 1), g.y().face(j + 1), g.z().face(k + 1))};
}

// The rectangle of face `axis` with index idx (at face(idx[axis] + 1)).
Aabb face_box(const Grid& g, int axis, const std::array<int, 3>& idx) {
  Aabb b;
  for (int d = 0; d < 3; ++d) {
    if (d == axis) {
      b.lo[d] = b.hi[d] = g.axis(d).face(idx[d] + 1);
    } else {
      b.lo[d] = g.axis(d).face(idx[d]);
      b.hi[d] = g.axis(d).face(idx[d] + 1);
    }
  }
  return b;
}

void exchange_all(const Comm& comm, Apertures& ap) {
  comm.exchange_ghosts(ap.Fb);
  comm.exchange_ghosts(ap.Ax);
  comm.exchange_ghosts(ap.Ay);
  comm.exchange_ghosts(ap.Az);
  comm.exchange_ghosts(ap.label);
}

}  // namespace

CellRange range_union(const CellRange& a, const CellRange& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  CellRange r;
  for (int d = 0; d < 3; ++d) {
    r.lo[d] = std::min(a.lo[d], b.lo[d]);
    r.hi[d] = std::max(a.hi[d], b.hi[d]);
  }
  return r;
}

CellRange widen(const Grid& g, const CellRange& r, int pad) {
  if (r.empty()) return r;
  CellRange w;
  for (int d = 0; d < 3; ++d) {
    w.lo[d] = std::max(r.lo[d] - pad, 0);
    w.hi[d] = std::min(r.hi[d] + pad, g.n(d) - 1);
  }
  return w;
}

CellRange cells_overlapping(const Grid& g, const Aabb& b, int pad) {
  CellRange r;
  if (b.empty()) return r;
  for (int d = 0; d < 3; ++d) {
    const Axis& a = g.axis(d);
    if (b.hi[d] < a.lo() || b.lo[d] > a.hi()) return CellRange{};
    r.lo[d] = std::max(a.locate(b.lo[d]) - pad, 0);
    r.hi[d] = std::min(a.locate(b.hi[d]) + pad, a.n() - 1);
  }
  return r;
}

namespace {

// The face rectangle's open fraction 1 − |face ∩ solid| / |face| (face `axis`, index idx).
double face_aperture(const Grid& g, int axis, const std::array<int, 3>& idx, const std::vector<ConvexPiece>& pieces,
                     const Prepared& P) {
  const int b = (axis + 1) % 3, c = (axis + 2) % 3;
  const Aabb fb = face_box(g, axis, idx);
  const double area = (fb.hi[b] - fb.lo[b]) * (fb.hi[c] - fb.lo[c]);
  return std::clamp(1.0 - solid_measure(fb, axis, idx, pieces, P) / area, 0.0, 1.0);
}

// What a recomputation of the cells `reach` touches on this process. reach is in this grid's
// indices but may extend beyond a slab's x ends into cells other ranks own (a serial grid's reach
// lies in it): the cells are reach clipped to the grid; the faces attached to reach's cells that
// this grid owns (the domain-edge faces, index −1 and n−1 at a wall, stay 0; otherwise faces
// 0..n−1, face −1 being the copy of n−1 (periodic) or of the west slab's face n−1, brought by the
// exchange); the labels of reach widened by one (label_range), clipped.
struct Touched {
  CellRange cells, labels;
  std::array<CellRange, 3> faces;
};

Touched touched(const Grid& g, const Comm& comm, const CellRange& reach) {
  Touched t;
  if (reach.empty()) return t;
  t.cells = reach;
  for (int a = 0; a < 3; ++a) {
    const int n = g.n(a);
    t.cells.lo[a] = std::max(reach.lo[a], 0);
    t.cells.hi[a] = std::min(reach.hi[a], n - 1);
    CellRange& f = t.faces[static_cast<std::size_t>(a)];
    f = t.cells;
    f.lo[a] = std::max(reach.lo[a] - 1, 0);
    f.hi[a] = std::min(reach.hi[a], comm.domain_edge(a, 1) ? n - 2 : n - 1);
  }
  // the cells whose labels depend on F_b in reach: reach widened by one, clamped to the interior
  for (int d = 0; d < 3; ++d) {
    t.labels.lo[d] = std::max(reach.lo[d] - 1, 0);
    t.labels.hi[d] = std::min(reach.hi[d] + 1, g.n(d) - 1);
  }
  // along a periodic axis, the whole axis once the widened range reaches an end (the neighbour
  // wraps): x split over ranks in the whole axis' indices
  for (int d = 0; d < 3; ++d) {
    const bool split = d == 0 && comm.size() > 1;
    const int lo = reach.lo[d] + (split ? comm.x_offset() : 0), n = split ? comm.nx_global() : g.n(d);
    if ((split ? comm.x_periodic() : g.axis(d).periodic()) && (lo - 1 < 0 || reach.hi[d] - reach.lo[d] + lo + 1 > n - 1)) {
      t.labels.lo[d] = 0;
      t.labels.hi[d] = g.n(d) - 1;
    }
  }
  // a range whose cells lie beyond the slab has no cells here (its faces and labels may)
  for (int d = 0; d < 3; ++d)
    if (t.cells.hi[d] < t.cells.lo[d]) t.cells = CellRange{};
  return t;
}

// F_b and the face apertures of what t touches, for the prepared `pieces`; no exchange.
void compute_values(const Grid& g, const std::vector<ConvexPiece>& pieces, const Prepared& P, const Touched& t,
                    Apertures& ap) {
  const CellRange& r = t.cells;
  Field* A[3] = {&ap.Ax, &ap.Ay, &ap.Az};
  // One parallel region (one barrier) for the four independent loops.
#pragma omp parallel
  {
    // F_b = 1 − |cell ∩ solid| / |cell|
#pragma omp for collapse(2) schedule(dynamic, 4) nowait
    for (int k = r.lo[2]; k <= r.hi[2]; ++k)
      for (int j = r.lo[1]; j <= r.hi[1]; ++j)
        for (int i = r.lo[0]; i <= r.hi[0]; ++i) {
          const Aabb box = cell_box(g, i, j, k);
          const double v = box.volume();
          ap.Fb(i, j, k) = std::clamp(1.0 - solid_measure(box, -1, {i, j, k}, pieces, P) / v, 0.0, 1.0);
        }
    // A_a = 1 − |face ∩ solid| / |face|
    for (int a = 0; a < 3; ++a) {
      const CellRange& f = t.faces[static_cast<std::size_t>(a)];
      if (f.empty()) continue;
      Field& Af = *A[a];
#pragma omp for collapse(2) schedule(dynamic, 4) nowait
      for (int k = f.lo[2]; k <= f.hi[2]; ++k)
        for (int j = f.lo[1]; j <= f.hi[1]; ++j)
          for (int i = f.lo[0]; i <= f.hi[0]; ++i) Af(i, j, k) = face_aperture(g, a, {i, j, k}, pieces, P);
    }
  }
}

// Labels of the cells l from F_b (its ghosts current): F if F_b >= 1/2; B if F_b < 1/2 and a
// face-neighbour is F; else X.
void compute_labels(const Grid& g, const CellRange& l, Apertures& ap) {
  (void)g;
#pragma omp parallel for collapse(2) schedule(static)
  for (int k = l.lo[2]; k <= l.hi[2]; ++k)
    for (int j = l.lo[1]; j <= l.hi[1]; ++j)
      for (int i = l.lo[0]; i <= l.hi[0]; ++i) {
        if (ap.Fb(i, j, k) >= 0.5) {
          ap.label(i, j, k) = kGeomF;
          continue;
        }
        const bool nb_f = ap.Fb(i - 1, j, k) >= 0.5 || ap.Fb(i + 1, j, k) >= 0.5 || ap.Fb(i, j - 1, k) >= 0.5 ||
                          ap.Fb(i, j + 1, k) >= 0.5 || ap.Fb(i, j, k - 1) >= 0.5 || ap.Fb(i, j, k + 1) >= 0.5;
        ap.label(i, j, k) = nb_f ? kGeomB : kGeomX;
      }
}

// One recomputation: each (pieces, prepared, reach) of `jobs` in turn, then the exchanges and
// the labels. Every rank makes the same collective calls whatever its jobs touch.
struct Job {
  const std::vector<ConvexPiece>* pieces;
  const Prepared* P;
  CellRange reach;
};
void recompute(const Grid& g, const Comm& comm, const std::vector<Job>& jobs, Apertures& ap) {
  std::vector<Touched> ts;
  ts.reserve(jobs.size());
  for (const Job& j : jobs) {
    ts.push_back(touched(g, comm, j.reach));
    compute_values(g, *j.pieces, *j.P, ts.back(), ap);
  }
  comm.exchange_ghosts(ap.Fb);
  for (const Touched& t : ts)
    if (!t.labels.empty()) compute_labels(g, t.labels, ap);
  comm.exchange_ghosts(ap.Ax);
  comm.exchange_ghosts(ap.Ay);
  comm.exchange_ghosts(ap.Az);
  comm.exchange_ghosts(ap.label);
}

}  // namespace

void compute_apertures_in(const Grid& g, const Comm& comm, const std::vector<ConvexPiece>& pieces,
                          const CellRange& region, Apertures& ap) {
  if (region.empty()) {
    exchange_all(comm, ap);
    return;
  }
  const Prepared P = prepare(g, pieces);
  recompute(g, comm, {Job{&pieces, &P, region}}, ap);
}

void compute_apertures(const Grid& g, const Comm& comm, const std::vector<ConvexPiece>& pieces, Apertures& ap) {
  if (ap.Fb.size() != g.size() || &ap.Fb.grid() != &g) ap = Apertures(g);
  // Ghosts solid, domain-edge faces walls; the interior is overwritten below.
  ap.Fb.fill(0.0);
  ap.Ax.fill(0.0);
  ap.Ay.fill(0.0);
  ap.Az.fill(0.0);
  ap.label.fill(kGeomX);
  CellRange all;
  for (int d = 0; d < 3; ++d) {
    all.lo[d] = 0;
    all.hi[d] = g.n(d) - 1;
  }
  compute_apertures_in(g, comm, pieces, all, ap);
}

ApertureBuilder::ApertureBuilder(const Grid& g, const Comm& comm, std::vector<ConvexPiece> static_pieces)
    : g_(&g), comm_(&comm), whole_x_(comm.whole_x_axis()), static_pieces_(std::move(static_pieces)),
      static_prep_(std::make_shared<const PreparedPieces>(prepare(g, static_pieces_))), current_(g) {
  compute_apertures(g, comm, static_pieces_, current_);
}

CellRange ApertureBuilder::reach_of(const std::vector<ConvexPiece>& moving) const {
  CellRange r;
  const int x0 = comm_->x_offset();
  for (const auto& p : moving) {
    // cells_overlapping on the whole grid (x: the whole axis), in this grid's x indices
    const Aabb& b = p.bounds;
    if (b.empty()) continue;
    CellRange c;
    bool outside = false;
    for (int d = 0; d < 3 && !outside; ++d) {
      const Axis& a = d == 0 ? whole_x_ : g_->axis(d);
      if (b.hi[d] < a.lo() || b.lo[d] > a.hi()) {
        outside = true;
        continue;
      }
      c.lo[d] = std::max(a.locate(b.lo[d]), 0) - (d == 0 ? x0 : 0);
      c.hi[d] = std::min(a.locate(b.hi[d]), a.n() - 1) - (d == 0 ? x0 : 0);
    }
    if (!outside) r = range_union(r, c);  // touching cells included; faces and labels widen it
  }
  return r;
}

namespace {
// r clipped to the cells of g.
CellRange clip(const Grid& g, CellRange r) {
  if (r.empty()) return r;
  for (int d = 0; d < 3; ++d) {
    r.lo[d] = std::max(r.lo[d], 0);
    r.hi[d] = std::min(r.hi[d], g.n(d) - 1);
  }
  return r.empty() ? CellRange{} : r;
}
}  // namespace

CellRange ApertureBuilder::region_of(const std::vector<ConvexPiece>& moving) const { return clip(*g_, reach_of(moving)); }

CellRange ApertureBuilder::last_region() const { return clip(*g_, last_reach_); }

void ApertureBuilder::restore(const CellRange& old_r, const CellRange& new_r, std::vector<RestoreJob>& jobs) const {
  if (old_r.empty()) return;
  // old_r minus new_r as disjoint slabs: along each axis in turn, the parts of what is left of
  // old_r below and above new_r. The cells of new_r (and their faces and labels) are recomputed
  // with the moving pieces right after, so only the rest needs its static values back.
  const bool overlap = !new_r.empty() && [&] {
    for (int d = 0; d < 3; ++d)
      if (old_r.hi[d] < new_r.lo[d] || old_r.lo[d] > new_r.hi[d]) return false;
    return true;
  }();
  if (!overlap) {
    jobs.push_back(old_r);
    return;
  }
  CellRange rest = old_r;
  for (int d = 0; d < 3; ++d) {
    if (rest.lo[d] < new_r.lo[d]) {
      CellRange s = rest;
      s.hi[d] = new_r.lo[d] - 1;
      jobs.push_back(s);
      rest.lo[d] = new_r.lo[d];
    }
    if (rest.hi[d] > new_r.hi[d]) {
      CellRange s = rest;
      s.lo[d] = new_r.hi[d] + 1;
      jobs.push_back(s);
      rest.hi[d] = new_r.hi[d];
    }
  }
}

double ApertureBuilder::static_face_aperture(int axis, std::array<int, 3> idx) const {
  const int n = g_->n(axis);
  if ((idx[axis] == -1 && comm_->domain_edge(axis, 0)) || (idx[axis] == n - 1 && comm_->domain_edge(axis, 1)))
    return 0.0;  // a wall
  if (idx[axis] == -1 && g_->axis(axis).periodic()) idx[axis] = n - 1;  // the periodic image of face n−1
  // (a slab's face −1 is its west neighbour's face n−1, clipped here the same way)
  if (static_pieces_.empty()) return 1.0;  // what face_aperture gives with no solid (|face| > 0)
  return face_aperture(*g_, axis, idx, static_pieces_, *static_prep_);
}

const Apertures& ApertureBuilder::update(const std::vector<ConvexPiece>& moving) {
  // The ranges are the whole grid's (a slab's x indices may reach beyond its ends): each rank
  // recomputes its share of what one process would, and all make the same exchanges.
  const CellRange r = reach_of(moving);
  // Outside the previous range the apertures are the static ones: the cells, faces and labels
  // the previous moving pieces changed get their static values back by clipping them with the
  // static pieces alone (the same arithmetic as the full static computation).
  std::vector<RestoreJob> back;
  restore(last_reach_, r, back);
  std::vector<ConvexPiece> all;
  if (!r.empty()) {
    all.reserve(static_pieces_.size() + moving.size());
    all = static_pieces_;
    all.insert(all.end(), moving.begin(), moving.end());
  }
  const Prepared P = prepare(*g_, all);
  std::vector<Job> jobs;
  for (const CellRange& b : back) jobs.push_back(Job{&static_pieces_, static_prep_.get(), b});
  jobs.push_back(Job{&all, &P, r});
  recompute(*g_, *comm_, jobs, current_);
  last_reach_ = r;
  last_cells_ = clip(*g_, r).count();
  return current_;
}

}  // namespace sl
