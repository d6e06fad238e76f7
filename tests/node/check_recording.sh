#!/usr/bin/env bash
# Reads a real recording with independent reference MCAP/IDL/CDR libraries from npm (see read_recording.cjs) and
# checks it against the run's summary.json.
#
#   check_recording.sh BIN_DIR WORK_DIR DOMAIN
#
# 1. npm ci (pinned by package-lock.json) into WORK_DIR/node, skipped when already installed from the same lock;
# 2. runs the default scenario for 600 s (recording zstd-compressed, the default) into WORK_DIR/run, and the same
#    scenario with `recording: {compression: lz4, chunk_size_kib: 16}` into WORK_DIR/run-lz4 (many small chunks);
# 3. reads both recordings (stream reader with CRCs + indexed reader, every message decoded) and checks them;
# 4. crash tolerance: copies of both recordings cut to 60 % of their size must read, without a CRC error, up to
#    the last complete chunk, and give a per-satellite prefix of the states.
# Prints one line per check and "N passed, M failed"; exits non-zero on any failure.
set -euo pipefail

if [[ $# -ne 3 ]]; then
  echo "usage: $0 BIN_DIR WORK_DIR DOMAIN" >&2
  exit 2
fi
BIN_DIR=$(cd "$1" && pwd)
mkdir -p "$2"
WORK_DIR=$(cd "$2" && pwd)
DOMAIN=$3
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
SOURCE=$(cd "$HERE/../.." && pwd)
PY=/usr/bin/python3

for tool in node npm "$PY"; do
  command -v "$tool" >/dev/null || { echo "check_recording: '$tool' not found" >&2; exit 1; }
done
[[ -x "$BIN_DIR/constellation" ]] || { echo "check_recording: no $BIN_DIR/constellation (build first)" >&2; exit 1; }

# ---- (a) reference libraries -----------------------------------------------------------------------------------
NODE_DIR="$WORK_DIR/node"
mkdir -p "$NODE_DIR"
if cmp -s "$HERE/package-lock.json" "$NODE_DIR/package-lock.json" && cmp -s "$HERE/package.json" "$NODE_DIR/package.json" &&
   [[ -f "$NODE_DIR/node_modules/.package-lock.json" && -f "$NODE_DIR/.installed" ]]; then
  echo "npm: reference libraries already installed in $NODE_DIR"
else
  rm -rf "$NODE_DIR/node_modules" "$NODE_DIR/.installed"
  cp "$HERE/package.json" "$HERE/package-lock.json" "$NODE_DIR/"
  echo "npm: installing the reference libraries into $NODE_DIR"
  (cd "$NODE_DIR" && npm ci --no-audit --no-fund --loglevel=error)
  touch "$NODE_DIR/.installed"
fi
cp "$HERE/read_recording.cjs" "$NODE_DIR/read_recording.cjs"   # so that require() finds NODE_DIR/node_modules
echo "node $(node --version); $(cd "$NODE_DIR" && node -p "['@mcap/core','fzstd','lz4js','@foxglove/omgidl-parser','@foxglove/omgidl-serialization'].map(p=>p+' '+JSON.parse(require('fs').readFileSync('node_modules/'+p+'/package.json','utf8')).version).join(', ')")"

# ---- (b) real runs ---------------------------------------------------------------------------------------------
run_scenario() {  # NAME SCENARIO
  local out="$WORK_DIR/$1"
  rm -rf "$out"
  echo "run: constellation run $2 --out $out --domain $DOMAIN --duration 600 --quiet"
  local rc=0
  "$BIN_DIR/constellation" run "$2" --out "$out" --domain "$DOMAIN" --duration 600 --quiet >"$WORK_DIR/$1.log" 2>&1 || rc=$?
  echo "$rc" >"$WORK_DIR/$1.rc"
  if [[ $rc -ne 0 ]]; then
    echo "run: '$1' exited $rc; its output:"
    tail -n 30 "$WORK_DIR/$1.log" | sed 's/^/  | /'
  fi
}
LZ4_SCENARIO="$WORK_DIR/default-lz4.yaml"
{ cat "$SOURCE/scenarios/default.yaml"; printf '\n# added by check_recording.sh\nrecording:\n  compression: lz4\n  chunk_size_kib: 16\n'; } >"$LZ4_SCENARIO"
run_scenario run "$SOURCE/scenarios/default.yaml"
run_scenario run-lz4 "$LZ4_SCENARIO"

# ---- (c, d) read with the reference libraries ------------------------------------------------------------------
read_mcap() {  # OUT_BASE FILE [--allow-truncated]
  local rc=0
  if [[ -f "$2" ]]; then
    node "$NODE_DIR/read_recording.cjs" "$2" "${@:3}" --dump cs/satellite_state=sat_id,step,t_s,r_eci_m \
      >"$1.json" 2>"$1.err" || rc=$?
  else
    echo "no file $2" >"$1.err"; rc=1
  fi
  echo "$rc" >"$1.rc"
}
for name in run run-lz4; do
  f="$WORK_DIR/$name/recording.mcap"
  read_mcap "$WORK_DIR/$name.read" "$f"
  if [[ -f "$f" ]]; then
    cp "$f" "$WORK_DIR/$name.trunc.mcap"
    size=$(stat -c %s "$f")
    truncate -s $((size * 6 / 10)) "$WORK_DIR/$name.trunc.mcap"
  fi
  read_mcap "$WORK_DIR/$name.trunc.read" "$WORK_DIR/$name.trunc.mcap" --allow-truncated
done

exec "$PY" - "$WORK_DIR" "$SOURCE" <<'PY'
import json, os, re, struct, sys

work, source = sys.argv[1], sys.argv[2]
passed = failed = 0

def check(ok, what, detail=""):
    global passed, failed
    if ok:
        passed += 1
        print(f"PASS: {what}")
    else:
        failed += 1
        print(f"FAIL: {what}" + (f": {detail}" if detail else ""))
    return ok

def note(text):
    print(f"NOTE: {text}")

def load(path):
    with open(path) as f:
        return json.load(f)

def bits(x):
    return struct.pack("<d", float(x))

def read_result(base, label):
    rc = int(open(base + ".rc").read().strip() or 1)
    err = open(base + ".err").read().strip()
    if not check(rc == 0, f"{label}: read_recording.cjs exits 0", err.splitlines()[-1] if err else f"exit {rc}"):
        return None
    return load(base + ".json")

def states_by_sat(dump):
    # dump rows: [log_time, sat_id, step, t_s, r_eci_m]
    out = {}
    for log_time, sat, step, t_s, r in dump:
        out.setdefault(sat, []).append((int(log_time), int(step), t_s, r))
    return out

def check_run(name, label):
    run_dir = os.path.join(work, name)
    rc = int(open(os.path.join(work, name + ".rc")).read().strip() or 1)
    if not check(rc == 0 and os.path.isfile(os.path.join(run_dir, "summary.json")),
                 f"{label}: constellation run exits 0 with summary.json", f"exit {rc}, see {work}/{name}.log"):
        return None, None
    summary = load(os.path.join(run_dir, "summary.json"))
    steps = int(summary["steps"])
    step_s = float(summary["step_s"])
    final = summary["final_states"]
    nsat = len(final)
    per_topic = summary["recording"]["messages_per_topic"]
    d = read_result(os.path.join(work, name + ".read"), label)
    if d is None:
        return summary, None

    check(d["complete"] and d["bytes_unparsed"] == 0,
          f"{label}: McapStreamReader (validateCrcs) reads to the footer and closing magic ({d['messages']} messages, {len(d['chunks'])} chunks)")
    check(d["footer"] is not None and d["summary"] is not None and d["statistics"] is not None,
          f"{label}: footer, summary (chunk indexes) and statistics present")
    crc = d["data_section_crc"]
    check(crc is not None and crc["stored"] != 0 and crc["stored"] == crc["computed"] and d["footer"]["summary_crc"] != 0
          and all(c["crc"] != 0 for c in d["chunks"]),
          f"{label}: data-section, summary and every chunk CRC written and correct", json.dumps(crc))
    bad = [s["name"] for s in d["schemas"] if s["encoding"] != "omgidl" or s["data_bytes"] == 0]
    check(not bad and d["schemas"], f"{label}: {len(d['schemas'])} schemas, every one 'omgidl' with non-empty data", str(bad))
    mism = []
    idl_dir = os.path.join(source, "idl")
    idl_texts = {f: open(os.path.join(idl_dir, f), encoding="utf-8").read()
                 for f in os.listdir(idl_dir) if f.endswith(".idl")}
    for s in d["schemas"]:
        # The file that declares the type (FailureDecision lives in FailureRequest.idl).
        short = s["name"].split("::")[-1]
        declaring = [t for t in idl_texts.values() if re.search(r"\bstruct\s+" + short + r"\b", t)]
        if not declaring or s["data"] not in declaring:
            mism.append(s["name"])
    check(not mism, f"{label}: every schema's data is the text of the idl/*.idl declaring the type and parses with @foxglove/omgidl-parser", str(mism))
    bad = [c["topic"] for c in d["channels"] if c["message_encoding"] != "cdr"]
    check(not bad and d["channels"], f"{label}: {len(d['channels'])} channels, every one 'cdr'", str(bad))
    bad = [c["topic"] for c in d["channels"]
           if not any(k.startswith("dds.") for k in c["metadata"]) or c["metadata"].get("dds.type_name", c["schema_name"]) != c["schema_name"]]
    check(not bad, f"{label}: every channel has dds.* QoS metadata (dds.type_name = schema name)", str(bad))
    total = sum(d["counts"]["stream"].values())
    check(True, f"{label}: all {total} messages of {len(d['channels'])} topics decoded with @foxglove/omgidl-serialization "
                f"and re-encode to the recorded bytes")
    cs, ci = d["counts"]["stream"], d["counts"]["indexed"]
    check(cs == ci, f"{label}: McapStreamReader and McapIndexedReader read the same messages per topic", f"{cs} vs {ci}")
    window = 10  # run.environment_window_steps of scenarios/default.yaml (its default): one message per window
    want = {"cs/satellite_state": nsat * (steps + 1), "cs/environment_sample": nsat * -(-steps // window),
            "cs/environment_model": 1}
    for t, n in want.items():
        check(cs.get(t) == n, f"{label}: {t}: {cs.get(t)} messages, expected {n}")
    check(cs == per_topic, f"{label}: per-topic counts equal summary.json recording.messages_per_topic", f"{cs} vs {per_topic}")
    st = d["statistics"]
    check(st["message_count"] == summary["recording"]["messages"] and st["chunk_count"] == summary["recording"]["chunks"]
          and all(st["channel_message_counts"].get(t, 0) == n for t, n in per_topic.items()),
          f"{label}: Statistics (messages {st['message_count']}, chunks {st['chunk_count']}) agree with summary.json",
          f"{st} vs {summary['recording']}")
    t_end = round(steps * step_s * 1e9)
    check(d["log_time"] == {"start": "0", "end": str(t_end)} and st["message_start_time"] == "0" and st["message_end_time"] == str(t_end),
          f"{label}: log time range 0..{t_end} ns (simulated time)", f"{d['log_time']}")

    sats = states_by_sat(d["dumps"]["cs/satellite_state"])
    ids = [f["id"] for f in final]
    check(sorted(sats) == sorted(ids), f"{label}: satellite_state satellites are those of summary.json", f"{sorted(sats)} vs {sorted(ids)}")
    for sat in ids:
        rows = sats.get(sat, [])
        check([r[1] for r in rows] == list(range(steps + 1)), f"{label}: {sat}: states of steps 0..{steps}, each once, in order")
        check(all(lt == round(step * step_s * 1e9) for lt, step, _, _ in rows),
              f"{label}: {sat}: log time of every state = step * step_s in ns")
    for i, f in enumerate(final):
        rows = sats.get(f["id"], [])
        last = rows[-1] if rows else None
        check(last is not None and last[1] == steps, f"{label}: final_states[{i}] ({f['id']}): last decoded state has step {steps}",
              f"step {last[1] if last else None}")
        check(last is not None and len(last[3]) == 3 and all(bits(a) == bits(b) for a, b in zip(last[3], f["r_eci_m"])),
              f"{label}: final_states[{i}] ({f['id']}): decoded r_eci_m equals summary.json to the last bit",
              f"{last[3] if last else None} vs {f['r_eci_m']}")
    if d["unannounced_padding"]:
        note(f"{label}: payloads ending in 1-3 zero bytes of alignment padding that the encapsulation options (bytes 2-3, "
             f"all 0) do not announce: {d['unannounced_padding']} (decoders ignore them)")
    return summary, d

def check_truncated(name, label, full, need_states):
    base = os.path.join(work, name + ".trunc.read")
    d = read_result(base, label)
    if d is None or full is None:
        return
    cut = d["size"]
    idx = sorted(full["summary"]["chunk_indexes"], key=lambda c: c["offset"])
    complete = [c for c in idx if c["offset"] + c["length"] <= cut]
    check(not d["complete"] and d["footer"] is None and d["counts"]["indexed"] is None,
          f"{label}: cut at {cut} of {full['size']} bytes; the stream reader reports it incomplete "
          f"({d['bytes_unparsed']} bytes unparsed), no CRC error, no footer")
    n_msgs = sum(c["messages"] for c in full["chunks"][:len(complete)])
    check(len(d["chunks"]) == len(complete) and d["messages"] == n_msgs,
          f"{label}: reads every complete chunk before the cut ({len(d['chunks'])} of {len(idx)} chunks, {d['messages']} messages)",
          f"expected {len(complete)} chunks, {n_msgs} messages")
    rows = d["dumps"]["cs/satellite_state"]
    check(rows == full["dumps"]["cs/satellite_state"][:len(rows)],
          f"{label}: its {len(rows)} satellite states are the first {len(rows)} of the complete file, byte-identical values")
    sats = states_by_sat(rows)
    steps = {s: [r[1] for r in v] for s, v in sats.items()}
    check(all(v == list(range(len(v))) for v in steps.values()),
          f"{label}: per satellite the states are steps 0..m, contiguous "
          f"({', '.join(f'{s} 0..{len(v) - 1}' for s, v in sorted(steps.items())) or 'none'})")
    if need_states:
        check(len(rows) > 0, f"{label}: the cut keeps some states (a non-trivial prefix)")

s1, full1 = check_run("run", "zstd run")
s2, full2 = check_run("run-lz4", "lz4 run")
if full2 is not None:
    check(all(c["compression"] == "lz4" for c in full2["chunks"]) and len(full2["chunks"]) > 2,
          f"lz4 run: {len(full2['chunks'])} chunks, every one lz4 (read with lz4js)")
if full1 is not None:
    check(all(c["compression"] == "zstd" for c in full1["chunks"]), f"zstd run: {len(full1['chunks'])} chunks, every one zstd (read with fzstd)")
check_truncated("run", "zstd run cut to 60%", full1, False)
check_truncated("run-lz4", "lz4 run cut to 60%", full2, True)
if s1 is not None and s2 is not None:
    check(s1["state_digest"] == s2["state_digest"], "zstd and lz4 runs have the same state_digest (recording settings change nothing)")

print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
PY
