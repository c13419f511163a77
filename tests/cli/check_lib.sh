# Shared by the end-to-end shell tests: source it after setting $out and $err (files for the
# command's stdout and stderr) and fail=0.
check() {  # check NAME EXPECTED_STATUS COMMAND...
  local name="$1" want="$2"; shift 2
  "$@" >"$out" 2>"$err"
  local got=$?
  if [ "$got" -ne "$want" ]; then
    echo "FAIL $name: exit $got, want $want"; cat "$err"; fail=1
  else
    echo "ok   $name"
  fi
}
says() {  # says NAME TEXT: stderr holds TEXT
  grep -qF -- "$2" "$err" || { echo "FAIL $1: stderr lacks '$2'"; cat "$err"; fail=1; }
}
