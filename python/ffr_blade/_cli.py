"""The `ffr-blade` command of the wheel: the library's own command line."""
import sys

from . import _ffr_blade


def main() -> None:
    args = ["ffr-blade"] + sys.argv[1:]
    if len(args) > 1 and args[1] == "sweep":  # the Dask sweep is Python's (ffr_blade.sweep)
        from .sweeps import main as sweep
        sys.exit(sweep(args[2:]))
    if len(args) > 1 and args[1] == "package" and "--binary" not in args:
        try:
            from . import _fmu_binary
            args += ["--binary", _fmu_binary()]
        except FileNotFoundError:
            pass
    sys.exit(_ffr_blade._run_cli(args))
