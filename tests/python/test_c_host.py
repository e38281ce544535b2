"""A C importer (tests/c_host/host.c) loads the packaged binary with dlopen and drives the
whole API, error paths and state functions included; then the same under valgrind."""
import os
import shutil
import subprocess
import zipfile

import fmpy
import pytest

from conftest import ROOT


@pytest.fixture(scope="module")
def host(tmp_path_factory, default_fmu):
    d = tmp_path_factory.mktemp("chost")
    exe = str(d / "host")
    subprocess.run(["cc", "-O1", "-g", "-Wall", "-Werror", "-o", exe, os.path.join(ROOT, "tests", "c_host", "host.c"), "-ldl", "-lm"], check=True)
    unz = str(d / "fmu")
    zipfile.ZipFile(default_fmu).extractall(unz)
    md = fmpy.read_model_description(default_fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    args = [os.path.join(unz, "binaries", "linux64", "ffr_blade.so"), md.guid, "file://" + os.path.join(unz, "resources"),
            str(vr["hub.omega[3]"]), str(vr["root.force[1]"]), str(vr["tip.disp[3]"]), str(vr["aero[1].force[3]"])]
    return exe, args


def test_c_host_drives_the_api(host):
    exe, args = host
    r = subprocess.run([exe] + args, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-3000:]
    assert r.stdout.strip() == "OK"
    assert "Illegal call sequence" in r.stderr and "unknown value reference" in r.stderr


@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind not installed")
def test_c_host_under_valgrind(host):
    exe, args = host
    r = subprocess.run(["valgrind", "--error-exitcode=99", "--leak-check=full", "--errors-for-leak-kinds=definite,indirect",
                        "--show-leak-kinds=definite,indirect", exe] + args, capture_output=True, text=True)
    summary = [l for l in r.stderr.splitlines() if "ERROR SUMMARY" in l or "definitely lost" in l or "indirectly lost" in l]
    print("\n".join(summary))
    assert r.returncode == 0, r.stderr[-4000:]
    assert any("ERROR SUMMARY: 0 errors" in l for l in summary), summary
