// `sidelaunch plot` (app/plot_cmd.hpp).
#include "app/plot_cmd.hpp"

#include "app/exit_codes.hpp"
#include "app/python_plot.hpp"

#include <filesystem>
#include <iostream>
#include <sstream>

namespace sl {

namespace fs = std::filesystem;

namespace {

// argv: out prefix, reference CSV ("" for none), times ("" or comma list), main h5, compared h5...
constexpr const char* kPlot = R"py(
import sys, csv, os
import numpy as np
import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
prefix, ref, times, files = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
def label(path, f):
    m = f["metadata"].attrs
    model = m.get("model", b"?"); model = model.decode() if isinstance(model, bytes) else model
    grid = m.get("grid", b""); grid = grid.decode() if isinstance(grid, bytes) else grid
    return "%s (%s%s)" % (os.path.basename(path), model, ", " + grid.split(",")[0] if model != "hydrostatic" else "")
runs = []
for p in files:
    f = h5py.File(p, "r")
    runs.append((p, f, label(p, f)))
main = runs[0][1]
ts = main["timeseries"]
wrote = []
if "y_G_thesis" in ts:
    fig, axs = plt.subplots(2, 2, figsize=(11, 7.5))
    panels = [("y_G_thesis", "y_G [m] (from the quay edge, toward the water)", "y_G"),
              ("z_G_thesis", "z_G [m] (below the quay edge, thesis frame)", "z_G"),
              ("phi_G_thesis", "heel phi_G [rad] (toward the water +)", "phi_G")]
    styles = ["k-", "b--", "g-.", "m:", "c-"]
    rrows = []
    if ref:
        rrows = list(csv.DictReader(open(ref)))
    for ax, (col, lab, refcol) in zip([axs[0][0], axs[0][1], axs[1][0]], panels):
        for k, (p, f, name) in enumerate(runs):
            t = f["timeseries"]
            if col in t: ax.plot(t["t"][:], t[col][:], styles[k % len(styles)], lw=1.3, label=name)
        if rrows and refcol in rrows[0]:
            ax.plot([float(r["t"]) for r in rrows], [float(r[refcol]) for r in rrows], "ro", ms=3, label="reference " + os.path.basename(ref))
        ax.set_xlabel("t [s]"); ax.set_ylabel(lab); ax.grid(alpha=0.3); ax.legend(fontsize=7)
    ax = axs[1][1]
    for k, (p, f, name) in enumerate(runs):
        t = f["timeseries"]
        if "left_chine_y" in t:
            ax.plot(t["left_chine_y"][:], t["left_chine_z"][:], styles[k % len(styles)], lw=1.2, label=name + ": quay-side chine")
            ax.plot(t["right_chine_y"][:], t["right_chine_z"][:], styles[k % len(styles)], lw=0.6, alpha=0.6, label=name + ": far chine")
    ax.axvline(0.0, color="0.4", lw=0.8); ax.axhline(0.0, color="0.4", lw=0.8)
    ax.invert_yaxis()
    ax.set_xlabel("chine y [m] from the quay edge"); ax.set_ylabel("chine z [m] below the quay edge")
    ax.set_title("chine paths (thesis frame, z down)", fontsize=9); ax.grid(alpha=0.3); ax.legend(fontsize=6)
    title = main["metadata"].attrs.get("title", b""); title = title.decode() if isinstance(title, bytes) else title
    fig.suptitle(runs[0][2] + (": " + title if title else ""), fontsize=10)
    fig.tight_layout(); out = prefix + "launch.png"; fig.savefig(out, dpi=110); plt.close(fig); wrote.append(out)
if times and "fields" in main:
    g = main["grid"]; y = g["y"][:]; z = g["z"][:]
    snaps = [(float(main["fields"][k].attrs["time"]), k) for k in main["fields"]]
    for tt in [float(x) for x in times.split(",")]:
        ts_, key = min(snaps, key=lambda s: abs(s[0] - tt))
        grp = main["fields"][key]
        if "F_s" not in grp and "F_b" not in grp:
            print("sidelaunch: plot: snapshot %s has neither F_s nor F_b (output.fields)" % key); continue
        nx = grp[list(grp.keys())[0]].shape[2]; i = nx // 2
        fig, ax = plt.subplots(figsize=(10, 3.6))
        if "F_s" in grp:
            m = ax.pcolormesh(y, z, grp["F_s"][:, :, i], cmap="Blues", vmin=0, vmax=1, shading="flat")
            fig.colorbar(m, ax=ax, label="F_s (water fraction)")
        else:
            ax.text(0.5, 0.95, "no F_s in this output (the hydrostatic model has no flow)", transform=ax.transAxes, ha="center", fontsize=8)
        if "F_b" in grp:
            fb = grp["F_b"][:, :, i]
            yc, zc = 0.5 * (y[1:] + y[:-1]), 0.5 * (z[1:] + z[:-1])
            ax.contour(yc, zc, fb, levels=[0.5], colors="k", linewidths=1.2)
        ax.set_aspect("equal"); ax.set_xlabel("y [m]"); ax.set_ylabel("z [m]")
        ax.set_title("t = %.3f s (snapshot %s)%s; black: solids (F_b = 1/2)" % (ts_, key, "" if nx == 1 else ", section x index %d" % i), fontsize=9)
        fig.tight_layout(); out = "%sfield_t%.3f.png" % (prefix, ts_); fig.savefig(out, dpi=110); plt.close(fig); wrote.append(out)
for w in wrote: print("sidelaunch: plot: wrote " + w)
if not wrote: print("sidelaunch: plot: nothing to plot (no launch time series and no --times)")
)py";

// The run's HDF5 file in a folder (the one <stem>.h5), or the file itself.
std::string find_h5(const std::string& where, const std::string& stem, std::string& err) {
  std::error_code ec;
  if (fs::is_regular_file(where, ec)) return where;
  if (!fs::is_directory(where, ec)) {
    err = where + ": no such run folder or file";
    return "";
  }
  if (!stem.empty()) {
    const fs::path p = fs::path(where) / (stem + ".h5");
    if (!fs::exists(p)) err = p.string() + ": no such file";
    return fs::exists(p) ? p.string() : "";
  }
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(where, ec))
    if (e.path().extension() == ".h5" && e.path().filename().string().find(".checkpoint") == std::string::npos)
      found.push_back(e.path().string());
  if (found.size() != 1) {
    err = where + (found.empty() ? ": no run output (.h5) in it" : ": several .h5 files; choose one with --stem");
    return "";
  }
  return found.front();
}

}  // namespace

