// The Martin & Moyce (1952) dam break on the free-surface solver: setup (tank, column, free-slip
// walls, CFL time step) and the surge-front measurement.
#include "solver/surface/dam_break.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sl {

Grid DamBreak::tank_grid(const DamBreakOptions& opt) {
  const double a = opt.a, h = a / opt.cells_per_a;
  const int ny = 12 * opt.cells_per_a, nz = static_cast<int>(std::lround(4.4 * opt.cells_per_a));
  return Grid(Axis::uniform(opt.nx, 0.0, opt.nx * h), Axis::uniform(ny, 0.0, 12.0 * a), Axis::uniform(nz, 0.0, nz * h));
}

DamBreak::DamBreak(const DamBreakOptions& opt) : opt_(opt) {
  g_ = std::make_unique<Grid>(tank_grid(opt));
  comm_ = std::make_unique<Comm>(*g_);
  set_up();
}

#ifdef SIDELAUNCH_HAVE_MPI
DamBreak::DamBreak(const DamBreakOptions& opt, MPI_Comm comm) : opt_(opt) {
  int size = 1, rank = 0;
  MPI_Comm_size(comm, &size);
  MPI_Comm_rank(comm, &rank);
  const Grid whole = tank_grid(opt);
  const std::vector<int> bounds = slab_bounds(whole.nx(), size);
  g_ = std::make_unique<Grid>(slab_grid(whole, bounds, rank));
  comm_ = std::make_unique<Comm>(*g_, comm, bounds, false);
  set_up();
}
#endif

void DamBreak::set_up() {
  const DamBreakOptions& opt = opt_;
  const double a = opt.a, h = a / opt.cells_per_a;
  if (!(opt.column_x > 0.0 && opt.column_x <= 1.0))
    throw std::invalid_argument("dam break: column_x = " + std::to_string(opt.column_x) + " must be in (0, 1]");
  ap_ = std::make_unique<Apertures>(*g_);
  fill_open_box_apertures(*g_, *comm_, *ap_);
  FlowBoundary bc = FlowBoundary::walls(*comm_);
  for (auto& s : bc.side) s.kind = opt.no_slip ? SideKind::NoSlip : SideKind::FreeSlip;
  bc.at(0, 0).kind = bc.at(0, 1).kind = SideKind::FreeSlip;  // no x-dependence
  FluidProps fluid;
  FreeSurfaceOptions fo;
  fo.pressure_solver = opt.pressure_solver;
  fo.pressure.rel_tol = opt.rel_tol;
  fo.momentum.convection = opt.convection;
  fo.theta_min = opt.theta_min;
  flow_ = std::make_unique<FreeSurfaceFlow>(*g_, *comm_, *ap_, bc, fluid, fo);
  // the column: x from the wall to column_x of the tank (beyond the tank when it is the whole)
  const double lx = opt.nx * h;
  geo::Aabb col;
  col.lo = Vec3(-1.0, -1.0, -1.0);
  col.hi = Vec3(opt.column_x < 1.0 ? opt.column_x * lx : lx + 1.0, a, 2.0 * a);
  fill_water_boxes(*g_, *ap_, {col}, {}, flow_->vof());
  flow_->initialise();
  V0_ = water_volume(*g_, *comm_, flow_->vof());
  dt_max_ = opt.dt_max_factor * h / std::sqrt(9.81 * a);
}

double DamBreak::front(int gi, bool volume_measure) const {
  const int i = gi - comm_->x_offset();
  if (comm_->size() == 1) return front_of_column(i, volume_measure);
  // the owner measures, the others take its value (a front is >= 0)
  const bool mine = i >= 0 && i < g_->nx();
  return comm_->max(mine ? front_of_column(i, volume_measure) : -HUGE_VAL);
}

double DamBreak::front_of_column(int i, bool volume_measure) const {
  const Grid& g = *g_;
  const Field& F = flow_->vof().Fs;
  if (volume_measure) {
    double s = 0.0;
    for (int j = 0; j < g.ny(); ++j) s += F(i, j, 0) * g.y().h(j);
    return s;
  }
  if (F(i, 0, 0) < 0.5) return 0.0;
  for (int j = 1; j < g.ny(); ++j)
    if (F(i, j, 0) < 0.5) {
      const double w = (F(i, j - 1, 0) - 0.5) / (F(i, j - 1, 0) - F(i, j, 0));
      return g.y().centre(j - 1) + w * g.y().dc(j - 1);
    }
  return g.y().hi();
}

DamBreakSample DamBreak::sample() const {
  DamBreakSample s;
  s.t = flow_->time();
  s.T = s.t * std::sqrt(2.0 * 9.81 / opt_.a);
  s.Z = front(0) / opt_.a;
  s.Z_volume = front(0, true) / opt_.a;
  s.volume = water_volume(*g_, *comm_, flow_->vof());
  s.min_Fs = min_fraction(*g_, *comm_, flow_->vof());
  s.max_excess = max_excess(*g_, *comm_, *ap_, flow_->vof());
  s.iterations = last_iterations_;
  s.dt = last_dt_;
  return s;
}

DamBreakSample DamBreak::step() {
  const double dt = std::min(flow_->cfl_dt(opt_.cfl), dt_max_);
  const FreeSurfaceStats st = flow_->step(dt);
  last_stats_ = st;
  ++steps_;
  for (std::size_t q = 0; q < phase_total_.size(); ++q) phase_total_[q] += st.phase_seconds[q];
  last_iterations_ = st.pressure.iterations;
  last_dt_ = dt;
  DamBreakSample s;
  s.t = flow_->time();
  s.T = s.t * std::sqrt(2.0 * 9.81 / opt_.a);
  s.Z = front(0) / opt_.a;
  s.Z_volume = front(0, true) / opt_.a;
  s.volume = st.volume;
  s.min_Fs = st.min_Fs;
  s.max_excess = st.max_excess;
  s.iterations = st.pressure.iterations;
  s.dt = dt;
  return s;
}

}  // namespace sl
