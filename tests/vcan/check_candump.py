#!/usr/bin/env python3
"""Checks a `candump -L` capture of the HRP-4 CAN buses (issue 5). Standard library only.

Parses the log (classic `id#data`, CAN FD `id##Fdata`, any interfaces), orders each bus's frames
by their timestamps, groups them into cycles by the SYNC frames (COB-ID 0x080) and checks:
  * SYNC period per bus: mean, p50, p99, jitter = max |period - nominal| (the mean is asserted
    with --expect-period-ms: within 1 %; the jitter only with --max-jitter-ms);
  * completeness: cycle k (SYNC counter k) has exactly one RPDO1 (0x200+id) per drive of the bus
    between SYNC(k-1) and SYNC(k) and exactly one TPDO1 (0x180+id) per node between SYNC(k) and
    SYNC(k+1), each carrying counter k (byte 0);
  * latencies (reported): RPDO1(k) of a node to its TPDO1(k), and SYNC(k) to the bus's last
    TPDO1(k);
  * bus load from the ISO 11898-1 worst-case frame lengths (own implementation below, as in
    hal/can/PROTOCOL.md's budget section): per cycle the SYNC + PDO part must not exceed the
    budget's, and the run's mean per cycle without the frames the budget leaves out (EMCY, SDO,
    NMT) must not exceed the budget total (heartbeats averaged) by more than one heartbeat per
    producer over the run.
Options: --expect-period-ms P, --max-jitter-ms X, --lockstep (a lock-step capture: no period
check), --buses vcan0,vcan1 (the interfaces to check, default the four), --json OUT,
--self-test LOG (the checker's own tests on a hand-written log).
Exit: 0 all checks passed, 1 a check failed, 2 usage / unreadable log.
"""
import argparse
import json
import math
import re
import sys

NOMINAL_BPS = 1_000_000   # arbitration phase (hal/can/PROTOCOL.md, "Buses")
DATA_BPS = 5_000_000      # CAN FD data phase with BRS
PERIOD_S = 0.005
HEARTBEAT_CYCLES = 20     # 100 ms heartbeat at 5 ms

# The node layout per bus, copied from hal/src/can/bus_layout.cpp (hal/can/PROTOCOL.md's table):
# drive node ids, and sensor node ids with their TPDO1 length.
LAYOUT = {
    0: {"drives": list(range(1, 7)), "sensors": {0x30: 32}},
    1: {"drives": list(range(1, 7)), "sensors": {0x30: 32}},
    2: {"drives": list(range(1, 12)), "sensors": {0x30: 32}},
    3: {"drives": list(range(1, 12)), "sensors": {0x30: 32, 0x38: 48}},
}
DRIVE_PDO_BYTES = 16
MASTER_NODE = 0x7F
FD_LENGTHS = (0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64)


# ---- ISO 11898-1:2015 worst-case frame lengths (base format, worst-case stuffing) ----------
def classic_bits(n):
    """Classic base frame with n data bytes: 47 + 8n bits, plus stuff bits: the 34 + 8n bits
    from SOF to the end of the CRC are stuffed, at most one after the first 5 and then one every
    4 bits: floor((34 + 8n - 1) / 4)."""
    return 47 + 8 * n + (34 + 8 * n - 1) // 4


def fd_bits(n):
    """CAN FD base frame with n data bytes: (nominal-rate bits, data-rate bits) with BRS.
    Nominal: 17 bits SOF..BRS (SOF, 11-bit id, RRS, IDE, FDF, res, BRS), at most 4 stuff bits
    among them, 13 bits CRC delimiter .. intermission (ACK slot + delimiter, EOF 7, IFS 3).
    Data: ESI, DLC (4), 8n data bits, the remaining dynamic stuff bits (at most
    floor((22 + 8n - 1) / 4) in total from SOF to the end of the data, 4 of them counted at the
    nominal rate), the stuff count (3-bit Gray code + parity), CRC-17 (n <= 16) or CRC-21, and
    the CRC field's fixed stuff bits (one before the stuff count, one after every 4 bits: 6 for
    CRC-17, 7 for CRC-21)."""
    if n not in FD_LENGTHS:
        raise ValueError("not a CAN FD length: %d" % n)
    nominal = 17 + 4 + 13
    crc, fixed = (17, 6) if n <= 16 else (21, 7)
    dyn_stuff = (22 + 8 * n - 1) // 4 - 4
    data = 1 + 4 + 8 * n + dyn_stuff + 4 + crc + fixed
    return nominal, data


