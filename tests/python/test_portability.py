"""The release binary (packaging/release.sh) needs only glibc (libc, libm, libpthread, libdl),
libgcc_s and the loader, and no glibc symbol newer than 2.17; and it computes what the host
build computes."""
import re
import shutil
import subprocess
import zipfile

import pytest

ALLOWED = {"libc.so.6", "libm.so.6", "libgcc_s.so.1", "ld-linux-x86-64.so.2", "libpthread.so.0", "libdl.so.2", "librt.so.1"}


@pytest.mark.skipif(shutil.which("objdump") is None or shutil.which("readelf") is None, reason="binutils missing")
def test_shipped_so_runs_on_glibc_2_17(release_fmu, tmp_path):
    so = tmp_path / "ffr_blade.so"
    so.write_bytes(zipfile.ZipFile(release_fmu).read("binaries/linux64/ffr_blade.so"))
    needed = set(re.findall(r"Shared library: \[([^\]]+)\]", subprocess.run(["readelf", "-d", str(so)], capture_output=True, text=True, check=True).stdout))
    assert needed <= ALLOWED, needed - ALLOWED
    syms = subprocess.run(["objdump", "-T", str(so)], capture_output=True, text=True, check=True).stdout
    versions = {tuple(int(x) for x in v.split(".")) for v in re.findall(r"GLIBC_([0-9.]+)", syms)}
    highest = max(versions)
    print("highest GLIBC_ symbol version required: %s; NEEDED: %s" % (".".join(map(str, highest)), sorted(needed)))
    assert highest <= (2, 17), highest


def test_release_and_host_builds_agree(release_fmu, default_fmu):
    import fmpy
    import numpy as np
    t = np.array([0.0, 0.3])
    u = np.array([(x, 44.4, 1000.0) for x in t], dtype=[("time", float), ("rotor.speed", float), ("aero[10].force[3]", float)])
    run = lambda f: fmpy.simulate_fmu(f, stop_time=0.3, output_interval=1e-3, input=u, start_values={"hub.frame": 2}, output=["root.force[1]", "tip.disp[3]"])
    a, b = run(release_fmu), run(default_fmu)
    for name in ("root.force[1]", "tip.disp[3]"):
        peak = np.abs(b[name]).max()
        diff = np.abs(a[name] - b[name]).max()
        print("%s: release vs host build, max |diff| / peak = %.1e" % (name, diff / peak))
        assert diff <= 1e-12 * peak
