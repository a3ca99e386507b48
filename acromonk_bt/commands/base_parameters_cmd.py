"""``acromonk sysid --base-parameters``: the arms' inertial parameters, the elbow's armature
and losses and the hook-on-bar loss by linear regression on the logs' inverse dynamics;
printed with their standard errors, the URDF's beside them, and each swing's torque
prediction and energy balance; optionally written as the identified file's option."""

from __future__ import annotations

import json
from pathlib import Path

from acromonk_bt.cli import EXIT_OK
from acromonk_bt.commands.common import print_table
from acromonk_bt.eval.base_parameters import (
    ARM_1,
    ARM_2,
    LOSSES,
    PARAMETERS,
    Regressor,
    SwingData,
    TorqueCheck,
    arm_summary,
    check,
    fit,
    normalize,
    read_swings,
)
from acromonk_bt.identified import ArmInertials, JointParameters, load_identified, write_identified
from acromonk_bt.model import RobotModel


def run_base_parameters(
    logs: list[Path],
    held_out: list[Path],
    cutoff_hz: float,
    start: Path | None,
    write: Path | None,
    plots: Path | None,
    as_json: bool,
) -> int:
    kept = load_identified(start)
    regressor = Regressor(RobotModel(damping=True))
    fit_swings = read_swings(logs, kept.sensors, cutoff_hz)
    held_swings = read_swings(held_out, kept.sensors, cutoff_hz)
    result = fit(regressor, fit_swings)
    scaled = normalize(regressor, result)
    urdf = regressor.urdf_theta()
    everything = fit_swings + held_swings
    before = check(regressor, everything, urdf)
    after = check(regressor, everything, scaled.theta, scaled.torque_scale)
    roles = {s.name: "fit" if s in fit_swings else "held out" for s in everything}
    document = {
        "fitted_swings": [s.name for s in fit_swings],
        "held_out_swings": [s.name for s in held_swings],
        "cutoff_hz": cutoff_hz,
        "condition_number": result.condition_number,
        "constrained": result.constrained,
        "torque_scale": scaled.torque_scale,
        "torque_scale_se": [scaled.torque_scale_formal_se, scaled.torque_scale_jackknife_se],
        "parameters": {
            name: {
                "urdf": float(urdf[i]),
                "fit_torque_scale_1": float(result.theta[i]),
                "fit": float(scaled.theta[i]),
                "formal_se": float(scaled.formal_se[i]),
                "jackknife_se": float(scaled.jackknife_se[i]),
            }
            for i, name in enumerate(PARAMETERS)
        },
        "arms_urdf": arm_summary(urdf),
        "arms_fit": arm_summary(scaled.theta),
        "swings": {
            b.name: {"role": roles[b.name], "urdf": b.__dict__, "identified": a.__dict__}
            for b, a in zip(before, after, strict=True)
        },
    }
    if write is not None:
        text = _source(result.swings, [s.name for s in held_swings], cutoff_hz, after)
        arms = ArmInertials(
            **{n: float(v) for n, v in zip(ARM_1 + ARM_2, scaled.theta[:8], strict=True)}
        )
        joints = JointParameters(
            **{n: float(v) for n, v in zip(LOSSES, scaled.theta[8:], strict=True)},
            elbow_torque_scale=scaled.torque_scale,
        )
        se = dict(
            zip(PARAMETERS, zip(scaled.formal_se, scaled.jackknife_se, strict=True), strict=True)
        )
        se["elbow_torque_scale"] = (scaled.torque_scale_formal_se, scaled.torque_scale_jackknife_se)
        sources = {
            name: f"{text}; SE formal {se[name][0]:.2g}, leave-one-swing-out {se[name][1]:.2g}"
            for name in se
        }
        sources["arm2_mass_kg"] = (
            "URDF (a point mass on the elbow's axis belongs to either arm: not identifiable); "
            + text
        )
        sources["elbow_torque_scale"] += "; the URDF's total mass (weighed) fixes the scale"
        sources["arm1_mass_kg"] = (
            "the URDF's total mass (weighed, the scale's choice) less arm 2's; the SEs are the "
            f"fitted total mass's, {se['arm1_mass_kg'][0]:.2g} / {se['arm1_mass_kg'][1]:.2g}; "
            + text
        )
        write_identified(
            write,
            kept.joints,
            kept.sources,
            kept.sensors,
            kept.sensor_sources,
            inertial=(arms, joints, sources),
        )
    if plots is not None:
        _plot(plots / "base_parameters_torque.png", regressor, everything, roles, urdf, scaled)
    if as_json:
        print(json.dumps(document, indent=2))
        return EXIT_OK
    _print(document, before, after, roles)
    if write is not None:
        print(f"wrote {write}")
    return EXIT_OK


