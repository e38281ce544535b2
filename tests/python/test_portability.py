"""The shipped binary needs only glibc (libc, libm, libpthread, libdl), libgcc_s and the
loader, and no glibc symbol newer than 2.17."""
import re
import shutil
import subprocess
import zipfile

import pytest

ALLOWED = {"libc.so.6", "libm.so.6", "libgcc_s.so.1", "ld-linux-x86-64.so.2", "libpthread.so.0", "libdl.so.2", "librt.so.1"}


@pytest.mark.skipif(shutil.which("objdump") is None or shutil.which("readelf") is None, reason="binutils missing")
def test_shipped_so_runs_on_glibc_2_17(default_fmu, tmp_path):
    so = tmp_path / "ffr_blade.so"
    so.write_bytes(zipfile.ZipFile(default_fmu).read("binaries/linux64/ffr_blade.so"))
    needed = set(re.findall(r"Shared library: \[([^\]]+)\]", subprocess.run(["readelf", "-d", str(so)], capture_output=True, text=True, check=True).stdout))
    assert needed <= ALLOWED, needed - ALLOWED
    syms = subprocess.run(["objdump", "-T", str(so)], capture_output=True, text=True, check=True).stdout
    versions = {tuple(int(x) for x in v.split(".")) for v in re.findall(r"GLIBC_([0-9.]+)", syms)}
    highest = max(versions)
    print("highest GLIBC_ symbol version required: %s; NEEDED: %s" % (".".join(map(str, highest)), sorted(needed)))
    assert highest <= (2, 17), highest
