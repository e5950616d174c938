#!/usr/bin/env python3
"""Where a campaign stands: per plan file, the cells done, the cells in training (who holds each, how far its last
checkpoint got, how long ago it was written, and a finish estimate from its learner's own time so far), the cells
a killed worker left (a checkpoint to resume, a claim nobody holds), and how many wait. Read-only: it looks at the
plan, the run files, the claims and the checkpoints' state.json, and changes none of them.
Usage: scripts/campaign_status.py [PLAN.plan.json ...]   (default: the three leaderboard plans under results/plans/)
Cell paths are read relative to the current folder, as `osil-bench run --plan` wrote them."""
import json
import os
import signal
import socket
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from campaign_cost import cell_done, label  # noqa: E402

DEFAULT_PLANS = [f"results/plans/{p}-leaderboard.plan.json" for p in ("vpam", "mujoco", "manipulation")]


def first_line(path):
    try:
        with open(path) as f:
            return f.readline().strip()
    except OSError:
        return ""


def start_ticks(pid):
    """When process pid started, in clock ticks after boot (field 22 of /proc/<pid>/stat), or None."""
    stat = first_line(f"/proc/{pid}/stat")
    fields = stat[stat.rfind(")") + 1:].split() if ")" in stat else []
    return int(fields[19]) if len(fields) > 19 and fields[19].isdigit() else None


def holder_alive(claim):
    """(holder text, alive?) of a claim file, as the runner judges it (benchmark/claim.cc): on this host, its pid
    must exist, and, where the claim records them, the boot id and the pid's start time must be the holder's; a
    claim from another host is taken as held (its pids mean nothing here)."""
    try:
        with open(claim) as f:
            h = json.load(f)
    except (OSError, ValueError):
        return "unreadable claim", False
    who = f"{h.get('host', '?')}:{h.get('pid', '?')}" + (f" ({h['task']})" if h.get("task") else "")
    if h.get("host") != socket.gethostname():
        return who, True
    boot = first_line("/proc/sys/kernel/random/boot_id")
    if h.get("boot") and boot and h["boot"] != boot:
        return who, False
    pid = h.get("pid", 0)
    if not (isinstance(pid, int) and pid > 0 and os.path.exists(f"/proc/{pid}")):
        return who, False
    start, now = h.get("start"), start_ticks(pid)
    return who, not (isinstance(start, int) and start >= 0 and now is not None and now != start)


def progress(ckpt):
    """(fraction of the training done, learner seconds spent, when state.json was written) from a checkpoint,
    or None."""
    try:
        with open(os.path.join(ckpt, "state.json")) as f:
            st = json.load(f)
    except (OSError, ValueError):
        return None
    config = st.get("config", {})
    if "bc_loss" in st:  # a supervised learner (trans4osil): its budget counts updates
        done, total, spent = st.get("updates", 0), config.get("updates", 0), st.get("update_s", 0.0)
    else:
        done, total = st.get("env_steps", 0), config.get("env_steps", 0)
        spent = sum((st.get("time_s") or {}).values())
    if not total:
        return None
    return min(1.0, done / total), spent, os.path.getmtime(os.path.join(ckpt, "state.json"))


def hours(s):
    return f"{s / 3600:.1f} h" if s >= 3600 else f"{s / 60:.0f} min"


def main():
    plans = sys.argv[1:]
    if not plans:  # the committed plans, whose cell paths are relative to the repository's root
        os.chdir(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
        plans = DEFAULT_PLANS
    if any(a.startswith("-") for a in plans):
        sys.exit(__doc__)
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # `| head` ends the output quietly
    now = time.time()
    failed = False
    for path in plans:
        try:
            with open(path) as f:
                cells = json.load(f)["cells"]
            bad = next((i for i, c in enumerate(cells) if not isinstance(c, dict) or not all(
                isinstance(c.get(k), t) for k, t in (("path", str), ("setting", str), ("learner", str), ("seed", int)))
                or not c["path"].endswith(".json")), None)
            if bad is not None:
                raise ValueError(f"cell {bad} lacks a path ending in .json, a setting, a learner or a seed")
        except (OSError, ValueError, KeyError, TypeError) as e:
            print(f"campaign_status.py: cannot read plan '{path}': {e}", file=sys.stderr)
            failed = True
            continue
        done, waiting, lines = 0, 0, []
        for cell in cells:
            if cell_done(cell):
                done += 1
                continue
            base = cell["path"][:-len(".json")]
            name = f"{cell['setting']} {label(cell)} seed {cell['seed']}"
            claim, ckpt = base + ".claim", base + ".ckpt"
            prog = progress(ckpt) if os.path.isdir(ckpt) else None
            where = ""
            if prog:
                frac, spent, written = prog
                eta = spent * (1 - frac) / frac if frac > 0 else float("nan")
                where = (f"{100 * frac:.0f}% at its checkpoint of {hours(now - written)} ago, {hours(spent)} of "
                         f"learner time" + (f", ~{hours(eta)} left" if eta == eta and frac < 1 else ""))
            if os.path.exists(claim):
                who, alive = holder_alive(claim)
                state = "training" if alive else "claim left by a process that is gone"
                lines.append(f"  {state}: {name} [{who}]" + (f": {where}" if where else ": no checkpoint yet"))
            elif prog:
                lines.append(f"  resumable (no worker): {name}: {where}")
            else:
                waiting += 1
        print(f"{path}: {done} / {len(cells)} cells done, {len(lines)} started, {waiting} waiting")
        for line in lines:
            print(line)
    sys.exit(2 if failed else 0)


if __name__ == "__main__":
    main()