int run_plot(const PlotOptions& opt) {
  std::string err;
  std::vector<std::string> args;
  const std::string main = find_h5(opt.dir, opt.stem, err);
  if (main.empty()) {
    std::cerr << "sidelaunch: error: plot: " << err << "\n";
    return kExitInput;
  }
  const std::string out = opt.out_dir.empty() ? fs::path(main).parent_path().string() : opt.out_dir;
  std::error_code ec;
  fs::create_directories(out.empty() ? "." : out, ec);
  if (!opt.reference.empty() && !fs::is_regular_file(opt.reference, ec)) {
    std::cerr << "sidelaunch: error: plot: --reference " << opt.reference << ": no such file\n";
    return kExitInput;
  }
  std::ostringstream times;
  for (std::size_t i = 0; i < opt.times.size(); ++i) times << (i ? "," : "") << opt.times[i];
  args = {(fs::path(out.empty() ? "." : out) / (fs::path(main).stem().string() + "_")).string(), opt.reference, times.str(), main};
  for (const auto& c : opt.compare) {
    const std::string h = find_h5(c, "", err);
    if (h.empty()) {
      std::cerr << "sidelaunch: error: plot: --compare " << err << "\n";
      return kExitInput;
    }
    args.push_back(h);
  }
  const std::string why = run_python_plot(kPlot, args);
  if (!why.empty()) {
    std::cerr << "sidelaunch: plot failed: " << why << "\n";
    return kExitInternal;
  }
  return kExitOk;
}

}  // namespace sl
