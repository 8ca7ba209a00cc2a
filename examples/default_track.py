"""The built-in default track: alignment, both rails as ANCF meshes, surfaces, exports.
====================================================================================

The track is the one the main job will run (:func:`track.scenarios.default_alignment`):
tangent, clothoid spiral with a linear cant ramp, circular curve (R 600 m, 120 mm cant on the
outer (right) rail), spiral back and tangent, on a 0.5 % grade with a parabolic vertical
curve. The script builds the alignment with :mod:`track`, the right and left rails as their own space curves, their relative pitch, both
rails as C2-constrained cubic ANCF meshes (nodes at every design joint, kinks kept at the
cant ramp ends) checked against their exact B-splines and against the exact rails, and the
60E1 rail surfaces swept along them.

``python examples/default_track.py [--out DIR]`` prints a summary and writes to ``DIR``
(default ``ancf-rail-out``): ``rails.csv`` (stations, rail positions, relative pitch,
cant), ``left_rail.stl`` / ``right_rail.glb`` surface meshes and, with matplotlib, plots.
``main()`` returns the key numbers without writing anything.
"""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path

import numpy as np

import ancf
import track
from track import RailPair, RailProfile
from track.scenarios import default_alignment
from track.surface import rail_surfaces

def main(element_length: float = 5.0) -> dict:
    """Mesh the default track's rails; return lengths, mesh errors and the relative pitch."""
    al = default_alignment()
    pair = RailPair(al)
    u = np.linspace(0.0, al.length, 2001)
    meshes = pair.to_ancf(element_length=element_length, order=3, c2=True)
    splines = {side: ancf.to_bspline(m) for side, m in meshes.items()}
    out = {"length": al.length, "stations": u}
    for side, rail in (("left", pair.left), ("right", pair.right)):
        m = meshes[side]
        xs = np.linspace(m.x[0], m.x[-1], 20 * m.n_elements + 1)
        err = rail.mesh_error(m)
        out[side] = dict(
            elements=m.n_elements,
            joints=int(m.joints.size),
            spline_vs_mesh=float(np.abs(splines[side](xs) - m.evaluate(xs)).max()),
            position_error=err["position"],
            tangent_error=err["tangent"],
            curvature_error=err["curvature"],
            rail_length=float(m.length()),
        )
    pitch = pair.relative_pitch(u)
    out["relative_pitch"] = pitch
    out["max_relative_pitch"] = float(np.abs(pitch).max())
    # small-bank estimate in the spiral: the cant gradient (Marquis et al., ASME JCND 5(1)
    # 2010: relative pitch b (phi' + psi' sin theta), phi' ~ cant gradient / b)
    spiral = al.horizontal[1]
    cant_end = al.cant(spiral.length + al.horizontal[0].length)
    out["cant_gradient"] = float(cant_end[1] - cant_end[0]) / spiral.length
    out["positions"] = {"left": pair.left.position(u), "right": pair.right.position(u)}
    return out


def _write_atomic(path: Path, data: bytes) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    with os.fdopen(fd, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


def write_outputs(res: dict, out_dir: Path) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    al = default_alignment()
    pair = RailPair(al)
    u = res["stations"]
    L, R = res["positions"]["left"], res["positions"]["right"]
    cant = al.cant(u)
    rows = np.column_stack([u, L, R, res["relative_pitch"], cant])
    header = "station,left_x,left_y,left_z,right_x,right_y,right_z,relative_pitch,cant_left,cant_right"
    lines = [header] + [",".join(f"{v:.9g}" for v in r) for r in rows]
    written = [out_dir / "rails.csv"]
    _write_atomic(written[0], ("\n".join(lines) + "\n").encode())
    surfaces = rail_surfaces(pair, RailProfile.uic60(inclination="1:40"))
    us = np.linspace(0.0, al.length, 581)
    for side, ext in (("left", "stl"), ("right", "glb")):
        mesh = surfaces[side].to_trimesh(us)
        path = out_dir / f"{side}_rail.{ext}"
        _write_atomic(path, mesh.export(file_type=ext))
        written.append(path)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot written (pip install ancf-rail[plot])")
        return written
    fig, ax = plt.subplots(3, 1, figsize=(8, 9))
    ax[0].plot(L[:, 0], L[:, 1], label="left rail")
    ax[0].plot(R[:, 0], R[:, 1], label="right rail")
    ax[0].set_aspect("equal", adjustable="datalim")
    ax[0].set_title("plan")
    ax[0].set_xlabel("x [m]")
    ax[0].set_ylabel("y [m]")
    ax[0].legend()
    ax[1].plot(u, 1e3 * al.curvature(u), color="C0", label="curvature")
    ax[1].set_ylabel("curvature [1/km]", color="C0")
    twin = ax[1].twinx()
    twin.plot(u, 1e3 * (cant[:, 1] - cant[:, 0]), color="C1", label="cant")
    ax[1].set_xlabel("station [m]")
    ax[1].legend(loc="upper left")
    twin.legend(loc="upper right")
    twin.set_ylabel("cant D_R - D_L [mm]", color="C1")
    ax[2].plot(u, 1e3 * res["relative_pitch"], label="beta_L - beta_R")
    ax[2].legend()
    ax[2].set_ylabel("relative rail pitch [mrad]")
    ax[2].set_xlabel("station [m]")
    fig.tight_layout()
    path = out_dir / "track.png"
    fig.savefig(path.with_suffix(".tmp.png"), dpi=110)
    os.replace(path.with_suffix(".tmp.png"), path)
    written.append(path)
    return written


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description="Default track: rails as ANCF meshes and surfaces")
    ap.add_argument("--out", default="ancf-rail-out",
                    help="output folder (default ancf-rail-out)")
    ap.add_argument("--element-length", type=float, default=5.0,
                    help="target ANCF element length in m (default 5.0)")
    args = ap.parse_args()
    res = main(args.element_length)
    print(f"default track, {res['length']:.1f} m; track package {track.__name__}")
    print(f"{'rail':<6} {'elements':>8} {'joints':>6} {'pos err [m]':>11} {'tan err':>9} "
          f"{'kappa err':>9} {'|spline-mesh|':>13} {'length [m]':>10}")
    for side in ("left", "right"):
        r = res[side]
        print(f"{side:<6} {r['elements']:8d} {r['joints']:6d} {r['position_error']:11.2e} "
              f"{r['tangent_error']:9.2e} {r['curvature_error']:9.2e} {r['spline_vs_mesh']:13.1e} "
              f"{r['rail_length']:10.3f}")
    print(f"max relative rail pitch {1e3 * res['max_relative_pitch']:.4f} mrad "
          f"(cant gradient {1e3 * res['cant_gradient']:.4f} mrad)")
    for p in write_outputs(res, Path(args.out)):
        print("wrote", p)
