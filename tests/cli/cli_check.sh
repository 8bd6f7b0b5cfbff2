# Shell helpers of the CLI tests (sourced by tests/cli/test_cli.sh and
# tests/cli/test_gl_from.sh; they set tool, py, tmp and fails first).

# expect CODE ARGS...: run the tool, check the exit status; on failure an
# error must be exactly one line on stderr.
expect() {
    want=$1; shift
    "$tool" "$@" >"$tmp/out" 2>"$tmp/err"
    got=$?
    if [ "$got" -ne "$want" ]; then
        echo "FAIL: wrinkle $* -> exit $got, expected $want"; cat "$tmp/err"
        fails=$((fails + 1)); return
    fi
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

