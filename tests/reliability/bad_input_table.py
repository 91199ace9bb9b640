"""The table of bad command-line inputs (used by ``test_bad_inputs.py``).

``python -m tests.reliability.bad_input_table`` prints it as Markdown for
docs/reliability.md. ``{name}`` in a command line is a file of ``FILES`` written in the
test's directory, ``{tmp}`` that directory (it also holds ``finished/``, a finished run,
and ``a_file``, a plain file).
"""

from __future__ import annotations

FILES: dict[str, str] = {
    "malformed": "[step\nstride = 1\n",
    "walk_unknown_key": "[step]\nstrid_m = 0.2\n",
    "walk_wrong_type": "[step]\nstride_m = \"big\"\n",
    "walk_nan": "[closed_loop]\nsensor_delay_s = nan\n",
    "walk_delay_step": "[closed_loop]\nsensor_delay_s = 0.00213\n",
    "walk_delay_long": "[closed_loop]\nsensor_delay_s = 2.0\n",
    "walk_bad_section": "closed_loop = 3\n",
    "walk_fault_key": "[faults]\nsensor_frame_los = 0.1\n",
    "walk_fault_rate": "[faults]\nsensor_frame_loss = 1.5\n",
    "walk_fault_jitter": "[faults]\nsensor_jitter_s = 0.00033\n",
    "walk_fault_joint": "[faults]\nencoder_outages_s = [[1.0, 0.05]]\n"
                        "encoder_outage_joints = [\"right_ankle_pich\"]\n",
    "walk_fault_window": "[faults]\nencoder_outages_s = [[1.0]]\n",
    "joint_unknown_key": "[referense]\namplitude_rad = 1\n",
    "joint_wrong_type": "[run]\nseed = \"x\"\n",
    "joint_nan": "[reference]\namplitude_rad = nan\n",
    "joint_delay_step": "[bus]\nsensor_delay_s = 0.00213\n",
    "joint_delay_long": "[bus]\nsensor_delay_s = 2.0\n",
    "joint_cycle": "[bus]\ncycle_s = -1\n",
    "joint_zero_cycle": "[bus]\ncycle_s = 0.0\n",
    "joint_fault_key": "[faults]\nsensor_jiter_s = 0.001\n",
    "joint_fault_rate": "[faults]\nsensor_frame_loss = -0.1\n",
    "not_a_domain": "{\"controllers\": 3}\n",
    # -- shipped package data (issue 15) --
    "walk_package_escape": "[robot]\nurdf_path = \"package:../../rh2.urdf\"\n",
    "walk_package_missing": "[robot]\nurdf_path = \"package:models/rh2/rh3.urdf\"\n",
}

_FAST = ["--duration", "0.01", "--pre-roll", "0"]
UNREACHABLE = "tcp://127.0.0.1:1"

