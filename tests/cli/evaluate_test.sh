#!/usr/bin/env bash
# `evogait evaluate --stdio`, the way other languages use it: a shell pipe, and a Python client
# talking to it over a subprocess's pipes (ask a batch, tell nothing back: the optimizer is the
# client's). The numbers are the learn run's: a recorded individual scores again exactly.
#   evaluate_test.sh EVOGAIT_BINARY
set -u
bin="$1"
fail=0
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
tiny=(--set episode.duration=0.5 --set episode.settle=0.2 --seed 3)

# A shell pipe: space, a bad line, a batch, quit; one answer per request, in order.
printf '%s\n' '{"op":"space","id":"s"}' 'oops' '{"op":"quit"}' '{"op":"space"}' |
  "$bin" evaluate --stdio "${tiny[@]}" --workers 1 >pipe.out 2>pipe.err
rc=$?
[ $rc -eq 0 ] || { echo "FAIL pipe: exit $rc"; cat pipe.err; fail=1; }
[ "$(wc -l <pipe.out)" -eq 3 ] || { echo "FAIL pipe: $(wc -l <pipe.out) answers, not 3"; fail=1; }
python3 - pipe.out <<'PY' || { echo "FAIL pipe answers: $(cat pipe.out)"; fail=1; }
import json, sys
a = [json.loads(l) for l in open(sys.argv[1])]
assert a[0]["op"] == "space" and a[0]["id"] == "s" and a[0]["dim"] == len(a[0]["names"]), a[0]
assert a[1]["error"].startswith("not JSON: "), a[1]
assert a[2] == {"op": "quit", "protocol": 1}, a[2]
PY

# A learn run to score again.
"$bin" learn --budget 24 --workers 2 "${tiny[@]}" --db run.db --out out --json >learn.json 2>/dev/null ||
  { echo "FAIL learn"; exit 1; }
"$bin" export 1 --db run.db --format json -o run.json 2>/dev/null ||
  { echo "FAIL export"; exit 1; }

# A Python client: the space, then generation 2 of the run asked back in two batches (the
# second from first_index 3), on two workers; every fitness is the recorded one, bit for bit.
python3 - "$bin" run.json <<'PY' || fail=1
import json, subprocess, sys
bin, table = sys.argv[1], sys.argv[2]
server = subprocess.Popen(
    [bin, "evaluate", "--stdio", "--set", "episode.duration=0.5", "--set", "episode.settle=0.2",
     "--seed", "3", "--workers", "2"],
    stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)

def ask(request):
    server.stdin.write(json.dumps(request) + "\n")
    server.stdin.flush()
    return json.loads(server.stdout.readline())

space = ask({"op": "space"})
names = space["names"]
rows = [r for r in json.load(open(table))["individuals"] if r["generation"] == 2]
rows.sort(key=lambda r: r["index"])
genomes = [[r["genome"][n] for n in names] for r in rows]
recorded = [r["fitness"] for r in rows]
assert len(rows) >= 4, len(rows)
first = ask({"op": "evaluate", "genomes": genomes[:3], "generation": 2, "id": 1})
rest = ask({"op": "evaluate", "genomes": genomes[3:], "generation": 2, "first_index": 3})
got = [r["fitness"] for r in first["results"] + rest["results"]]
if got != recorded:
    print("FAIL python client: fitness", got, "recorded", recorded)
    sys.exit(1)
bad = ask({"op": "evaluate", "genomes": [[0.0]]})
assert "the search space has %d" % space["dim"] in bad["error"], bad
assert ask({"op": "quit"})["op"] == "quit"
server.stdin.close()
assert server.wait(timeout=30) == 0
PY

# Without --stdio there is nothing to serve: one line, exit 2.
"$bin" evaluate >none.out 2>none.err
[ $? -eq 2 ] && grep -q "evaluate: give --stdio" none.err || { echo "FAIL no --stdio"; fail=1; }

[ $fail -eq 0 ] && echo "evaluate: all passed"
exit $fail
