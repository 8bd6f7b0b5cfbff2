#!/bin/sh
# Fail if the shared library exports a dynamic symbol not starting with wr_.
set -eu
lib=${1:-lib/libwrinkle.so}
bad=$(nm -D --defined-only "$lib" | awk 'NF >= 3 {print $3}' | grep -v '^wr_' || true)
if [ -n "$bad" ]; then
    echo "check-symbols: $lib exports symbols outside the wr_ namespace:" >&2
    echo "$bad" >&2
    exit 1
fi
n=$(nm -D --defined-only "$lib" | awk 'NF >= 3' | wc -l)
echo "check-symbols: $n exported symbols, all wr_*"
