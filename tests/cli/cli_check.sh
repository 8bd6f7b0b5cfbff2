# Shell helpers of the CLI tests (sourced by tests/cli/test_cli.sh,
# tests/cli/test_gl_from.sh and tests/cli/test_si.sh; they set tool first,
# and may set py, tmp and fails; else the defaults below).
py=${py:-/usr/bin/python3}
fails=${fails:-0}
if [ -z "${tmp:-}" ]; then
    tmp=$(mktemp -d /tmp/wrinkle-cli.XXXXXX)
    trap 'rm -rf "$tmp"' EXIT
fi

# runx CODE ARGS...: run the tool, check the exit status only (1 if it
# differs; a relax run that stops at --max-steps exits 1 with its report
# on stdout).
runx() {
    want=$1; shift
    "$tool" "$@" >"$tmp/out" 2>"$tmp/err"
    got=$?
    if [ "$got" -ne "$want" ]; then
        echo "FAIL: wrinkle $* -> exit $got, expected $want"; cat "$tmp/err"
        fails=$((fails + 1)); return 1
    fi
}

# expect CODE ARGS...: run the tool, check the exit status; on failure an
# error must be exactly one line on stderr.
expect() {
    want=$1
    runx "$@" || return
    if [ "$want" -ne 0 ]; then
        n=$(wc -l <"$tmp/err")
        if [ "$n" -ne 1 ] || ! grep -q '^wrinkle: ' "$tmp/err"; then
            echo "FAIL: wrinkle $* -> stderr is not one 'wrinkle: ' line:"; cat "$tmp/err"
            fails=$((fails + 1))
        fi
        if [ -s "$tmp/out" ]; then
            echo "FAIL: wrinkle $* -> wrote to stdout on error"; fails=$((fails + 1))
        fi
    fi
}

# pycheck 'python expression over j (the parsed JSON)'
pycheck() {
    if ! "$py" -c "import json,math,sys; j=json.load(open('$tmp/out')); sys.exit(0 if ($1) else 1)"; then
        echo "FAIL: JSON check: $1"; head -c 400 "$tmp/out"; echo
        fails=$((fails + 1))
    fi
}

