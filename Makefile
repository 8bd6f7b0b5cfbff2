# libwrinkle build.  `make` (library + tool), `make check`, `make demo`,
# `make bench`, `make install`/`uninstall`, `make clean`.
# Missing Debian packages are installed by scripts/deps.sh when run as root,
# by the targets check, demo, bench and deps* only: plain `make` (and
# `make build`, `install`) never installs anything.

VERSION_H := include/wrinkle/version.h
V_MAJOR := $(shell sed -n 's/^\#define WR_VERSION_MAJOR \([0-9]*\)/\1/p' $(VERSION_H))
V_MINOR := $(shell sed -n 's/^\#define WR_VERSION_MINOR \([0-9]*\)/\1/p' $(VERSION_H))
V_PATCH := $(shell sed -n 's/^\#define WR_VERSION_PATCH \([0-9]*\)/\1/p' $(VERSION_H))
VERSION := $(V_MAJOR).$(V_MINOR).$(V_PATCH)

PREFIX       ?= /usr/local
LIBDIR       ?= $(PREFIX)/lib
INCLUDEDIR   ?= $(PREFIX)/include
BINDIR       ?= $(PREFIX)/bin
PKGCONFIGDIR ?= $(LIBDIR)/pkgconfig
# Debian's python3 searches PREFIX/lib/python3.X/dist-packages for PREFIX
# /usr/local and /usr (X from $(PYTHON); python3 if there is none); for
# another prefix `make install` prints the PYTHONPATH line to use.
PYTHONDIR    ?= $(PREFIX)/lib/python$(PYVER)/dist-packages
DESTDIR      ?=

CC     ?= cc
PYTHON ?= /usr/bin/python3
PYVER  := $(or $(shell $(PYTHON) -c 'import sys; print("%d.%d" % sys.version_info[:2])' 2>/dev/null),3)
OPT    ?= -O2
CSTD   := -std=c11
WARN   := -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes
ifneq ($(CI),)
WERROR ?= 1
endif
ifeq ($(WERROR),1)
WARN += -Werror
endif
ifeq ($(SANITIZE),1)
SANFLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
OPT := -O1
endif

# Open MPI (bin/wrinkle-sweep-mpi) does not free everything at MPI_Finalize:
# those leaks are suppressed by library (scripts/lsan.supp); the slow
# unwinder lets the suppressions see through its unloaded components.
# (Settings from the environment win: check-python's nested makes run
# with the interpreter's ASAN_OPTIONS.)
ifeq ($(SANITIZE),1)
LSAN_OPTIONS ?= suppressions=$(CURDIR)/scripts/lsan.supp:print_suppressions=0
ASAN_OPTIONS ?= fast_unwind_on_malloc=0
export LSAN_OPTIONS ASAN_OPTIONS
endif

# Build flavours live in separate trees, so objects of a sanitizer build and
# of a plain build never mix and switching flavour rebuilds nothing twice:
# plain objects in build/, the library in lib/ and the tools in bin/;
# SANITIZE=1 objects in build/sanitize/ and its library and tools in
# build/sanitize/lib and build/sanitize/bin.
ifeq ($(SANITIZE),1)
B   := build/sanitize
OUT := build/sanitize/
else
B   := build
OUT :=
endif

# Dependency flags (recursive variables: expanded when a recipe runs).
DEP_CFLAGS = $(shell pkg-config --cflags gsl fftw3 nlopt zlib)
DEP_LIBS   = $(shell pkg-config --libs gsl fftw3 nlopt zlib) -lfftw3_omp -lm
CMOCKA_CFLAGS = $(shell pkg-config --cflags cmocka)
CMOCKA_LIBS   = $(shell pkg-config --libs cmocka)

# -MMD -MP: every compile writes its header dependencies next to the object.
BASE_CFLAGS = $(CSTD) $(OPT) -g $(WARN) -MMD -MP -fopenmp -D_POSIX_C_SOURCE=200809L \
              -Iinclude $(SANFLAGS) $(CFLAGS)
LIB_CFLAGS  = $(BASE_CFLAGS) -fPIC -fvisibility=hidden -DWR_BUILDING_LIBRARY \
              $(SRC_INC) $(DEP_CFLAGS)
