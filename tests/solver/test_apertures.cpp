// Apertures F_b, A_x, A_y, A_z and geometry labels (thesis 3.2.1) for the canal of Appendix A
// (case 2a with a slanted talus) and a box hull: volume conservation against hand-computed
// cross-sections, per-cell closure (discrete divergence theorem), continuity under motion,
// labels on a known configuration, and the cached builder against a full recompute.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "geometry/box_hull.hpp"
#include "geometry/canal.hpp"
#include "solver/apertures.hpp"
#include "solver/apertures_builder.hpp"

using namespace sl;
using namespace sl::geo;

namespace {

CanalParams canal_2a_talus() {
  CanalParams c;  // Table A.2 + left underwater talus 0.2 m wide, 0.1 m high
  c.b_lwt = 0.2;
  c.h_lwt = 0.1;
  c.x_lo = -5;
  c.x_hi = 5;
  c.y_lo = -2;
  c.y_hi = 4;
  c.z_floor = -1;
  return c;
}

double open_volume(const Grid& g, const Comm& comm, const Apertures& ap) {
  return comm.sum_cells([&](int i, int j, int k) { return ap.Fb(i, j, k) * g.cell_volume(i, j, k); });
}

// Stretched axes so that no face lines up with the profile's corners.
Grid canal_grid(int nx, double xl, double xh, bool periodic_x) {
  return Grid(Axis::uniform(nx, xl, xh, periodic_x), Axis::stretched(57, -0.3, 1.5, 1.013),
              Axis::stretched(23, -0.246, 0.2, 0.97));
}

}  // namespace

TEST(Apertures, CanalOpenVolumeMatchesCrossSection) {
  const CanalParams p = canal_2a_talus();
  const Canal canal(p);
  const Grid g = canal_grid(4, -0.5, 0.5, false);
  const Comm comm(g);
  Apertures ap(g);
  std::vector<ConvexPiece> pieces;
  canal.pieces(pieces);
  compute_apertures(g, comm, pieces, ap);
  // Cross-section of the domain [-0.3, 1.5] × [-0.246, 0.2] minus the slipway (its part over
  // y ∈ [-0.3, 0] above z = -h_lc, under z = -tanα·y) and the talus triangle; the right wall is
  // the domain edge.
  const double tana = p.h_lk / p.b_lk;
  const double solid = 0.3 * p.h_lc + 0.5 * tana * 0.3 * 0.3 + 0.5 * p.b_lwt * p.h_lwt;
  const double ref = 1.0 * (1.8 * 0.446 - solid);
  const double V = open_volume(g, comm, ap);
  std::printf("canal: sum F_b V = %.15f, analytic %.15f, rel. error %.2e\n", V, ref, std::abs(V - ref) / ref);
  EXPECT_NEAR(V, ref, 1e-12 * ref);  // exact clipping: round-off only (~1e4 cut cells × 1e-16)
}

