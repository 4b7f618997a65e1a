"""Every HDF5 file given opens with h5py and its objects read: /usr/bin/python3 h5_open_all.py [--killed] F.h5...

A run output must show /status (state, t_reached) and every dataset must read; a checkpoint
must show its magic. Exits non-zero naming the first file that does not.

--killed: the run outputs are those of killed runs. A kill inside one of the run's flushes may
leave a dataset that references space the flush had not yet declared part of the file
(io/h5_output.hpp: "A kill during a flush itself is not covered"); such datasets are counted and
named, not failed. The file must still open and its /status read, and a checkpoint (written
under a temporary name and renamed) must always read in full.
"""
import sys

import h5py

killed = "--killed" in sys.argv[1:]
unreadable = []
for path in [a for a in sys.argv[1:] if a != "--killed"]:
    with h5py.File(path, "r") as f:
        n = 0
        checkpoint = "magic" in f
        def visit(name, obj):
            global n
            if isinstance(obj, h5py.Dataset):
                try:
                    obj[()]
                except OSError as e:
                    if checkpoint or not killed:
                        raise
                    unreadable.append("%s:/%s (%s)" % (path, name, e))
                    return
                n += 1
        f.visititems(visit)
        if checkpoint:
            what = bytes(f["magic"][()]).decode()
        else:
            st = f["status"].attrs
            what = "%s at t = %s" % (st["state"], st["t_reached"])
        print("h5_open_all: %s: %d datasets read, %s" % (path, n, what))
for u in unreadable:
    print("h5_open_all: unreadable after a kill inside a flush: %s" % u)
print("h5_open_all: ok; h5_unreadable_parts %d" % len(unreadable))