LDLIBS_ALL  = $(DEP_LIBS) -fopenmp $(SANFLAGS) $(LDFLAGS)

LIB_SRC := $(sort $(wildcard src/*/*.c))
# The library's modules are the folders of src/; their private headers are
# included by name.
SRC_INC := $(patsubst %/,-I%,$(sort $(dir $(wildcard src/*/*.c src/*/*.h))))
LIB_OBJ := $(patsubst src/%.c,$(B)/lib/%.o,$(LIB_SRC))
CLI_SRC := $(sort $(wildcard cli/*.c))
CLI_OBJ := $(patsubst cli/%.c,$(B)/cli/%.o,$(CLI_SRC))
TEST_SRC := $(sort $(wildcard tests/c/test_*.c))
TEST_BIN := $(patsubst tests/c/%.c,$(B)/tests/%,$(TEST_SRC))
TEST_UTIL := $(B)/tests/testutil.o
BENCH_SRC := $(sort $(wildcard bench/bench_*.c))
BENCH_BIN := $(patsubst bench/%.c,$(B)/bench/%,$(BENCH_SRC))

STATIC   := $(OUT)lib/libwrinkle.a
SONAME   := libwrinkle.so.$(V_MAJOR)
SHARED   := $(OUT)lib/libwrinkle.so.$(VERSION)
SOLINK   := $(OUT)lib/libwrinkle.so
PCFILE   := pkgconfig/libwrinkle.pc
TOOL     := $(OUT)bin/wrinkle

.PHONY: all build mpi deps deps-python deps-vtk deps-mpi check check-run check-c \
        check-python check-symbols check-install check-cli check-vts \
        check-headers check-notebook check-docs check-docs-slow check-slow \
        check-examples demo \
        demo-run bench bench-run install uninstall clean valgrind
.DELETE_ON_ERROR:

# ---- top-level targets -----------------------------------------------------
# Only these (not `all`) install missing Debian packages (scripts/deps.sh: as root it
# runs apt-get, otherwise it prints the command): first the installer, then
# a fresh make that sees what was installed (pkg-config flags, MPI).  The
# rules below never run the installer.
SUBMAKE = @$(MAKE) --no-print-directory

all: build
check:
	@scripts/deps.sh core python vtk notebook
	$(SUBMAKE) check-run
demo:
	@scripts/deps.sh core python
	$(SUBMAKE) demo-run
bench:
	@scripts/deps.sh core python
	$(SUBMAKE) bench-run

deps:
	@scripts/deps.sh core
deps-python:
	@scripts/deps.sh core python
deps-vtk:
	@scripts/deps.sh core python vtk
deps-mpi:
	@scripts/deps.sh core mpi

# ---- library and tools -----------------------------------------------------
build: $(STATIC) $(SOLINK) $(TOOL) $(PCFILE)

$(B)/lib/%.o: src/%.c
	@mkdir -p $(@D)
	$(CC) $(LIB_CFLAGS) -c $< -o $@

$(B)/cli/%.o: cli/%.c
	@mkdir -p $(@D)
	$(CC) $(BASE_CFLAGS) -Icli -c $< -o $@

$(STATIC): $(LIB_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	ar rcs $@ $^

$(SHARED): $(LIB_OBJ)
	@mkdir -p $(@D)
	$(CC) -shared -Wl,-soname,$(SONAME) -o $@ $^ $(LDLIBS_ALL)

$(OUT)lib/$(SONAME): $(SHARED)
	ln -sf $(notdir $(SHARED)) $@
$(SOLINK): $(OUT)lib/$(SONAME)
	ln -sf $(SONAME) $@

$(TOOL): $(CLI_OBJ) $(STATIC)
	@mkdir -p $(@D)
	$(CC) $(BASE_CFLAGS) -o $@ $(CLI_OBJ) $(STATIC) $(LDLIBS_ALL)

# Optional MPI sweep driver (mpi/), built only where a test program that
# includes <mpi.h> compiles and links with $(MPICC): Open MPI's runtime
# (openmpi-bin, pulled in by python3-vtk9) brings an mpicc without the
# header, which is in libopenmpi-dev (`make deps-mpi` installs both).  The
# library itself never needs MPI.
MPICC    ?= mpicc
MPI_TOOL := $(OUT)bin/wrinkle-sweep-mpi
HAVE_MPI := $(shell command -v $(MPICC) >/dev/null 2>&1 && \
    printf '\043include <mpi.h>\nint main(void) { return MPI_Finalize(); }\n' | \
    $(MPICC) -x c -o /dev/null - >/dev/null 2>&1 && echo yes)
MPI_CLI_OBJ = $(filter-out $(B)/cli/wrinkle.o,$(CLI_OBJ))
build: $(if $(HAVE_MPI),$(MPI_TOOL))
mpi: $(MPI_TOOL)
$(MPI_TOOL): mpi/wrinkle_sweep_mpi.c $(MPI_CLI_OBJ) $(STATIC)
	@mkdir -p $(@D)
	$(MPICC) $(BASE_CFLAGS) -Icli -o $@ $< $(MPI_CLI_OBJ) $(STATIC) $(LDLIBS_ALL)

$(PCFILE): pkgconfig/libwrinkle.pc.in $(VERSION_H)
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@LIBDIR@|$(LIBDIR)|g' \
	    -e 's|@INCLUDEDIR@|$(INCLUDEDIR)|g' -e 's|@VERSION@|$(VERSION)|g' $< > $@

$(TEST_UTIL): tests/c/testutil.c
	@mkdir -p $(@D)
	$(CC) $(BASE_CFLAGS) $(SRC_INC) $(DEP_CFLAGS) $(CMOCKA_CFLAGS) -c $< -o $@

$(B)/tests/test_%: tests/c/test_%.c $(TEST_UTIL) $(STATIC)
	@mkdir -p $(@D)
	$(CC) $(BASE_CFLAGS) $(SRC_INC) $(DEP_CFLAGS) $(CMOCKA_CFLAGS) -o $@ $< \
	    $(TEST_UTIL) $(STATIC) $(CMOCKA_LIBS) $(LDLIBS_ALL)

$(B)/bench/bench_%: bench/bench_%.c $(STATIC)
	@mkdir -p $(@D)
	$(CC) $(BASE_CFLAGS) -O3 $(SRC_INC) -Icli $(DEP_CFLAGS) -o $@ $< $(STATIC) $(LDLIBS_ALL)

# Header dependencies written by -MMD -MP (absent before the first build).
-include $(wildcard $(B)/lib/*/*.d $(B)/cli/*.d $(B)/tests/*.d $(B)/bench/*.d $(B)/examples/*.d \
                    build/fuzz/lib/*/*.d build/fuzz/cli/*.d build/fuzz/*.d)

# ---- tests -----------------------------------------------------------------
# (The C tests write scratch files below build/tests/ in either flavour.)
check-run: check-headers check-c check-symbols check-cli check-install \
           check-python check-vts check-notebook check-docs check-examples
	@echo "make check: all tests passed"

check-c: $(TEST_BIN) $(TOOL) $(if $(HAVE_MPI),$(MPI_TOOL))
	@mkdir -p build/tests
	@set -e; for t in $(TEST_BIN); do \
	    echo "== $$t"; WRINKLE_TOOL=$(CURDIR)/$(TOOL) $$t; done

# examples/paper_case.c (the paper's case through wr_case_run) on a small
# grid: 40 x 128, a few seconds.
EXAMPLE_BIN := $(B)/examples/paper_case
$(B)/examples/%: examples/%.c $(STATIC)
	@mkdir -p $(@D)
	$(CC) $(BASE_CFLAGS) -o $@ $< $(STATIC) $(LDLIBS_ALL)
check-examples: $(EXAMPLE_BIN)
	@$(EXAMPLE_BIN) 40 128

# Every public header compiles alone, as C11 and as C++17.
CXX ?= c++
PUB_H := include/wrinkle.h $(sort $(wildcard include/wrinkle/*.h))
check-headers:
	@set -e; for h in $(PUB_H); do \
	    printf "#include \"%s\"\ntypedef int wr_check_;\n" $$h | $(CC) -std=c11 $(WARN) -Werror -Iinclude -x c -fsyntax-only -; \
	    printf "#include \"%s\"\ntypedef int wr_check_;\n" $$h | $(CXX) -std=c++17 $(filter-out -Wstrict-prototypes,$(WARN)) -Werror \
	        -Iinclude -x c++ -fsyntax-only -; done; \
	echo "check-headers: $(words $(PUB_H)) headers compile alone as C11 and C++17"

check-symbols: $(SOLINK)
	@scripts/check_symbols.sh $(SOLINK)

# test_plot.sh: `wrinkle plot` runs the Python package (PYTHONPATH for
# the SANITIZE=1 tree, whose library needs the preloaded ASan runtime).
check-cli: $(TOOL)
	@tests/cli/test_cli.sh $(TOOL)
	@tests/cli/test_gl_from.sh $(TOOL)
	@tests/cli/test_si.sh $(TOOL)
	@$(PY_SANENV) PYTHONPATH=$(CURDIR)/python tests/cli/test_plot.sh $(TOOL)

check-install: build
	@WR_SANFLAGS="$(SANFLAGS)" tests/cli/test_install.sh

check-vts: $(TOOL)
	@tests/cli/test_vts.sh $(TOOL)

# Under SANITIZE=1 the interpreter is not instrumented: the ASan runtime is
# preloaded, leak detection (which would report the interpreter's own
# allocations) is off, and so is the free-memory quarantine (it holds freed
# blocks and would defeat the resident-memory growth tests).
PY_SANENV = $(if $(filter 1,$(SANITIZE)),LD_PRELOAD=$(shell $(CC) -print-file-name=libasan.so) ASAN_OPTIONS=detect_leaks=0:quarantine_size_mb=0)
PY_ENV = PYTHONPATH=$(CURDIR)/python WRINKLE_LIBRARY=$(CURDIR)/$(SOLINK) \
         WRINKLE_TOOL=$(CURDIR)/$(TOOL)
check-python: build
	@$(PY_SANENV) $(PY_ENV) $(PYTHON) -m pytest -q tests/python

# The documentation test: every command shown in README.md and docs/ is run,
# checked through its committed JSON or skipped with a reason, and the
# numbers written beside it are compared with its output
# (tests/docs/claims.py); check-docs-slow also re-runs the committed ones.
check-docs: build
	@$(PY_SANENV) $(PY_ENV) $(PYTHON) tests/docs/doccheck.py --tool $(CURDIR)/$(TOOL)
	@$(PY_SANENV) $(PY_ENV) $(PYTHON) tests/docs/doccheck.py --tool $(CURDIR)/$(TOOL) --self-test
check-docs-slow: build
	@$(PY_ENV) $(PYTHON) tests/docs/doccheck.py --tool $(CURDIR)/$(TOOL) --slow

# Slow checks, not part of `make check` (several minutes of CPU): the
# `lowest` protocol from seed 1 must end at or below the imposed m = 34
# state at tau 5, Bo 20, sqrt(Bo eps) 0.03 (docs/relax.md "Protocols").
check-slow: build
	$(PY_ENV) OMP_NUM_THREADS=1 $(PYTHON) studies/protocol_states.py --check lowest

# examples/*.ipynb run headless by Debian's nbconvert (jupyter-nbconvert,
# python3-ipykernel: the python3 kernel is /usr/bin/python3); a failing cell
# (each checks its numbers) fails the target.
NOTEBOOKS := $(sort $(wildcard examples/*.ipynb))
check-notebook: build
	@set -e; out=$$(mktemp -d /tmp/wrinkle-nb.XXXXXX); trap 'rm -rf "$$out"' EXIT; \
	for nb in $(NOTEBOOKS); do \
	    if ! PYDEVD_DISABLE_FILE_VALIDATION=1 MPLBACKEND=Agg $(PY_SANENV) $(PY_ENV) \
	        jupyter nbconvert --to notebook --execute "$$nb" --output-dir "$$out" \
	        > "$$out/log" 2>&1; then cat "$$out/log"; exit 1; fi; \
	    echo "check-notebook: $$nb executed headless"; done

valgrind: $(TEST_BIN) $(TOOL)
	@set -e; for t in $(TEST_BIN); do echo "== valgrind $$t"; \
	    WRINKLE_TOOL=$(CURDIR)/$(TOOL) CMOCKA_TEST_ABORT=1 valgrind --error-exitcode=1 --leak-check=full \
	    --errors-for-leak-kinds=definite,indirect -q $$t; done

# ---- fuzzing (clang libFuzzer + ASan + UBSan) -------------------------------
# `make fuzz` builds every tests/fuzz/fuzz_<name>.c against an instrumented copy of
# the library in build/fuzz/ and runs it FUZZ_SECONDS seconds on the seeds in
# tests/fuzz/corpus/<name>/ (new inputs go to build/fuzz/corpus/<name>/, crashes to
# build/fuzz/artifacts/); extra libFuzzer flags of a target in
# tests/fuzz/<name>.options; FUZZ_RUNS caps the executions per target instead
# (-1: none).  Summary: build/fuzz/summary.txt.  A target that
# crashes is reported and the next one still runs; `make fuzz` fails at the
# end if any did.  `make fuzz-regress` runs each committed input once.
FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 30
FUZZ_RUNS    ?= -1
# (a long run: make fuzz FUZZ_SECONDS=0 FUZZ_RUNS=10000000 -- 0 s is no limit)
FUZZ_SRC  := $(sort $(wildcard tests/fuzz/fuzz_*.c))
FUZZ_BIN  := $(patsubst tests/fuzz/%.c,build/fuzz/%,$(FUZZ_SRC))
FUZZ_OBJ  := $(patsubst src/%.c,build/fuzz/lib/%.o,$(LIB_SRC)) \
             $(patsubst cli/%.c,build/fuzz/cli/%.o,$(filter-out cli/wrinkle.c,$(CLI_SRC)))
FUZZ_SAN   = -fsanitize=address,undefined -fno-sanitize-recover=undefined
FUZZ_CFLAGS = -std=c11 -g -O1 -MMD -MP -fopenmp -D_POSIX_C_SOURCE=200809L -Iinclude \
              '-DCMPLX(x,y)=__builtin_complex((double)(x),(double)(y))' \
              $(SRC_INC) -Icli $(DEP_CFLAGS) $(FUZZ_SAN)

build/fuzz/lib/%.o: src/%.c
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link -c $< -o $@
build/fuzz/cli/%.o: cli/%.c
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link -c $< -o $@
build/fuzz/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz_common.h $(FUZZ_OBJ)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer -o $@ $< $(FUZZ_OBJ) $(DEP_LIBS)

.PHONY: fuzz fuzz-build fuzz-regress
.SECONDARY: $(FUZZ_OBJ)
fuzz-build: $(FUZZ_BIN)
fuzz: fuzz-build
	@mkdir -p build/fuzz/artifacts; : > build/fuzz/summary.txt; failed=""; \
	for b in $(FUZZ_BIN); do n=$${b#build/fuzz/}; n=$${n#fuzz_}; \
	    mkdir -p build/fuzz/corpus/$$n tests/fuzz/corpus/$$n; echo "== fuzz $$n"; \
	    t0=$$(date +%s); \
	    if $$b -max_total_time=$(FUZZ_SECONDS) -runs=$(FUZZ_RUNS) -print_final_stats=1 \
	        $$(cat tests/fuzz/$$n.options 2>/dev/null) \
	        -artifact_prefix=build/fuzz/artifacts/$$n- \
	        build/fuzz/corpus/$$n tests/fuzz/corpus/$$n > build/fuzz/$$n.log 2>&1; \
	    then res="no crash"; else res="CRASH (build/fuzz/$$n.log)"; \
	        failed="$$failed $$n"; tail -40 build/fuzz/$$n.log; fi; \
	    ex=$$(sed -n 's/^stat::number_of_executed_units: *//p' build/fuzz/$$n.log); \
	    rate=$$(sed -n 's/^stat::average_exec_per_sec: *//p' build/fuzz/$$n.log); \
	    nc=$$(ls build/fuzz/corpus/$$n | wc -l); \
	    echo "$$n: $${ex:-?} executions in $$(( $$(date +%s) - t0 )) s" \
	        "($${rate:-?}/s), $$res; working corpus $$nc inputs" \
	        | tee -a build/fuzz/summary.txt; done; \
	if [ -n "$$failed" ]; then echo "make fuzz: crashes in:$$failed" \
	    | tee -a build/fuzz/summary.txt; exit 1; fi

# Each committed seed and regression input (tests/fuzz/corpus/<name>/) run once.
fuzz-regress: fuzz-build
	@failed=""; for b in $(FUZZ_BIN); do n=$${b#build/fuzz/}; n=$${n#fuzz_}; \
	    if $$b $$(cat tests/fuzz/$$n.options 2>/dev/null) tests/fuzz/corpus/$$n/* \
	        > build/fuzz/$$n.regress.log 2>&1; then \
	        echo "fuzz-regress $$n: $$(ls tests/fuzz/corpus/$$n | wc -l) inputs, no crash"; \
	    else echo "fuzz-regress $$n: CRASH (build/fuzz/$$n.regress.log)"; \
	        failed="$$failed $$n"; fi; done; [ -z "$$failed" ]

# ---- demo and benchmarks ---------------------------------------------------
demo-run: build
	@WRINKLE_LIBRARY=$(CURDIR)/$(SOLINK) scripts/demo.sh $(TOOL)

bench-run: build $(BENCH_BIN)
	@WR_BENCH_BIN=$(B)/bench WRINKLE_LIBRARY=$(CURDIR)/$(SOLINK) scripts/bench.sh

# ---- install ---------------------------------------------------------------
install: build
	install -d $(DESTDIR)$(LIBDIR) $(DESTDIR)$(INCLUDEDIR)/wrinkle \
	    $(DESTDIR)$(PKGCONFIGDIR) $(DESTDIR)$(BINDIR)
	install -m 644 $(STATIC) $(DESTDIR)$(LIBDIR)/
	install -m 755 $(SHARED) $(DESTDIR)$(LIBDIR)/
	ln -sf $(notdir $(SHARED)) $(DESTDIR)$(LIBDIR)/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(LIBDIR)/libwrinkle.so
	install -m 644 include/wrinkle.h $(DESTDIR)$(INCLUDEDIR)/
	install -m 644 include/wrinkle/*.h $(DESTDIR)$(INCLUDEDIR)/wrinkle/
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@LIBDIR@|$(LIBDIR)|g' \
	    -e 's|@INCLUDEDIR@|$(INCLUDEDIR)|g' -e 's|@VERSION@|$(VERSION)|g' \
	    pkgconfig/libwrinkle.pc.in > $(DESTDIR)$(PKGCONFIGDIR)/libwrinkle.pc
	install -m 755 $(TOOL) $(DESTDIR)$(BINDIR)/
	@if [ -d python/wrinkle ]; then cd python && find wrinkle -name '*.py' | \
	    while read -r f; do install -D -m 644 "$$f" "$(DESTDIR)$(PYTHONDIR)/$$f" \
	    || exit 1; done; fi
	@if [ -d python/wrinkle ] && [ -z "$(DESTDIR)" ] && ! $(PYTHON) -c 'import os, sys; \
	    d = os.path.realpath("$(PYTHONDIR)"); \
	    sys.exit(0 if d in map(os.path.realpath, filter(None, sys.path)) else 1)' 2>/dev/null; then \
	    echo "make install: $(PYTHON) does not search $(PYTHONDIR); for the Python package:"; \
	    echo "  export PYTHONPATH=$(PYTHONDIR)\$${PYTHONPATH:+:\$$PYTHONPATH}"; fi

uninstall:
	rm -f $(DESTDIR)$(LIBDIR)/libwrinkle.a $(DESTDIR)$(LIBDIR)/$(notdir $(SHARED)) \
	    $(DESTDIR)$(LIBDIR)/$(SONAME) $(DESTDIR)$(LIBDIR)/libwrinkle.so \
	    $(DESTDIR)$(INCLUDEDIR)/wrinkle.h $(DESTDIR)$(PKGCONFIGDIR)/libwrinkle.pc \
	    $(DESTDIR)$(BINDIR)/wrinkle
	rm -rf $(DESTDIR)$(INCLUDEDIR)/wrinkle $(DESTDIR)$(PYTHONDIR)/wrinkle

clean:
	rm -rf build lib bin $(PCFILE) out
