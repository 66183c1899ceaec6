# Builds the shorefix C examples against the Rust library, static and shared.
#
#   make                 # all programs into build/
#   make run             # build and run the example both ways
#   make LIBDIR=../../target/release   # after a plain `cargo build -p shorefix-ffi --release`
#
# The flags are the pkg-config-style ones of README.md:
#   Cflags:         -I$(ROOT)/include
#   Libs (shared):  -L$(LIBDIR) -lshorefix_ffi   (SONAME libshorefix.so.0)
#   Libs (static):  $(LIBDIR)/libshorefix_ffi.a + Libs.private
#   Libs.private:   -lpthread -ldl -lm  (`cargo rustc ... -- --print native-static-libs`
#                   lists the full set: -lgcc_s -lutil -lrt -lpthread -lm -ldl -lc)
# The installed library (libshorefix, with pkg-config and CMake files) is
# built by the CMakeLists.txt at the repository root; examples/c-downstream
# uses it.

ROOT    ?= ../..
LIBDIR  ?= $(ROOT)/target/ffi/release
BUILD   ?= build
CC      ?= cc
OPT     ?= -O2 -g
CFLAGS  += -std=c11 -Wall -Wextra -Werror -pedantic $(OPT)

SHOREFIX_CFLAGS       = -I$(ROOT)/include
SHOREFIX_LIBS_PRIVATE = -lpthread -ldl -lm
SHOREFIX_LIBS_STATIC  = $(LIBDIR)/libshorefix_ffi.a $(SHOREFIX_LIBS_PRIVATE)
# The shared library's SONAME is libshorefix.so.0 (the installed name): the
# programs look for that name at run time, so build/ holds it as a link to
# cargo's libshorefix_ffi.so and is their rpath.
SHOREFIX_SONAME       = libshorefix.so.0
SHOREFIX_LIBS_SHARED  = -L$(LIBDIR) -lshorefix_ffi -Wl,-rpath,$(abspath $(BUILD)) -lm

PROGRAMS = example status_test bench lut_example
STATIC   = $(PROGRAMS:%=$(BUILD)/%-static)
SHARED   = $(PROGRAMS:%=$(BUILD)/%-shared)
HEADER   = $(ROOT)/include/shorefix.h

.PHONY: all run clean
all: $(STATIC) $(SHARED)

$(BUILD):
	mkdir -p $@

$(BUILD)/%-static: %.c $(HEADER) $(LIBDIR)/libshorefix_ffi.a | $(BUILD)
	$(CC) $(CFLAGS) $(SHOREFIX_CFLAGS) -o $@ $< $(SHOREFIX_LIBS_STATIC)

$(BUILD)/$(SHOREFIX_SONAME): $(LIBDIR)/libshorefix_ffi.so | $(BUILD)
	ln -sf $(abspath $<) $@

$(BUILD)/%-shared: %.c $(HEADER) $(LIBDIR)/libshorefix_ffi.so $(BUILD)/$(SHOREFIX_SONAME) | $(BUILD)
	$(CC) $(CFLAGS) $(SHOREFIX_CFLAGS) -o $@ $< $(SHOREFIX_LIBS_SHARED)

run: $(BUILD)/example-static $(BUILD)/example-shared
	$(BUILD)/example-static
	$(BUILD)/example-shared

clean:
	rm -rf $(BUILD)
