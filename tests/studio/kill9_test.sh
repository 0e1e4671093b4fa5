#!/usr/bin/env bash
# Durability test: every event the studio acknowledged survives `kill -9` of the server.
# Starts `ird studio --port 0 --db tmp.db`, creates sessions and study participants, posts slider
# events and runs from several threads at once, SIGKILLs the server while requests are still in flight, restarts it
# on the same database and checks that every acknowledged event is stored and every slider
# holds its last acknowledged value (or a later one that was sent but whose ack was lost).
#
# Usage: tests/studio/kill9_test.sh IRD_CLI [SOURCE_DIR]
set -euo pipefail
cli=${1:?usage: kill9_test.sh IRD_CLI [SOURCE_DIR]}
src=${2:-$(dirname "${BASH_SOURCE[0]}")/../..}
src=$(cd "$src" && pwd)
tmp=$(mktemp -d)
pid=""
cleanup() {
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then kill -9 "$pid" 2>/dev/null || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT

# start: runs the studio in the background and sets $pid and $url from its first stdout line.
start() {
  : >"$tmp/out"
  IRD_STUDIO_ADMIN_TOKEN=t "$cli" studio --port 0 --db "$tmp/studio.db" \
      --project "$src/examples/studio/grid.json" --web "$tmp" >"$tmp/out" 2>>"$tmp/err" &
  pid=$!
  for _ in $(seq 1 200); do
    if head -n1 "$tmp/out" | grep -q '^ird studio: http://'; then break; fi
    kill -0 "$pid" 2>/dev/null || { echo "FAIL: the studio exited"; cat "$tmp/err"; exit 1; }
    sleep 0.05
  done
  url=$(head -n1 "$tmp/out" | sed 's/^ird studio: //')
  [ -n "$url" ] || { echo "FAIL: no URL on stdout"; cat "$tmp/err"; exit 1; }
}

start
echo "started $url (pid $pid)"
# Phase 1: concurrent writers, acks recorded as they arrive; the server is killed mid-way.
/usr/bin/python3 - "$url" "$tmp/acks.json" "$pid" <<'PY'
import json, os, signal, sys, threading, time, urllib.request
url, acks_file, pid = sys.argv[1], sys.argv[2], int(sys.argv[3])
def call(method, path, body=None):
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(url.rstrip("/") + path, data=data, method=method,
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=10) as r:
        return r.status, json.loads(r.read())
sessions = [call("POST", "/api/sessions", {"project": "grid"})[1]["session"] for _ in range(4)]
# Study participants too: their slider log is what a study's measures come from.
admin = urllib.request.Request(url.rstrip("/") + "/api/admin/studies", method="POST",
    headers={"Content-Type": "application/json", "Authorization": "Bearer t"},
    data=json.dumps({"title": "kill -9", "project": "grid", "order": "independent_first", "participants": 4,
                     "truth": {"road": -0.1, "grass": -0.35, "sand": -0.5, "water": -0.7, "lava": -0.95}}).encode())
with urllib.request.urlopen(admin, timeout=10) as r:
    tokens = [p["link"].rsplit("/", 1)[1] for p in json.loads(r.read())["participants"]]
for t in tokens: call("POST", f"/api/study/{t}/start", {})
features = ["road", "grass", "sand", "water", "lava"]
envs = ["train-1", "train-2", "train-3", "train-4", "train-5", None]
acks, sent, lock = [], [], threading.Lock()
stop = threading.Event()
def participant(w):
    t = tokens[w % len(tokens)]
    env = envs[w % 5]
    f = features[w % len(features)]
    i = 0
    while not stop.is_set():
        i += 1
        value = -0.05 - ((i * 6271 + w * 7927) % 9500) / 10000.0
        ev = {"participant": t, "environment": env, "feature": f, "value": value, "seq": i}
        with lock: sent.append(ev)
        try:
            status, body = call("POST", f"/api/study/{t}/events",
                                {"type": "slider", "environment": env, "feature": f, "value": value})
        except Exception:
            return
        if status == 200 and body == {"ok": True}:
            with lock: acks.append(ev)
def writer(w):
    s = sessions[w % len(sessions)]
    env = envs[w % len(envs)]
    f = features[w % len(features)]
    i = 0
    while not stop.is_set():
        i += 1
        value = -0.05 - ((i * 7919 + w * 104729) % 9500) / 10000.0   # in [-1, -0.05]
        ev = {"session": s, "environment": env, "feature": f, "value": value, "seq": i}
        with lock: sent.append(ev)
        try:
            if i % 5 == 0:
                status, body = call("POST", f"/api/sessions/{s}/run", {"environment": env})
                ok = status == 200 and "runs" in body
                ev["run"] = True
            else:
                status, body = call("POST", f"/api/sessions/{s}/events",
                                    {"type": "slider", "environment": env, "feature": f, "value": value})
                ok = status == 200 and body == {"ok": True}
        except Exception:
            return  # the server is gone
        if ok:
            with lock: acks.append(ev)
threads = [threading.Thread(target=writer, args=(w,)) for w in range(12)]
threads += [threading.Thread(target=participant, args=(w,)) for w in range(4)]
for t in threads: t.start()
# Kill once enough writes were acknowledged, while the writers keep sending.
deadline = time.time() + 30
while time.time() < deadline:
    with lock: n = len(acks)
    if n >= 300: break
    time.sleep(0.01)
os.kill(pid, signal.SIGKILL)
stop.set()
for t in threads: t.join()
json.dump({"acks": acks, "sent": sent}, open(acks_file, "w"))
print(f"acknowledged {len(acks)} writes of {len(sent)} sent before kill -9")
if len(acks) < 300: sys.exit("FAIL: fewer than 300 acknowledged writes")
PY
wait "$pid" 2>/dev/null || true
pid=""

# Phase 2: restart on the same database; every acknowledged write must be there.
start
echo "restarted $url (pid $pid)"
/usr/bin/python3 - "$url" "$tmp/acks.json" "$tmp/studio.db" <<'PY'
import json, sqlite3, sys, urllib.request
from collections import defaultdict
url, acks_file, db = sys.argv[1], sys.argv[2], sys.argv[3]
data = json.load(open(acks_file))
acks, sent = data["acks"], data["sent"]
def get(path):
    with urllib.request.urlopen(url.rstrip("/") + path, timeout=10) as r:
        return json.loads(r.read())
failed = 0
# Every acknowledged slider event is in the event log (matched by session, slider and value).
con = sqlite3.connect(db)
stored = defaultdict(int)
for s, env, f, v in con.execute("SELECT session, environment, feature, value FROM session_events WHERE type = 'slider'"):
    stored[(s, env, f, v)] += 1
runs_logged = defaultdict(int)
for s, env in con.execute("SELECT session, environment FROM session_events WHERE type = 'run'"):
    runs_logged[(s, env)] += 1
study_stored = defaultdict(int)
for t, env, f, v in con.execute("SELECT participant, environment, feature, value FROM study_events WHERE type = 'slider'"):
    study_stored[(t, env, f, v)] += 1
study_acks = [a for a in acks if "participant" in a]
if len(study_acks) < 20:
    print(f"FAIL  only {len(study_acks)} participant events acknowledged"); failed += 1
for a in study_acks:
    if study_stored[(a["participant"], a["environment"], a["feature"], a["value"])] < 1:
        print("FAIL  acknowledged participant event missing:", a); failed += 1
acks = [a for a in acks if "participant" not in a]
sent = [e for e in sent if "participant" not in e]
acked_runs = defaultdict(int)
for a in acks:
    if a.get("run"):
        acked_runs[(a["session"], a["environment"])] += 1
        continue
    key = (a["session"], a["environment"], a["feature"], a["value"])
    if stored[key] < 1:
        print("FAIL  acknowledged event missing:", a); failed += 1
# Run counts: at least the acknowledged runs (a run sent but not acknowledged may be there).
states = {}
for (s, env), n in acked_runs.items():
    st = states.setdefault(s, get(f"/api/sessions/{s}"))
    count = st["joint_runs"] if env is None else st["runs"][env]
    if count < n or runs_logged[(s, env)] < n:
        print(f"FAIL  session {s[:8]} {env}: {count} runs stored, {n} acknowledged"); failed += 1
# Each slider holds its last acknowledged value, or a value sent after it.
by_slider = defaultdict(list)
for e in sent:
    if not e.get("run"): by_slider[(e["session"], e["environment"], e["feature"])].append(e)
acked_seq = {(a["session"], a["environment"], a["feature"], a["seq"]) for a in acks if not a.get("run")}
for (s, env, f), events in by_slider.items():
    st = states.setdefault(s, get(f"/api/sessions/{s}"))
    value = st["joint"][f] if env is None else st["proxies"][env][f]
    last = max((e["seq"] for e in events if (s, env, f, e["seq"]) in acked_seq), default=0)
    allowed = {e["value"] for e in events if e["seq"] >= last}
    if last and value not in allowed:
        print(f"FAIL  session {s[:8]} {env} {f}: stored {value}, last acknowledged differs"); failed += 1
print(f"checked {len(acks)} designer and {len(study_acks)} participant acknowledged writes after restart: {failed} problems")
sys.exit(1 if failed else 0)
PY
kill -TERM "$pid"
wait "$pid" || { echo "FAIL: SIGTERM exit code $?"; exit 1; }
pid=""
echo "ok    kill -9 durability"