def _source(
    fitted: tuple[str, ...], held: list[str], cutoff_hz: float, after: list[TorqueCheck]
) -> str:
    rms = ", ".join(f"{c.name} {c.rms_elbow_nm:.3f}" for c in after)
    return (
        f"fitted by acromonk sysid --base-parameters (weighted least squares on inverse dynamics, "
        f"{cutoff_hz:g} Hz zero-phase low-pass) on {', '.join(fitted)}; held out "
        f"{', '.join(held) or 'none'}; RMS elbow torque error N m: {rms}"
    )


def _print(
    document: dict, before: list[TorqueCheck], after: list[TorqueCheck], roles: dict
) -> None:
    print(
        f"{len(document['fitted_swings'])} swings fitted, {len(document['held_out_swings'])} "
        f"held out; low-pass {document['cutoff_hz']:g} Hz; condition number "
        f"{document['condition_number']:.1f}; "
        f"{'constrained' if document['constrained'] else 'unconstrained: physically consistent'}"
    )
    se = document["torque_scale_se"]
    print(
        f"torque scale {document['torque_scale']:.3f} (SE formal {se[0]:.3f}, "
        "leave-one-swing-out {se[1]:.3f}) at the URDF's total mass".replace(
            "{se[1]:.3f}", f"{se[1]:.3f}"
        )
    )
    rows = [
        [
            name,
            f"{p['urdf']:.5g}",
            f"{p['fit_torque_scale_1']:.5g}",
            f"{p['fit']:.5g}",
            f"{p['formal_se']:.2g}",
            f"{p['jackknife_se']:.2g}",
        ]
        for name, p in document["parameters"].items()
    ]
    print_table(
        ["parameter", "URDF", "fit, torque scale 1", "fit, URDF mass", "SE formal", "SE jackknife"],
        rows,
    )
    print()
    urdf, fitted = document["arms_urdf"], document["arms_fit"]
    print_table(["arm", "URDF", "fit"], [[k, f"{urdf[k]:.5g}", f"{fitted[k]:.5g}"] for k in urdf])
    print()
    rows = []
    for b, a in zip(before, after, strict=True):
        rows.append(
            [
                b.name,
                roles[b.name],
                f"{b.rms_torque_nm:.3f}",
                f"{b.rms_elbow_nm:.3f}",
                f"{a.rms_elbow_nm:.3f}",
                f"{b.rms_shoulder_nm:.3f}",
                f"{a.rms_shoulder_nm:.3f}",
                f"{b.energy_change_j:+.2f} / {b.work_less_losses_j:+.2f}",
                f"{a.energy_change_j:+.2f} / {a.work_less_losses_j:+.2f}",
            ]
        )
    print_table(
        [
            "swing",
            "role",
            "RMS torque",
            "elbow err URDF",
            "elbow err fit",
            "shoulder URDF",
            "shoulder fit",
            "dE / work-loss URDF J",
            "dE / work-loss fit J",
        ],
        rows,
    )


def _plot(path: Path, regressor: Regressor, swings: list[SwingData], roles, urdf, scaled) -> None:
    from acromonk_bt.viz.fidelity import torque_prediction_figure
    from acromonk_bt.viz.figures import save_figure

    panels = []
    for s in swings:
        y = regressor.rows(s.support, s.q, s.dq, s.ddq)[:, 1]
        predicted = {"URDF": y @ urdf, "identified": y @ scaled.theta / scaled.torque_scale}
        label = f"{s.name} ({s.support.value}, {roles[s.name]})"
        panels.append((label, s.time_s, s.torque_nm, predicted))
    title = "elbow torque: measured (filtered) against inverse dynamics of the measured motion"
    save_figure(torque_prediction_figure(panels, title), path, dpi=80)