def frame_time_s(fr):
    """Worst-case duration of a captured frame on the bus."""
    n = len(fr["data"])
    if not fr["fd"]:
        return classic_bits(n) / NOMINAL_BPS
    nom, dat = fd_bits(n)
    return nom / NOMINAL_BPS + dat / (DATA_BPS if fr["brs"] else NOMINAL_BPS)


# ---- parser --------------------------------------------------------------------------------
LINE_RE = re.compile(
    r"^\((\d+)\.(\d+)\)\s+(\S+)\s+([0-9A-Fa-f]{3}|[0-9A-Fa-f]{8})(##|#)(\S*)\s*$")


def parse_line(line):
    """One `candump -L` line -> dict(t, iface, id, ext, fd, brs, rtr, data) or None (blank /
    comment). Raises ValueError on a malformed line."""
    line = line.strip()
    if not line or line.startswith("#"):
        return None
    m = LINE_RE.match(line)
    if not m:
        raise ValueError("not a candump -L line: %r" % line)
    sec, frac, iface, ident, sep, rest = m.groups()
    t = int(sec) + int(frac) / (10 ** len(frac))
    fr = {"t": t, "iface": iface, "id": int(ident, 16), "ext": len(ident) == 8,
          "fd": sep == "##", "brs": False, "rtr": False, "err": False}
    if fr["fd"]:
        if not rest:
            raise ValueError("CAN FD frame without flags: %r" % line)
        flags = int(rest[0], 16)
        fr["brs"] = bool(flags & 0x1)
        rest = rest[1:]
    elif rest.startswith("R"):
        fr["rtr"] = True
        rest = ""
    if len(rest) % 2 != 0 or (rest and not re.fullmatch(r"[0-9A-Fa-f]+", rest)):
        raise ValueError("bad data: %r" % line)
    fr["data"] = bytes.fromhex(rest)
    if fr["ext"] and fr["id"] & 0x20000000:
        fr["err"] = True
    if fr["fd"] and len(fr["data"]) not in FD_LENGTHS:
        raise ValueError("bad CAN FD length %d: %r" % (len(fr["data"]), line))
    if not fr["fd"] and len(fr["data"]) > 8:
        raise ValueError("classic frame longer than 8 bytes: %r" % line)
    return fr


DROP_RE = re.compile(r"^DROPCOUNT: dropped (\d+) CAN frames? on '([^']*)' socket")


def read_log(path, drops=None):
    """The frames of a log; `drops` (a dict) gets candump -d's DROPCOUNT reports per iface."""
    frames = []
    with open(path, "r", encoding="ascii", errors="replace") as f:
        for i, line in enumerate(f, 1):
            m = DROP_RE.match(line.strip())
            if m:
                if drops is not None:
                    drops[m.group(2)] = drops.get(m.group(2), 0) + int(m.group(1))
                continue
            try:
                fr = parse_line(line)
            except ValueError as e:
                raise ValueError("%s:%d: %s" % (path, i, e))
            if fr is not None:
                fr["line"] = i
                frames.append(fr)
    return frames


def kind_of(fr):
    """CiA 301 predefined connection set: (kind, node id)."""
    if fr["err"]:
        return "error", 0
    if fr["ext"]:
        return "other", 0
    cob = fr["id"]
    if cob == 0x000:
        return "nmt", 0
    if cob == 0x080:
        return "sync", 0
    fn, node = cob & 0x780, cob & 0x7F
    return {0x080: "emcy", 0x180: "tpdo1", 0x200: "rpdo1", 0x580: "sdo_tx", 0x600: "sdo_rx",
            0x700: "heartbeat"}.get(fn, "other"), node


# ---- statistics ----------------------------------------------------------------------------
def percentile(values, p):
    """Nearest-rank percentile (p in 0..100)."""
    if not values:
        return None
    s = sorted(values)
    k = max(1, math.ceil(p / 100.0 * len(s)))
    return s[k - 1]


def summary_ms(values_s):
    if not values_s:
        return None
    ms = [1e3 * v for v in values_s]
    return {"n": len(ms), "mean": sum(ms) / len(ms), "p50": percentile(ms, 50),
            "p99": percentile(ms, 99), "min": min(ms), "max": max(ms)}