TEST(Apertures, CanalPlusRotatedBoxAndOverlap) {
  const CanalParams p = canal_2a_talus();
  const Canal canal(p);
  const Grid g = canal_grid(12, -1.2, 1.2, false);
  const Comm comm(g);
  const BoxHull hull(BoxHullParams{});
  const double Vh = 1.76 * 0.47 * 0.228;
  const double tana = p.h_lk / p.b_lk;
  const double canal_solid = 0.3 * p.h_lc + 0.5 * tana * 0.3 * 0.3 + 0.5 * p.b_lwt * p.h_lwt;
  const double dom = 1.8 * 0.446;
  {
    // Heeled 0.2 rad and yawed 0.1 rad, in the water clear of the canal's walls.
    const Quat q = Quat(Eigen::AngleAxisd(0.1, Vec3::UnitZ())) * Quat(Eigen::AngleAxisd(0.2, Vec3::UnitX()));
    std::vector<ConvexPiece> pieces;
    canal.pieces(pieces);
    hull.pieces_at(Vec3(0.05, 0.75, 0.0), q, pieces);
    const Aabb hb = pieces.back().bounds;
    ASSERT_GT(hb.lo.x(), -1.2);
    ASSERT_LT(hb.hi.x(), 1.2);
    ASSERT_GT(hb.lo.y(), p.b_lwt);
    ASSERT_LT(hb.hi.y(), 1.5);
    ASSERT_GT(hb.lo.z(), -0.246);
    ASSERT_LT(hb.hi.z(), 0.2);
    Apertures ap(g);
    compute_apertures(g, comm, pieces, ap);
    const double ref = 2.4 * (dom - canal_solid) - Vh;
    const double V = open_volume(g, comm, ap);
    std::printf("canal + rotated box: rel. error %.2e\n", std::abs(V - ref) / ref);
    EXPECT_NEAR(V, ref, 1e-12 * ref);
  }
  {
    // Axis-aligned box y ∈ [-0.1, 0.3], z ∈ [-0.15, 0.05], x ∈ [-0.5, 0.5] pushed into the left
    // quay: the union counts the overlap once. Overlap with the quay: ∫_{-0.1}^{0} (−tanα y + 0.15)
    // dy; with the talus (top z = −0.146 − 0.5 y above z = −0.15 for y < 0.008): ½·0.008·0.004.
    BoxHullParams bp;
    bp.l_v = 1.0;
    bp.b_v = 0.4;
    bp.h_v = 0.2;
    bp.KG = 0.1;
    const BoxHull box(bp);
    std::vector<ConvexPiece> pieces;
    canal.pieces(pieces);
    box.pieces_at(Vec3(0.0, 0.1, -0.05), Quat::Identity(), pieces);
    Apertures ap(g);
    compute_apertures(g, comm, pieces, ap);
    const double overlap = 0.015 + 0.5 * tana * 0.01 + 0.5 * 0.008 * 0.004;
    const double ref = 2.4 * (dom - canal_solid) - 1.0 * (0.4 * 0.2 - overlap);
    const double V = open_volume(g, comm, ap);
    std::printf("canal + overlapping box: rel. error %.2e\n", std::abs(V - ref) / ref);
    EXPECT_NEAR(V, ref, 1e-12 * ref);
    // All apertures stay in [0, 1].
    for (std::size_t n = 0; n < g.size(); ++n) {
      ASSERT_GE(ap.Fb[n], 0.0);
      ASSERT_LE(ap.Fb[n], 1.0);
      ASSERT_GE(ap.Ay[n], 0.0);
      ASSERT_LE(ap.Ay[n], 1.0);
    }
  }
}

TEST(Apertures, CutCellClosure) {
  // Σ_faces ±A_f S_f e_f = ∮_{solid boundary in cell} n dS (outward from the solid), the latter
  // from the clipped polyhedra's faces that come from the pieces' planes. x periodic so that no
  // cut cell touches a wall in x.
  const CanalParams p = canal_2a_talus();
  const Canal canal(p);
  const Grid g = canal_grid(12, -1.2, 1.2, true);
  const Comm comm(g);
  const BoxHull hull(BoxHullParams{});
  const Quat q = Quat(Eigen::AngleAxisd(0.1, Vec3::UnitZ())) * Quat(Eigen::AngleAxisd(0.2, Vec3::UnitX()));
  std::vector<ConvexPiece> pieces;
  canal.pieces(pieces);
  hull.pieces_at(Vec3(0.05, 0.75, 0.0), q, pieces);
  Apertures ap(g);
  compute_apertures(g, comm, pieces, ap);
  double worst = 0.0;
  int cut = 0;
  for (int k = 1; k < g.nz() - 1; ++k)
    for (int j = 1; j < g.ny() - 1; ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const double F = ap.Fb(i, j, k);
        if (F <= 0.0 || F >= 1.0) continue;
        ++cut;
        const double hx = g.x().h(i), hy = g.y().h(j), hz = g.z().h(k);
        const Vec3 lhs((ap.Ax(i, j, k) - ap.Ax(i - 1, j, k)) * hy * hz, (ap.Ay(i, j, k) - ap.Ay(i, j - 1, k)) * hx * hz,
                       (ap.Az(i, j, k) - ap.Az(i, j, k - 1)) * hx * hy);
        const Aabb cell{Vec3(g.x().face(i), g.y().face(j), g.z().face(k)),
                        Vec3(g.x().face(i + 1), g.y().face(j + 1), g.z().face(k + 1))};
        Vec3 rhs = Vec3::Zero();
        for (const auto& piece : pieces) {
          const Polyhedron P = clip_box(cell, piece);
          for (std::size_t f = 0; f < P.faces.size(); ++f)
            if (P.tags[f] >= 0) rhs += P.area_vector(f);
        }
        const double scale = std::max({hy * hz, hx * hz, hx * hy});
        worst = std::max(worst, (lhs - rhs).norm() / scale);
      }
  std::printf("closure: %d cut cells, max |Σ ±A S e − ∮ n dS| / face area = %.2e\n", cut, worst);
  EXPECT_GT(cut, 500);
  EXPECT_LT(worst, 1e-12);  // exact areas: round-off only
}

