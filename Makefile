# libwrinkle build.  `make` (library + tool), `make check`, `make demo`,
# `make bench`, `make install`/`uninstall`, `make clean`.
# Missing Debian packages are installed by scripts/deps.sh when run as root.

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
PYTHONDIR    ?= $(PREFIX)/lib/python3/dist-packages
DESTDIR      ?=

CC     ?= cc
PYTHON ?= /usr/bin/python3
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

# Dependency flags are computed when a recipe runs, after `deps` has installed
# what is missing (recursive variables are expanded late).
DEP_CFLAGS = $(shell pkg-config --cflags gsl fftw3 nlopt zlib)
DEP_LIBS   = $(shell pkg-config --libs gsl fftw3 nlopt zlib) -lfftw3_omp -lm
CMOCKA_CFLAGS = $(shell pkg-config --cflags cmocka)
CMOCKA_LIBS   = $(shell pkg-config --libs cmocka)

BASE_CFLAGS = $(CSTD) $(OPT) -g $(WARN) -fopenmp -D_POSIX_C_SOURCE=200809L \
              -Iinclude $(SANFLAGS) $(CFLAGS)
LIB_CFLAGS  = $(BASE_CFLAGS) -fPIC -fvisibility=hidden -DWR_BUILDING_LIBRARY \
              -Isrc $(DEP_CFLAGS)
LDLIBS_ALL  = $(DEP_LIBS) -fopenmp $(SANFLAGS) $(LDFLAGS)