def budget_us(bus):
    """The budget's load per cycle (hal/can/bus_budget.hpp, recomputed with the formulas above):
    SYNC, every RPDO1 and TPDO1, and the heartbeats of the bus's nodes and the master averaged
    over 100 ms. Returns (cyclic part, heartbeat part) in microseconds."""
    lay = LAYOUT[bus]
    sync = classic_bits(1) / NOMINAL_BPS
    nom, dat = fd_bits(DRIVE_PDO_BYTES)
    pdo = nom / NOMINAL_BPS + dat / DATA_BPS
    cyclic = sync + 2 * len(lay["drives"]) * pdo
    for n in lay["sensors"].values():
        nom, dat = fd_bits(n)
        cyclic += nom / NOMINAL_BPS + dat / DATA_BPS
    producers = len(lay["drives"]) + len(lay["sensors"]) + 1
    heartbeats = producers / HEARTBEAT_CYCLES * classic_bits(1) / NOMINAL_BPS
    return 1e6 * cyclic, 1e6 * heartbeats


# ---- analysis ------------------------------------------------------------------------------
def analyse_bus(bus, frames, args):
    """frames: this bus's frames. Returns (report dict, list of failure strings)."""
    fails = []
    lay = LAYOUT[bus]
    drives = lay["drives"]
    nodes = drives + sorted(lay["sensors"])
    frames = sorted(frames, key=lambda f: f["t"])  # stable: equal stamps keep the log order
    # The master's boot starts with NMT reset communication (0x82): a capture holding several
    # boots (e.g. a retried start) is checked from the last one.
    resets = [i for i, f in enumerate(frames)
              if kind_of(f)[0] == "nmt" and len(f["data"]) == 2 and f["data"][0] == 0x82]
    boots = len(resets)
    if resets:
        frames = frames[resets[-1]:]
    syncs = [i for i, f in enumerate(frames) if kind_of(f)[0] == "sync"]
    rep = {"frames": len(frames), "syncs": len(syncs), "boots": boots}
    if len(syncs) < 2:
        fails.append("bus %d: fewer than 2 SYNC frames" % bus)
        return rep, fails
    sync_counter = []
    for i in syncs:
        d = frames[i]["data"]
        sync_counter.append(d[0] if len(d) == 1 else None)
        if len(d) != 1 or not 1 <= d[0] <= 240:
            fails.append("bus %d: SYNC at line %d is not 1 byte 1..240" % (bus, frames[i]["line"]))

    # Consecutive SYNC counters must follow 1..240, 1, ...: a gap is a SYNC the capture lacks
    # (candump dropped frames) or the master skipped.
    gaps, missing_syncs = 0, 0
    at_gap = [False] * len(syncs)  # a SYNC next to a gap: its windows mix several cycles
    for i, (a, b) in enumerate(zip(sync_counter, sync_counter[1:])):
        if a is None or b is None:
            continue
        step = (b - a) % 240
        if step != 1:
            gaps += 1
            missing_syncs += (step - 1) if step > 1 else 239
            at_gap[i] = at_gap[i + 1] = True
    rep["sync_counter_gaps"] = gaps
    rep["sync_missing_from_counters"] = missing_syncs
    if gaps:
        fails.append("bus %d: %d gaps in the SYNC counter sequence (%d SYNCs not captured)"
                     % (bus, gaps, missing_syncs))

    # Window w (0..len(syncs)): frames between SYNC w-1 and SYNC w (window 0: before the first).
    win = [[] for _ in range(len(syncs) + 1)]
    w = 0
    for i, f in enumerate(frames):
        if w < len(syncs) and i == syncs[w]:
            w += 1
            continue
        win[w].append(f)

    # Cycle c = SYNC occurrence c (counter sync_counter[c]): RPDO1s in window c, TPDO1s in c+1.
    # Checked from the first cycle whose RPDO window holds an RPDO1 (before that: activation).
    first = next((c for c in range(len(syncs))
                  if any(kind_of(f)[0] == "rpdo1" for f in win[c])), None)
    if first is None:
        fails.append("bus %d: no RPDO1 at all" % bus)
        return rep, fails
    incomplete = []
    stray = 0
    lat_cmd, lat_sync = [], []
    cycle_cyclic_us, cycle_total_us, cycle_budgeted_us = [], [], []
    excluded_s = {"emcy": 0.0, "sdo": 0.0, "nmt": 0.0}
    other_frames = 0
    checked = 0
    skipped_at_gaps = 0
    for c in range(first, len(syncs)):
        if at_gap[c]:
            skipped_at_gaps += 1  # reported as the gap; not a cycle of its own
            continue
        k = sync_counter[c]
        tsync = frames[syncs[c]]["t"]
        rp, tp = {}, {}
        for f in win[c]:
            kd, n = kind_of(f)
            if kd == "rpdo1":
                if len(f["data"]) >= 1 and f["data"][0] == k:
                    rp.setdefault(n, []).append(f)
                else:
                    stray += 1
        for f in win[c + 1]:
            kd, n = kind_of(f)
            if kd == "tpdo1":
                if len(f["data"]) >= 1 and f["data"][0] == k:
                    tp.setdefault(n, []).append(f)
                else:
                    stray += 1  # late: carries another cycle's counter
        problems = []
        for n in drives:
            if len(rp.get(n, [])) != 1:
                problems.append("RPDO1 node %d x%d" % (n, len(rp.get(n, []))))
        for n in nodes:
            if len(tp.get(n, [])) != 1:
                problems.append("TPDO1 node 0x%02x x%d" % (n, len(tp.get(n, []))))
        for n in list(rp) + list(tp):
            if n not in nodes:
                problems.append("PDO of unknown node 0x%02x" % n)
        # The last cycle's TPDO window runs to the end of the capture; a run that ended
        # before it (no frame after the last SYNC) is not a missing-feedback error.
        # A capture cut by a frame count (--truncated) ends anywhere in the last cycle.
        last_unanswered = c == len(syncs) - 1 and (getattr(args, "truncated", False) or not win[c + 1])
        if problems and not last_unanswered:
            incomplete.append({"cycle": c, "counter": k, "t": tsync, "problems": problems})
        checked += 1
        for n in drives:
            if len(rp.get(n, [])) == 1 and len(tp.get(n, [])) == 1:
                lat_cmd.append(tp[n][0]["t"] - rp[n][0]["t"])
        if tp:
            lat_sync.append(max(f["t"] for v in tp.values() for f in v) - tsync)
        # Bits of the cycle: SYNC(k) + the frames between SYNC(k) and SYNC(k+1) except the
        # RPDO1s of the next cycle, + this cycle's RPDO1s (which precede the SYNC).
        cyc = frame_time_s(frames[syncs[c]]) + sum(frame_time_s(f) for v in rp.values() for f in v)
        cyc += sum(frame_time_s(f) for v in tp.values() for f in v)
        tot, budgeted = cyc, cyc
        for f in win[c + 1]:
            kd, _ = kind_of(f)
            if kd in ("rpdo1", "tpdo1"):
                if kd == "tpdo1" and (not f["data"] or f["data"][0] != k):
                    tot += frame_time_s(f)
                    budgeted += frame_time_s(f)
                continue
            ft = frame_time_s(f)
            tot += ft
            if kd in ("emcy",):
                excluded_s["emcy"] += ft
            elif kd in ("sdo_tx", "sdo_rx"):
                excluded_s["sdo"] += ft
            elif kd == "nmt":
                excluded_s["nmt"] += ft
            else:
                budgeted += ft  # heartbeats (in the budget), error / unknown frames (not)
                if kd in ("other", "error"):
                    other_frames += 1
        cycle_cyclic_us.append(1e6 * cyc)
        cycle_total_us.append(1e6 * tot)
        cycle_budgeted_us.append(1e6 * budgeted)

    rep["cycles_checked"] = checked
    rep["cycles_skipped_at_gaps"] = skipped_at_gaps
    rep["first_checked_cycle"] = first
    rep["incomplete_cycles"] = len(incomplete)
    rep["incomplete_examples"] = incomplete[:10]
    rep["stray_pdos"] = stray
    if incomplete:
        ex = incomplete[0]
        fails.append("bus %d: %d of %d cycles incomplete (first: SYNC #%d counter %s: %s)"
                     % (bus, len(incomplete), checked, ex["cycle"], ex["counter"],
                        ", ".join(ex["problems"][:4])))

    # SYNC period over the checked cycles (consecutive captured SYNCs without a gap between).
    ts = [frames[syncs[c]]["t"] for c in range(first, len(syncs))]
    periods = [frames[syncs[c + 1]]["t"] - frames[syncs[c]]["t"]
               for c in range(first, len(syncs) - 1)
               if sync_counter[c] is not None and sync_counter[c + 1] is not None
               and (sync_counter[c + 1] - sync_counter[c]) % 240 == 1]
    ps = summary_ms(periods)
    if ps is not None:
        nominal_ms = 1e3 * PERIOD_S
        ps["jitter_max_abs_dev"] = max(abs(1e3 * p - nominal_ms) for p in periods)
        ps["std"] = math.sqrt(sum((1e3 * p - ps["mean"]) ** 2 for p in periods) / len(periods))
        ps["over_1.5_periods"] = sum(1 for p in periods if p > 1.5 * PERIOD_S)
    rep["sync_period_ms"] = ps
    min_cycles = getattr(args, "min_cycles", None)
    if min_cycles is not None and checked < min_cycles:
        fails.append("bus %d: %d cycles checked, fewer than --min-cycles %d"
                     % (bus, checked, min_cycles))
    if not args.lockstep and ps is None and args.expect_period_ms is not None:
        fails.append("bus %d: no SYNC period to check" % bus)
    if not args.lockstep and ps is not None:
        if args.expect_period_ms is not None:
            if abs(ps["mean"] - args.expect_period_ms) > 0.01 * args.expect_period_ms:
                fails.append("bus %d: SYNC period mean %.4f ms, expected %.3f ms +- 1 %%"
                             % (bus, ps["mean"], args.expect_period_ms))
        if args.max_jitter_ms is not None and ps["jitter_max_abs_dev"] > args.max_jitter_ms:
            fails.append("bus %d: SYNC jitter %.3f ms > %.3f ms"
                         % (bus, ps["jitter_max_abs_dev"], args.max_jitter_ms))
    rep["latency_cmd_to_feedback_ms"] = summary_ms(lat_cmd)
    rep["latency_sync_to_last_tpdo_ms"] = summary_ms(lat_sync)

    # Load.
    b_cyc, b_hb = budget_us(bus)
    rep["budget_us_per_cycle"] = {"cyclic": b_cyc, "heartbeats": b_hb, "total": b_cyc + b_hb,
                                  "load_pct": 100.0 * (b_cyc + b_hb) / (1e6 * PERIOD_S)}
    n = len(cycle_total_us)
    if n == 0:
        fails.append("bus %d: no cycle to check" % bus)
        return rep, fails
    mean_tot = sum(cycle_total_us) / n
    mean_budgeted = sum(cycle_budgeted_us) / n
    all_s = sum(frame_time_s(f) for f in frames)
    elapsed = frames[-1]["t"] - frames[0]["t"]
    window_s = ts[-1] - ts[0] + PERIOD_S if len(ts) > 1 else PERIOD_S
    rep["measured"] = {
        "us_per_cycle_mean": mean_tot,
        "us_per_cycle_max": max(cycle_total_us),
        "us_per_cycle_budgeted_mean": mean_budgeted,
        "us_per_cycle_budgeted_max": max(cycle_budgeted_us),
        "cyclic_us_per_cycle_max": max(cycle_cyclic_us),
        "load_pct_per_cycle_mean": 100.0 * mean_tot / (1e6 * PERIOD_S),
        "load_pct_per_cycle_max": 100.0 * max(cycle_total_us) / (1e6 * PERIOD_S),
        # Over wall time: a lock-step capture runs slower than real time, so this is lower.
        "load_pct_wall_cyclic_window": 100.0 * (sum(cycle_total_us) * 1e-6) / window_s,
        "load_pct_wall_whole_capture": 100.0 * all_s / elapsed if elapsed > 0 else None,
        "excluded_us": {k: 1e6 * v for k, v in excluded_s.items()},
        "unknown_or_error_frames": other_frames,
    }
    tol = 1e-6  # us, float noise
    over = [i for i, v in enumerate(cycle_cyclic_us) if v > b_cyc + tol]
    if over:
        fails.append("bus %d: %d cycles' SYNC + PDO bits exceed the budget's %.1f us (max %.1f)"
                     % (bus, len(over), b_cyc, max(cycle_cyclic_us)))
    producers = len(lay["drives"]) + len(lay["sensors"]) + 1
    slack = producers * 1e6 * classic_bits(1) / NOMINAL_BPS / n
    if mean_budgeted > b_cyc + b_hb + slack + tol:
        fails.append("bus %d: mean %.1f us per cycle without EMCY / SDO / NMT exceeds the "
                     "budget %.1f us (+ %.1f us edge slack)" % (bus, mean_budgeted, b_cyc + b_hb,
                                                                slack))
    return rep, fails