TEST(Apertures, ContinuousUnderMotion) {
  // Σ |ΔF_b V| for a displacement δ of the hull is O(δ) (≈ δ ∮ |e·n| dS restricted to cells),
  // with the same slope down to δ = 1e-9 m: no jumps as faces and corners cross cell faces.
  const CanalParams p = canal_2a_talus();
  const Canal canal(p);
  const Grid g = canal_grid(12, -1.2, 1.2, false);
  const Comm comm(g);
  const BoxHull hull(BoxHullParams{});
  const Quat q = Quat(Eigen::AngleAxisd(0.1, Vec3::UnitZ())) * Quat(Eigen::AngleAxisd(0.2, Vec3::UnitX()));
  std::vector<ConvexPiece> stat;
  canal.pieces(stat);
  ApertureBuilder builder(g, comm, stat);
  const Vec3 x0(0.05, 0.75, 0.0), dir = Vec3(0.2, 1.0, -0.6).normalized();
  auto fb_at = [&](double s) {
    std::vector<ConvexPiece> mv;
    hull.pieces_at(x0 + s * dir, Quat(Eigen::AngleAxisd(0.5 * s, Vec3::UnitX())) * q, mv);
    return builder.update(mv).Fb;
  };
  const Field f0 = fb_at(0.0);
  auto change = [&](double s) {
    const Field f1 = fb_at(s);
    return comm.sum_cells([&](int i, int j, int k) { return std::abs(f1(i, j, k) - f0(i, j, k)) * g.cell_volume(i, j, k); });
  };
  const double d1 = change(2e-3), d2 = change(1e-3), d3 = change(1e-9);
  std::printf("continuity: D(2e-3)/2e-3 = %.6f, D(1e-3)/1e-3 = %.6f, D(1e-9)/1e-9 = %.6f m^2\n", d1 / 2e-3, d2 / 1e-3,
              d3 / 1e-9);
  // Linear: D(2δ)/D(δ) = 2 up to the O(δ²) curvature term (< 2 % for δ = 1e-3 on 2 cm cells).
  EXPECT_NEAR(d1 / d2, 2.0, 0.04);
  // The slope stays the same down to 1e-9 (a jump would make D(1e-9) ≫ 1e-9·slope); 1e-9 m
  // resolves the slope to ~1e-6 relative given ~1e-16 round-off per cell.
  EXPECT_NEAR((d3 / 1e-9) / (d2 / 1e-3), 1.0, 0.02);
  // The slope is bounded by ∮ |dir·n| dS over the moved box (+ rotation term) ≈ its surface.
  const double surface = 2 * (1.76 * 0.47 + 1.76 * 0.228 + 0.47 * 0.228);
  EXPECT_LT(d2 / 1e-3, surface);
}

