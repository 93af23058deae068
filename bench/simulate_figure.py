"""The README's figure for `simulate rigid`: a corpus mesh spinning
torque-free, forward Euler against RK4 at the same step (slides 58-59 of the
talk): the kinetic energy over time, and the spin axis (the angle between
the body-frame angular velocity and the principal axis of the smallest
moment, where Euler's spin ends) over time.

    python bench/simulate_figure.py [--solidkit build/solidkit] [--mesh tests/corpus/spot.obj]
                                    [--omega 0.2,5,0.3] [--dt 0.01] [--duration 100] [-o docs/images/simulate_spin.png]

Runs `solidkit simulate rigid` once per integrator and draws its NDJSON with
matplotlib (the peer venv has it: ${XDG_CACHE_HOME:-~/.cache}/solidkit-peers).
"""
import argparse
import json
import math
import os
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.dirname(here)


def run(solidkit, mesh, omega, dt, duration, integrator):
    out = subprocess.run([solidkit, "simulate", "rigid", mesh, "--omega", omega, "--dt", str(dt), "--duration",
                          str(duration), "--every", "5", "--integrator", integrator],
                         check=True, capture_output=True, text=True).stdout
    lines = [json.loads(line) for line in out.splitlines()]
    return lines[:-1], lines[-1]["summary"]


def axis_angles(step, axes):
    """Degrees between the body-frame ω and each principal axis (columns of `axes`)."""
    w = step["omega_body"]
    norm = math.sqrt(sum(c * c for c in w))
    out = []
    for k in range(3):
        a = [axes[0][k], axes[1][k], axes[2][k]]
        c = abs(sum(w[i] * a[i] for i in range(3))) / norm
        out.append(math.degrees(math.acos(min(1.0, c))))
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--solidkit", default=os.path.join(repo, "build", "solidkit"))
    p.add_argument("--mesh", default=os.path.join(repo, "tests", "corpus", "spot.obj"))
    p.add_argument("--omega", default="0.2,5,0.3")
    p.add_argument("--dt", type=float, default=0.01)
    p.add_argument("--duration", type=float, default=100)
    p.add_argument("-o", "--output", default=os.path.join(repo, "docs", "images", "simulate_spin.png"))
    a = p.parse_args()

    fig, (energy, axis) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    styles = {"euler": ("tab:red", "forward Euler"), "rk4": ("tab:blue", "RK4")}
    for integrator, (colour, label) in styles.items():
        steps, summary = run(a.solidkit, a.mesh, a.omega, a.dt, a.duration, integrator)
        t = [s["t"] for s in steps]
        e0 = summary["kinetic_energy"]
        energy.plot(t, [s["kinetic_energy"] / e0 for s in steps], color=colour, label=label)
        angles = [axis_angles(s, summary["principal_axes"]) for s in steps]
        axis.plot(t, [x[0] for x in angles], color=colour, label=label)
    energy.set_ylabel("kinetic energy / initial")
    energy.legend(loc="upper left")
    energy.set_title("%s spinning torque-free, ω₀ = (%s), dt = %g" % (os.path.basename(a.mesh), a.omega, a.dt))
    axis.set_ylabel("spin axis to the smallest-\nmoment axis, degrees")
    axis.set_xlabel("time")
    axis.set_ylim(0, 90)
    axis.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(a.output, dpi=100)
    print(a.output)


if __name__ == "__main__":
    main()