LIB_SRC := $(sort $(wildcard src/*.c))
LIB_OBJ := $(patsubst src/%.c,build/lib/%.o,$(LIB_SRC))
CLI_SRC := $(sort $(wildcard cli/*.c))
CLI_OBJ := $(patsubst cli/%.c,build/cli/%.o,$(CLI_SRC))
TEST_SRC := $(sort $(wildcard tests/test_*.c))
TEST_BIN := $(patsubst tests/%.c,build/tests/%,$(TEST_SRC))
TEST_UTIL := build/tests/testutil.o
BENCH_SRC := $(sort $(wildcard bench/bench_*.c))
BENCH_BIN := $(patsubst bench/%.c,build/bench/%,$(BENCH_SRC))

STATIC   := lib/libwrinkle.a
SONAME   := libwrinkle.so.$(V_MAJOR)
SHARED   := lib/libwrinkle.so.$(VERSION)
PCFILE   := pkgconfig/libwrinkle.pc
TOOL     := bin/wrinkle

.PHONY: all deps deps-python deps-vtk deps-mpi check check-c check-python \
        check-symbols check-install check-cli demo bench install uninstall \
        clean valgrind
.DELETE_ON_ERROR:

all: $(STATIC) lib/libwrinkle.so $(TOOL) $(PCFILE)

deps:
	@scripts/deps.sh core
deps-python:
	@scripts/deps.sh core python
deps-vtk:
	@scripts/deps.sh core python vtk
deps-mpi:
	@scripts/deps.sh core mpi

build/lib/%.o: src/%.c $(wildcard include/*.h include/wrinkle/*.h src/*.h) | deps
	@mkdir -p $(@D)
	$(CC) $(LIB_CFLAGS) -c $< -o $@

build/cli/%.o: cli/%.c $(wildcard include/*.h include/wrinkle/*.h cli/*.h) | deps
	@mkdir -p $(@D)
	$(CC) $(BASE_CFLAGS) -Icli -c $< -o $@

$(STATIC): $(LIB_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	ar rcs $@ $^

$(SHARED): $(LIB_OBJ)
	@mkdir -p $(@D)
	$(CC) -shared -Wl,-soname,$(SONAME) -o $@ $^ $(LDLIBS_ALL)

lib/$(SONAME): $(SHARED)
	ln -sf $(notdir $(SHARED)) $@
lib/libwrinkle.so: lib/$(SONAME)
	ln -sf $(SONAME) $@

$(TOOL): $(CLI_OBJ) $(STATIC)
	@mkdir -p $(@D)
	$(CC) $(BASE_CFLAGS) -o $@ $(CLI_OBJ) $(STATIC) $(LDLIBS_ALL)

$(PCFILE): pkgconfig/libwrinkle.pc.in $(VERSION_H)
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@LIBDIR@|$(LIBDIR)|g' \
	    -e 's|@INCLUDEDIR@|$(INCLUDEDIR)|g' -e 's|@VERSION@|$(VERSION)|g' $< > $@

$(TEST_UTIL): tests/testutil.c tests/testutil.h | deps
	@mkdir -p $(@D)
	$(CC) $(BASE_CFLAGS) -Isrc $(DEP_CFLAGS) $(CMOCKA_CFLAGS) -c $< -o $@

build/tests/test_%: tests/test_%.c $(TEST_UTIL) $(STATIC) tests/testutil.h
	@mkdir -p $(@D)
	$(CC) $(BASE_CFLAGS) -Isrc $(DEP_CFLAGS) $(CMOCKA_CFLAGS) -o $@ $< \
	    $(TEST_UTIL) $(STATIC) $(CMOCKA_LIBS) $(LDLIBS_ALL)

build/bench/bench_%: bench/bench_%.c $(STATIC)
	@mkdir -p $(@D)
	$(CC) $(BASE_CFLAGS) -O3 -Isrc $(DEP_CFLAGS) -o $@ $< $(STATIC) $(LDLIBS_ALL)

# ---- tests ---------------------------------------------------------------
check: check-c check-symbols check-cli check-install check-python
	@scripts/test_vts.sh $(TOOL)
	@echo "make check: all tests passed"

check-c: $(TEST_BIN) $(TOOL)
	@set -e; for t in $(TEST_BIN); do \
	    echo "== $$t"; WRINKLE_TOOL=$(CURDIR)/$(TOOL) $$t; done

check-symbols: lib/libwrinkle.so
	@scripts/check_symbols.sh lib/libwrinkle.so

check-cli: $(TOOL)
	@scripts/test_cli.sh $(TOOL)

check-install: all
	@scripts/test_install.sh

check-python: all | deps-python
	@if [ -d python/tests ]; then \
	    PYTHONPATH=$(CURDIR)/python WRINKLE_LIBRARY=$(CURDIR)/lib/libwrinkle.so \
	    $(PYTHON) -m pytest -q python/tests; fi

valgrind: $(TEST_BIN)
	@set -e; for t in $(TEST_BIN); do echo "== valgrind $$t"; \
	    CMOCKA_TEST_ABORT=1 valgrind --error-exitcode=1 --leak-check=full \
	    --errors-for-leak-kinds=definite,indirect -q $$t; done

# ---- demo and benchmarks ---------------------------------------------------
demo: all
	@scripts/demo.sh $(TOOL)

bench: all $(BENCH_BIN) | deps-python
	@scripts/bench.sh

# ---- install ---------------------------------------------------------------
install: all
	install -d $(DESTDIR)$(LIBDIR) $(DESTDIR)$(INCLUDEDIR)/wrinkle \
	    $(DESTDIR)$(PKGCONFIGDIR) $(DESTDIR)$(BINDIR)
	install -m 644 $(STATIC) $(DESTDIR)$(LIBDIR)/
	install -m 755 $(SHARED) $(DESTDIR)$(LIBDIR)/
	ln -sf $(notdir $(SHARED)) $(DESTDIR)$(LIBDIR)/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(LIBDIR)/libwrinkle.so
	install -m 644 include/wrinkle.h $(DESTDIR)$(INCLUDEDIR)/
	install -m 644 include/wrinkle/*.h $(DESTDIR)$(INCLUDEDIR)/wrinkle/
	install -m 644 $(PCFILE) $(DESTDIR)$(PKGCONFIGDIR)/
	install -m 755 $(TOOL) $(DESTDIR)$(BINDIR)/
	@if [ -d python/wrinkle ]; then \
	    install -d $(DESTDIR)$(PYTHONDIR)/wrinkle && \
	    install -m 644 python/wrinkle/*.py $(DESTDIR)$(PYTHONDIR)/wrinkle/; fi

uninstall:
	rm -f $(DESTDIR)$(LIBDIR)/libwrinkle.a $(DESTDIR)$(LIBDIR)/$(notdir $(SHARED)) \
	    $(DESTDIR)$(LIBDIR)/$(SONAME) $(DESTDIR)$(LIBDIR)/libwrinkle.so \
	    $(DESTDIR)$(INCLUDEDIR)/wrinkle.h $(DESTDIR)$(PKGCONFIGDIR)/libwrinkle.pc \
	    $(DESTDIR)$(BINDIR)/wrinkle
	rm -rf $(DESTDIR)$(INCLUDEDIR)/wrinkle $(DESTDIR)$(PYTHONDIR)/wrinkle

clean:
	rm -rf build lib bin $(PCFILE) out