TEST(Apertures, LabelsAndWallsOnKnownConfiguration) {
  // 2D grid 1 × 4 × 4 on [0,1]², solid below z = 0.4 (k = 0 solid, k = 1 has F_b = 0.4).
  const Grid g(Axis::uniform(1, 0, 1), Axis::uniform(4, 0, 1), Axis::uniform(4, 0, 1));
  const Comm comm(g);
  ConvexPiece slab;
  slab.planes = {{Vec3::UnitZ(), 0.4}};
  slab.bounds = Aabb{Vec3(-1, -1, -1), Vec3(2, 2, 0.4)};
  Apertures ap(g);
  compute_apertures(g, comm, {slab}, ap);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(ap.Fb(0, j, 0), 0.0);
    EXPECT_NEAR(ap.Fb(0, j, 1), 0.4, 1e-15);
    EXPECT_EQ(ap.Fb(0, j, 2), 1.0);
    EXPECT_EQ(ap.label(0, j, 0), kGeomX);
    EXPECT_EQ(ap.label(0, j, 1), kGeomB);  // F_b < 1/2 next to an F cell
    EXPECT_EQ(ap.label(0, j, 2), kGeomF);
    EXPECT_EQ(ap.label(0, j, 3), kGeomF);
    EXPECT_EQ(ap.Az(0, j, 0), 0.0);  // z = 0.25 under the solid
    EXPECT_EQ(ap.Az(0, j, 1), 1.0);  // z = 0.5 open
    EXPECT_EQ(ap.Az(0, j, -1), 0.0);  // bottom wall
    EXPECT_EQ(ap.Az(0, j, 3), 0.0);   // top wall
    EXPECT_EQ(ap.Ax(-1, j, 2), 0.0);  // x walls in 2D
    EXPECT_EQ(ap.Ax(0, j, 2), 0.0);
  }
  EXPECT_NEAR(ap.Ay(0, 1, 1), 0.4, 1e-15);  // open 0.1 of the 0.25 m high face
  EXPECT_EQ(ap.Ay(0, -1, 2), 0.0);          // y walls
  EXPECT_EQ(ap.Ay(0, 3, 2), 0.0);
  EXPECT_EQ(ap.Fb(0, -1, 2), 0.0);  // ghosts solid
  EXPECT_EQ(ap.label(0, 4, 2), kGeomX);
  // Periodic in y: edge faces open and ghosts wrapped.
  const Grid gp(Axis::uniform(1, 0, 1), Axis::uniform(4, 0, 1, true), Axis::uniform(4, 0, 1));
  const Comm cp(gp);
  Apertures app(gp);
  compute_apertures(gp, cp, {slab}, app);
  EXPECT_NEAR(app.Ay(0, -1, 1), 0.4, 1e-15);
  EXPECT_NEAR(app.Ay(0, 3, 1), 0.4, 1e-15);
  EXPECT_EQ(app.Ay(0, 3, 2), 1.0);
  EXPECT_NEAR(app.Fb(0, -1, 1), 0.4, 1e-15);
}

// Without static pieces (a hull in an open box): the builder's static face apertures are those
// of compute_apertures with no solid (1 inside, 0 on the walls), and a hull heaving through
// overlapping regions leaves bitwise the full recompute.
TEST(ApertureBuilder, NoStaticPiecesMatchesFullRecompute) {
  const Grid g(Axis::uniform(10, -1.0, 1.0, true), Axis::uniform(12, -0.6, 0.6), Axis::uniform(10, -0.5, 0.5));
  const Comm comm(g);
  const BoxHull hull(BoxHullParams{});
  ApertureBuilder builder(g, comm, {});
  Apertures st(g);
  compute_apertures(g, comm, {}, st);
  const Field* As[3] = {&st.Ax, &st.Ay, &st.Az};
  for (int d = 0; d < 3; ++d)
    for (int k = 0; k < g.nz(); ++k)
      for (int j = 0; j < g.ny(); ++j)
        for (int i = -1; i < g.nx(); ++i) {
          std::array<int, 3> idx{i, j, k};
          if (i < 0 && d != 0) continue;
          ASSERT_EQ(builder.static_face_aperture(d, idx), (*As[d])(i, j, k)) << "axis " << d;
        }
  for (int s = 0; s <= 8; ++s) {
    const double t = s / 8.0;
    std::vector<ConvexPiece> mv;
    hull.pieces_at(Vec3(0.9 * t, 0.05 * t, 0.02 * std::sin(6.0 * t)), Quat(Eigen::AngleAxisd(0.3 * t, Vec3::UnitX())), mv);
    const Apertures& ap = builder.update(mv);
    Apertures ref(g);
    compute_apertures(g, comm, mv, ref);
    for (std::size_t n = 0; n < g.size(); ++n) {
      ASSERT_EQ(ap.Fb[n], ref.Fb[n]) << "step " << s;
      ASSERT_EQ(ap.Ax[n], ref.Ax[n]) << "step " << s;
      ASSERT_EQ(ap.Ay[n], ref.Ay[n]) << "step " << s;
      ASSERT_EQ(ap.Az[n], ref.Az[n]) << "step " << s;
      ASSERT_EQ(ap.label[n], ref.label[n]) << "step " << s;
    }
  }
}