BAD_INPUTS: list[tuple[str, list[str], str, int]] = [
    # -- the dispatcher -------------------------------------------------------------------
    ("unknown subcommand", ["simulate"], "invalid choice: 'simulate'", 2),
    ("unknown option", ["walk", "--controler", "pid"], "unrecognized arguments", 2),
    # -- joint ----------------------------------------------------------------------------
    ("joint: unknown controller", ["joint", "--controller", "ipd"],
     "unknown controller 'ipd' (did you mean 'ipid'?); choose one of: pid, hlpid", 2),
    ("joint: unknown scenario", ["joint", "--scenario", "papr"],
     "did you mean 'paper'?", 2),
    ("joint: missing scenario file", ["joint", "--scenario", "{tmp}/none.toml"],
     "is neither a file nor one of: paper, feasible", 2),
    ("joint: malformed TOML", ["joint", "--scenario", "{malformed}"], "invalid TOML", 2),
    ("joint: unknown key", ["joint", "--scenario", "{joint_unknown_key}"],
     "unknown key 'referense' (did you mean 'reference'?)", 2),
    ("joint: wrong type", ["joint", "--scenario", "{joint_wrong_type}"],
     "run.seed = 'x' is invalid; allowed: an integer >= 0", 2),
    ("joint: NaN", ["joint", "--scenario", "{joint_nan}"],
     "reference.amplitude_rad = nan is invalid; allowed: a finite real number", 2),
    ("joint: delay not a whole physics step", ["joint", "--scenario", "{joint_delay_step}"],
     "bus.sensor_delay_s = 0.00213 is invalid; allowed: a multiple of the physics step", 2),
    ("joint: delay longer than the history buffer",
     ["joint", "--scenario", "{joint_delay_long}"],
     "bus.sensor_delay_s = 2.0 is invalid; allowed: a delay (with jitter) <= 1 s", 2),
    ("joint: negative cycle", ["joint", "--scenario", "{joint_cycle}"],
     "bus.cycle_s = -1 is invalid; allowed: a finite number > 0", 2),
    ("joint: zero cycle", ["joint", "--scenario", "{joint_zero_cycle}"],
     "bus.cycle_s = 0.0 is invalid; allowed: a finite number > 0", 2),
    ("joint: unknown fault key", ["joint", "--scenario", "{joint_fault_key}"],
     "unknown key faults.'sensor_jiter_s' (did you mean 'sensor_jitter_s'?)", 2),
    ("joint: negative frame loss", ["joint", "--scenario", "{joint_fault_rate}"],
     "faults.sensor_frame_loss = -0.1 is invalid; allowed: a number in [0, 0.999]", 2),
    ("joint: negative duration", ["joint", "--duration", "-1"],
     "--duration = -1.0 is invalid; allowed: a number > 0 [s]", 2),
    ("joint: NaN duration", ["joint", "--duration", "nan"], "--duration = nan is invalid", 2),
    ("joint: negative seed", ["joint", "--seed", "-1"], "--seed = -1 is invalid", 2),
    ("joint: missing gains file", ["joint", "--gains", "nope"], "not found", 2),
    ("joint: unwritable output directory", ["joint", *_FAST, "--out", "/proc/rh2/run"],
     "cannot create output directory '/proc/rh2/run'", 2),
    ("joint: output under a file", ["joint", *_FAST, "--out", "{tmp}/a_file/run"],
     "is not a directory", 2),
    ("joint: finished run as output", ["joint", *_FAST, "--out", "{tmp}/finished"],
     "already holds a finished run", 2),
    # -- tune -----------------------------------------------------------------------------
    ("tune: unknown controller", ["tune", "--controller", "ipd"],
     "unknown controller 'ipd' (did you mean 'ipid'?)", 2),
    ("tune: zero budget", ["tune", "--budget", "0"], "--budget = 0.0 is invalid", 2),
    ("tune: saturation fraction > 1", ["tune", "--max-saturation", "2"],
     "max_saturation = 2.0 is invalid; allowed: a fraction in [0, 1]", 2),
    ("tune: unknown scenario", ["tune", "--scenario", "nope"], "is neither a file", 2),
    ("tune: unwritable gains file", ["tune", "--out", "/proc/rh2/gains.toml"],
     "cannot create gains file '/proc/rh2/gains.toml'", 2),
    # -- domain ---------------------------------------------------------------------------
    ("domain: unknown controller", ["domain", "--controllers", "pidff,ipd"],
     "unknown controller 'ipd' (did you mean 'ipid'?)", 2),
    ("domain: unknown parameter", ["domain", "--params", "c,Jl"],
     "unknown Table 2 parameter 'Jl' (did you mean 'J_l'?)", 2),
    ("domain: negative duration", ["domain", "--duration", "-1"],
     "duration_s = -1.0 is invalid; allowed: a number > 0 [s]", 2),
    ("domain: zero points", ["domain", "--points", "0"],
     "points = 0 is invalid; allowed: an integer >= 1", 2),
    ("domain: unwritable output directory", ["domain", "--out", "/proc/rh2/run"],
     "cannot create output directory '/proc/rh2/run'", 2),
    ("domain: zero workers", ["domain", "--params", "c", "--workers", "0", "--out",
                              "{tmp}/d"], "workers = 0 is invalid", 2),
    # -- montecarlo -----------------------------------------------------------------------
    ("montecarlo: unknown controller", ["montecarlo", "--controllers", "ipd"],
     "unknown controller 'ipd' (did you mean 'ipid'?)", 2),
    ("montecarlo: zero samples", ["montecarlo", "--samples", "0"],
     "samples = 0 is invalid; allowed: an integer >= 1", 2),
    ("montecarlo: zero batch size", ["montecarlo", "--batch-size", "0"],
     "batch_size = 0 is invalid", 2),
    ("montecarlo: physics step not dividing the cycle",
     ["montecarlo", "--physics-step", "0.0007"],
     "physics_step_s = 0.0007 is invalid; allowed: a positive divisor of the control cycle", 2),
    ("montecarlo: unknown integrator", ["montecarlo", "--integrator", "rk4"],
     "invalid choice: 'rk4' (choose from 'euler', 'implicitfast')", 2),
    ("montecarlo: negative seed", ["montecarlo", "--seed", "-1"], "seed = -1 is invalid", 2),
    ("montecarlo: negative duration", ["montecarlo", "--duration", "-1"],
     "need duration_s > 0", 2),
    ("montecarlo: missing domain file", ["montecarlo", "--domain", "{tmp}/none.json"],
     "is not a `rh2-sim domain` summary.json", 2),
    ("montecarlo: malformed domain file", ["montecarlo", "--domain", "{not_a_domain}"],
     "is not a `rh2-sim domain` summary.json", 2),
    ("montecarlo: --resume without --out", ["montecarlo", "--resume"],
     "--resume needs the --out directory", 2),
    ("montecarlo: nothing to resume", ["montecarlo", "--resume", "--out", "{tmp}/none"],
     "--resume: nothing to resume at", 2),
    ("montecarlo: finished run as output", ["montecarlo", "--out", "{tmp}/finished"],
     "already holds a finished run", 2),
    ("montecarlo: unwritable output directory",
     ["montecarlo", "--samples", "2", "--out", "/proc/rh2/run"],
     "cannot create output directory '/proc/rh2/run'", 2),
    ("montecarlo: zero workers", ["montecarlo", "--samples", "2", "--workers", "0",
                                  "--out", "{tmp}/m"], "workers = 0 is invalid", 2),
    ("montecarlo: unreachable Dask scheduler",
     ["montecarlo", "--samples", "2", "--scheduler", UNREACHABLE, "--out", "{tmp}/m"],
     f"cannot reach the Dask scheduler at '{UNREACHABLE}'", 2),
    # -- walk -----------------------------------------------------------------------------
    ("walk: missing scenario file", ["walk", "{tmp}/none.toml"], "no scenario file", 2),
    ("walk: misspelt shipped scenario", ["walk", "high_step_lft"],
     "did you mean 'high_step_left'?", 2),
    ("walk: malformed TOML", ["walk", "{malformed}"], "is not valid TOML", 2),
    ("walk: unknown key", ["walk", "{walk_unknown_key}"],
     "unknown key 'strid_m' in [step]; valid keys: stride_m, lift_height_m, swing_leg "
     "(did you mean 'stride_m'?)", 2),
    ("walk: section not a table", ["walk", "{walk_bad_section}"],
     "[closed_loop] must be a table, got 3", 2),
    ("walk: wrong type", ["walk", "{walk_wrong_type}"],
     "step.stride_m = 'big' is invalid; allowed: a real number", 2),
    ("walk: NaN", ["walk", "{walk_nan}"],
     "closed_loop.sensor_delay_s = nan is invalid; allowed: a finite real number", 2),
    ("walk: delay not a whole physics step", ["walk", "{walk_delay_step}"],
     "closed_loop.sensor_delay_s = 0.00213 is invalid; allowed: a multiple of the physics "
     "step 0.0002 s", 2),
    ("walk: delay longer than the history buffer", ["walk", "{walk_delay_long}"],
     "closed_loop.sensor_delay_s = 2.0 is invalid; allowed: a number in [0, 1]", 2),
    ("walk: unknown fault key", ["walk", "{walk_fault_key}"],
     "unknown key 'sensor_frame_los' in [faults]", 2),
    ("walk: frame loss > 1", ["walk", "{walk_fault_rate}"],
     "faults.sensor_frame_loss = 1.5 is invalid; allowed: a number in [0, 0.999]", 2),
    ("walk: jitter not a whole physics step", ["walk", "{walk_fault_jitter}"],
     "faults.sensor_jitter_s = 0.00033 is invalid; allowed: a multiple of the physics step",
     2),
    ("walk: unknown outage joint", ["walk", "{walk_fault_joint}"],
     "faults.encoder_outage_joints = 'right_ankle_pich' is invalid", 2),
    ("walk: outage window not a pair", ["walk", "{walk_fault_window}"],
     "faults.encoder_outages_s = (1.0,) is invalid; allowed: pairs (start_s, duration_s)", 2),
    ("walk: unknown controller", ["walk", "--controller", "ipd"],
     "unknown controller 'ipd' (did you mean 'ipid'?)", 2),
    ("walk: physics step not dividing the delays", ["walk", "--physics-step", "0.00013"],
     "is invalid; allowed: a multiple of the physics step 0.00013 s", 2),
    ("walk: NaN physics step", ["walk", "--physics-step", "nan"],
     "physics_step_s = nan is invalid", 2),
    ("walk: missing gains file", ["walk", "--gains", "{tmp}/none.toml"],
     "--gains: no gains file", 2),
    ("walk: negative seed", ["walk", "--seed", "-1"], "noise_seed = -1 is invalid", 2),
    ("walk: unwritable output directory", ["walk", "--out", "/proc/rh2/run"],
     "cannot create output directory '/proc/rh2/run'", 2),
    ("walk: output is a file", ["walk", "--out", "{tmp}/a_file"], "is a file", 2),
    ("walk: finished run as output", ["walk", "--out", "{tmp}/finished"],
     "already holds a finished run", 2),
    ("walk: unwritable Rerun file", ["walk", "--rerun", "/proc/rh2/walk.rrd", "--out",
                                     "{tmp}/w"], "cannot create Rerun recording", 2),
    # -- plan, view, model ----------------------------------------------------------------
    ("plan: missing scenario file", ["plan", "{tmp}/none.toml"], "no scenario file", 2),
    ("plan: unknown key", ["plan", "{walk_unknown_key}"], "did you mean 'stride_m'?", 2),
    ("plan: unwritable output directory", ["plan", "--out", "/proc/rh2/run"],
     "cannot create output directory '/proc/rh2/run'", 2),
    ("view: missing recording", ["view", "{tmp}/none.rrd"], "no such recording", 2),
    ("model: nothing to do", ["model"], "nothing to do; use: rh2-sim model --check", 2),
    ("model: missing actuator file", ["model", "--check", "--actuators", "{tmp}/none.toml"],
     "actuator data file", 2),
    ("model: unknown robot", ["model", "--check", "--robot", "asimo"],
     "invalid choice: 'asimo' (choose from 'rh2', 'talos')", 2),
    # -- shipped package data (issue 15) --
    ("plan: package reference outside the package data", ["plan", "{walk_package_escape}"],
     "robot.urdf_path 'package:../../rh2.urdf': a package reference must be", 2),
    ("plan: package reference to no shipped file", ["plan", "{walk_package_missing}"],
     "robot.urdf_path: no URDF file at", 2),
]
"""(id, command line, text of the one-line message, exit status)."""


def markdown() -> str:
    """The table as Markdown (docs/reliability.md)."""
    rows = ["| # | input | command line | message contains | exit |", "|---|---|---|---|---|"]
    for i, (name, argv, expected, status) in enumerate(BAD_INPUTS, 1):
        cmd = " ".join(["rh2-sim", *argv]).replace("|", "\\|")
        rows.append(f"| {i} | {name} | `{cmd}` | {expected.replace('|', '/')} | {status} |")
    return "\n".join(rows) + "\n"


if __name__ == "__main__":
    print(markdown(), end="")
