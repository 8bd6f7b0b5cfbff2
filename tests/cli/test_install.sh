#!/bin/sh
# make install into a temporary prefix, then build and run external
# programs with `pkg-config --cflags --libs libwrinkle`: the C example
# (also compiled as C++17) and a C++17 program that includes every public
# header (tests/c/external/); then uninstall.
set -eu
top=$(cd "$(dirname "$0")/../.." && pwd)
prefix=$(mktemp -d /tmp/wrinkle-install.XXXXXX)
trap 'rm -rf "$prefix"' EXIT
make -s -C "$top" install PREFIX="$prefix" > "$prefix/install.txt"
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
flags=$(pkg-config --cflags --libs libwrinkle)
# A sanitizer build (make check SANITIZE=1) passes its flags: programs that
# link the instrumented library must link the sanitizer runtimes too, and
# the uninstrumented interpreter needs the ASan runtime preloaded.
san=${WR_SANFLAGS:-}
pyenv=""
# (The sanitizer driver links with --no-as-needed, which would make the
# static example depend on libwrinkle.so; restore --as-needed.)
[ -n "$san" ] && pyenv="LD_PRELOAD=$(cc -print-file-name=libasan.so) ASAN_OPTIONS=detect_leaks=0" &&
    san="$san -Wl,--as-needed"
cc -std=c11 -Wall -Wextra -Werror $san -o "$prefix/example" "$top/tests/c/external/example.c" \
    $flags -lm -Wl,-rpath,"$prefix/lib"
"$prefix/example"
# The same program as C++17, and the C++ example (headers valid in C++).
cxx=${CXX:-c++}
$cxx -std=c++17 -Wall -Wextra -Wpedantic -Werror $san -o "$prefix/example_cxx" \
    -x c++ "$top/tests/c/external/example.c" -x none $flags -Wl,-rpath,"$prefix/lib"
"$prefix/example_cxx" >/dev/null
$cxx -std=c++17 -Wall -Wextra -Wpedantic -Werror $san -o "$prefix/example_cxx2" \
    "$top/tests/c/external/cxx_example.cc" $flags -Wl,-rpath,"$prefix/lib"
"$prefix/example_cxx2"
# The quick start exactly as the README links it: shared (with the rpath
# the README gives) and static (-l:libwrinkle.a: with both libraries
# installed, -lwrinkle would pick the shared one).
cc -std=c11 -Wall -Wextra -Werror $san "$top/examples/quickstart.c" $flags \
    -Wl,-rpath,"$(pkg-config --variable=libdir libwrinkle)" -lm -o "$prefix/quickstart"
"$prefix/quickstart"
# shellcheck disable=SC2046
cc -std=c11 $san "$top/examples/quickstart.c" \
    $(pkg-config --cflags --libs --static libwrinkle | sed 's/-lwrinkle /-l:libwrinkle.a /') \
    -o "$prefix/quickstart_static"
"$prefix/quickstart_static" >/dev/null
if readelf -d "$prefix/quickstart_static" | grep -q 'NEEDED.*libwrinkle'; then
    echo "test_install: the static quick start needs libwrinkle.so" >&2; exit 1
fi
# static link through pkg-config --static
sflags=$(pkg-config --static --cflags --libs libwrinkle)
cc -std=c11 $san -o "$prefix/example_static" "$top/tests/c/external/example.c" \
    -Wl,-Bstatic -L"$prefix/lib" -lwrinkle -Wl,-Bdynamic $sflags -lm -fopenmp
"$prefix/example_static" >/dev/null
[ -x "$prefix/bin/wrinkle" ] && "$prefix/bin/wrinkle" --version >/dev/null
# The Python package: for a prefix python3 does not search, make install
# prints the PYTHONPATH line, and that line (with nothing else: the package
# finds PREFIX/lib/libwrinkle.so itself) makes it importable.
if [ -x /usr/bin/python3 ] && [ -d "$top/python/wrinkle" ]; then
    pyver=$(/usr/bin/python3 -c 'import sys; print("%d.%d" % sys.version_info[:2])')
    pydir="$prefix/lib/python$pyver/dist-packages"
    [ -f "$pydir/wrinkle/__init__.py" ] ||
        { echo "test_install: no Python package in $pydir" >&2; exit 1; }
    line=$(grep '^  export PYTHONPATH=' "$prefix/install.txt") ||
        { echo "test_install: make install printed no PYTHONPATH line:" >&2; cat "$prefix/install.txt" >&2; exit 1; }
    (eval "$line" && env -u WRINKLE_LIBRARY $pyenv /usr/bin/python3 -c \
        "import wrinkle, sys; assert wrinkle._lib.path.startswith('$prefix/lib/'), wrinkle._lib.path; print('python package', wrinkle.__version__)")
    # The installed `wrinkle plot` finds the installed package and library
    # by itself (PREFIX/lib/python3.X/dist-packages, PREFIX/lib).
    run=$(mktemp -d /tmp/wrinkle-install-run.XXXXXX)
    "$prefix/bin/wrinkle" relax --tau 3 --bond 5 --eps 1e-3 --rout 3 --nr 24 \
        --ntheta 32 --max-steps 50 --out "$run/r" >/dev/null 2>&1 || true
    env -u PYTHONPATH -u WRINKLE_LIBRARY $pyenv "$prefix/bin/wrinkle" plot "$run/r" \
        --out "$run/f.png" >/dev/null ||
        { echo "test_install: the installed wrinkle plot failed" >&2; rm -rf "$run"; exit 1; }
    rm -rf "$run"
    # The default prefix /usr/local: the package lands where Debian's
    # python3 looks (/usr/local/lib/python3.X/dist-packages), so no line.
    stage="$prefix/stage"
    make -s -C "$top" install DESTDIR="$stage" > /dev/null
    /usr/bin/python3 -c "import sys; sys.exit(0 if '/usr/local/lib/python$pyver/dist-packages' in sys.path else 1)" &&
        [ -f "$stage/usr/local/lib/python$pyver/dist-packages/wrinkle/__init__.py" ] ||
        { echo "test_install: the default prefix's package is not on python3's path" >&2; exit 1; }
    make -s -C "$top" uninstall DESTDIR="$stage" > /dev/null
    [ "$(find "$stage" -type f | wc -l)" -eq 0 ] ||
        { echo "test_install: uninstall DESTDIR left files" >&2; exit 1; }
    rm -rf "$stage"
fi
make -s -C "$top" uninstall PREFIX="$prefix" >/dev/null
left=$(find "$prefix" -type f ! -name 'example*' ! -name 'quickstart*' ! -name install.txt | wc -l)
[ "$left" -eq 0 ] || { echo "test_install: uninstall left $left files" >&2; exit 1; }
echo "test_install: install, pkg-config build (C, C as C++17, C++17, quick start; shared and static), Python package (PYTHONPATH line; default prefix on python3's path; wrinkle plot), uninstall: ok"
