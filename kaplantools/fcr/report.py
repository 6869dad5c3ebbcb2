"""Report of a prequalification: pass/fail table (markdown), JSON of every figure, Bode and Nyquist figures.

Files are written atomically (a temporary file renamed into place), so an interrupted run never leaves a
half-written report.
"""
from __future__ import annotations

import json
import math
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from kaplantools.fcr.criteria import DISTURBANCE_T, PERFORMANCE_FACTOR, STABILITY_RADIUS, interpolate_response
from kaplantools.fcr.grid import disturbance_profile, grid_model
from kaplantools.fcr.prequalification import entity_summary


def _atomic_write(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _yes(v: Any) -> str:
    return "pass" if v else "FAIL"


def markdown(results: Sequence[dict[str, Any]], seconds: float | None = None,
             tuning: dict[str, Any] | None = None) -> str:
    lines = ["# FCR prequalification of the reference Kaplan unit", "",
             "Requirements: the Nordic TSOs' Technical Requirements for Frequency Containment Reserve Provision in "
             "the Nordic Synchronous Area (26 May 2023); the reading and the choices are in docs/fcr.md.", ""]
    if seconds is not None:
        lines += [f"Wall time of the simulations and the evaluation: {seconds:.1f} s.", ""]
    lines += ["| product | condition | steady state | stability margin (> 0.43) | FCR-N performance (< 1) | "
              "FCR-D power / energy at 7.5 s | deactivation | K_red | prequalified [MW] | result |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        if "error" in r:
            lines.append(f"| {r['product']} | {r['condition']} | run failed: {r['error']} | | | | | | | FAIL |")
            continue
        c = r["checks"]
        perf = f"{r['performance']['worst_ratio']:.3f} ({_yes(c['performance'])})" if "performance" in r else "-"
        if "activation" in r:
            a = r["activation"]
            act = (f"{a['power_MW']:.3f}/{a['power_required_MW']:.3f} MW, {a['energy_MWs']:.2f}/"
                   f"{a['energy_required_MWs']:.2f} MWs ({_yes(c['activation'])}); qualifies for "
                   f"{a['capacity_MW']:.3f} MW")
            deact = f"{r['deactivation']['remaining_MW']:.3f} MW ({_yes(c['deactivation'])})"
        else:
            act = deact = "-"
        k = "-" if r["k_red"] is None else f"{r['k_red']:.3f}"
        lines.append(f"| {r['product']} | {r['condition']} | {_yes(c['steady state'])} | "
                     f"{r['stability']['margin']:.3f} ({_yes(c['stability'])}) | {perf} | {act} | {deact} | {k} | "
                     f"{r['prequalified_capacity_MW']:.3f} | {_yes(r['passed'])} |")
    entity = entity_summary(results)
    if entity:
        lines += ["", "Per-entity limits (70 MW per product and direction, 100 MW FCR-N + FCR-D per direction):", ""]
        lines += [f"- {e['condition']}: upwards {e['upward_MW']:.3f} MW, downwards {e['downward_MW']:.3f} MW "
                  f"({_yes(e['passed'])})" for e in entity]
    lin = [r for r in results if "linearity" in r]
    if lin:
        lines += ["", "Linearity (stationary activations against the droop's line, tolerance "
                  f"{lin[0]['linearity']['tolerance']:g} of the capacity; FCR-N: the holds at 49.95, 49.9 and "
                  "50.1 Hz; FCR-D: the holds of its step sequence, a quarter to all of the range beyond the "
                  "deadband and back to 50 Hz):", ""]
        lines += [f"- {r['product']}, {r['condition']}: worst deviation {r['linearity']['worst']:.4f} of the capacity "
                  f"({_yes(r['linearity']['passed'])})" for r in lin]
    if tuning is not None:
        b = tuning["best"]
        lines += ["", "## Tuning (linearised unit, python-control)", "",
                  f"Chosen: rule inputs Tw = {b['Tw']:g} s, Tm = {b['Tm']:.3g} s, i.e. Kp = {b['Kp']:.3f}, "
                  f"Ki = {b['Ki']:.3f} 1/s, FCR-N capacity {b['capacity']:g} pu; on the linearised unit stability "
                  f"margin {b['margin']:.3f}, performance {b['worst_ratio']:.3f}. The table above is the same "
                  f"setting on the nonlinear FMU. Candidates searched: {len(tuning['candidates'])}, admissible: "
                  f"{sum(c['stable'] and c['margin'] > 0.43 and c['worst_ratio'] < 1 for c in tuning['candidates'])}."]
    if tuning is not None and tuning.get("fcrd") is not None:
        b = tuning["fcrd"]["best"]
        lines += ["", "## FCR-D tuning (linearised unit for stability, FMU ramp test for activation)", "",
                  f"Chosen: rule inputs Tw = {b['Tw']:g} s, Tm = {b['Tm']:.3g} s, i.e. Kp = {b['Kp']:.3f}, "
                  f"Ki = {b['Ki']:.3f} 1/s, FCR-D capacity {b['capacity']:g} pu; linearised stability margin "
                  f"{b['margin']:.3f}; ramp test: dP_ss {b['dp_ss']:.3f} MW, a(7.5 s) {b['power']:.3f} MW "
                  f"(required 0.86 dP_ss), E(7.5 s) {b['energy']:.2f} MWs (required 3.2 s dP_ss), deactivation "
                  f"leaves {b['remaining']:.3f} MW; qualifies for {b['qualified_MW']:.3f} MW. Candidates: "
                  f"{len(tuning['fcrd']['candidates'])}, qualifying: "
                  f"{sum(c['qualified_MW'] > 0 for c in tuning['fcrd']['candidates'])}."]
    lines += ["", "## Sine tests", ""]
    for r in results:
        if "sine" not in r:
            continue
        lines += [f"### {r['product']}, {r['condition']} (dP_ss = {r['dP_ss_MW']:.4f} MW)", "",
                  "| period [s] | gain abs(F) | phase [deg] | settled |", "|---|---|---|---|"]
        lines += [f"| {s['period_s']:g} | {s['gain']:.4f} | {s['phase_deg']:.2f} | {s['settled']} |" for s in r["sine"]]
        lines.append("")
    return "\n".join(lines) + "\n"


def _F(r: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    periods = np.array([s["period_s"] for s in r["sine"]])
    F = np.array([s["gain"] * np.exp(1j * math.radians(s["phase_deg"])) for s in r["sine"]])
    order = np.argsort(2 * math.pi / periods)
    return (2 * math.pi / periods)[order], F[order]


def figures(results: Sequence[dict[str, Any]], out_dir: Path) -> list[Path]:
    """Bode, Nyquist and FCR-N performance figures with the requirements' limits, one set per product."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    paths: list[Path] = []
    for product in sorted({r["product"] for r in results if "sine" in r}):
        rs = [r for r in results if r["product"] == product and "sine" in r]
        fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
        for r in rs:
            w, F = _F(r)
            ax1.semilogx(2 * math.pi / w, np.abs(F), "o-", label=r["condition"])
            ax2.semilogx(2 * math.pi / w, np.degrees(np.unwrap(np.angle(F))), "o-")
        ax1.set_ylabel("gain |F| [1]")
        ax2.set_ylabel("phase of F [deg]")
        ax2.set_xlabel("period of the sine test [s]")
        ax1.legend(fontsize=7)
        ax1.set_title(f"{product}: normalised frequency response of the unit")
        paths.append(_save(fig, out_dir / f"bode_{_slug(product)}.png"))
        grid = grid_model("FCR-D" if product.startswith("FCR-D") else product, "stability")
        fig, ax = plt.subplots(figsize=(6, 6))
        th = np.linspace(0, 2 * math.pi, 200)
        ax.plot(-1 + STABILITY_RADIUS * np.cos(th), STABILITY_RADIUS * np.sin(th), "r-",
                label=f"circle of radius {STABILITY_RADIUS} around -1")
        for r in rs:
            w, F = _F(r)
            wd = np.geomspace(w[0], w[-1], 400)
            L = interpolate_response(w, F, wd) * grid.at(wd)
            ax.plot(L.real, L.imag, "-", label=r["condition"])
            ax.plot((F * grid.at(w)).real, (F * grid.at(w)).imag, "k.")
        ax.plot([-1], [0], "r+")
        ax.set_xlabel("Re F(jw) G(jw) [1]")
        ax.set_ylabel("Im F(jw) G(jw) [1]")
        ax.set_title(f"{product}: Nyquist curve of F G (stability grid model)")
        ax.set_xlim(-3, 3)
        ax.set_ylim(-3, 3)
        ax.legend(fontsize=7)
        paths.append(_save(fig, out_dir / f"nyquist_{_slug(product)}.png"))
        if product == "FCR-N":
            perf = grid_model("FCR-N", "performance")
            fig, ax = plt.subplots(figsize=(7, 4))
            for r in rs:
                w, F = _F(r)
                wd = np.geomspace(w[0], w[-1], 400)
                G = perf.at(wd)
                ax.semilogx(2 * math.pi / wd, PERFORMANCE_FACTOR * np.abs(G / (1 + interpolate_response(w, F, wd) * G)),
                            label=r["condition"])
            wd = np.geomspace(2 * math.pi / 300, 2 * math.pi / 10, 400)
            ax.semilogx(2 * math.pi / wd, 1 / np.abs(disturbance_profile(wd, DISTURBANCE_T)), "r--",
                        label="limit |1/D|, D = 1/(70 s + 1)")
            ax.set_xlabel("period [s]")
            ax.set_ylabel("0.95 |G/(1 + F G)| [1]")
            ax.set_title("FCR-N performance requirement")
            ax.legend(fontsize=7)
            paths.append(_save(fig, out_dir / "performance_FCR-N.png"))
    return paths


def _slug(product: str) -> str:
    """A product's name in a file name: 'FCR-D down' -> 'FCR-D_down' (the names stay as they were otherwise)."""
    return product.replace(" ", "_")


def _save(fig: Any, path: Path) -> Path:
    import io

    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.tight_layout()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    _atomic_write(path, buf.getvalue())
    return path


def write_report(results: Sequence[dict[str, Any]], out_dir: Path, extra: dict[str, Any] | None = None,
                 seconds: float | None = None) -> dict[str, Path]:
    out_dir = Path(out_dir)
    data = {"results": list(results), **(extra or {})}
    _atomic_write(out_dir / "fcr_prequalification.json", json.dumps(data, indent=2, default=float).encode())
    _atomic_write(out_dir / "report.md", markdown(results, seconds, (extra or {}).get("tuning")).encode())
    figs = figures(results, out_dir)
    return {"json": out_dir / "fcr_prequalification.json", "report": out_dir / "report.md",
            **{p.stem: p for p in figs}}
