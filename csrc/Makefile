# Builds the C library and its unit tests.  `make test` runs them.
# Variables: CC, CFLAGS (e.g. CFLAGS="-O1 -g -fsanitize=address,undefined"),
# OPENMP (-fopenmp by default; OPENMP= builds the serial library).
CC ?= cc
CFLAGS ?= -O2 -g
OPENMP ?= -fopenmp
WARN = -std=c99 -Wall -Wextra -pedantic -Werror $(OPENMP)
BUILD ?= build

SRC := $(wildcard src/*.c)
OBJ := $(patsubst src/%.c,$(BUILD)/obj/%.o,$(SRC))
TESTS := $(patsubst tests/%.c,$(BUILD)/%,$(wildcard tests/test_*.c))

all: $(BUILD)/libpysmooth.a $(TESTS)

$(BUILD)/obj/%.o: src/%.c include/pysmooth.h $(wildcard src/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(WARN) $(CFLAGS) -Iinclude -c $< -o $@

$(BUILD)/libpysmooth.a: $(OBJ)
	ar rcs $@ $^

$(BUILD)/test_%: tests/test_%.c tests/check.h $(BUILD)/libpysmooth.a
	$(CC) $(WARN) $(CFLAGS) -Iinclude $< $(BUILD)/libpysmooth.a -lm $(OPENMP) -o $@

test: $(TESTS)
	@fail=0; for t in $(TESTS); do echo "== $$t"; $$t || fail=1; done; exit $$fail

clean:
	rm -rf $(BUILD)

.PHONY: all test clean