def analyse(frames, args, drops=None):
    buses = {}
    names = args.buses.split(",")
    for f in frames:
        buses.setdefault(f["iface"], []).append(f)
    report = {"buses": {}, "lockstep": bool(args.lockstep), "frames": len(frames)}
    fails = []
    for b, name in enumerate(names):
        if b not in LAYOUT:
            fails.append("more than %d buses" % len(LAYOUT))
            break
        if name not in buses:
            fails.append("bus %d (%s): no frames" % (b, name))
            continue
        rep, fl = analyse_bus(b, buses[name], args)
        rep["iface"] = name
        report["buses"][name] = rep
        fails += fl
    report["capture_drops"] = dict(drops or {})
    for name, n in sorted((drops or {}).items()):
        if n:
            fails.append("candump dropped %d frames on %s: the capture is incomplete" % (n, name))
    report["failures"] = fails
    report["pass"] = not fails
    return report


def print_report(report, out=sys.stdout):
    def fmt(s, keys=("mean", "p50", "p99", "max")):
        return "n/a" if s is None else " ".join("%s %.3f" % (k, s[k]) for k in keys)
    for name, r in report["buses"].items():
        p = r.get("sync_period_ms")
        print("%s: %d frames, %d SYNC (%d counter gaps, %d SYNCs missing), %d cycles checked "
              "(%d skipped next to gaps), %d incomplete, %d stray PDOs, %d boots (checked from the last)"
              % (name, r["frames"], r["syncs"], r.get("sync_counter_gaps", 0),
                 r.get("sync_missing_from_counters", 0), r.get("cycles_checked", 0),
                 r.get("cycles_skipped_at_gaps", 0),
                 r.get("incomplete_cycles", 0), r.get("stray_pdos", 0), r.get("boots", 0)),
              file=out)
        if p:
            print("  SYNC period ms: %s std %.3f jitter(max|dev|) %.3f, >1.5 periods: %d"
                  % (fmt(p), p["std"], p["jitter_max_abs_dev"], p["over_1.5_periods"]), file=out)
        print("  RPDO1 -> TPDO1 ms: %s" % fmt(r.get("latency_cmd_to_feedback_ms")), file=out)
        print("  SYNC -> last TPDO1 ms: %s" % fmt(r.get("latency_sync_to_last_tpdo_ms")), file=out)
        m, bu = r.get("measured"), r.get("budget_us_per_cycle")
        if m and bu:
            print("  load: %.1f us/cycle mean (%.1f %%), max %.1f us (%.1f %%); without EMCY/SDO/"
                  "NMT %.1f mean; SYNC+PDO max %.1f us; budget %.1f us (%.1f %%, SYNC+PDO %.1f);"
                  " wall-clock load %.1f %%"
                  % (m["us_per_cycle_mean"], m["load_pct_per_cycle_mean"], m["us_per_cycle_max"],
                     m["load_pct_per_cycle_max"], m["us_per_cycle_budgeted_mean"],
                     m["cyclic_us_per_cycle_max"], bu["total"], bu["load_pct"], bu["cyclic"],
                     m["load_pct_wall_cyclic_window"]), file=out)
    for f in report["failures"]:
        print("FAIL: " + f, file=out)
    print("check_candump: %s" % ("PASS" if report["pass"] else "FAIL"), file=out)