TEST(ApertureBuilder, MatchesFullRecomputeAlongAPath) {
  const CanalParams p = canal_2a_talus();
  const Canal canal(p);
  const Grid g = canal_grid(12, -1.2, 1.2, true);
  const Comm comm(g);
  const BoxHull hull(BoxHullParams{});
  std::vector<ConvexPiece> stat;
  canal.pieces(stat);
  ApertureBuilder builder(g, comm, stat);
  double worst = 0.0;
  std::size_t max_cells = 0;
  // A launch-like path: sliding off the quay, tilting, into the water, and back out.
  for (int s = 0; s <= 12; ++s) {
    const double t = s / 12.0;
    const Vec3 xg(0.1 * t, -0.1 + 0.9 * t, 0.19 - 0.25 * t);
    const Quat q(Eigen::AngleAxisd(0.5 * std::sin(3 * t), Vec3::UnitX()));
    std::vector<ConvexPiece> mv;
    hull.pieces_at(xg, q, mv);
    const Apertures& ap = builder.update(mv);
    max_cells = std::max(max_cells, builder.last_recomputed_cells());
    std::vector<ConvexPiece> all = stat;
    all.insert(all.end(), mv.begin(), mv.end());
    Apertures ref(g);
    compute_apertures(g, comm, all, ref);
    for (std::size_t n = 0; n < g.size(); ++n) {
      worst = std::max({worst, std::abs(ap.Fb[n] - ref.Fb[n]), std::abs(ap.Ax[n] - ref.Ax[n]),
                        std::abs(ap.Ay[n] - ref.Ay[n]), std::abs(ap.Az[n] - ref.Az[n])});
      ASSERT_EQ(ap.label[n], ref.label[n]) << "step " << s << " index " << n;
    }
  }
  // The hull moved away from its last box: updating with no hull gives the static apertures
  // (restored by re-clipping the static pieces, bitwise the full static computation), and the
  // builder's per-face static aperture is that computation's value on every face.
  Apertures st(g);
  compute_apertures(g, comm, stat, st);
  const Apertures& ap = builder.update({});
  for (std::size_t n = 0; n < g.size(); ++n) {
    ASSERT_EQ(ap.Fb[n], st.Fb[n]);
    ASSERT_EQ(ap.Ax[n], st.Ax[n]);
    ASSERT_EQ(ap.Ay[n], st.Ay[n]);
    ASSERT_EQ(ap.Az[n], st.Az[n]);
    ASSERT_EQ(ap.label[n], st.label[n]);
  }
  const Field* As[3] = {&st.Ax, &st.Ay, &st.Az};
  for (int d = 0; d < 3; ++d)
    for (int k = 0; k < g.nz(); ++k)
      for (int j = 0; j < g.ny(); ++j)
        for (int i = 0; i < g.nx(); ++i) {
          std::array<int, 3> idx{i, j, k};
          ASSERT_EQ(builder.static_face_aperture(d, idx), (*As[d])(i, j, k)) << "axis " << d;
          if (idx[static_cast<std::size_t>(d)] == 0) {
            idx[static_cast<std::size_t>(d)] = -1;
            ASSERT_EQ(builder.static_face_aperture(d, idx), d == 0 ? (*As[d])(-1, j, k) : d == 1 ? (*As[d])(i, -1, k) : (*As[d])(i, j, -1));
          }
        }
  std::printf("builder: max deviation %.2e, at most %zu of %zu cells recomputed\n", worst, max_cells, g.cells());
  EXPECT_EQ(worst, 0.0);  // the same arithmetic on the same cells
  EXPECT_LT(max_cells, g.cells());
}
