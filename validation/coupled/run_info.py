"""What the coupled validations record of the run: the machine and the sidelaunch binary."""
import datetime
import os
import subprocess


def machine(load=False):
    """Usable cores (as nproc), the CPU model and, with load, the load average at the call."""
    cpu = subprocess.run("lscpu | grep 'Model name'", shell=True, capture_output=True, text=True).stdout.strip()
    s = f"nproc {len(os.sched_getaffinity(0))}, {' '.join(cpu.split())}"
    if load:  # wall times grow on a busy shared machine
        s += ", load average at the end " + ", ".join(f"{x:.1f}" for x in os.getloadavg())
    return s


def binary(exe):
    """Version line and build time of the binary, to tell which build the table is from."""
    v = subprocess.run([exe, "--version"], capture_output=True, text=True).stdout.strip()
    built = datetime.datetime.fromtimestamp(os.path.getmtime(exe), datetime.timezone.utc)
    return f"{v}, built {built:%Y-%m-%d %H:%M:%S} UTC"
