"""First use against warm use: wall time with an empty numba cache, then with the cache filled.

Runs, each in a fresh Python process from the repository root:

- ``geometry``: ``import ancf`` and the README's geometry tour (its first python block);
- ``static``: ``import ancf`` and the README's mechanics tour up to its first static solve
  (the second python block without the eigen analysis);
- ``mechanics``: ``import ancf`` and the README's mechanics tour (the first static solve and
  an eigen solve, its second python block);
- ``job``: the main job, ``python -m contact.cli run --quiet`` on the built-in default track;
- ``suite`` (only with ``--suite``): ``python -m pytest -q``.

Each case gets its own new, empty ``NUMBA_CACHE_DIR`` and runs once (cold: it compiles all it
needs) and once more (warm). Interpreter start-up and imports are included. Run by hand: ``python benchmarks/bench_cold_start.py [--cases geometry job]``.
``--repeat N`` times N such pairs per case, each with a new cache, and reports each pair and
the medians: on a machine whose speed drifts over minutes the ratio of a pair taken back to
back is the robust figure.
``--profile CASE`` instead runs one cold ``CASE`` under numba's compile-event recorder and lists
each kernel's own compile time and number of compiles (its specialisations).
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TARGETS = {"geometry": 5.0, "static": 10.0, "mechanics": 10.0, "job": 60.0}


def _tour_script(block: int, stop: str | None = None) -> str:
    blocks = re.findall(r"```python\n(.*?)```", (ROOT / "README.md").read_text(), re.S)
    text = blocks[block]
    if stop is not None:  # up to the first line containing ``stop``
        text = text[: text.index(stop)]
        text = text[: text.rindex("\n") + 1]
    return "import ancf\n" + text


def _command(case: str, out: Path) -> list[str]:
    if case == "geometry":
        return [sys.executable, "-c", _tour_script(0)]
    if case == "static":
        return [sys.executable, "-c", _tour_script(1, stop="ancf.eigen")]
    if case == "mechanics":
        return [sys.executable, "-c", _tour_script(1)]
    if case == "job":
        return [sys.executable, "-m", "contact.cli", "run", "--quiet", "--out", str(out)]
    return [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"]


def _cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _timed(cmd: list[str], env: dict, cwd: Path) -> tuple[float, float]:
    """Wall time and CPU time (s) of one run of ``cmd``."""
    c0 = _cpu()
    t0 = time.perf_counter()
    res = subprocess.run(cmd, env=env, cwd=cwd, stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    dt = time.perf_counter() - t0
    if res.returncode != 0:
        raise SystemExit(f"{cmd[:3]} failed ({res.returncode}):\n{res.stderr[-2000:]}")
    return dt, _cpu() - c0


#: run in a child process by ``--profile``: the case under numba's compile-event recorder,
#: then each kernel's own compile time (its callees' compiles subtracted) and its number of
#: compiles (specialisations, nested ones included)
_PROFILER = r"""
import collections, contextlib, io, sys
from numba.core.event import install_recorder
case, code = sys.argv[1], sys.argv[2]
with install_recorder("numba:compile") as rec, contextlib.redirect_stdout(io.StringIO()):
    if case == "suite":
        import pytest
        pytest.main(["-q", "-p", "no:cacheprovider"])
    else:
        exec(compile(code, "<case>", "exec"), {"__name__": "__main__"})
stack, own, count = [], collections.Counter(), collections.Counter()
for ts, ev in rec.buffer:
    f = ev.data["dispatcher"].py_func
    if ev.is_start:
        stack.append([f.__module__ + "." + f.__qualname__, ts, 0.0])
    else:
        key, t0, inner = stack.pop()
        own[key] += ts - t0 - inner
        count[key] += 1
        if stack:
            stack[-1][2] += ts - t0
mods = collections.Counter()
for k, v in own.items():
    mods[k.rsplit(".", 1)[0]] += v
print(f"compile time {sum(own.values()):.1f} s; by module:")
for m, v in mods.most_common(8):
    print(f"  {v:7.2f} s  {m}")
print("by kernel (own time, compiles):")
for k, v in own.most_common(25):
    print(f"  {v:7.2f} s  x{count[k]:<3d} {k}")
"""


def profile(case: str) -> None:
    """Print where the compile time of one cold run of ``case`` goes."""
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, NUMBA_CACHE_DIR=str(Path(tmp) / "numba"),
                   PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""),
                   MPLBACKEND="Agg")
        code = ""
        if case in ("geometry", "static", "mechanics"):
            code = _command(case, Path(tmp))[2]
        elif case == "job":
            code = ("import sys\nfrom contact.cli import main\n"
                    f"main(['run', '--quiet', '--out', {str(Path(tmp) / 'out')!r}])")
        subprocess.run([sys.executable, "-c", _PROFILER, case, code], env=env,
                       cwd=ROOT if case == "suite" else tmp, check=True)


def main(cases: list[str], repeat: int = 1) -> dict[str, list]:
    """``repeat`` pairs of cold and warm (wall, CPU) times (s) of each case, each pair with its
    own new cache."""
    if repeat < 1:
        raise SystemExit(f"--repeat must be at least 1, got {repeat}")
    out: dict = {}
    for case in cases:
        out[case] = []
        for _ in range(repeat):
            with tempfile.TemporaryDirectory() as tmp:
                env = dict(os.environ, NUMBA_CACHE_DIR=str(Path(tmp) / "numba"),
                           PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""),
                           MPLBACKEND="Agg")
                work = Path(tmp) / "work"
                work.mkdir()
                cmd = _command(case, work / "out")
                cwd = ROOT if case == "suite" else work
                out[case].append((_timed(cmd, env, cwd), _timed(cmd, env, cwd)))
    return out


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cases", nargs="+", choices=("geometry", "static", "mechanics", "job"),
                    default=["geometry", "static", "mechanics", "job"],
                    help="cases to time (default: geometry static mechanics job)")
    ap.add_argument("--suite", action="store_true",
                    help="also time the test suite cold and warm (several minutes; default off)")
    ap.add_argument("--repeat", type=int, default=1,
                    help="cold/warm pairs per case, each with a new cache; the medians are "
                         "reported too (default 1)")
    ap.add_argument("--profile", choices=("geometry", "static", "mechanics", "job", "suite"),
                    help="instead of timing, one cold run of this case with the compile time "
                         "of each kernel and its number of compiles (default: off)")
    args = ap.parse_args()
    if args.profile:
        profile(args.profile)
        raise SystemExit(0)
    cases = list(args.cases) + (["suite"] if args.suite else [])
    print(f"cores: {os.cpu_count()}, load average: {os.getloadavg()[0]:.1f}")
    for case, pairs in main(cases, args.repeat).items():
        target = f"  (target cold <= {TARGETS[case]:g} s)" if case in TARGETS else ""
        for (cold, cold_cpu), (warm, warm_cpu) in pairs:
            print(f"{case:>10}: cold {cold:7.1f} s (CPU {cold_cpu:5.1f} s)   warm {warm:6.1f} s "
                  f"(CPU {warm_cpu:5.1f} s)   ratio {cold / warm:5.2f}{target}")
        if len(pairs) > 1:
            colds = [c[0] for c, _ in pairs]
            ratios = [c[0] / w[0] for c, w in pairs]
            print(f"{case:>10}: median of {len(pairs)}: cold {statistics.median(colds):7.1f} s, "
                  f"ratio {statistics.median(ratios):5.2f} (range {min(ratios):.2f}-"
                  f"{max(ratios):.2f})")
