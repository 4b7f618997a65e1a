// The free-surface flow's state for checkpoints (FreeSurfaceFlow::save / load).
#include "geometry/hull.hpp"
#include "solver/surface/free_surface_flow.hpp"

#include <algorithm>
#include <stdexcept>

namespace sl {

namespace {

void put(Archive& a, const std::string& k, const Field& f) { a.num[k].assign(f.data(), f.data() + f.size()); }
void put(Archive& a, const std::string& k, const LabelField& f) { a.bytes[k].assign(f.data(), f.data() + f.size()); }
void put(Archive& a, const std::string& k, const BasicField<std::int32_t>& f) { a.ints[k].assign(f.data(), f.data() + f.size()); }

template <class T, class V>
void take(const V& v, BasicField<T>& f, const std::string& k) {
  if (v.size() != f.size()) throw std::runtime_error("checkpoint: " + k + " has " + std::to_string(v.size()) +
                                                     " values, the grid " + std::to_string(f.size()) + " (another grid?)");
  std::transform(v.begin(), v.end(), f.data(), [](auto x) { return static_cast<T>(x); });
}
void get(const Archive& a, const std::string& k, Field& f) { take(a.get_num(k), f, k); }
void get(const Archive& a, const std::string& k, LabelField& f) { take(a.get_bytes(k), f, k); }
void get(const Archive& a, const std::string& k, BasicField<std::int32_t>& f) { take(a.get_ints(k), f, k); }

}  // namespace

void FreeSurfaceFlow::save(Archive& a, const std::string& prefix) const {
  const std::string p = prefix;
  put(a, p + "u", s_.u);
  put(a, p + "v", s_.v);
  put(a, p + "w", s_.w);
  put(a, p + "p", s_.p);
  a.num[p + "t"] = {s_.t};
  put(a, p + "Fs", vof_.Fs);
  put(a, p + "c", vof_.c);
  put(a, p + "plane_id", vof_.plane_id);
  std::vector<double> planes;
  planes.reserve(4 * vof_.planes.size());
  for (const auto& q : vof_.planes) planes.insert(planes.end(), {q.n[0], q.n[1], q.n[2], q.alpha});
  a.num[p + "planes"] = std::move(planes);
  put(a, p + "cell_label", vof_.cell_label);
  a.ints[p + "vof_flags"] = {vof_.step_parity, vof_.planes_current ? 1 : 0};
  put(a, p + "mask_x", mask_.x);
  put(a, p + "mask_y", mask_.y);
  put(a, p + "mask_z", mask_.z);
  put(a, p + "pcell", pcell_);
  if (kappa_.size() > 0) put(a, p + "kappa", kappa_);
  a.num[p + "body"] = {body_.x.x(), body_.x.y(), body_.x.z(), body_.q.w(), body_.q.x(), body_.q.y(), body_.q.z(),
                       body_.v.x(), body_.v.y(), body_.v.z(), body_.omega.x(), body_.omega.y(), body_.omega.z()};
  // The filter history in cell order (the map's own order is not part of the state).
  std::vector<std::size_t> cells;
  for (const auto& [c, h] : p_hist_) cells.push_back(c);
  std::sort(cells.begin(), cells.end());
  std::vector<std::int64_t> hc;
  std::vector<double> hv;
  for (std::size_t c : cells) {
    hc.push_back(static_cast<std::int64_t>(c));
    hv.insert(hv.end(), {p_hist_.at(c)[0], p_hist_.at(c)[1]});
  }
  a.ints[p + "p_hist_cells"] = hc;
  a.num[p + "p_hist"] = hv;
  std::vector<std::int64_t> cc;
  std::vector<double> cv;
  for (const auto& [c, v] : carried_) {
    cc.push_back(static_cast<std::int64_t>(c));
    cv.push_back(v);
  }
  a.ints[p + "carried_cells"] = cc;
  a.num[p + "carried"] = cv;
  for (std::size_t i = 0; i < probe_stats_.size(); ++i) {
    const ProbeStats& q = probe_stats_[i];
    a.num[p + "probe_" + std::to_string(i)] = {q.last, q.min, q.max, q.sum, static_cast<double>(q.count)};
  }
}

void FreeSurfaceFlow::load(const Archive& a, const std::string& prefix) {
  const std::string p = prefix;
  get(a, p + "u", s_.u);
  get(a, p + "v", s_.v);
  get(a, p + "w", s_.w);
  get(a, p + "p", s_.p);
  s_.t = a.scalar(p + "t");
  get(a, p + "Fs", vof_.Fs);
  get(a, p + "c", vof_.c);
  get(a, p + "plane_id", vof_.plane_id);
  const std::vector<double>& planes = a.get_num(p + "planes");
  if (planes.size() % 4 != 0) throw std::runtime_error("checkpoint: PLIC planes of the wrong size");
  vof_.planes.resize(planes.size() / 4);
  for (std::size_t i = 0; i < vof_.planes.size(); ++i)
    vof_.planes[i] = vof::PlicPlane{{planes[4 * i], planes[4 * i + 1], planes[4 * i + 2]}, planes[4 * i + 3]};
  get(a, p + "cell_label", vof_.cell_label);
  const std::vector<std::int64_t>& vf = a.get_ints(p + "vof_flags");
  if (vf.size() != 2) throw std::runtime_error("checkpoint: VOF flags of the wrong size");
  vof_.step_parity = static_cast<int>(vf[0]);
  vof_.planes_current = vf[1] != 0;
  get(a, p + "mask_x", mask_.x);
  get(a, p + "mask_y", mask_.y);
  get(a, p + "mask_z", mask_.z);
  get(a, p + "pcell", pcell_);
  if (kappa_.size() > 0) get(a, p + "kappa", kappa_);
  const std::vector<double>& b = a.get_num(p + "body");
  if (b.size() != 13) throw std::runtime_error("checkpoint: body state of the wrong size");
  body_.x = Vec3(b[0], b[1], b[2]);
  body_.q = Quat(b[3], b[4], b[5], b[6]);
  body_.v = Vec3(b[7], b[8], b[9]);
  body_.omega = Vec3(b[10], b[11], b[12]);
  if (builder_) {
    // The apertures at the saved pose: the builder restores the static values where the start
    // pose was and re-clips around this one, as the uninterrupted run's last placement did.
    std::vector<geo::ConvexPiece> moving;
    for (std::size_t q = 0; q < body_geom_.pieces.size(); ++q)
      moving.push_back(geo::transform_piece(body_geom_.pieces[q], body_geom_.vertices[q], body_.x, body_.q));
    builder_->update(moving);
    pieces_now_ = builder_->static_pieces();
    pieces_now_.insert(pieces_now_.end(), moving.begin(), moving.end());
  }
  const std::vector<std::int64_t>& hc = a.get_ints(p + "p_hist_cells");
  const std::vector<double>& hv = a.get_num(p + "p_hist");
  if (hv.size() != 2 * hc.size()) throw std::runtime_error("checkpoint: pressure-filter history of the wrong size");
  p_hist_.clear();
  for (std::size_t i = 0; i < hc.size(); ++i) p_hist_[static_cast<std::size_t>(hc[i])] = {hv[2 * i], hv[2 * i + 1]};
  const std::vector<std::int64_t>& cc = a.get_ints(p + "carried_cells");
  const std::vector<double>& cv = a.get_num(p + "carried");
  if (cv.size() != cc.size()) throw std::runtime_error("checkpoint: carried volumes of the wrong size");
  carried_.clear();
  for (std::size_t i = 0; i < cc.size(); ++i) carried_.push_back({static_cast<std::size_t>(cc[i]), cv[i]});
  for (std::size_t i = 0; i < probe_stats_.size(); ++i) {
    const std::vector<double>& q = a.get_num(p + "probe_" + std::to_string(i));
    if (q.size() != 5) throw std::runtime_error("checkpoint: probe record of the wrong size");
    probe_stats_[i] = {q[0], q[1], q[2], q[3], static_cast<long>(q[4])};
  }
}

}  // namespace sl
