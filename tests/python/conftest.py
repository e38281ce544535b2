"""Fixtures: the packaged default FMU and FMUs built on the fly with `ffr-blade package`."""
import os
import subprocess

import pytest

ROOT = os.environ.get("FFR_BLADE_ROOT", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
CLI = os.path.join(ROOT, "target", "release", "ffr-blade")


def shipped_binary():
    """The binary packaging/build-fmu.sh packages: the host build."""
    return os.path.join(ROOT, "target", "release", "libffr_blade.so")


def package(tmp_path, blade=None, stations=None, name="blade.fmu"):
    out = os.path.join(str(tmp_path), name)
    cmd = [CLI, "package", "--binary", shipped_binary(), "--out", out]
    if blade:
        cmd.insert(2, blade)
    if stations:
        cmd += ["--stations", str(stations)]
    subprocess.run(cmd, check=True, capture_output=True)
    return out


@pytest.fixture(scope="session")
def default_fmu():
    path = os.path.join(ROOT, "target", "fmu", "ffr_blade.fmu")
    assert os.path.exists(path), "build it first: bash packaging/build-fmu.sh"
    return path


@pytest.fixture(scope="session")
def release_fmu():
    """The portable FMU of packaging/release.sh (glibc 2.17); packaging/test.sh builds it."""
    path = os.path.join(ROOT, "target", "fmu", "release", "ffr_blade.fmu")
    if not os.path.exists(path):
        pytest.skip("no release FMU: run bash packaging/release.sh (packaging/test.sh does)")
    return path


@pytest.fixture(scope="session")
def uniform_fmu(tmp_path_factory):
    return package(tmp_path_factory.mktemp("uniform"), os.path.join(ROOT, "tests", "fixtures", "fmu_uniform.toml"))