# ---- the checker's own tests -------------------------------------------------------------
def self_test(log_path):
    """Oracles: ISO 11898-1 / hal/can/PROTOCOL.md's table (hand-computed), and the hand-written
    log tests/vcan/data/candump_sample.log, whose timestamps were chosen so that every number
    below follows by hand (see the comments in the log)."""
    errors = []

    def expect(cond, what):
        if not cond:
            errors.append(what)

    # Bit lengths: classic 1 byte 65 bits (SYNC, heartbeat), 2 bytes 75 (NMT), 8 bytes 135
    # (SDO, EMCY), 0 bytes 55; FD 16 / 32 / 48 bytes: 34 nominal + 193 / 358 / 518 data bits.
    expect(classic_bits(1) == 65, "classic 1 byte")
    expect(classic_bits(2) == 75, "classic 2 bytes")
    expect(classic_bits(8) == 135, "classic 8 bytes")
    expect(classic_bits(0) == 55, "classic 0 bytes")
    expect(fd_bits(16) == (34, 193), "FD 16 bytes %r" % (fd_bits(16),))
    expect(fd_bits(32) == (34, 358), "FD 32 bytes %r" % (fd_bits(32),))
    expect(fd_bits(48) == (34, 518), "FD 48 bytes %r" % (fd_bits(48),))
    # PROTOCOL.md's budget table: 1067.8 / 1810.1 / 1950.9 us per cycle.
    for bus, total in ((0, 1067.8), (1, 1067.8), (2, 1810.1), (3, 1950.9)):
        c, h = budget_us(bus)
        expect(abs(c + h - total) < 0.05, "budget bus %d: %.2f != %.1f" % (bus, c + h, total))

    # Parser.
    f = parse_line("(1700000000.000100) vcan3 1B8##1" + "00" * 48)
    expect(f["fd"] and f["brs"] and f["id"] == 0x1B8 and len(f["data"]) == 48 and
           f["iface"] == "vcan3" and abs(f["t"] - 1700000000.0001) < 1e-7, "FD line")
    f = parse_line("(1.5) vcan1 181##4" + "11" * 16)
    expect(f["fd"] and not f["brs"] and abs(frame_time_s(f) - 227e-6) < 1e-12,
           "FD without BRS: all bits at 1 Mbit/s")
    f = parse_line("(2.000001) vcan0 080#01")
    expect(not f["fd"] and f["data"] == b"\x01" and kind_of(f) == ("sync", 0), "classic line")
    expect(kind_of(parse_line("(2.0) vcan0 5B0#4300100000000000")) == ("sdo_tx", 0x30), "SDO id")
    expect(parse_line("(2.0) vcan0 12345678#") ["ext"], "extended id")
    for bad in ("(1.0) vcan0 080#0", "vcan0 080#01", "(1.0) vcan0 181##1" + "00" * 9,
                "(1.0) vcan0 080#" + "00" * 9):
        try:
            parse_line(bad)
            errors.append("accepted a bad line: %s" % bad)
        except ValueError:
            pass

    # The hand-written log: bus vcan0 (bus 0), SYNC counters 1..5 at 1.000000, 1.005000,
    # 1.010100, 1.014900, 1.020000 s -> periods 5.0, 5.1, 4.8, 5.1 ms: mean 5.0, p50 5.0,
    # p99 5.1, jitter 0.2; RPDO1 of node n at SYNC - 700 + 100 (n - 1) us, TPDO1 of node n at
    # SYNC + 200 + 100 n us (FT 0x30 as n = 7): RPDO1 -> TPDO1 = 1.0 ms, SYNC -> last TPDO1
    # 0.9 ms; cycle 3 lacks node 4's TPDO1. Extra frames: a heartbeat (cycle 2), an SDO answer
    # and an NMT command (cycle 4).
    frames = read_log(log_path)
    args = argparse.Namespace(lockstep=False, expect_period_ms=5.0, max_jitter_ms=None,
                              buses="vcan0")
    rep = analyse(frames, args)
    r = rep["buses"]["vcan0"]
    p = r["sync_period_ms"]
    expect(r["cycles_checked"] == 5, "cycles checked %r" % r["cycles_checked"])
    expect(abs(p["mean"] - 5.0) < 1e-6 and abs(p["p50"] - 5.0) < 1e-6 and
           abs(p["p99"] - 5.1) < 1e-6 and abs(p["jitter_max_abs_dev"] - 0.2) < 1e-6,
           "period stats %r" % p)
    lc, ls = r["latency_cmd_to_feedback_ms"], r["latency_sync_to_last_tpdo_ms"]
    expect(lc["n"] == 29 and abs(lc["min"] - 1.0) < 1e-6 and abs(lc["max"] - 1.0) < 1e-6,
           "cmd -> feedback %r" % lc)
    expect(ls["n"] == 5 and abs(ls["min"] - 0.9) < 1e-6 and abs(ls["max"] - 0.9) < 1e-6,
           "sync -> last %r" % ls)
    expect(r["incomplete_cycles"] == 1 and r["incomplete_examples"][0]["counter"] == 3 and
           r["incomplete_examples"][0]["problems"] == ["TPDO1 node 0x04 x0"],
           "completeness %r" % r["incomplete_examples"])
    expect(not rep["pass"] and len(rep["failures"]) == 1 and "incomplete" in rep["failures"][0],
           "the missing TPDO1 must fail the check, nothing else: %r" % rep["failures"])
    # Load: a complete cycle is SYNC 65 + 12 x 72.6 + FT 105.6 = 1041.8 us; cycle 3 lacks one
    # TPDO1 (969.2); cycle 2 + heartbeat 65 (1106.8); cycle 4 + SDO 135 + NMT 75 (1251.8, of
    # which 1041.8 budgeted). Mean over the 5 cycles: (1041.8 * 4 + 969.2 + 65 + 210) / 5.
    m = r["measured"]
    expect(abs(m["cyclic_us_per_cycle_max"] - 1041.8) < 1e-6, "cyclic max %r" % m)
    expect(abs(m["us_per_cycle_max"] - 1251.8) < 1e-6, "cycle max %r" % m["us_per_cycle_max"])
    expect(abs(m["us_per_cycle_mean"] - (1041.8 * 4 + 969.2 + 65 + 210) / 5) < 1e-6,
           "cycle mean %r" % m["us_per_cycle_mean"])
    expect(abs(m["excluded_us"]["sdo"] - 135) < 1e-6 and abs(m["excluded_us"]["nmt"] - 75) < 1e-6,
           "excluded %r" % m["excluded_us"])
    # The period and jitter assertions fire on their own; --lockstep skips them.
    args.expect_period_ms = 4.9
    rep2 = analyse(frames, args)
    expect(any("period mean" in x for x in rep2["failures"]), "period assertion")
    args.expect_period_ms, args.max_jitter_ms = 5.0, 0.1
    rep3 = analyse(frames, args)
    expect(any("jitter" in x for x in rep3["failures"]), "jitter assertion")
    args.lockstep = True
    rep4 = analyse(frames, args)
    expect(not any("jitter" in x or "period" in x for x in rep4["failures"]), "lockstep")
    # candump -d's drop report and a gap in the SYNC counters.
    import os
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "gap.log")
        with open(path, "w") as f:
            f.write("(0.999000) vcan0 201##1010F0008" + "00" * 12 + "\n"
                    "(1.000000) vcan0 080#01\n(1.005000) vcan0 080#02\n"
                    "DROPCOUNT: dropped 3 CAN frames on 'vcan0' socket (total drops 3)\n"
                    "(1.010000) vcan0 080#05\n(1.015000) vcan0 080#06\n")
        drops = {}
        fr = read_log(path, drops)
        expect(len(fr) == 5 and drops == {"vcan0": 3}, "DROPCOUNT parse %r" % drops)
        rep5, _ = analyse_bus(0, fr, args)
        expect(rep5["sync_counter_gaps"] == 1 and rep5["sync_missing_from_counters"] == 2,
               "counter gap %r" % rep5)
        # SYNCs 2 and 5 border the gap; periods only 1 -> 2 and 5 -> 6.
        expect(rep5.get("cycles_skipped_at_gaps") == 2 and
               rep5["sync_period_ms"]["n"] == 2, "gap handling %r" % rep5)
    for e in errors:
        print("SELF-TEST FAIL: " + e)
    print("check_candump self-test: %s (%d checks failed)"
          % ("PASS" if not errors else "FAIL", len(errors)))
    return 0 if not errors else 1


