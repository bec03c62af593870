# Helpers shared by the ptisim command-line tests; source it after setting
# `ptisim` to the binary. Each test counts passes and failures with `check`
# and ends with `finish`.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0

check() {  # check NAME CONDITION...
  local name="$1"; shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL: $name"; fi
}

run() {  # run EXPECTED_CODE ARGS... ; output in $tmp/out
  local expected="$1"; shift
  "$ptisim" "$@" >"$tmp/out" 2>&1
  local code=$?
  if [ "$code" -ne "$expected" ]; then
    echo "exit code $code, expected $expected, for: ptisim $*"; cat "$tmp/out"; return 1
  fi
}

contains() { grep -q -- "$1" "$tmp/out" || { echo "output lacks '$1':"; cat "$tmp/out"; return 1; }; }

same() { cmp -s "$1" "$2" || { echo "$1 and $2 differ"; return 1; }; }

# A sweep's results.csv without its timing columns: what must match when the
# same jobs run on another engine (local pool, GNU parallel, Slurm).
deterministic() {  # deterministic RESULTS_CSV
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) keep[i] = ($i !~ /_ms$|wall_s/) }
           { line = ""; for (i = 1; i <= NF; i++) if (keep[i]) line = line $i ","; print line }' "$1"
}

finish() {  # prints the tally; the exit status says whether all passed
  echo "$passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}
