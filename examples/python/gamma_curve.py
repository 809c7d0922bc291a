"""Draws the cost curve gamma(w) of a model's optimal gaits with matplotlib (docs/python.md).

    python examples/python/gamma_curve.py triangular --lo 1 --hi 100 --out gamma.png
"""

import argparse

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt
import numpy as np

import wingc


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("model", help="a .wing file or a built-in model name")
    ap.add_argument("--lo", type=float, default=1.0, help="lowest frequency, rad/s")
    ap.add_argument("--hi", type=float, default=100.0, help="highest frequency, rad/s")
    ap.add_argument("--grid", type=int, default=96, help="log-spaced frequencies")
    ap.add_argument("--out", default="gamma.png", help="the figure (png, svg or pdf)")
    args = ap.parse_args()

    m = wingc.load(args.model)
    g = m.gait_optimal(search=(args.lo, args.hi), grid=args.grid)
    c = g.curve_arrays()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    if np.isfinite(c["gamma_sym"]).any():
        ax.loglog(c["omega"], c["gamma_sym"], label="symmetric inputs")
        ax.loglog(c["omega"], c["gamma_anti"], label="antisymmetric inputs")
    else:
        ax.loglog(c["omega"], c["gamma"], label="all inputs")
    ax.plot([g.omega], [g.gamma], "o", color="black",
            label=f"optimum: w* = {g.omega:.3g} rad/s, gamma* = {g.gamma:.3g}")
    ax.set_xlabel("w [rad/s]")
    ax.set_ylabel("gamma(w) [N² m²]  (mean effort to swim at v_y)")
    ax.set_title(f"{m.name}: least effort to swim at v_y = {m.v_y:g} m/s")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out} (w* = {g.omega:.6g} rad/s, gamma* = {g.gamma:.6e})")


if __name__ == "__main__":
    main()