def set_period(period_ms):
    """The nominal cycle (the per-cycle load's denominator and the jitter's reference)."""
    global PERIOD_S
    PERIOD_S = 1e-3 * period_ms


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("log", help="candump -L log")
    ap.add_argument("--expect-period-ms", type=float, default=None)
    ap.add_argument("--max-jitter-ms", type=float, default=None)
    ap.add_argument("--lockstep", action="store_true")
    ap.add_argument("--truncated", action="store_true",
                    help="the capture was cut by a frame count (candump -n): its last cycle may "
                         "be partial on every bus")
    ap.add_argument("--min-cycles", type=int, default=None,
                    help="fail when a bus has fewer checked cycles")
    ap.add_argument("--buses", default="vcan0,vcan1,vcan2,vcan3",
                    help="interface of bus 0,1,2,3 (comma separated)")
    ap.add_argument("--json", default=None)
    ap.add_argument("--self-test", action="store_true",
                    help="run the checker's own tests on LOG (tests/vcan/data/candump_sample.log)")
    args = ap.parse_args()
    if args.self_test:
        return self_test(args.log)
    if args.expect_period_ms is not None:
        set_period(args.expect_period_ms)
    drops = {}
    try:
        frames = read_log(args.log, drops)
    except (OSError, ValueError) as e:
        print("check_candump: %s" % e, file=sys.stderr)
        return 2
    report = analyse(frames, args, drops)
    print_report(report)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(report, f, indent=1)
    return 0 if report["pass"] else 1


if __name__ == "__main__":
    sys.exit(main())
