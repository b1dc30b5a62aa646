# Builds the C library and its unit tests.  `make test` runs them.
# The compiler flags are the list in cflags.txt (shared with CMakeLists.txt
# and the cffi build in pysmooth/_build.py), then WERROR, OPENMP and CFLAGS.
# Variables: CC, CFLAGS (extra flags, last on the command line, e.g.
# CFLAGS="-O1 -g -fsanitize=address,undefined"), WERROR (-Werror by default;
# WERROR= lets warnings pass), OPENMP (-fopenmp by default; OPENMP= builds
# the serial library), BUILD (output directory, build by default).
CC ?= cc
CFLAGS ?= -g
WERROR ?= -Werror
OPENMP ?= -fopenmp
BUILD ?= build

HERE := $(dir $(lastword $(MAKEFILE_LIST)))
PS_CFLAGS := $(shell grep -v '^[[:space:]]*\#' $(HERE)cflags.txt)
ifeq ($(strip $(PS_CFLAGS)),)
$(error no flags read from $(HERE)cflags.txt)
endif
FLAGS = $(PS_CFLAGS) $(WERROR) $(OPENMP) $(CFLAGS)

SRC := $(wildcard src/*.c)
OBJ := $(patsubst src/%.c,$(BUILD)/obj/%.o,$(SRC))
TESTS := $(patsubst tests/%.c,$(BUILD)/%,$(wildcard tests/test_*.c))

all: $(BUILD)/libpysmooth.a $(TESTS)

$(BUILD)/obj/%.o: src/%.c include/pysmooth.h $(wildcard src/*.h) cflags.txt
	@mkdir -p $(dir $@)
	$(CC) $(FLAGS) -Iinclude -c $< -o $@

$(BUILD)/libpysmooth.a: $(OBJ)
	ar rcs $@ $^

$(BUILD)/test_%: tests/test_%.c tests/check.h $(BUILD)/libpysmooth.a
	$(CC) $(FLAGS) -Iinclude $< $(BUILD)/libpysmooth.a -lm $(OPENMP) -o $@

test: $(TESTS)
	@fail=0; for t in $(TESTS); do echo "== $$t"; $$t || fail=1; done; exit $$fail

# The flags this Makefile compiles with (tests/test_packaging.py reads them).
print-flags:
	@echo $(FLAGS)

clean:
	rm -rf $(BUILD)

.PHONY: all test clean print-flags
